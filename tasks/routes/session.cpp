// The road-network task (session.h): the graph + trips document with whole-snapshot undo, its
// files, presets and edits, learning runs, script commands and the report. The scene, the
// pointer and the predictions are in session_draw.cpp.

#include "tasks/routes/session.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "tasks/routes/learning.h"

namespace apprentice::tasks::routes {

std::unique_ptr<Task> MakeRoutesTask() { return std::make_unique<RoutesTask>(); }

RoutesTask::RoutesTask() : theta_(TimeWeights()) {
  if (Status s = OpenPreset("city"); !s) Say(s.error().message, true);
}

void RoutesTask::Say(std::string text, bool error) {
  message_ = std::move(text), message_error_ = error;
  if (host().say) host().say(message_, error);
}

std::vector<TaskPreset> RoutesTask::Presets() const {
  return {{"city", "Seeded city with 400 simulated taxi trips"}, {"city-empty", "Seeded city, no trips"},
          {"blank", "Blank map: draw intersections and roads (E)"}};
}

void RoutesTask::ClearScene() {
  demo_.clear(), demo_start_ = -1, predict_node_ = -1;
  predicted_.clear(), predicted_p_.clear(), posterior_.clear(), continuation_.clear(), candidates_.clear();
}

void RoutesTask::ReplaceDocument(Doc doc) {
  ClearScene();
  doc.graph_id = versions_.NewId();
  doc.trips_id = versions_.NewId();
  doc_ = std::move(doc);
  versions_.Saved({doc_.graph_id, doc_.trips_id});
  undo_.Clear();
  versions_.Changed();
  if (host().document_changed) host().document_changed();
}

Status RoutesTask::OpenPreset(const std::string& id) {
  if (id != "city" && id != "city-empty" && id != "blank") return Error{"no routes preset \"" + id + "\" (city, city-empty, blank)"};
  Doc doc;
  if (id == "blank") {
    doc.graph.name = "drawn-city";
  } else {
    Result<RoadGraph> g = LoadGraph(AssetPath("routes/city.json"));
    if (!g) return g.error();
    doc.graph = std::move(*g);
  }
  if (id == "city") {
    Result<std::vector<Trip>> trips = LoadTrips(AssetPath("routes/trips.json"), doc.graph);
    if (!trips) return trips.error();
    doc.trips = std::move(*trips);
  }
  ReplaceDocument(std::move(doc));
  path_.clear(), trips_path_.clear();
  SetWeights(TimeWeights(), "time-based");
  learned_ = false;
  if (id == "blank") SetDrawing(true);
  else if (drawing_) SetDrawing(false);
  Say("opened the preset " + id + (id == "blank" ? ": click to place intersections, drag to join them" : ""));
  return Status::Ok();
}

Status RoutesTask::Open(const std::string& path) {
  // an OpenStreetMap extract is imported: it has no document path (saving asks for a .json)
  const bool osm = IsOsmPath(path);
  Result<RoadGraph> g = osm ? ImportOsm(path) : LoadGraph(path);
  if (!g) return g.error();
  Doc doc;
  doc.graph = std::move(*g);
  const std::string summary = std::to_string(doc.graph.nodes.size()) + " intersections, " + std::to_string(doc.graph.roads.size()) + " roads";
  ReplaceDocument(std::move(doc));
  path_ = osm ? std::string() : path, trips_path_.clear();
  // the file's name, not its path: the message shares the status bar at 1024 px
  Say((osm ? "imported " : "opened ") + std::filesystem::path(path).filename().string() + " (" + summary + ")");
  return Status::Ok();
}

Status RoutesTask::Save(const std::string& path) {
  if (Status s = SaveGraph(path, doc_.graph); !s) return s;
  path_ = path;
  versions_.SavedWorld(doc_.graph_id);
  Say("saved the road graph to " + path);
  return Status::Ok();
}

Status RoutesTask::OpenDemonstrations(const std::string& path) {
  Result<std::vector<Trip>> trips = LoadTrips(path, doc_.graph);
  if (!trips) return trips.error();
  ClearScene();
  Doc before = doc_;
  doc_.trips = std::move(*trips);
  Commit(std::move(before), "open trips", false, true);
  trips_path_ = path;
  versions_.SavedDemos(doc_.trips_id);
  return Status::Ok();
}

Status RoutesTask::SaveDemonstrations(const std::string& path) {
  if (doc_.trips.empty()) return Error{"no trips to save: demonstrate one (click an origin and waypoints)"};
  if (Status s = SaveTrips(path, doc_.trips, doc_.graph.name); !s) return s;
  trips_path_ = path;
  versions_.SavedDemos(doc_.trips_id);
  Say("saved " + std::to_string(doc_.trips.size()) + " trip(s) to " + path);
  return Status::Ok();
}

void RoutesTask::Commit(Doc before, std::string label, bool graph_changed, bool trips_changed) {
  if (graph_changed) doc_.graph_id = versions_.NewId();
  if (trips_changed) doc_.trips_id = versions_.NewId();
  Say(label);
  undo_.Push(std::move(before), std::move(label));
  versions_.Changed();
  if (host().document_changed) host().document_changed();
}

bool RoutesTask::Restore(bool undo) {
  if (!(undo ? undo_.CanUndo() : undo_.CanRedo())) return false;
  ClearScene();
  auto restored = undo ? undo_.Undo(std::move(doc_)) : undo_.Redo(std::move(doc_));
  doc_ = std::move(restored->first);
  versions_.Changed();
  if (host().document_changed) host().document_changed();
  Say((undo ? "undid " : "redid ") + restored->second);
  return true;
}

std::shared_ptr<const PathModel> RoutesTask::Model() const {
  if (!model_ || model_graph_id_ != doc_.graph_id) {
    model_ = std::make_shared<const PathModel>(doc_.graph);
    model_graph_id_ = doc_.graph_id;
  }
  return model_;
}

std::vector<std::string> RoutesTask::EditKinds() const {
  return {"add-simulated-trip", "delete-trip", "toggle-construction", "add-intersection", "add-road", "set-road-type"};
}

Status RoutesTask::ApplyEdit(const std::string& kind, uint64_t seed) {
  if (kind == "add-simulated-trip") {
    SimulationOptions o;
    o.trips = 1, o.seed = seed + 1000, o.horizon = kHorizon;
    std::vector<Trip> t = SimulateTrips(*Model(), HiddenWeights(), o);
    if (t.empty()) return Error{"no simulated trip fits this road graph"};
    t[0].driver = "simulated-seed-" + std::to_string(seed);
    ClearScene();
    Doc before = doc_;
    doc_.trips.push_back(std::move(t[0]));
    Commit(std::move(before), "add a simulated trip", false, true);
    return Status::Ok();
  }
  if (kind == "delete-trip") {
    if (doc_.trips.empty()) return Error{"no trip to delete"};
    ClearScene();
    Doc before = doc_;
    const size_t i = seed % doc_.trips.size();
    doc_.trips.erase(doc_.trips.begin() + static_cast<std::ptrdiff_t>(i));
    Commit(std::move(before), "delete trip " + std::to_string(i + 1), false, true);
    return Status::Ok();
  }
  if (kind == "toggle-construction") {
    if (doc_.graph.roads.empty()) return Error{"no road to put under construction"};
    ClearScene();
    Doc before = doc_;
    Road& r = doc_.graph.roads[seed % doc_.graph.roads.size()];
    r.construction = !r.construction;
    Commit(std::move(before), std::string(r.construction ? "construction on road " : "no construction on road ") +
                                  std::to_string(seed % doc_.graph.roads.size()),
           true, false);
    return Status::Ok();
  }
  // the drawing tools (session_edit.cpp)
  const size_t n = doc_.graph.nodes.size();
  if (kind == "add-intersection")
    return AddIntersection(static_cast<double>(seed % 2000) - 200.0, static_cast<double>((seed / 2000) % 2000) - 200.0);
  if (kind == "add-road") {
    // from the seed's intersection to the nearest one it has no road to
    if (n < 2) return Error{"two intersections are needed for a road"};
    const int a = static_cast<int>(seed % n);
    int best = -1;
    double d = std::numeric_limits<double>::infinity();
    for (size_t b = 0; b < n; ++b) {
      if (static_cast<int>(b) == a) continue;
      bool joined = false;
      for (const Road& r : doc_.graph.roads) joined |= r.from == a && r.to == static_cast<int>(b);
      const double e = std::hypot(doc_.graph.nodes[b].x - doc_.graph.nodes[static_cast<size_t>(a)].x,
                                  doc_.graph.nodes[b].y - doc_.graph.nodes[static_cast<size_t>(a)].y);
      if (!joined && e < d) d = e, best = static_cast<int>(b);
    }
    if (best < 0) return Error{"intersection " + std::to_string(a) + " has a road to every other one"};
    return AddRoad(a, best, seed % 3 == 0);
  }
  if (kind == "set-road-type") {
    if (doc_.graph.roads.empty()) return Error{"no road to set"};
    const int r = static_cast<int>(seed % doc_.graph.roads.size());
    return SetRoad(r, static_cast<RoadType>((static_cast<int>(doc_.graph.roads[static_cast<size_t>(r)].type) + 1) % kNumRoadTypes),
                   std::nullopt, std::nullopt);
  }
  return Error{"routes: no edit \"" + kind + "\" (" + [&] {
    std::string all;
    for (const std::string& k : EditKinds()) all += (all.empty() ? "" : ", ") + k;
    return all;
  }() + ")"};
}

std::vector<learners::LearnerInfo> RoutesTask::Learners() const { return RouteLearners(); }

Result<learners::BuiltRun> RoutesTask::BuildRun(const learners::LearnerInfo& info, const learners::ParamValues& params) {
  if (doc_.trips.empty()) return Error{"no trips to learn from: demonstrate one or open the city preset"};
  auto model = Model();
  Result<std::unique_ptr<learners::Learner>> learner = MakeRouteLearner(info.id, params, model, doc_.trips, kHorizon);
  if (!learner) return learner.error();
  learners::BuiltRun built;
  built.run = std::make_unique<learners::LearnerRun>();
  learners::LearnerRun& run = *built.run;
  run.learner_id = info.id;
  run.params = params;
  run.feature_names = FeatureNames();
  run.mu_expert = RouteObjective(*model, doc_.trips, kHorizon).empirical();
  run.scaled = false;
  bool simulated = true;
  for (const Trip& t : doc_.trips) simulated = simulated && t.driver.rfind("simulated", 0) == 0;
  if (simulated) run.true_weights = HiddenWeights();
  auto it = params.find("iterations");
  run.budget = static_cast<int>(it != params.end() ? it->second : info.Param("iterations")->default_value);
  run.document_version = versions_.version();
  run.task_data = std::shared_ptr<const PathModel>(model);
  built.learner = std::move(*learner);
  return built;
}

void RoutesTask::ShowLearning(const learners::LearnerRun* run, const learners::RecordPtr& record, bool scene_follows,
                              bool refresh) {
  (void)refresh;
  if (!run || !scene_follows || !record || record->weights.size() != kNumFeatures) return;
  if (learned_ && record->weights == theta_) return;
  SetWeights(record->weights, run->learner_id + " iteration " + std::to_string(record->iteration));
  learned_ = true;
}

std::optional<Status> RoutesTask::Command(const std::vector<std::string>& words, const CommandPaths& paths) {
  (void)paths;
  if (words.empty()) return std::nullopt;
  const std::string& c = words[0];
  auto node = [&](size_t i) -> Result<int> {
    // "X Y" in metres: the nearest intersection
    if (words.size() < i + 2) return Error{c + ": expected X Y (metres)"};
    char *e1 = nullptr, *e2 = nullptr;
    const double x = std::strtod(words[i].c_str(), &e1), y = std::strtod(words[i + 1].c_str(), &e2);
    if (*e1 != '\0' || *e2 != '\0' || !std::isfinite(x) || !std::isfinite(y) || std::abs(x) > 1e8 || std::abs(y) > 1e8)
      return Error{c + ": X and Y must be numbers (metres)"};
    const int n = NearestNode({static_cast<float>(x), static_cast<float>(y)});
    if (n < 0) return Error{c + ": the graph has no intersections"};
    return n;
  };
  if (c == "routes-waypoint" || c == "routes-predict") {
    Result<int> n = node(1);
    if (!n) return Status{n.error()};
    return c == "routes-waypoint" ? AddWaypoint(*n) : PredictFrom(*n);
  }
  // drawing the map (session_edit.cpp): points in metres; a road is the one nearest the point
  auto number = [&](size_t i, double* out) {
    char* e = nullptr;
    *out = i < words.size() ? std::strtod(words[i].c_str(), &e) : NAN;
    return i < words.size() && *e == '\0' && std::isfinite(*out) && std::abs(*out) <= 1e8;
  };
  auto road_at = [&](size_t i) -> Result<int> {
    double x = 0, y = 0;
    if (!number(i, &x) || !number(i + 1, &y)) return Error{c + ": expected X Y (metres)"};
    const int r = NearestRoad({static_cast<float>(x), static_cast<float>(y)}, 50.0);
    if (r < 0) return Error{c + ": no road within 50 m of (" + words[i] + ", " + words[i + 1] + ")"};
    return r;
  };
  if (c == "routes-draw") {
    if (words.size() != 2 || (words[1] != "on" && words[1] != "off")) return Status{Error{"routes-draw on|off"}};
    return SetDrawing(words[1] == "on"), Status::Ok();
  }
  if (c == "routes-node") {
    double x = 0, y = 0;
    if (words.size() != 3 || !number(1, &x) || !number(2, &y)) return Status{Error{"routes-node X Y (metres)"}};
    return AddIntersection(x, y);
  }
  if (c == "routes-road") {
    if (words.size() != 5 && !(words.size() == 6 && words[5] == "one-way")) return Status{Error{"routes-road X1 Y1 X2 Y2 [one-way]"}};
    Result<int> a = node(1), b = node(3);
    if (!a) return Status{a.error()};
    if (!b) return Status{b.error()};
    return AddRoad(*a, *b, words.size() == 6);
  }
  if (c == "routes-set") {
    Result<int> r = road_at(1);
    if (!r) return Status{r.error()};
    double v = 0;
    if (words.size() != 5) return Status{Error{"routes-set X Y type highway|arterial|street|ramp | speed KMH | lanes N"}};
    if (words[3] == "type") {
      RoadType t;
      if (!RoadTypeFromName(words[4], &t)) return Status{Error{"routes-set: type highway, arterial, street or ramp"}};
      return SetRoad(*r, t, std::nullopt, std::nullopt);
    }
    if (words[3] == "speed" && number(4, &v)) return SetRoad(*r, std::nullopt, v, std::nullopt);
    if (words[3] == "lanes" && number(4, &v) && v == std::floor(v)) return SetRoad(*r, std::nullopt, std::nullopt, static_cast<int>(v));
    return Status{Error{"routes-set X Y type T | speed KMH | lanes N"}};
  }
  if (c == "routes-one-way" || c == "routes-delete-road") {
    Result<int> r = road_at(1);
    if (!r) return Status{r.error()};
    if (c == "routes-one-way") return ToggleOneWay(*r);
    std::vector<int> both = {*r};
    if (const int twin = TwinOf(*r); twin >= 0) both.push_back(twin);
    return DeleteRoads(both, "delete road " + std::to_string(*r));
  }
  if (c == "routes-finish") {
    if (words.size() > 1 && words[1] == "discard") return FinishTrip(false);
    return FinishTrip(true);
  }
  if (c == "routes-weights") {
    const std::string w = words.size() > 1 ? words[1] : "";
    if (w == "hidden") return SetWeights(HiddenWeights(), "the drivers' hidden weights"), Status::Ok();
    if (w == "time") return SetWeights(TimeWeights(), "time-based"), Status::Ok();
    if (w == "learn") {
      if (doc_.trips.empty()) return Status{Error{"routes-weights learn: no trips"}};
      auto learner = MakeRouteLearner("routes-maxent", {}, Model(), doc_.trips, kHorizon);
      if (!learner) return Status{learner.error()};
      if (Status s = learners::RunToCompletion(**learner, std::stop_token()); !s) return s;
      SetWeights((*learner)->Learned().weights, "routes-maxent (learned)");
      learned_ = true;
      return Status::Ok();
    }
    return Status{Error{"routes-weights hidden|time|learn"}};
  }
  return std::nullopt;
}

std::optional<std::string> RoutesTask::ExpectValue(const std::string& what) const {
  if (what == "demos" || what == "trips") return std::to_string(doc_.trips.size());
  if (what == "undo") return undo_.UndoLabel();
  if (what == "demonstrating") return std::to_string(demo_.size());
  return std::nullopt;
}

engine::Json RoutesTask::Report() const {
  using engine::Json;
  Json weights = Json::object();
  for (int k = 0; k < kNumFeatures; ++k) weights[FeatureNames()[static_cast<size_t>(k)]] = theta_[k];
  Json out{{"graph", doc_.graph.name},
           {"intersections", doc_.graph.nodes.size()},
           {"roads", doc_.graph.roads.size()},
           {"trips", doc_.trips.size()},
           {"weights", weights_label_},
           {"theta", weights}};
  if (!demo_.empty()) out["demonstrating"] = demo_;
  if (!posterior_.empty()) {
    Json post = Json::array();
    for (size_t c = 0; c < candidates_.size(); ++c) post.push_back(Json{{"road", candidates_[c]}, {"p", posterior_[c]}});
    out["destination_posterior"] = post;
  }
  if (!predicted_.empty()) out["predicted"] = predicted_;
  return out;
}

}  // namespace apprentice::tasks::routes
