// The parking-lot task's script commands and its section of the report (session.h,
// docs/workbench-parking.md).

#include "tasks/parking_lot/session.h"

#include "tasks/parking_lot/session_internal.h"

namespace apprentice::tasks::parking {

using namespace detail;

// ---- scripts and the report ----

std::optional<Status> ParkingTask::Command(const std::vector<std::string>& w, const CommandPaths& paths) {
  if (w.empty() || w[0] != "parking") return std::nullopt;
  auto usage = [](const std::string& u) { return Status(Error{"usage: parking " + u}); };
  if (w.size() < 2)
    return usage("tool|style|preset|open|save|drive|gear|replay|select|demo|rotate|heading|duplicate|delete|two-way|close|plan-learned|wait-plan|expect …");
  const std::string& c = w[1];
  auto arg = [&](size_t i) -> std::string { return i < w.size() ? w[i] : ""; };
  if (c == "tool") {
    auto t = ParseTool(arg(2));
    if (!t) return usage("tool select|car|island|lane|start|goal");
    SetTool(*t);
    return Status::Ok();
  }
  if (c == "style") return ChooseStyle(arg(2));
  if (c == "preset") return OpenPreset(arg(2));
  if (c == "open" || c == "save") {
    if (w.size() < 4 || (w[2] != "lot" && w[2] != "demos")) return usage(c + " lot|demos FILE");
    if (c == "open") return w[2] == "lot" ? Open(paths.input(w[3])) : OpenDemonstrations(paths.input(w[3]));
    return w[2] == "lot" ? Save(paths.output(w[3])) : SaveDemonstrations(paths.output(w[3]));
  }
  if (c == "drive") {
    const std::string a = arg(2);
    if (a == "begin") return BeginDrive();
    if (a == "end") return EndDrive();
    if (a == "keep") return KeepDrive();
    if (a == "discard") return DiscardDrive(), Status::Ok();
    if (a == "cancel") return CancelDrive(), Status::Ok();
    return usage("drive begin|end|keep|discard|cancel");
  }
  if (c == "gear") {
    if (!drive_) return Status(Error{"not driving (parking drive begin)"});
    if (arg(2) != "reverse" && arg(2) != "forward") return usage("gear reverse|forward");
    drive_->controls.reverse = arg(2) == "reverse";
    return Status::Ok();
  }
  if (c == "replay") {
    if (selected_demo_ < 0) return Status(Error{"no demonstration is selected"});
    if (arg(2) == "play" || arg(2) == "pause") return SetPlaying(arg(2) == "play"), Status::Ok();
    Result<double> t = ParseNumber(arg(2));
    if (!t) return usage("replay SECONDS|play|pause");
    playing_ = false;
    SetReplayTime(*t);
    return Status::Ok();
  }
  if (c == "demo") {
    if ((arg(2) != "select" && arg(2) != "delete") || !ParseNumber(arg(3))) return usage("demo select|delete N (from 1)");
    // range-checked before the cast (1e300 is an error, not undefined behaviour)
    Result<ArgValue> i = ParseArg(ArgSpec::Int("N", 1, std::max(1, static_cast<int>(doc_.demos.size()))), arg(3));
    if (!i || doc_.demos.empty())
      return Status(Error{"no demonstration " + arg(3) + " (1.." + std::to_string(doc_.demos.size()) + ")"});
    const int k = i->integer - 1;
    if (arg(2) == "select") return SelectDemo(k), Status::Ok();
    return DeleteDemo(k);
  }
  if (c == "select") {
    static const std::pair<const char*, Selection::Kind> kKinds[] = {
        {"obstacle", Selection::Kind::kObstacle}, {"goal", Selection::Kind::kGoal},
        {"lane", Selection::Kind::kLane},         {"start", Selection::Kind::kStart},
        {"none", Selection::Kind::kNone}};
    for (const auto& [name, kind] : kKinds) {
      if (arg(2) != name) continue;
      int idx = 0;
      if (kind != Selection::Kind::kStart && kind != Selection::Kind::kNone) {
        if (!ParseNumber(arg(3))) return usage("select obstacle|goal|lane N (from 1) | select start|none");
        const int n = static_cast<int>(kind == Selection::Kind::kObstacle ? doc_.lot.obstacles.size()
                                       : kind == Selection::Kind::kGoal   ? doc_.lot.goals.size()
                                                                          : doc_.lot.lanes.size());
        Result<ArgValue> i = ParseArg(ArgSpec::Int("N", 1, std::max(1, n)), arg(3));
        if (!i || n == 0) return Status(Error{"no " + arg(2) + " " + arg(3) + " (1.." + std::to_string(n) + ")"});
        idx = i->integer - 1;
      }
      selection_ = {kind, kind == Selection::Kind::kNone ? -1 : idx};
      return Status::Ok();
    }
    return usage("select obstacle|goal|lane N | select start|none");
  }
  if (c == "rotate" || c == "heading") {
    Result<double> d = ParseNumber(arg(2));
    if (!d) return usage(c + " DEGREES");
    return c == "rotate" ? RotateSelection(*d) : SetSelectionHeading(*d);
  }
  if (c == "duplicate") return DuplicateSelection();
  if (c == "delete") return DeleteSelection();
  if (c == "two-way") {
    if (arg(2) != "on" && arg(2) != "off") return usage("two-way on|off");
    SetLaneTwoWay(arg(2) == "on");
    return Status::Ok();
  }
  if (c == "close") return CloseIsland();
  if (c == "plan-learned") return PlanLearned();
  if (c == "wait-plan") {
    Result<double> t = w.size() > 2 ? ParseNumber(arg(2)) : Result<double>(60.0);
    if (!t || *t <= 0) return usage("wait-plan SECONDS");
    return WaitPlan(*t);
  }
  if (c == "expect") {
    const std::string what = arg(2), want = arg(3);
    if (what.empty() || want.empty())
      return usage("expect demos|obstacles|goals|lanes|valid|driving|dirty|tool|collided|learned-reverse VALUE");
    std::string actual;
    if (what == "demos") actual = std::to_string(doc_.demos.size());
    else if (what == "obstacles") actual = std::to_string(doc_.lot.obstacles.size());
    else if (what == "goals") actual = std::to_string(doc_.lot.goals.size());
    else if (what == "lanes") actual = std::to_string(doc_.lot.lanes.size());
    else if (what == "valid") actual = Validity() ? "true" : "false";
    else if (what == "driving") actual = driving() ? "true" : "false";
    else if (what == "dirty") actual = Dirty() ? "true" : "false";
    else if (what == "tool") actual = ToolName(tool_);
    else if (what == "collided") actual = doc_.demos.empty() ? "none" : doc_.demos.back().Collided() ? "true" : "false";
    else if (what == "learned-reverse") {
      // "above X" / "below X": the learned plan's reverse share in this lot
      if (!learned_plan_ || !learned_plan_->result) return Status(Error{"no learned plan in this lot (parking plan-learned)"});
      Result<double> x = ParseNumber(arg(4));
      if ((want != "above" && want != "below") || !x) return usage("expect learned-reverse above|below SHARE");
      const double share = ReverseShare(learned_plan_->result->mu);
      if (want == "above" ? share > *x : share < *x) return Status::Ok();
      return Status(Error{"expected the learned plan's reverse share " + want + " " + arg(4) + ", found " + Fixed(share, 3)});
    } else return Status(Error{"unknown parking expectation \"" + what + "\""});
    if (actual != want) return Status(Error{"expected " + what + " " + want + ", found " + actual});
    return Status::Ok();
  }
  return Status(Error{"unknown parking command \"" + c + "\" (docs/workbench-parking.md)"});
}

engine::Json ParkingTask::Report() const {
  engine::Json r;
  r["lot"] = doc_.lot.name;
  r["obstacles"] = doc_.lot.obstacles.size();
  r["goals"] = doc_.lot.goals.size();
  r["lanes"] = doc_.lot.lanes.size();
  const Status& v = Validity();
  r["valid"] = v.ok();
  if (!v) r["invalid"] = v.error().message;
  r["dirty"] = Dirty();
  r["tool"] = ToolName(tool_);
  r["style"] = style_;
  r["driving"] = driving();
  if (drive_) {
    r["drive"] = {{"samples", drive_->demo.samples.size()},
                  {"time", drive_->sim->time()},
                  {"x", drive_->sim->pose().x},
                  {"y", drive_->sim->pose().y},
                  {"reverse_gear", drive_->controls.reverse},
                  {"collided", drive_->sim->ever_collided()}};
  }
  engine::Json demos = engine::Json::array();
  for (int i = 0; i < static_cast<int>(doc_.demos.size()); ++i) {
    const pk::Demonstration& d = doc_.demos[i];
    demos.push_back({{"style", d.style},
                     {"goal", d.goal},
                     {"samples", d.samples.size()},
                     {"duration", d.samples.empty() ? 0.0 : d.samples.back().t - d.samples.front().t},
                     {"collided", d.Collided()},
                     {"reached_goal", d.reached_goal},
                     {"features", FeaturesJson(DemoFeatures(i))}});
  }
  r["demonstrations"] = demos;
  if (last_run_) {
    const auto behaviours = last_run_->Snapshot();
    engine::Json run = {{"lot", last_run_->lot_name}, {"behaviours", behaviours.size()}};
    if (ParkingBehaviourPtr best = ClosestBehaviour(behaviours, last_run_->mu_demo)) {
      run["closest_cost"] = std::vector<double>(best->planned.cost.data(), best->planned.cost.data() + best->planned.cost.size());
      run["closest_features"] = FeaturesJson(best->planned.mu);
      run["closest_distance"] = (best->planned.mu - last_run_->mu_demo).norm();
    }
    r["learning"] = run;
  }
  if (learned_plan_) {
    engine::Json p = {{"lot", learned_plan_->lot_name}, {"style", learned_plan_->style}, {"seconds", learned_plan_->seconds},
                      {"current", learned_plan_->document_version == doc_.lot_id}};
    if (learned_plan_->result) {
      p["features"] = FeaturesJson(learned_plan_->result->mu);
      p["reverse_share"] = ReverseShare(learned_plan_->result->mu);
      p["plans"] = learned_plan_->result->plans.size();
    } else {
      p["error"] = learned_plan_->result.error().message;
    }
    r["learned_plan"] = p;
  }
  return r;
}

std::unique_ptr<Task> MakeParkingTask() { return std::make_unique<ParkingTask>(); }

}  // namespace apprentice::tasks::parking
