// The parking-lot task's script commands and its section of the report (session.h,
// docs/workbench-parking.md).

#include "tasks/parking_lot/session.h"

#include "tasks/parking_lot/session_internal.h"

namespace apprentice::tasks::parking {

using namespace detail;

// ---- scripts and the report ----

// One table (tasks/command_table.h): every command's arguments are checked before its handler runs,
// `commands` lists them and tests/tasks/parking_lot_commands_test.cpp checks them against
// docs/workbench-parking.md. A member function, so the handlers reach the session's state.
CommandTable ParkingTask::BuildCommandTable() {
  CommandTable t;
  t.set_unknown_hint(" (docs/workbench-parking.md)");
  auto add = [&t](std::string name, std::vector<ArgSpec> args, std::string help, std::function<Status(const CommandArgs&)> handler) {
    t.Add(CommandSpec{"parking " + std::move(name), std::move(args), std::move(help), std::move(handler)});
  };
  add("tool", {ArgSpec::Choice("NAME", {"select", "car", "island", "lane", "start", "goal"})}, "pick a tool",
      [this](const CommandArgs& a) { return SetTool(*ParseTool(a.Word("NAME"))), Status::Ok(); });
  add("style", {ArgSpec::Word("STYLE")}, "load the style's shipped demonstrations (nice, sloppy, reverse)",
      [this](const CommandArgs& a) { return ChooseStyle(a.Word("STYLE")); });
  add("preset", {ArgSpec::Word("ID")}, "open a preset (as `open preset ID`)",
      [this](const CommandArgs& a) { return OpenPreset(a.Word("ID")); });
  add("open", {ArgSpec::Choice("WHAT", {"lot", "demos"}), ArgSpec::PathIn()}, "open a lot or demonstrations file",
      [this](const CommandArgs& a) {
        return a.Word("WHAT") == "lot" ? Open(a.Path("FILE")) : OpenDemonstrations(a.Path("FILE"));
      });
  add("save", {ArgSpec::Choice("WHAT", {"lot", "demos"}), ArgSpec::PathOut()}, "save the lot or the demonstrations",
      [this](const CommandArgs& a) {
        return a.Word("WHAT") == "lot" ? Save(a.Path("FILE")) : SaveDemonstrations(a.Path("FILE"));
      });
  add("drive", {ArgSpec::Choice("STEP", {"begin", "end", "keep", "discard", "cancel", "rewind"})},
      "drive (end = Enter; keep / discard answer a collision; rewind = Backspace, 3 s back)", [this](const CommandArgs& a) -> Status {
        const std::string& step = a.Word("STEP");
        if (step == "begin") return BeginDrive();
        if (step == "end") return EndDrive();
        if (step == "keep") return KeepDrive();
        if (step == "discard") return DiscardDrive(), Status::Ok();
        if (step == "rewind") return RewindDrive();
        return CancelDrive(), Status::Ok();
      });
  add("gear", {ArgSpec::Choice("GEAR", {"reverse", "forward"})}, "the gear while driving (R toggles it)",
      [this](const CommandArgs& a) -> Status {
        if (!drive_) return a.Fail("not driving (parking drive begin)");
        drive_->controls.reverse = a.Word("GEAR") == "reverse";
        return Status::Ok();
      });
  add("replay", {ArgSpec::Word("SECONDS|play|pause")}, "the selected demonstration's replay",
      [this](const CommandArgs& a) -> Status {
        if (selected_demo_ < 0) return a.Fail("no demonstration is selected");
        const std::string& w = a.Word("SECONDS|play|pause");
        if (w == "play" || w == "pause") return SetPlaying(w == "play"), Status::Ok();
        Result<ArgValue> seconds = a.Parse(ArgSpec::Number("SECONDS", 0), w);
        if (!seconds) return seconds.error();
        playing_ = false;
        SetReplayTime(seconds->number);
        return Status::Ok();
      });
  add("demo", {ArgSpec::Choice("ACTION", {"select", "delete"}), ArgSpec::Word("N")}, "a demonstration (N from 1)",
      [this](const CommandArgs& a) -> Status {
        const int n = static_cast<int>(doc_.demos.size());
        // range-checked before the cast (1e300 is an error, not undefined behaviour)
        Result<ArgValue> i = ParseArg(ArgSpec::Int("N", 1, std::max(1, n)), a.Word("N"));
        if (!i || n == 0) return a.Fail("no demonstration " + a.Word("N") + " (1.." + std::to_string(n) + ")");
        if (a.Word("ACTION") == "select") return SelectDemo(i->integer - 1), Status::Ok();
        return DeleteDemo(i->integer - 1);
      });
  add("select", {ArgSpec::Choice("KIND", {"obstacle", "goal", "lane", "start", "none"}), ArgSpec::Word("N").Optional()},
      "select an obstacle, goal or lane (N from 1), the start, or nothing", [this](const CommandArgs& a) -> Status {
        static const std::pair<const char*, Selection::Kind> kKinds[] = {
            {"obstacle", Selection::Kind::kObstacle}, {"goal", Selection::Kind::kGoal},
            {"lane", Selection::Kind::kLane},         {"start", Selection::Kind::kStart},
            {"none", Selection::Kind::kNone}};
        Selection::Kind kind = Selection::Kind::kNone;
        for (const auto& [name, k] : kKinds)
          if (a.Word("KIND") == name) kind = k;
        if (kind == Selection::Kind::kStart || kind == Selection::Kind::kNone) {
          if (a.Has("N")) return a.Fail("select start|none takes no number");
          selection_ = {kind, kind == Selection::Kind::kNone ? -1 : 0};
          return Status::Ok();
        }
        if (!a.Has("N")) return a.Fail("usage: parking select " + a.Word("KIND") + " N (from 1)");
        const int n = static_cast<int>(kind == Selection::Kind::kObstacle ? doc_.lot.obstacles.size()
                                       : kind == Selection::Kind::kGoal   ? doc_.lot.goals.size()
                                                                          : doc_.lot.lanes.size());
        Result<ArgValue> i = ParseArg(ArgSpec::Int("N", 1, std::max(1, n)), a.Word("N"));
        if (!i || n == 0) return a.Fail("no " + a.Word("KIND") + " " + a.Word("N") + " (1.." + std::to_string(n) + ")");
        selection_ = {kind, i->integer - 1};
        return Status::Ok();
      });
  add("rotate", {ArgSpec::Number("DEG")}, "rotate the selection by DEG",
      [this](const CommandArgs& a) { return RotateSelection(a.Number("DEG")); });
  add("heading", {ArgSpec::Number("DEG")}, "set the selection's heading to DEG",
      [this](const CommandArgs& a) { return SetSelectionHeading(a.Number("DEG")); });
  add("duplicate", {}, "duplicate the selection", [this](const CommandArgs&) { return DuplicateSelection(); });
  add("delete", {}, "delete the selection", [this](const CommandArgs&) { return DeleteSelection(); });
  add("two-way", {ArgSpec::OnOff()}, "the lane tool's (and the selected lane's) direction",
      [this](const CommandArgs& a) { return SetLaneTwoWay(a.On("on|off")), Status::Ok(); });
  add("close", {}, "close the island being drawn", [this](const CommandArgs&) { return CloseIsland(); });
  add("plan-learned", {}, "plan the current lot with the last learned cost (background)",
      [this](const CommandArgs&) { return PlanLearned(); });
  add("wait-plan", {ArgSpec::Positive("SECONDS").Optional("60")}, "wait for that plan (fails when it failed)",
      [this](const CommandArgs& a) { return WaitPlan(a.Number("SECONDS")); });
  add("expect",
      {ArgSpec::Choice("WHAT", {"demos", "obstacles", "goals", "lanes", "valid", "driving", "dirty", "tool", "collided",
                                "learned-reverse"}),
       ArgSpec::Word("VALUE"), ArgSpec::Number("SHARE").Optional()},
      "check a count, a state, the last demonstration's collision or the learned plan's reverse share",
      [this](const CommandArgs& a) { return Expect(a); });
  return t;
}

Status ParkingTask::Expect(const CommandArgs& a) const {
  const std::string& what = a.Word("WHAT");
  const std::string& want = a.Word("VALUE");
  if (what == "learned-reverse") {
    // "above X" / "below X": the learned plan's reverse share in this lot
    if (!learned_plan_ || !learned_plan_->result) return a.Fail("no learned plan in this lot (parking plan-learned)");
    if ((want != "above" && want != "below") || !a.Has("SHARE"))
      return a.Fail("usage: parking expect learned-reverse above|below SHARE");
    const double share = ReverseShare(learned_plan_->result->mu);
    if (want == "above" ? share > a.Number("SHARE") : share < a.Number("SHARE")) return Status::Ok();
    return a.Fail("expected the learned plan's reverse share " + want + " " + a.Get("SHARE").word + ", found " + Fixed(share, 3));
  }
  if (a.Has("SHARE")) return a.Fail("unexpected \"" + a.Get("SHARE").word + "\"");
  auto flag = [](bool b) { return std::string(b ? "true" : "false"); };
  std::string actual;
  if (what == "demos") actual = std::to_string(doc_.demos.size());
  else if (what == "obstacles") actual = std::to_string(doc_.lot.obstacles.size());
  else if (what == "goals") actual = std::to_string(doc_.lot.goals.size());
  else if (what == "lanes") actual = std::to_string(doc_.lot.lanes.size());
  else if (what == "valid") actual = flag(Validity().ok());
  else if (what == "driving") actual = flag(driving());
  else if (what == "dirty") actual = flag(Dirty());
  else if (what == "tool") actual = ToolName(tool_);
  else actual = doc_.demos.empty() ? "none" : flag(doc_.demos.back().Collided());  // collided
  if (actual != want) return Error{"expected " + what + " " + want + ", found " + actual};
  return Status::Ok();
}

std::optional<Status> ParkingTask::Command(const std::vector<std::string>& w, const CommandPaths& paths) {
  if (w.empty() || w[0] != "parking") return std::nullopt;
  return Commands()->Dispatch(w, paths);
}

const CommandTable* ParkingTask::Commands() const {
  if (!commands_) commands_ = std::make_unique<CommandTable>(const_cast<ParkingTask*>(this)->BuildCommandTable());
  return commands_.get();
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
