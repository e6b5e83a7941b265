// The general script commands as a table (docs/workbench.md, "Script format"): each entry declares
// its name, its typed arguments and a help line, so the table checks the words before the handler
// runs. The active task's own commands (Task::Command) are tried before these, except
// `task`. Handlers that change what is shown run one frame after, as a person's action would.

#include <Eigen/Core>
#include <algorithm>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "gui/image_io.h"
#include "gui/json_expect.h"
#include "gui/platform/keys.h"
#include "gui/script.h"
#include "tasks/registry.h"

namespace apprentice::gui {

using tasks::ArgSpec;
using tasks::CommandArgs;
using tasks::CommandSpec;
using tasks::CommandTable;

namespace {

int ButtonIndex(const std::string& s) {
  if (s == "right") return 1;
  if (s == "middle") return 2;
  return 0;  // left
}

const std::vector<std::string> kSpaces{"screen", "world", "cell"};
const std::vector<std::string> kButtons{"left", "right", "middle"};

std::vector<std::string> TaskIdList() {
  std::vector<std::string> ids;
  for (const tasks::TaskInfo& t : tasks::Tasks()) ids.push_back(t.id);
  return ids;
}

}  // namespace

CommandTable ScriptCommandTable(ScriptRunner* r) {
  CommandTable t;
  t.set_unknown_hint(" (see docs/workbench.md)");
  auto ws = [r]() -> Workspace& { return r->app_.workspace(); };
  auto frame = [r]() { return r->Frames(1); };
  // a command that does `action` and then runs one frame
  auto then_frame = [frame](std::function<Status(const CommandArgs&)> action) {
    return [action, frame](const CommandArgs& a) -> Status {
      if (Status s = action(a); !s) return s;
      return frame();
    };
  };
  auto add = [&t](std::string name, std::vector<ArgSpec> args, std::string help, std::function<Status(const CommandArgs&)> handler) {
    t.Add(CommandSpec{std::move(name), std::move(args), std::move(help), std::move(handler)});
  };

  // ---- the task and the files ----
  add("task", {ArgSpec::Choice("ID", TaskIdList())}, "switch the task (its own commands are then tried first)",
      then_frame([r](const CommandArgs& a) { return r->app_.SwitchTask(a.Word("ID")); }));
  add("open preset", {ArgSpec::Word("NAME")}, "open a preset of the active task",
      then_frame([ws](const CommandArgs& a) { return ws().OpenPreset(a.Word("NAME")); }));
  add("open scenario", {ArgSpec::PathIn()}, "load a scenario (and its .demos.json)",
      then_frame([ws](const CommandArgs& a) { return ws().OpenScenario(a.Path("FILE")); }));
  add("open demos", {ArgSpec::PathIn()}, "load demonstrations of the current world",
      then_frame([ws](const CommandArgs& a) { return ws().OpenDemonstrations(a.Path("FILE")); }));
  add("save scenario", {ArgSpec::PathOut()}, "save the scenario atomically (into --out when relative)",
      [ws](const CommandArgs& a) { return ws().SaveScenario(a.Path("FILE")); });
  add("save demos", {ArgSpec::PathOut()}, "save the demonstrations atomically",
      [ws](const CommandArgs& a) { return ws().SaveDemonstrations(a.Path("FILE")); });
  add("save result", {ArgSpec::PathOut()}, "save the run as a learning-result file",
      [ws](const CommandArgs& a) { return ws().SaveLearningResult(a.Path("FILE")); });

  // ---- the file dialogs: the workbench's own browser (scripts never get the desktop's) ----
  add("dialog open", {ArgSpec::Choice("WHICH", {"scenario", "demos", "save-scenario", "save-demos", "screenshot"})},
      "open a file dialog as the File menu does (the workbench's own browser)", [r](const CommandArgs& a) -> Status {
        const std::string& w = a.Word("WHICH");
        r->app_.OpenFileDialog(w == "scenario" ? "Open scenario" : w == "demos" ? "Open demonstrations"
                               : w == "save-scenario" ? "Save scenario as" : w == "save-demos" ? "Save demonstrations as"
                                                                          : "Export screenshot");
        return r->Frames(2);
      });
  add("dialog type", {ArgSpec::PathIn()}, "put FILE (resolved as `open scenario` does) in the open dialog's path field",
      [r](const CommandArgs& a) -> Status {
        if (r->app_.file_dialog().empty()) return a.Fail("no file dialog is open (dialog open …)");
        r->app_.file_browser().SetField(a.Path("FILE"));
        return r->Frames(1);
      });
  add("dialog folder", {ArgSpec::PathIn("DIR")}, "list DIR in the open dialog", [r](const CommandArgs& a) -> Status {
    if (r->app_.file_dialog().empty()) return a.Fail("no file dialog is open (dialog open …)");
    if (Status s = r->app_.file_browser().SetFolder(a.Path("DIR")); !s) return s;
    return r->Frames(1);
  });
  add("dialog enter", {}, "press Enter in the open dialog (opens the folder or file named, or saves)",
      [r](const CommandArgs& a) -> Status {
        if (r->app_.file_dialog().empty()) return a.Fail("no file dialog is open (dialog open …)");
        r->input_.keys[keys::kEnter] = true;
        r->Advance(1);
        r->input_.keys[keys::kEnter] = false;
        return r->Frames(2);
      });

  // ---- editing ----
  add("edit", {ArgSpec::Word("KIND"), ArgSpec::Int("SEED", 0, 1000000000).Optional("0")},
      "one edit of KIND as the active task's tool makes it (Task::EditKinds), at a place SEED picks",
      then_frame([ws](const CommandArgs& a) {
        return ws().active().ApplyEdit(a.Word("KIND"), static_cast<uint64_t>(a.Int("SEED")));
      }));
  // a command that may fail without stopping the script (soak tests, malformed files): its error
  // becomes the last one, and the report counts it
  add("try", {ArgSpec::Rest("COMMAND")}, "run COMMAND; a failure is counted in the report instead of stopping the script",
      [r](const CommandArgs& a) -> Status {
        if (a.Rest("COMMAND").empty() || a.Rest("COMMAND").front() == "try") return Error{"try: expected a command"};
        if (Status s = r->Execute(ScriptLine{r->line_, a.Rest("COMMAND")}); !s) {
          ++r->tried_failures_;
          r->app_.ReportError(s.error().message);
        }
        return Status::Ok();
      });
  // ---- what the scene shows, appearance ----
  add("overlay path", {ArgSpec::OnOff()}, "show or hide the learned path at the timeline's iteration (off by default)",
      then_frame([ws](const CommandArgs& a) { return ws().overlays().learned_path = a.On("on|off"), Status::Ok(); }));
  add("panel", {ArgSpec::Choice("TAB", {"edit", "demos", "weights", "learn", "view"})}, "select a side-panel tab",
      then_frame([ws](const CommandArgs& a) -> Status {
        static const std::map<std::string, PanelTab> kTabs{{"edit", PanelTab::kEdit},       {"demos", PanelTab::kDemos},
                                                           {"weights", PanelTab::kWeights}, {"learn", PanelTab::kLearn},
                                                           {"view", PanelTab::kView}};
        ws().SetPanel(kTabs.at(a.Word("TAB")));
        return Status::Ok();
      }));
  add("theme", {ArgSpec::Choice("THEME", {"light", "dark"})}, "the colour theme",
      then_frame([r](const CommandArgs& a) { return r->app_.settings().dark = a.Word("THEME") == "dark", Status::Ok(); }));
  add("font-scale", {ArgSpec::Number("X", 0.5, 3)}, "scale the text",
      then_frame([r](const CommandArgs& a) {
        return r->app_.settings().font_scale = static_cast<float>(a.Number("X")), Status::Ok();
      }));
  add("present", {ArgSpec::OnOff()}, "Present mode (F5): no side panel, the scene beside the learning plots",
      then_frame([r, ws](const CommandArgs& a) {
        r->app_.settings().present = a.On("on|off");
        return ws().RequestFit(), Status::Ok();
      }));
  add("resize", {ArgSpec::Int("W", 16, 8192), ArgSpec::Int("H", 16, 8192)}, "resize the headless frame to W×H pixels",
      then_frame([r, ws](const CommandArgs& a) -> Status {
        if (!r->app_.platform().Resize(a.Int("W"), a.Int("H"))) return Error{"resize: only the headless frame can be resized"};
        return ws().RequestFit(), Status::Ok();
      }));
  add("help", {ArgSpec::OnOff()}, "show or hide the keyboard-shortcut overlay (F1)",
      then_frame([r](const CommandArgs& a) { return r->app_.settings().show_help = a.On("on|off"), Status::Ok(); }));
  add("commands", {}, "list these commands with their usages in the report (\"commands\")",
      [r](const CommandArgs&) { return r->list_commands_ = true, Status::Ok(); });

  // ---- camera and pointer ----
  add("fit", {}, "fit the world into the scene", then_frame([ws](const CommandArgs&) { return ws().RequestFit(), Status::Ok(); }));
  add("zoom",
      {ArgSpec::Positive("FACTOR"), ArgSpec::Choice("SPACE", kSpaces).Optional(), ArgSpec::Number("X").Optional(),
       ArgSpec::Number("Y").Optional()},
      "zoom by FACTOR around a point (default: the scene's centre)", then_frame([r, ws](const CommandArgs& a) -> Status {
        const Camera2D& c = ws().camera();
        float x = c.viewport.x + c.viewport.w * 0.5f, y = c.viewport.y + c.viewport.h * 0.5f;
        if (a.Has("SPACE") != a.Has("X") || a.Has("X") != a.Has("Y")) return a.Fail("the point needs screen|world|cell X Y");
        if (a.Has("SPACE"))
          if (Status s = r->MoveTo(a.Word("SPACE"), a.Number("X"), a.Number("Y"), &x, &y); !s) return s;
        ws().camera().ZoomAt({x, y}, static_cast<float>(a.Number("FACTOR")));
        return Status::Ok();
      }));
  const std::vector<ArgSpec> point{ArgSpec::Choice("SPACE", kSpaces), ArgSpec::Number("X"), ArgSpec::Number("Y")};
  add("move", point, "move the pointer", then_frame([r](const CommandArgs& a) {
        return r->MoveTo(a.Word("SPACE"), a.Number("X"), a.Number("Y"), &r->input_.mouse_x, &r->input_.mouse_y);
      }));
  for (const char* name : {"down", "up"}) {
    const bool down = name == std::string("down");
    add(name, {ArgSpec::Choice("BUTTON", kButtons).Optional("left")}, down ? "press a mouse button" : "release a mouse button",
        then_frame([r, down](const CommandArgs& a) { return r->input_.buttons[ButtonIndex(a.Word("BUTTON"))] = down, Status::Ok(); }));
  }
  std::vector<ArgSpec> click = point;
  click.push_back(ArgSpec::Choice("BUTTON", kButtons).Optional("left"));
  add("click", click, "move, press, release", [r](const CommandArgs& a) -> Status {
    float x, y;
    if (Status s = r->MoveTo(a.Word("SPACE"), a.Number("X"), a.Number("Y"), &x, &y); !s) return s;
    const int b = ButtonIndex(a.Word("BUTTON"));
    r->input_.mouse_x = x, r->input_.mouse_y = y;
    r->Advance(1);
    r->input_.buttons[b] = true;
    r->Advance(1);
    r->input_.buttons[b] = false;
    return r->Frames(1);
  });
  add("drag",
      {ArgSpec::Choice("SPACE0", kSpaces), ArgSpec::Number("X0"), ArgSpec::Number("Y0"), ArgSpec::Choice("SPACE1", kSpaces).Optional(),
       ArgSpec::Number("X1"), ArgSpec::Number("Y1"), ArgSpec::Choice("BUTTON", kButtons).Optional("left"),
       ArgSpec::Int("N", 1, 100000).Keyword("steps")},
      "press at the first point, move in N steps (default 8) to the second (in the first's space unless it names one), release",
      [r](const CommandArgs& a) -> Status {
        float x0, y0, x1, y1;
        if (Status s = r->MoveTo(a.Word("SPACE0"), a.Number("X0"), a.Number("Y0"), &x0, &y0); !s) return s;
        const std::string& space1 = a.Has("SPACE1") ? a.Word("SPACE1") : a.Word("SPACE0");
        if (Status s = r->MoveTo(space1, a.Number("X1"), a.Number("Y1"), &x1, &y1); !s) return s;
        const int b = ButtonIndex(a.Word("BUTTON"));
        const int steps = a.Has("steps") ? a.Int("steps") : 8;
        r->input_.mouse_x = x0, r->input_.mouse_y = y0;
        r->Advance(1);
        r->input_.buttons[b] = true;
        r->Advance(1);
        for (int i = 1; i <= steps; ++i) {
          r->input_.mouse_x = x0 + (x1 - x0) * i / steps;
          r->input_.mouse_y = y0 + (y1 - y0) * i / steps;
          r->Advance(1);
        }
        r->input_.buttons[b] = false;
        return r->Frames(1);
      });
  add("wheel", {ArgSpec::Number("N")}, "scroll N notches (positive zooms in)",
      then_frame([r](const CommandArgs& a) { return r->input_.wheel = static_cast<float>(a.Number("N")), Status::Ok(); }));

  // ---- keys and text ----
  for (const char* name : {"key", "keydown", "keyup"}) {
    const std::string cmd = name;
    const char* help = cmd == "key" ? "press and release each key (combinations as ctrl+z)" : cmd == "keydown" ? "hold keys" : "release keys";
    add(cmd, {ArgSpec::Rest("NAME")}, help, [r, cmd](const CommandArgs& a) -> Status {
      for (const std::string& word : a.Rest("NAME")) {
        std::vector<int> combo;
        std::stringstream parts(word);
        std::string part;
        while (std::getline(parts, part, '+')) {
          const int k = keys::KeyFromName(part.empty() ? "=" : part);
          if (k < 0) return Error{"unknown key \"" + part + "\""};
          combo.push_back(k);
        }
        if (cmd != "keyup") {
          for (int k : combo) r->input_.keys[k] = true;
          r->Advance(1);
        }
        if (cmd != "keydown") {
          for (int k : combo) r->input_.keys[k] = false;
          r->Advance(1);
        }
      }
      return Status::Ok();
    });
  }
  add("text", {ArgSpec::Word("\"…\"")}, "type characters into the focused text field",
      then_frame([r](const CommandArgs& a) { return r->input_.text = a.Word("\"…\""), Status::Ok(); }));
  add("frames", {ArgSpec::Int("N", 0, 100000)}, "run N frames with the input unchanged",
      [r](const CommandArgs& a) { return r->Frames(a.Int("N")); });

  // ---- waiting ----
  add("wait plan", {}, "block until the plan for the current weights is published", then_frame([ws](const CommandArgs&) -> Status {
        if (!ws().WaitForPlan(120.0)) return Error{"the plan did not finish within 120 s"};
        return Status::Ok();
      }));
  add("wait converged", {ArgSpec::Positive("SECONDS").Optional("120")},
      "resume the run and block until the learner ends (default 120 s)",
      then_frame([ws](const CommandArgs& a) { return ws().learning().WaitFinished(a.Number("SECONDS")); }));

  // ---- undo, demonstrations, replay ----
  add("undo", {}, "undo the last edit", then_frame([ws](const CommandArgs&) -> Status {
        return ws().Undo() ? Status::Ok() : Status(Error{"nothing to undo"});
      }));
  add("redo", {}, "redo the last undone edit", then_frame([ws](const CommandArgs&) -> Status {
        return ws().Redo() ? Status::Ok() : Status(Error{"nothing to redo"});
      }));
  // ---- learning ----
  add("learner", {ArgSpec::Word("NAME"), ArgSpec::Rest("param=value").Optional()},
      "choose the learner; its parameters go back to their defaults, then each param=value is set",
      then_frame([ws](const CommandArgs& a) -> Status {
        Learning& L = ws().learning();
        if (Status s = L.SelectLearner(a.Word("NAME")); !s) return s;
        for (const std::string& p : a.Rest("param=value")) {
          const auto eq = p.find('=');
          if (eq == std::string::npos || eq == 0) return Error{"expected param=value, got \"" + p + "\""};
          if (Status s = L.SetParamText(p.substr(0, eq), p.substr(eq + 1)); !s) return s;
        }
        return Status::Ok();
      }));
  // ---- Fleet mode (docs/fleet.md): started paused, stepped by exact ticks ----
  add("fleet start", {ArgSpec::Choice("CONDITION", {"robot-gated", "human-gated"}), ArgSpec::Int("N", 1, imitation::kMaxFleetRobots),
                      ArgSpec::Choice("MODE", {"scripted", "live"}).Optional("scripted")},
      "Fleet mode on the active task: N robots, one condition, stepped only by `fleet ticks` (live: at its rate by the "
      "wall clock, for frame timings; screenshots then do not repeat)",
      then_frame([ws](const CommandArgs& a) -> Status {
        Result<imitation::FleetCondition> c = imitation::ParseCondition(a.Word("CONDITION"));
        if (!c) return c.error();
        return ws().fleet().Start(ws().active(), *c, a.Int("N"), 1, a.Word("MODE") == "live");
      }));
  add("fleet ticks", {ArgSpec::Int("T", 1, 1000000)}, "step the fleet T ticks",
      then_frame([ws](const CommandArgs& a) { return ws().fleet().Ticks(a.Int("T")); }));
  add("fleet pick", {ArgSpec::Int("I", 0, imitation::kMaxFleetRobots)}, "the person picks robot I (1-based; 0 hands back)",
      then_frame([ws](const CommandArgs& a) -> Status {
        if (!ws().fleet().active()) return Error{"no fleet session (fleet start CONDITION N)"};
        ws().fleet().person()->Pick(a.Int("I") - 1);
        return Status::Ok();
      }));
  add("fleet stop", {}, "leave Fleet mode", then_frame([ws](const CommandArgs&) { return ws().fleet().Stop(), Status::Ok(); }));
  add("fleet compare", {ArgSpec::PathIn("ROBOT_GATED"), ArgSpec::PathIn("HUMAN_GATED")},
      "the comparison page of two session files (apprentice fleet writes them), one of each condition",
      then_frame([ws](const CommandArgs& a) -> Status {
        for (const char* name : {"ROBOT_GATED", "HUMAN_GATED"})
          if (Status s = ws().fleet().LoadCompared(a.Path(name)); !s) return s;
        ws().fleet().ShowComparison(true);
        return Status::Ok();
      }));
  add("fleet comparison", {ArgSpec::Choice("STATE", {"on", "off"})},
      "show or hide the comparison page (the last session of each condition)",
      then_frame([ws](const CommandArgs& a) { return ws().fleet().ShowComparison(a.Word("STATE") == "on"), Status::Ok(); }));
  add("learn", {ArgSpec::Int("N", 1, 100000)}, "run exactly N more iterations, waiting for each",
      then_frame([ws](const CommandArgs& a) { return ws().LearnIterations(a.Int("N"), 600.0); }));
  add("learn run", {}, "the Learn tab's Run (in Teach mode: one iteration)", then_frame([ws](const CommandArgs&) { return ws().LearnRun(); }));
  add("learn pause", {}, "pause after the current iteration",
      then_frame([ws](const CommandArgs&) { return ws().learning().Pause(), Status::Ok(); }));
  // one iteration, waited for, so what follows sees it
  add("learn step", {}, "run one iteration and wait for it", then_frame([ws](const CommandArgs&) { return ws().LearnIterations(1, 120.0); }));
  add("learn reset", {}, "forget the run", then_frame([ws](const CommandArgs&) { return ws().learning().Reset(), Status::Ok(); }));
  add("learn cancel", {}, "stop the run now, keeping its iterations",
      then_frame([ws](const CommandArgs&) { return ws().learning().Cancel(), Status::Ok(); }));
  add("learn tab", {ArgSpec::Choice("TAB", {"parameters", "weights", "plots", "compare"})}, "select the Learn tab's inner tab",
      then_frame([ws](const CommandArgs& a) -> Status {
        static const std::map<std::string, LearnTab> kTabs{{"parameters", LearnTab::kParameters}, {"weights", LearnTab::kWeights},
                                                           {"plots", LearnTab::kPlots}, {"compare", LearnTab::kCompare}};
        ws().SetLearnTab(kTabs.at(a.Word("TAB")));
        return Status::Ok();
      }));
  add("learn scene", {ArgSpec::Choice("WEIGHTS", {"learned", "what-if"})},
      "the scene shows the learned weights of the timeline's iteration, or the what-if weights",
      then_frame([ws](const CommandArgs& a) { return ws().SetSceneFollowsLearner(a.Word("WEIGHTS") == "learned"), Status::Ok(); }));
  add("iteration", {ArgSpec::Int("K")}, "move the timeline to iteration K (0-based)", then_frame([ws](const CommandArgs& a) -> Status {
        Learning& L = ws().learning();
        const int n = static_cast<int>(L.records().size());
        if (n == 0) return Error{"no iterations yet (learn N, learn run)"};
        if (a.Int("K") < 0 || a.Int("K") >= n) return Error{"no iteration " + a.Word("K") + " (0.." + std::to_string(n - 1) + ")"};
        L.Select(a.Int("K"));
        return Status::Ok();
      }));
  add("iteration last", {}, "make the timeline follow the newest iteration", then_frame([ws](const CommandArgs&) -> Status {
        Learning& L = ws().learning();
        if (L.records().empty()) return Error{"no iterations yet (learn N, learn run)"};
        L.SelectLast();
        return Status::Ok();
      }));
  add("learn pace", {ArgSpec::Number("PER_SECOND", 0, 1000)}, "iterations per second for Run and auto-play (0: full speed)",
      then_frame([ws](const CommandArgs& a) { return ws().learning().SetPace(a.Number("PER_SECOND")), Status::Ok(); }));
  add("learn rate", {ArgSpec::Number("STEPS_PER_SECOND", 0, 1000)},
      "an imitation run's environment steps per second from the next Run (the Learn tab's slider; 0: full speed)",
      then_frame([ws](const CommandArgs& a) { return ws().SetStepsPerSecond(a.Number("STEPS_PER_SECOND")), Status::Ok(); }));
  add("learn autoplay", {ArgSpec::OnOff()}, "Teach's auto-play: one iteration after another at the pace",
      then_frame([ws](const CommandArgs& a) { return ws().LearnAutoPlay(a.On("on|off")); }));
  add("teach", {ArgSpec::OnOff()}, "Teach mode", then_frame([ws](const CommandArgs& a) { return ws().learning().SetTeach(a.On("on|off")), Status::Ok(); }));
  add("compare", {ArgSpec::Rest("NAME")},
      "run each learner on the current demonstrations and wait for all ([timeout=SECONDS] among them, default 600 s)",
      then_frame([ws](const CommandArgs& a) -> Status {
        std::vector<std::string> ids;
        double timeout = 600.0;
        for (const std::string& w : a.Rest("NAME")) {
          if (w.rfind("timeout=", 0) == 0) {
            Result<tasks::ArgValue> t = a.Parse(ArgSpec::Positive("timeout"), w.substr(8));
            if (!t) return t.error();
            timeout = t->number;
          } else {
            ids.push_back(w);
          }
        }
        if (Status s = ws().Compare(ids); !s) return s;
        return ws().learning().WaitCompare(timeout);
      }));
  add("export iterations", {ArgSpec::PathOut("FILE.csv")}, "the run's iteration records as CSV",
      [ws](const CommandArgs& a) { return ws().ExportIterations(a.Path("FILE.csv")); });
  // what the window does (every 30 s): here for tests of autosave and recovery; a script that ends
  // without `autosave clean` leaves its autosave behind, as a crash would
  add("autosave", {ArgSpec::PathOut("DIR"), ArgSpec::Positive("SECONDS").Optional("30")},
      "autosave into DIR every SECONDS (default 30), and offer an autosave found there",
      then_frame([r](const CommandArgs& a) { return r->app_.EnableAutosave(a.Path("DIR"), a.Number("SECONDS")), Status::Ok(); }));
  add("autosave clean", {}, "remove the autosave, as a clean exit does",
      then_frame([r](const CommandArgs&) { return r->app_.CleanAutosave(), Status::Ok(); }));

  // ---- checks and measurements ----
  add("screenshot", {ArgSpec::Word("NAME")}, "wait for the plan, run 2 settling frames, capture the next one to NAME.png",
      [r](const CommandArgs& a) { return r->Screenshot(a.Word("NAME"), r->line_); });
  add("expect",
      {ArgSpec::Choice("WHAT", {"task", "demos", "undo", "dirty", "tool", "fill", "recording", "error", "learner", "learner-state",
                                "iterations", "actor", "layout"}),
       ArgSpec::Word("VALUE")},
      "fail unless WHAT has VALUE", [r, ws](const CommandArgs& a) -> Status {
        const std::string& what = a.Word("WHAT");
        Workspace& w = ws();
        std::string actual;
        if (what == "task") actual = w.TaskId();
        else if (what == "dirty") actual = w.Dirty() ? "true" : "false";
        else if (what == "demos" || what == "undo" || what == "tool" || what == "fill" || what == "recording") {
          std::optional<std::string> value = w.active().ExpectValue(what);
          if (!value) return Error{"expect " + what + ": the " + w.TaskId() + " task has no such value"};
          actual = *value;
        }
        else if (what == "error") actual = r->app_.last_error().empty() ? "none" : "some";
        else if (what == "learner-state") actual = w.learning().stale() ? "stale" : learners::RunnerStateName(w.learning().state());
        else if (what == "iterations") actual = std::to_string(w.learning().records().size());
        else if (what == "actor") {  // who drives an imitation run now (its newest live frame)
          const auto live = LiveOf(w.learning().run());
          if (!live) return Error{"expect actor: no imitation run (learner NAME of an imitation learner, learn N)"};
          actual = ActorLabel(live->actor);
        }
        else if (what == "layout") {  // "fits": nothing cut off or covered in the last frame
          const std::vector<std::string>& problems = r->app_.LayoutProblems();
          actual = "fits";
          if (!problems.empty()) {
            actual = problems.front();
            for (size_t i = 1; i < problems.size(); ++i) actual += "; " + problems[i];
          }
        }
        else actual = w.learning().info().id;  // learner
        if (actual != a.Word("VALUE")) return Error{"expected " + what + " " + a.Word("VALUE") + ", found " + actual};
        return Status::Ok();
      });
  add("layout", {ArgSpec::Word("NAME")},
      "record the last frame's layout (the scene, the world, the panel, the plots, the banner: report.json \"layouts\") as NAME",
      [r](const CommandArgs& a) -> Status {
        r->layouts_.push_back({{"name", a.Word("NAME")}, {"line", r->line_}, {"layout", r->LayoutJson()}});
        return Status::Ok();
      });
  add("expect json", {ArgSpec::Word("PATH"), ArgSpec::Choice("OP", {"==", "!=", "<", "<=", ">", ">=", "contains"}), ArgSpec::Rest("VALUE")},
      "fail unless the report's value at PATH (dotted: learner.run.iteration_count, demonstrations.0.length, "
      "demonstrations.count()) compares so with VALUE (JSON, or a bare word as a string)",
      [r](const CommandArgs& a) -> Status {
        std::string value;
        for (const std::string& w : a.Rest("VALUE")) value += (value.empty() ? "" : " ") + w;
        if (value.empty()) return a.Fail("missing VALUE");
        Result<engine::Json> actual = JsonAtPath(r->Report(), a.Word("PATH"));
        if (!actual) return actual.error();
        if (Status s = CompareJson(*actual, a.Word("OP"), value); !s) return Error{"expect json " + a.Word("PATH") + ": " + s.error().message};
        return Status::Ok();
      });
  add("expect screenshot", {ArgSpec::Word("NAME"), ArgSpec::PathIn("GOLDEN.png"), ArgSpec::Number("PERCENT", 0, 100).Optional("0.2")},
      "capture NAME.png as screenshot does, and fail unless it matches GOLDEN.png: at most PERCENT % of the pixels "
      "(default 0.2) and 150 in any 48-px square differ (NAME.diff.png shows where)",
      [r](const CommandArgs& a) -> Status {
        Result<Image> golden = ReadPng(a.Path("GOLDEN.png"));
        if (!golden) return golden.error();
        if (Status s = r->Screenshot(a.Word("NAME"), r->line_); !s) return s;
        Result<Image> actual = ReadPng(r->shots_.back().file);
        if (!actual) return actual.error();
        ImageTolerance tolerance;
        tolerance.max_fraction = a.Number("PERCENT") / 100.0;
        const ImageVerdict v = JudgeImages(*actual, *golden, tolerance);
        if (v.same) return Status::Ok();
        const std::string diff = r->OutputPath(a.Word("NAME") + ".diff.png");
        if (v.diff.same_size) (void)WritePng(diff, v.diff.diff);
        return Error{a.Word("NAME") + " differs from " + a.Path("GOLDEN.png") + ": " + v.message +
                     (v.diff.same_size ? " (" + diff + ")" : "")};
      });
  add("bench", {ArgSpec::Int("FRAMES", 1, 100000), ArgSpec::Choice("VARIANT", {"replan", "learn"}).Optional()},
      "time FRAMES frames (replan: a weight changes every frame; learn: the chosen learner runs meanwhile)",
      [r, ws](const CommandArgs& a) -> Status {
        const int n = a.Int("FRAMES");
        const std::string variant = a.Has("VARIANT") ? a.Word("VARIANT") : "";
        const bool replan = variant == "replan";
        const bool learn = variant == "learn";
        Workspace& w = ws();
        Learning& L = w.learning();
        const FrameStats& stats = r->app_.stats();
        size_t iterations_before = 0;
        if (learn) {
          // the chosen learner iterates on its own thread while the frames are timed
          L.SetTeach(false);
          if (Status s = w.LearnRun(); !s) return s;
          iterations_before = L.records().size();
        }
        const size_t first = stats.frame_ms.size();
        for (int i = 0; i < n; ++i) {
          if (replan) w.active().BenchReplanStep(i);
          r->Advance(1);
        }
        auto since = [first](const std::vector<double>& v) {
          return std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(first), v.end());
        };
        const std::vector<double> ms = since(stats.frame_ms);
        ScriptRunner::Bench b;
        b.frames = n;
        Percentiles(ms, &b.median_ms, &b.p99_ms, &b.max_ms);
        double sum = 0;
        for (double x : ms) sum += x;
        b.mean_ms = sum / ms.size();
        double unused1, unused2;
        Percentiles(since(stats.ui_ms), &b.ui_median_ms, &unused1, &unused2);
        Percentiles(since(stats.render_ms), &b.render_median_ms, &unused1, &unused2);
        b.variant = variant.empty() ? "plain" : variant;
        if (learn) {
          b.learner = L.info().id;
          b.learner_state = learners::RunnerStateName(L.state());
          b.iterations = static_cast<int>(L.records().size() - std::min(iterations_before, L.records().size()));
          L.Pause();
        }
        r->benches_.push_back(b);
        return Status::Ok();
      });
  return t;
}

}  // namespace apprentice::gui
