// The parking-lot task's scene: the lot, the demonstrations, the car, tool previews, the planned
// behaviour of the timeline's iteration, the legend, caption and status (session.h).

#include "tasks/parking_lot/session.h"

#include "engine/palette.h"

#include "tasks/parking_lot/session_internal.h"

namespace apprentice::tasks::parking {

using namespace detail;

// ---- drawing ----

namespace {

void Outline(const std::vector<pk::Vec2>& pts, uint32_t color, float width, engine::DrawList* out) {
  engine::Polyline l;
  for (const pk::Vec2& p : pts) l.points.push_back(V(p));
  l.color = color;
  l.width = width;
  l.closed = true;
  out->polylines.push_back(std::move(l));
}

// the replayed pose at time t (linear between samples, the heading the short way round)
pk::DemoSample SampleAt(const pk::Demonstration& d, double t) {
  const auto& s = d.samples;
  if (s.empty()) return {};
  const double at = s.front().t + t;
  if (at <= s.front().t) return s.front();
  for (size_t i = 1; i < s.size(); ++i) {
    if (s[i].t < at) continue;
    const double u = (at - s[i - 1].t) / std::max(1e-9, s[i].t - s[i - 1].t);
    pk::DemoSample r = s[i - 1];
    r.pose.x += u * (s[i].pose.x - r.pose.x);
    r.pose.y += u * (s[i].pose.y - r.pose.y);
    r.pose.theta += u * pk::WrapAngle(s[i].pose.theta - r.pose.theta);
    return r;
  }
  return s.back();
}

// one meaning per colour (engine/palette.h): demonstrations amber, what was learned blue
namespace palette = engine::palette;
constexpr uint32_t kSelection = palette::kSelection;
constexpr uint32_t kFaintPath = palette::kDemonstrationFaint;
constexpr uint32_t kLearnedCar = palette::kLearner;
constexpr uint32_t kPlanCar = palette::kLearner;

// the lot and the learned plans: lanes neutral (amber is the demonstrations'), cusps a white mark,
// a plan in the learner's blue (reverse lighter)
pk::LotDrawStyle SceneStyle() {
  pk::LotDrawStyle s;
  s.lane = engine::PackRgba(125, 135, 155);
  s.cusp = engine::PackRgba(255, 255, 255);
  s.car = palette::kInk;  // the start's outline: a mark, not the learner's blue
  s.forward = palette::kLearner;
  s.reverse = palette::kLearnerReverse;
  return s;
}

// a demonstration's path (driven or kept) in the demonstration's colours (reverse darker)
pk::LotDrawStyle DemoStyle() {
  pk::LotDrawStyle s = SceneStyle();
  s.forward = palette::kDemonstration;
  s.reverse = palette::kDemonstrationReverse;
  return s;
}

}  // namespace

void ParkingTask::DrawScene(std::vector<engine::CachedLayer>* cached, engine::DrawList* out) {
  const pk::Lot& lot = doc_.lot;
  if (lot.boundary.size() >= 3 && !cached) {
    pk::DrawLot(lot, out, SceneStyle());
  } else if (lot.boundary.size() >= 3) {
    // the lot changes only with the document: its shapes go to the host's texture cache
    // (engine/cached_layer.h); its labels stay in the list, over the cars and paths
    if (!lot_layer_ || lot_layer_version_ != DocumentVersion()) {
      auto layer = std::make_shared<engine::DrawList>();
      pk::DrawLot(lot, layer.get(), SceneStyle());
      lot_texts_ = std::move(layer->texts);
      layer->texts.clear();
      // the goal spots' and the start's outlines (DrawLot's last polylines) stay over a car parked
      // there, as in a direct drawing: they show that it fits the spot
      const size_t marks = std::min(layer->polylines.size(), lot.goals.size() + 1);
      lot_marks_.assign(layer->polylines.end() - static_cast<std::ptrdiff_t>(marks), layer->polylines.end());
      layer->polylines.resize(layer->polylines.size() - marks);
      lot_layer_ = std::move(layer);
      lot_layer_version_ = DocumentVersion();
    }
    cached->push_back({lot_layer_version_, lot_layer_});
    out->polylines.insert(out->polylines.end(), lot_marks_.begin(), lot_marks_.end());
    out->texts.insert(out->texts.end(), lot_texts_.begin(), lot_texts_.end());
  }
  // the demonstrations: the selected one in the path colours (forward blue, reverse red, cusps
  // yellow), the others as faint lines so the lot stays readable
  for (int i = 0; i < static_cast<int>(doc_.demos.size()); ++i) {
    if (i == selected_demo_ || driving()) continue;
    engine::Polyline l;
    for (const pk::DemoSample& s : doc_.demos[i].samples) l.points.push_back(V(s.pose.Position()));
    l.color = kFaintPath;
    l.width = 2.0f;
    out->polylines.push_back(std::move(l));
  }
  if (!driving() && selected_demo_ >= 0 && selected_demo_ < static_cast<int>(doc_.demos.size())) {
    const pk::Demonstration& d = doc_.demos[selected_demo_];
    pk::DrawPath(d.ToPath(), out, DemoStyle());
    const pk::DemoSample s = SampleAt(d, replay_t_);
    pk::DrawCar(lot.car, s.pose, s.collision ? palette::kDanger : palette::kDemonstration, out, s.controls.steer, DemoStyle());
  }
  // the learned plan in this lot
  if (learned_plan_ && learned_plan_->document_version == doc_.lot_id && learned_plan_->result) {
    for (const pk::PlanResult& plan : learned_plan_->result->plans) {
      pk::DrawPath(plan.path, out, SceneStyle());
      if (!plan.path.empty()) pk::DrawCar(lot.car, plan.path.back().pose, kPlanCar, out, 0.0, SceneStyle());
    }
  }
  // the selection and the tool previews
  if (selection_.kind == Selection::Kind::kObstacle && selection_.index < static_cast<int>(lot.obstacles.size()))
    Outline(lot.obstacles[selection_.index].Outline(), kSelection, 3.0f, out);
  else if (selection_.kind == Selection::Kind::kGoal && selection_.index < static_cast<int>(lot.goals.size()))
    Outline(Footprint(lot.car, lot.goals[selection_.index].pose), kSelection, 3.0f, out);
  else if (selection_.kind == Selection::Kind::kStart)
    Outline(Footprint(lot.car, lot.start), kSelection, 3.0f, out);
  else if (selection_.kind == Selection::Kind::kLane && selection_.index < static_cast<int>(lot.lanes.size()))
    out->segments.push_back({V(lot.lanes[selection_.index].from), V(lot.lanes[selection_.index].to), kSelection, 4.0f});
  if (tool_ == Tool::kIsland && !island_.empty()) {
    engine::Polyline l;
    for (const pk::Vec2& p : island_) l.points.push_back(V(p));
    if (hover_) l.points.push_back(*hover_);
    l.color = kSelection;
    l.width = 2.5f;
    out->polylines.push_back(l);
    for (const pk::Vec2& p : island_) out->discs.push_back({V(p), 0.25f, kSelection});
  }
  if (tool_ == Tool::kLane && gesture_label_ == "add lane" && (gesture_now_ - gesture_start_).norm() > 0.5)
    out->segments.push_back({V(gesture_start_), V(gesture_now_), kSelection, 3.0f});
  // the car being driven, its trail, and a label over it (speed and gear)
  if (drive_) {
    pk::DrawPath(drive_->demo.ToPath(), out, DemoStyle());
    const pk::Pose pose = drive_->sim->pose();
    pk::DrawCar(lot.car, pose, drive_->sim->touching() ? palette::kDanger : palette::kDemonstration, out,
                drive_->controls.steer, DemoStyle());
    // the HUD over the car: gear, speed, time, then the driven path's features a teacher reads
    const Eigen::VectorXd phi = DriveFeatures();
    const double length = phi[pk::kLength] * (doc_.lot.Bounds()[1] - doc_.lot.Bounds()[0]).sum();  // × L_ref
    const double reverse = phi[pk::kLength] > 0 ? 100.0 * phi[pk::kReverseLength] / phi[pk::kLength] : 0.0;
    double top = pose.y;  // just over the car's highest corner, whatever its heading
    for (const pk::Vec2& c : Footprint(lot.car, pose)) top = std::max(top, c.y());
    engine::Text t;
    t.anchor = {static_cast<float>(pose.x), static_cast<float>(top + 1.9)};
    t.text = std::string(drive_->controls.reverse ? "R" : "D") + "  " + Fixed(std::abs(drive_->sim->speed())) + " m/s  " +
             Fixed(drive_->sim->time()) + " s";
    t.color = engine::PackRgba(20, 20, 20);
    out->texts.push_back(t);
    t.anchor.y -= 1.15f;
    const long cusps = std::lround(phi[pk::kCusps] * 10.0);  // the feature counts cusps per 10
    t.text = Fixed(length) + " m · " + Fixed(reverse, 0) + " % reverse · " + std::to_string(cusps) + (cusps == 1 ? " cusp" : " cusps");
    t.size = 0.85f;
    out->texts.push_back(t);
  }
}

ParkingBehaviourPtr ParkingTask::RecordBehaviour(const learners::LearnerRun& run, const learners::IterationRecord& record) const {
  auto data = learners::TaskData<ParkingRunData>(run);
  if (!data) return nullptr;
  return FindRecordBehaviour(data->Snapshot(), record, data->mu_demo);
}

void ParkingTask::DrawLearned(const learners::LearnerRun& run, const learners::RecordPtr& record, engine::DrawList* out) {
  if (!record) return;
  ParkingBehaviourPtr b = RecordBehaviour(run, *record);
  if (!b) return;
  for (const pk::PlanResult& plan : b->planned.plans) {
    pk::DrawPath(plan.path, out, SceneStyle());
    if (!plan.path.empty()) pk::DrawCar(doc_.lot.car, plan.path.back().pose, kLearnedCar, out, 0.0, SceneStyle());
  }
}

std::vector<LegendEntry> ParkingTask::Legend(bool learned) const {
  const pk::LotDrawStyle style = SceneStyle();
  std::vector<LegendEntry> out = {{style.lane, "lane, one way"}, {style.goal, "goal spot"}, {style.car, "start"}};
  const bool selected = !driving() && selected_demo_ >= 0 && selected_demo_ < static_cast<int>(doc_.demos.size());
  const bool plan_here = learned_plan_ && learned_plan_->document_version == doc_.lot_id && learned_plan_->result;
  if (selected || driving()) {
    out.push_back({palette::kDemonstration, "demonstration, forward"});
    out.push_back({palette::kDemonstrationReverse, "reverse"});
  }
  if (learned || plan_here) {
    out.push_back({style.forward, "learned plan, forward"});
    out.push_back({style.reverse, "reverse"});
  }
  if (selected || driving() || learned || plan_here) out.push_back({style.cusp, "cusp", true});
  if (driving() || selected) out.push_back({palette::kDanger, "car touching an obstacle", true});
  const bool others = !driving() && static_cast<int>(doc_.demos.size()) > (selected ? 1 : 0);
  if (others) out.push_back({kFaintPath, selected ? "other demonstrations" : "demonstrations"});
  if (learned) out.push_back({kLearnedCar, "plan at the timeline's iteration", true});
  if (plan_here) out.push_back({kPlanCar, "planned here, learned cost", true});
  return out;
}

std::string ParkingTask::Caption() const {
  std::string c = doc_.lot.name;
  if (doc_.lot.boundary.size() >= 3) {
    const auto b = doc_.lot.Bounds();
    c += " · " + Fixed(b[1].x() - b[0].x(), 0) + "×" + Fixed(b[1].y() - b[0].y(), 0) + " m";
  }
  c += " · " + (doc_.demos.empty() ? std::string("no demonstrations") : doc_.demos_label);
  if (driving()) c += " · driving";
  if (planning()) c += " · planning…";
  if (learned_plan_ && learned_plan_->document_version == doc_.lot_id && learned_plan_->result)
    c += " · planned with the learned " + learned_plan_->style + " cost";
  return c;
}

std::string ParkingTask::StatusText() const {
  if (const Status& v = Validity(); !v) return "invalid lot: " + v.error().message;
  if (driving()) return message_;
  std::string s = std::string("tool: ") + ToolName(tool_);
  if (hover_) s += " · (" + Fixed(hover_->x) + ", " + Fixed(hover_->y) + ") m";
  if (!message_.empty()) s += " · " + message_;
  return s;
}

std::vector<std::pair<std::string, std::string>> ParkingTask::KeyHelp() const {
  return {{"↑ / W, ↓ / S", "throttle, brake (driving; ↑ or ↓ starts a drive)"},
          {"← → / A D", "steer (driving)"},
          {"R", "reverse gear on / off (driving)"},
          {"Backspace", "rewind the drive 3 s (undo a touch)"},
          {"Enter, Esc", "end the drive, cancel it; close an island"},
          {"V C I N T G", "tools: select, car, island, lane, start, goal"},
          {"Q / E", "rotate the selection by 15°"},
          {"Delete", "delete the selection"},
          {"Shift", "no snapping (0.5 m, 15°)"},
          {"Space", "play / pause the replay"}};
}

}  // namespace apprentice::tasks::parking
