// The highway task (session.h): the road + demonstrations document with whole-snapshot undo, its
// files, presets and edits, learning runs and the report. Driving, replay and the learned driver
// are in session_drive.cpp, the scene in session_draw.cpp.

#include "tasks/highway/session.h"

#include <filesystem>

#include "engine/hash.h"
#include "tasks/highway/drivers.h"
#include "tasks/imitation_run.h"
#include "tasks/highway/mdp.h"

namespace apprentice::tasks::highway {

std::unique_ptr<Task> MakeHighwayTask() { return std::make_unique<HighwayTask>(); }

Eigen::VectorXd StyleWeights(const std::string& style) {
  // order: off-road left, left, middle, right, off-road right, car −7 … −1, collision, car +1, +2
  Eigen::VectorXd w = Eigen::VectorXd::Zero(kNumFeatures);
  if (style == "nice") {
    w.head(5) << -0.4, 0.0, 0.1, 0.2, -0.3;
    w[kCollisionFeature] = -1.0;
    w[DistanceFeature(1)] = -0.5, w[DistanceFeature(2)] = -0.3;  // keep a gap to the car ahead
  } else if (style == "nasty") {
    w.head(5) << -0.3, 0.0, 0.0, 0.0, -0.3;
    w[kCollisionFeature] = 1.0;
  } else if (style == "right-lane-nice") {
    w.head(5) << -0.5, -0.3, -0.2, 0.4, 0.1;
    w[kCollisionFeature] = -1.0;
    w[DistanceFeature(1)] = -0.5, w[DistanceFeature(2)] = -0.3;
  } else if (style == "right-lane-nasty") {
    w.head(5) << -0.5, -0.3, -0.2, 0.0, 0.3;
    w[kCollisionFeature] = 1.0;
  } else if (style == "middle-lane") {
    w[2] = 1.0;
  } else {
    return {};
  }
  return w;
}

HighwayTask::HighwayTask() {
  if (Status s = OpenPreset("nice"); !s) Say(s.error().message, true);
}

HighwayTask::~HighwayTask() = default;

void HighwayTask::Say(std::string text, bool error) {
  message_ = std::move(text), message_error_ = error;
  if (host().say) host().say(message_, error);
}

std::vector<TaskPreset> HighwayTask::Presets() const {
  std::vector<TaskPreset> out;
  for (const std::string& style : StyleNames()) out.push_back({style, "Training road: " + StyleLabel(style) + " demonstration"});
  out.push_back({"empty", "Training road, no demonstration"});
  return out;
}

void HighwayTask::ReplaceDocument(Doc doc) {
  Stop();
  doc.road_id = versions_.NewId();
  doc.demos_id = versions_.NewId();
  doc_ = std::move(doc);
  versions_.Saved({doc_.road_id, doc_.demos_id});
  undo_.Clear();
  versions_.Changed();
  if (host().document_changed) host().document_changed();
}

Status HighwayTask::OpenPreset(const std::string& id) {
  bool known = false;
  std::string ids;
  for (const TaskPreset& p : Presets()) known = known || p.id == id, ids += (ids.empty() ? "" : ", ") + p.id;
  if (!known) return Error{"no highway preset \"" + id + "\" (" + ids + ")"};
  Result<Road> road = LoadRoad(AssetPath("highway/training.json"));
  if (!road) return road.error();
  Doc doc;
  doc.road = std::move(*road);
  if (id != "empty") {
    Result<std::vector<Demonstration>> demos = LoadDemonstrations(AssetPath("highway/demos-" + id + ".json"));
    if (!demos) return demos.error();
    doc.demos = std::move(*demos);
  }
  ReplaceDocument(std::move(doc));
  path_.clear();
  demos_path_.clear();
  Say("opened the preset " + id);
  return Status::Ok();
}

Status HighwayTask::Open(const std::string& path) {
  Result<Road> road = LoadRoad(path);
  if (!road) return road.error();
  Doc doc;
  doc.road = std::move(*road);
  ReplaceDocument(std::move(doc));
  path_ = path;
  demos_path_.clear();
  Say("opened " + path);
  return Status::Ok();
}

Status HighwayTask::Save(const std::string& path) {
  if (Status s = SaveRoad(path, doc_.road); !s) return s;
  path_ = path;
  versions_.SavedWorld(doc_.road_id);
  Say("saved the road to " + path);
  return Status::Ok();
}

Status HighwayTask::OpenDemonstrations(const std::string& path) {
  Result<std::vector<Demonstration>> demos = LoadDemonstrations(path);
  if (!demos) return demos.error();
  Stop();
  Doc before = doc_;
  doc_.demos = std::move(*demos);
  Commit(std::move(before), "open demonstrations", false, true);
  demos_path_ = path;
  versions_.SavedDemos(doc_.demos_id);
  return Status::Ok();
}

Status HighwayTask::SaveDemonstrations(const std::string& path) {
  if (doc_.demos.empty()) return Error{"no demonstrations to save: drive one (arrow keys) or add a style's"};
  if (Status s = highway::SaveDemonstrations(path, doc_.demos, doc_.road.name); !s) return s;
  demos_path_ = path;
  versions_.SavedDemos(doc_.demos_id);
  Say("saved " + std::to_string(doc_.demos.size()) + " demonstration(s) to " + path);
  return Status::Ok();
}

void HighwayTask::Commit(Doc before, std::string label, bool road_changed, bool demos_changed) {
  if (road_changed) doc_.road_id = versions_.NewId();
  if (demos_changed) doc_.demos_id = versions_.NewId();
  Say(label);
  undo_.Push(std::move(before), std::move(label));
  versions_.Changed();
  if (host().document_changed) host().document_changed();
}

bool HighwayTask::Restore(bool undo) {
  if (!(undo ? undo_.CanUndo() : undo_.CanRedo()) || mode_ == Mode::kDriving) return false;
  Stop();
  auto restored = undo ? undo_.Undo(std::move(doc_)) : undo_.Redo(std::move(doc_));
  doc_ = std::move(restored->first);
  versions_.Changed();
  if (host().document_changed) host().document_changed();
  Say((undo ? "undid " : "redid ") + restored->second);
  return true;
}

std::vector<std::string> HighwayTask::EditKinds() const {
  return {"add-style-demonstration", "delete-demonstration", "traffic-spacing"};
}

Status HighwayTask::ApplyEdit(const std::string& kind, uint64_t seed) {
  if (kind == "add-style-demonstration") return AddStyleDemonstration(StyleNames()[seed % StyleNames().size()]);
  if (kind == "delete-demonstration") {
    if (doc_.demos.empty()) return Error{"no demonstration to delete"};
    return DeleteDemonstration(static_cast<int>(seed % doc_.demos.size()));
  }
  if (kind == "traffic-spacing") {
    // denser or sparser traffic: the spacing's upper bound by ±10 m within the valid range
    Doc before = doc_;
    TrafficSettings& t = doc_.road.traffic;
    const double step = seed % 2 == 0 ? -10.0 : 10.0;
    t.gap_hi = t.gap_hi + step >= t.gap_lo ? t.gap_hi + step : t.gap_hi + 10.0;
    if (Status s = t.Validate(); !s) {
      doc_ = std::move(before);
      return s;
    }
    Commit(std::move(before), "traffic spacing up to " + std::to_string(static_cast<int>(t.gap_hi)) + " m", true, false);
    return Status::Ok();
  }
  return Error{"highway: no edit \"" + kind + "\" (" + [this] {
    std::string k;
    for (const std::string& e : EditKinds()) k += (k.empty() ? "" : ", ") + e;
    return k;
  }() + ")"};
}

Status HighwayTask::AddStyleDemonstration(const std::string& style) {
  if (mode_ == Mode::kDriving) return Error{"finish the drive first (Enter keeps it, Escape discards it)"};
  Result<Demonstration> demo = RecordStyle(style, doc_.road);
  if (!demo) return demo.error();
  Doc before = doc_;
  doc_.demos.push_back(std::move(*demo));
  Commit(std::move(before), "add the " + StyleLabel(style) + " demonstration", false, true);
  return Status::Ok();
}

Status HighwayTask::DeleteDemonstration(int i) {
  if (i < 0 || i >= static_cast<int>(doc_.demos.size()))
    return Error{"no demonstration " + std::to_string(i + 1) + " (1.." + std::to_string(doc_.demos.size()) + ")"};
  Stop();
  Doc before = doc_;
  doc_.demos.erase(doc_.demos.begin() + i);
  Commit(std::move(before), "delete demonstration " + std::to_string(i + 1), false, true);
  return Status::Ok();
}

std::shared_ptr<const engine::TabularMdp> HighwayTask::Mdp() const {
  if (!mdp_ || !(mdp_traffic_ == doc_.road.traffic)) {
    Result<engine::TabularMdp> mdp = BuildHighwayMdp(doc_.road.traffic);
    mdp_ = mdp ? std::make_shared<const engine::TabularMdp>(std::move(*mdp)) : nullptr;
    mdp_traffic_ = doc_.road.traffic;
  }
  return mdp_;
}

Result<learners::BuiltRun> HighwayTask::BuildRun(const learners::LearnerInfo& info, const learners::ParamValues& params) {
  // behavioural cloning and the DAgger family drive the road's Environment (tasks/imitation_run.h)
  if (info.requirements.environment) return BuildImitationRun(*this, info, params, versions_.version());
  return BuildHighwayRun(doc_.road, doc_.demos, Mdp(), info, params, versions_.version());
}

void HighwayTask::ShowLearning(const learners::LearnerRun* run, const learners::RecordPtr& record, bool scene_follows,
                               bool refresh) {
  (void)refresh;
  if (!run || !scene_follows || !run->snapshot) return;
  // π̃: the policy closest to μ̂_E so far (Abbeel & Ng's pick), with its weights
  const learners::LearnedResult& learned = run->snapshot->learned;
  if (learned.policies.empty()) return;
  const int k = learned.closest_single >= 0 ? learned.closest_single : static_cast<int>(learned.policies.size()) - 1;
  if (learned_policy_ == learned.policies[static_cast<size_t>(k)]) return;
  learned_policy_ = learned.policies[static_cast<size_t>(k)];
  learned_weights_ = record ? record->weights : learned.weights;
  learned_label_ = run->learner_id + " π(" + std::to_string(k) + ")";
}

bool HighwayTask::LearningStarted(bool run, bool scene_follows) {
  (void)run, (void)scene_follows;
  return false;  // the scene shows the learned driver when asked (DriveLearned), not a path
}

std::optional<std::string> HighwayTask::ExpectValue(const std::string& what) const {
  if (what == "demos") return std::to_string(doc_.demos.size());
  if (what == "undo") return undo_.UndoLabel();
  if (what == "mode") {
    static const char* kModes[] = {"idle", "driving", "replay", "learned"};
    return kModes[static_cast<int>(mode_)];
  }
  if (what == "collisions") return std::to_string(sim_ ? sim_->collisions() : 0);
  return std::nullopt;
}

engine::Json HighwayTask::Report() const {
  using engine::Json;
  Json demos = Json::array();
  for (const Demonstration& d : doc_.demos)
    demos.push_back(Json{{"driver", d.driver}, {"seed", d.seed}, {"samples", d.actions.size()}, {"collisions", Drive(d).collisions}});
  Json out{{"road", doc_.road.name}, {"demonstrations", demos}};
  static const char* kModes[] = {"idle", "driving", "replay", "learned"};
  out["mode"] = kModes[static_cast<int>(mode_)];
  if (sim_) out["drive"] = Json{{"steps", sim_->steps()}, {"collisions", sim_->collisions()}, {"lane", LaneNames()[static_cast<size_t>(sim_->lane())]}};
  return out;
}

std::optional<uint64_t> HighwayTask::ContentHash() const {
  // what Save and SaveDemonstrations write (a road and a few 1,200-step drives: small)
  engine::Fnv1a h;
  h.AddBytes(RoadToJson(doc_.road).dump());
  h.AddBytes(DemosToJson(doc_.demos, doc_.road.name).dump());
  return h.Value();
}

}  // namespace apprentice::tasks::highway
