#include "conformance_checks.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

namespace apprentice::tasks::conformance {

namespace fs = std::filesystem;
namespace ln = learners;
using ::testing::AssertionFailure;
using ::testing::AssertionResult;
using ::testing::AssertionSuccess;

TempDir::TempDir() {
  std::string tmpl = "/tmp/apprentice-conformance-XXXXXX";
  if (mkdtemp(tmpl.data()) == nullptr) ADD_FAILURE() << "mkdtemp failed under /tmp";
  path_ = tmpl;
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

namespace {

bool Finite(engine::Vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }

std::string Message(const Status& s) { return s ? "ok" : s.error().message; }

/// What a document saves to: the world's bytes and, when its demonstrations save, theirs.
struct Saved {
  std::string world, demos;
  bool has_demos = false;
  bool operator==(const Saved&) const = default;
};

AssertionResult SaveAll(Task& t, const TempDir& dir, const std::string& name, Saved* out) {
  const std::string world = dir.File(name + ".json"), demos = dir.File(name + "-demos.json");
  if (Status s = t.Save(world); !s) return AssertionFailure() << "Save(" << world << ") failed: " << Message(s);
  out->world = ReadBytes(world);
  out->has_demos = t.SaveDemonstrations(demos).ok();
  out->demos = out->has_demos ? ReadBytes(demos) : "";
  if (t.Dirty()) return AssertionFailure() << "still Dirty after saving to " << world;
  return AssertionSuccess();
}

std::unique_ptr<Task> Make(const TaskInfo& info) { return info.make(); }

/// Where a check runs: a preset as it opens or, where no preset has what the check needs, a preset
/// after one of the task's own edits (the parking lot's presets open without demonstrations;
/// choosing a style's is one of its edits).
struct Setup {
  std::string preset, edit;
  std::string Name() const { return "preset " + preset + (edit.empty() ? "" : " after edit " + edit); }
};

/// Every preset, then (`with_edits`) every preset after each edit kind but `except`.
std::vector<Setup> Setups(const Task& t, bool with_edits, const std::string& except = "") {
  std::vector<Setup> out;
  for (const TaskPreset& p : t.Presets()) out.push_back({p.id, ""});
  if (with_edits)
    for (const TaskPreset& p : t.Presets())
      for (const std::string& kind : t.EditKinds())
        if (kind != except) out.push_back({p.id, kind});
  return out;
}

Status Enter(Task& t, const Setup& s) {
  if (Status st = t.OpenPreset(s.preset); !st) return st;
  return s.edit.empty() ? Status::Ok() : t.ApplyEdit(s.edit, 1);
}

}  // namespace

AssertionResult CheckPresets(const TaskInfo& info) {
  std::unique_ptr<Task> t = Make(info);
  if (t->Id() != info.id) return AssertionFailure() << "Id() is \"" << t->Id() << "\", the registry says " << info.id;
  if (t->Presets().empty()) return AssertionFailure() << "no presets";
  for (const TaskPreset& p : t->Presets()) {
    if (Status s = t->OpenPreset(p.id); !s) return AssertionFailure() << "preset " << p.id << " fails: " << Message(s);
    if (t->Dirty()) return AssertionFailure() << "preset " << p.id << " opens Dirty";
    if (t->DocumentName().empty()) return AssertionFailure() << "preset " << p.id << " has no DocumentName";
    if (p.label.empty()) return AssertionFailure() << "preset " << p.id << " has no label";
    const auto [lo, hi] = t->Bounds();
    if (!Finite(lo) || !Finite(hi) || !(hi.x > lo.x) || !(hi.y > lo.y))
      return AssertionFailure() << "preset " << p.id << ": Bounds {" << lo.x << ", " << lo.y << "} – {" << hi.x << ", "
                                << hi.y << "} are not a finite box";
  }
  const uint64_t version = t->DocumentVersion();
  const std::string path = t->Path();
  const Status bad = t->OpenPreset("no-such-preset");
  if (bad) return AssertionFailure() << "an unknown preset opens";
  if (bad.error().message.empty()) return AssertionFailure() << "an unknown preset fails without a message";
  if (t->DocumentVersion() != version || t->Path() != path || t->Dirty())
    return AssertionFailure() << "an unknown preset changed the document (" << bad.error().message << ")";
  return AssertionSuccess();
}

namespace {

// save → open → save of the world and, when they save, the demonstrations (`demos` says so)
AssertionResult RoundTrip(Task& t, const Setup& setup, const TempDir& dir, bool* demos) {
  const std::string where = setup.Name(), stem = setup.preset + (setup.edit.empty() ? "" : "-" + setup.edit);
  const std::string w1 = dir.File(stem + "-1.json"), w2 = dir.File(stem + "-2.json");
  const std::string d1 = dir.File(stem + "-demos-1.json"), d2 = dir.File(stem + "-demos-2.json");
  if (Status s = t.Save(w1); !s) return AssertionFailure() << where << ": Save: " << Message(s);
  *demos = t.SaveDemonstrations(d1).ok();
  if (t.Dirty()) return AssertionFailure() << where << ": Dirty after Save";
  if (t.Path() != w1) return AssertionFailure() << where << ": Path() is \"" << t.Path() << "\" after Save";
  if (Status s = t.Open(w1); !s) return AssertionFailure() << where << ": Open of its save: " << Message(s);
  if (t.Dirty()) return AssertionFailure() << where << ": Dirty after Open";
  if (Status s = t.Save(w2); !s) return AssertionFailure() << where << ": second Save: " << Message(s);
  if (ReadBytes(w1) != ReadBytes(w2) || ReadBytes(w1).empty())
    return AssertionFailure() << where << ": save → open → save differs (" << w1 << ", " << w2 << ")";
  if (!*demos) return AssertionSuccess();
  if (Status s = t.OpenDemonstrations(d1); !s)
    return AssertionFailure() << where << ": OpenDemonstrations of its save: " << Message(s);
  if (Status s = t.SaveDemonstrations(d2); !s) return AssertionFailure() << where << ": second SaveDemonstrations: " << Message(s);
  if (ReadBytes(d1) != ReadBytes(d2) || ReadBytes(d1).empty())
    return AssertionFailure() << where << ": demonstrations save → open → save differs (" << d1 << ", " << d2 << ")";
  if (t.Dirty()) return AssertionFailure() << where << ": Dirty after SaveDemonstrations";
  return AssertionSuccess();
}

}  // namespace

AssertionResult CheckRoundTrip(const TaskInfo& info, const TempDir& dir) {
  std::unique_ptr<Task> t = Make(info);
  bool any_demos = false;
  for (const Setup& setup : Setups(*t, /*with_edits=*/true)) {
    if (!setup.edit.empty() && any_demos) break;  // after edits only until some demonstrations saved
    if (Status s = Enter(*t, setup); !s) {
      if (setup.edit.empty()) return AssertionFailure() << setup.Name() << ": " << Message(s);
      continue;  // an edit that does not apply there
    }
    bool demos = false;
    if (AssertionResult r = RoundTrip(*t, setup, dir, &demos); !r) return r;
    any_demos = any_demos || demos;
  }
  if (!any_demos) return AssertionFailure() << "no preset has demonstrations that save, even after one edit";
  return AssertionSuccess();
}

AssertionResult CheckUndo(const TaskInfo& info, const TempDir& dir) {
  std::unique_ptr<Task> t = Make(info);
  const std::vector<std::string> kinds = t->EditKinds();
  std::string log;
  if (kinds.empty()) return AssertionFailure() << "EditKinds() is empty: the suite cannot edit the document";
  for (const std::string& kind : kinds) {
    std::string refusals;
    bool applied = false;
    for (const Setup& setup : Setups(*t, /*with_edits=*/true, kind)) {
      const std::string where = "edit " + kind + " on " + setup.Name();
      if (Status s = Enter(*t, setup); !s) {
        if (setup.edit.empty()) return AssertionFailure() << where << ": " << Message(s);
        continue;
      }
      Saved a, b, c;
      if (AssertionResult r = SaveAll(*t, dir, "undo-a", &a); !r) return AssertionFailure() << where << ": " << r.message();
      const uint64_t v0 = t->DocumentVersion();
      const std::optional<uint64_t> h0 = t->ContentHash();  // (tasks that hash their content)
      if (Status s = t->ApplyEdit(kind, 1); !s) {
        refusals += "\n  " + setup.Name() + ": " + s.error().message;
        if (t->DocumentVersion() != v0 || t->Dirty()) return AssertionFailure() << where << ": refused, yet changed the document";
        continue;
      }
      applied = true;
      if (!t->Dirty()) return AssertionFailure() << where << ": not Dirty after the edit";
      if (t->DocumentVersion() == v0) return AssertionFailure() << where << ": DocumentVersion unchanged";
      if (!t->CanUndo() || t->UndoLabel().empty()) return AssertionFailure() << where << ": no labelled undo step";
      const std::string label = t->UndoLabel();
      const std::optional<uint64_t> h1 = t->ContentHash();
      if (h0.has_value() != h1.has_value()) return AssertionFailure() << where << ": ContentHash known only sometimes";
      if (h0 && *h1 == *h0) return AssertionFailure() << where << ": ContentHash unchanged by the edit";
      if (!t->Undo()) return AssertionFailure() << where << ": Undo refused";
      // the undone document is the one before: a learning run of it is current again (Learning::DocumentChanged)
      if (h0 && t->ContentHash() != h0) return AssertionFailure() << where << ": Undo does not restore ContentHash";
      if (t->Dirty()) return AssertionFailure() << where << ": Dirty after undoing back to the saved state";
      if (!t->CanRedo() || t->RedoLabel() != label)
        return AssertionFailure() << where << ": redo label \"" << t->RedoLabel() << "\", expected \"" << label << "\"";
      if (AssertionResult r = SaveAll(*t, dir, "undo-b", &b); !r) return AssertionFailure() << where << ": " << r.message();
      if (!(a == b)) return AssertionFailure() << where << ": Undo (\"" << label << "\") does not restore the saved bytes";
      const uint64_t v1 = t->DocumentVersion();
      if (!t->Redo()) return AssertionFailure() << where << ": Redo refused";
      if (h1 && t->ContentHash() != h1) return AssertionFailure() << where << ": Redo does not restore the edit's ContentHash";
      if (!t->Dirty() || t->DocumentVersion() == v1) return AssertionFailure() << where << ": Redo changed nothing";
      if (!t->Undo()) return AssertionFailure() << where << ": Undo after Redo refused";
      if (AssertionResult r = SaveAll(*t, dir, "undo-c", &c); !r) return AssertionFailure() << where << ": " << r.message();
      if (!(a == c)) return AssertionFailure() << where << ": Redo then Undo does not restore the saved bytes";
      log += (log.empty() ? "" : "; ") + where + " (\"" + label + "\")";
      break;
    }
    if (!applied) return AssertionFailure() << "edit " << kind << " applies to no preset:" << refusals;
  }
  if (t->ApplyEdit("no-such-edit", 1)) return AssertionFailure() << "an unknown edit kind is applied";
  return AssertionSuccess() << log;
}

namespace {

AssertionResult FiniteDrawing(const engine::DrawList& list) {
  for (const engine::CellField& f : list.fields)
    if (!Finite(f.origin) || f.width < 0 || f.height < 0 || f.colors.size() != static_cast<size_t>(f.width) * f.height)
      return AssertionFailure() << "a field is not finite or its colours do not fill it";
  for (const engine::Polygon& p : list.polygons)
    for (engine::Vec2 v : p.points)
      if (!Finite(v) || !std::isfinite(p.outline_width)) return AssertionFailure() << "a polygon is not finite";
  for (const engine::Disc& d : list.discs)
    if (!Finite(d.center) || !std::isfinite(d.radius) || !std::isfinite(d.outline_width))
      return AssertionFailure() << "a disc is not finite";
  for (const engine::Segment& s : list.segments)
    if (!Finite(s.a) || !Finite(s.b) || !std::isfinite(s.width)) return AssertionFailure() << "a segment is not finite";
  for (const engine::Polyline& p : list.polylines)
    for (engine::Vec2 v : p.points)
      if (!Finite(v) || !std::isfinite(p.width)) return AssertionFailure() << "a polyline is not finite";
  for (const engine::Text& t : list.texts)
    if (!Finite(t.anchor) || !std::isfinite(t.size)) return AssertionFailure() << "text \"" << t.text << "\" is not finite";
  return AssertionSuccess();
}

}  // namespace

AssertionResult CheckDraw(const TaskInfo& info) {
  std::unique_ptr<Task> t = Make(info);
  for (const TaskPreset& p : t->Presets()) {
    if (Status s = t->OpenPreset(p.id); !s) return AssertionFailure() << "preset " << p.id << ": " << Message(s);
    for (int frame = 0; frame < 2; ++frame) {  // the second frame draws from the caches
      engine::DrawList list;
      t->Tick(1.0 / 60.0);
      t->Draw(&list);
      if (list.Empty()) return AssertionFailure() << "preset " << p.id << ": Draw is empty";
      if (AssertionResult r = FiniteDrawing(list); !r) return AssertionFailure() << "preset " << p.id << ": " << r.message();
    }
    if (t->Caption().empty()) return AssertionFailure() << "preset " << p.id << ": no Caption";
    for (const LegendEntry& e : t->Legend(false))
      if (e.label.empty()) return AssertionFailure() << "preset " << p.id << ": a Legend entry without a label";
  }
  return AssertionSuccess();
}

namespace {

ln::ParamValues TwoIterations(const ln::LearnerInfo& learner) {
  ln::ParamValues values;
  for (const ln::ParamSpec& p : learner.params) values[p.name] = p.default_value;
  if (learner.Param("iterations")) values["iterations"] = 2;
  // the imitation learners: one roll-out and one validation episode per iteration, a short Q_risk
  // fit (their own tests check what they learn; here: that every task's run steps)
  for (const char* small : {"episodes", "eval_episodes"})
    if (learner.Param(small)) values[small] = 1;
  if (learner.Param("q_steps")) values["q_steps"] = 100;
  return values;
}

bool Terminal(ln::RunnerState s) {
  return s == ln::RunnerState::kFinished || s == ln::RunnerState::kFailed || s == ln::RunnerState::kStopped;
}

}  // namespace

AssertionResult CheckLearners(const TaskInfo& info) {
  std::unique_ptr<Task> t = Make(info);
  const std::vector<ln::LearnerInfo> learners = t->Learners();
  if (learners.empty()) return AssertionFailure() << "Learners() is empty";
  // the first preset the default learner builds a run on (presets without demonstrations refuse)
  std::string preset, refusals;
  for (const Setup& setup : Setups(*t, /*with_edits=*/true)) {
    if (Status s = Enter(*t, setup); !s) {
      if (setup.edit.empty()) return AssertionFailure() << setup.Name() << ": " << Message(s);
      continue;
    }
    Result<ln::BuiltRun> built = t->BuildRun(learners.front(), TwoIterations(learners.front()));
    if (built) {
      preset = setup.Name();
      break;
    }
    if (setup.edit.empty()) refusals += "\n  " + setup.Name() + ": " + built.error().message;
  }
  if (preset.empty())
    return AssertionFailure() << "no preset has demonstrations a run builds on, even after one edit:" << refusals;
  std::string log = "on " + preset + ":";
  for (const ln::LearnerInfo& learner : learners) {
    const std::string where = "learner " + learner.id + " on " + preset;
    Result<ln::BuiltRun> built = t->BuildRun(learner, TwoIterations(learner));
    if (!built) return AssertionFailure() << where << ": BuildRun: " << built.error().message;
    ln::LearnerRun& run = *built->run;
    if (run.document_version != t->DocumentVersion()) return AssertionFailure() << where << ": run of another document version";
    ln::StartRun(run, std::move(built->learner), /*paused=*/false);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);  // minutes under AddressSanitizer
    std::shared_ptr<const ln::LearnerSnapshot> snap = run.runner->Latest();
    while (!Terminal(snap->state) && snap->history.size() < 2 && std::chrono::steady_clock::now() < deadline)
      snap = run.runner->WaitForNewer(snap->version, std::chrono::milliseconds(500));
    run.runner->Stop();
    if (snap->state == ln::RunnerState::kFailed) return AssertionFailure() << where << ": failed: " << snap->status;
    if (snap->history.empty()) return AssertionFailure() << where << ": no record within 300 s (" << snap->status << ")";
    if (snap->history.size() < 2 && !(snap->state == ln::RunnerState::kFinished || snap->history.back()->converged))
      return AssertionFailure() << where << ": 1 record within 300 s and not finished (" << snap->status << ")";
    for (const ln::RecordPtr& r : snap->history) {
      if (!r->weights.allFinite() || !r->mu.allFinite() || !std::isfinite(r->objective))
        return AssertionFailure() << where << ": iteration " << r->iteration << " has a non-finite w, μ or objective";
      if (r->weights.size() != static_cast<int>(run.feature_names.size()))
        return AssertionFailure() << where << ": iteration " << r->iteration << " has " << r->weights.size()
                                  << " weights for " << run.feature_names.size() << " features";
    }
    log += " " + learner.id + " " + std::to_string(snap->history.size()) + " records (" + ln::RunnerStateName(snap->state) + ")";
  }
  return AssertionSuccess() << log;
}

namespace {

using imitation::Action;
using imitation::Environment;

// the fixed policy: action t mod n of a discrete space, the box's midpoint of a continuous one
struct FixedPolicy {
  int t = 0;
  Action operator()(const Environment& env) {
    const imitation::ActionSpace& a = env.Actions();
    Action out;
    if (a.Discrete()) out.index = t % a.discrete;
    else out.value = (a.low + a.high) / 2;
    ++t;
    return out;
  }
};

AssertionResult ValidAction(const imitation::ActionSpace& space, const Action& a) {
  if (space.Discrete()) {
    if (a.index < 0 || a.index >= space.discrete)
      return AssertionFailure() << "action index " << a.index << " outside 0.." << space.discrete - 1;
    return AssertionSuccess();
  }
  if (a.value.size() != space.low.size() || !a.value.allFinite() || (a.value.array() < space.low.array()).any() ||
      (a.value.array() > space.high.array()).any())
    return AssertionFailure() << "a continuous action outside [low, high] (or of the wrong size)";
  return AssertionSuccess();
}

}  // namespace

AssertionResult CheckEnvironment(const TaskInfo& info, std::string* offered) {
  std::unique_ptr<Task> t = Make(info);
  std::unique_ptr<Environment> env = t->MakeEnvironment();
  std::unique_ptr<imitation::Expert> expert = t->MakeExpert();
  const imitation::HumanControl* human = t->Human();
  *offered = std::string(env ? "environment" : "") + (expert ? ", expert" : "") + (human ? ", human control" : "");
  if (offered->empty()) *offered = "none";
  if (!env) {
    if (expert || human) return AssertionFailure() << "an Expert or HumanControl without an environment";
    return AssertionSuccess();
  }
  const imitation::ActionSpace& space = env->Actions();
  if (!space.Discrete() && (space.low.size() == 0 || space.low.size() != space.high.size() ||
                            (space.low.array() > space.high.array()).any()))
    return AssertionFailure() << "a continuous action space without a [low, high] box";
  if (env->MaxSteps() <= 0) return AssertionFailure() << "MaxSteps() " << env->MaxSteps();
  const auto a1 = imitation::RolloutDigests(*env, 7, FixedPolicy{});
  const auto a2 = imitation::RolloutDigests(*env, 7, FixedPolicy{});
  if (a1 != a2) return AssertionFailure() << "two rollouts with seed 7 differ";
  std::unique_ptr<Environment> other = t->MakeEnvironment();
  if (imitation::RolloutDigests(*other, 7, FixedPolicy{}) != a1)
    return AssertionFailure() << "a second environment's rollout with seed 7 differs";
  const auto b1 = imitation::RolloutDigests(*env, 8, FixedPolicy{});
  if (imitation::RolloutDigests(*env, 8, FixedPolicy{}) != b1) return AssertionFailure() << "two rollouts with seed 8 differ";
  // Clone mid-rollout continues identically
  env->Reset(7);
  FixedPolicy p1;
  bool done = false;
  for (int k = 0; k < std::min(5, env->MaxSteps() / 2) && !done; ++k) done = env->Step(p1(*env)).done;
  if (!done) {
    std::unique_ptr<Environment> copy = env->Clone();
    FixedPolicy p2 = p1;
    if (copy->StateDigest() != env->StateDigest()) return AssertionFailure() << "Clone() has another state digest";
    for (int k = 0; k < 20; ++k) {
      const bool d1 = env->Step(p1(*env)).done, d2 = copy->Step(p2(*copy)).done;
      if (env->StateDigest() != copy->StateDigest() || d1 != d2) return AssertionFailure() << "a Clone diverged at step " << k;
      if (d1) break;
    }
  }
  env->Reset(7);
  const Eigen::VectorXd obs = env->Observe();
  if (obs.size() != static_cast<int>(env->ObservationNames().size()) || !obs.allFinite())
    return AssertionFailure() << "Observe() is not finite or not of ObservationNames()' size";
  if (expert) {
    for (int k = 0; k < 20; ++k) {
      Result<Action> a = expert->Act(*env);
      if (!a) return AssertionFailure() << "the Expert fails on state " << k << ": " << a.error().message;
      if (AssertionResult r = ValidAction(space, *a); !r) return AssertionFailure() << "the Expert: " << r.message();
      if (env->Step(*a).done) break;
    }
  }
  if (human) {
    env->Reset(7);
    const std::optional<Action> a = human->FromKeys(engine::KeyInput{}, *env);
    if (a)
      if (AssertionResult r = ValidAction(space, *a); !r) return AssertionFailure() << "HumanControl with no keys: " << r.message();
  }
  return AssertionSuccess();
}

namespace {

// the first number after a ':' in `text` replaced by 1e999 (a real file with one number too large)
std::string WithHugeNumber(std::string text) {
  for (size_t i = text.find(':'); i != std::string::npos; i = text.find(':', i + 1)) {
    size_t j = text.find_first_not_of(" \n", i + 1);
    if (j == std::string::npos || !(std::isdigit(static_cast<unsigned char>(text[j])) || text[j] == '-')) continue;
    size_t e = text.find_first_not_of("-+.eE0123456789", j);
    return text.replace(j, e - j, "1e999");
  }
  return "[1e999]";
}

}  // namespace

AssertionResult CheckCorruptFiles(const TaskInfo& info, const TempDir& dir) {
  std::unique_ptr<Task> t = Make(info);
  Saved before;
  if (AssertionResult r = SaveAll(*t, dir, "kept", &before); !r) return r;
  // the corrupt files, from the task's own save
  std::vector<std::pair<std::string, std::string>> files = {
      {"truncated", before.world.substr(0, before.world.size() / 2)},
      {"huge-number", WithHugeNumber(before.world)},
      {"bare-huge-number", "1e999"},
      {"deep", std::string(10000, '[') + std::string(10000, ']')},
      {"deep-objects", [] {
         std::string s;
         for (int k = 0; k < 10000; ++k) s += "{\"a\":";
         return s + "1" + std::string(10000, '}');
       }()},
      {"empty", ""},
  };
  std::string soup;
  uint64_t z = 0x2545f4914f6cdd1dull;
  for (int k = 0; k < 4096; ++k) z ^= z << 13, z ^= z >> 7, z ^= z << 17, soup += static_cast<char>(z & 0xff);
  files.push_back({"byte-soup", soup});
  std::vector<std::string> paths;
  for (const auto& [name, bytes] : files) {
    const std::string path = dir.File("corrupt-" + name + ".json");
    std::ofstream(path, std::ios::binary) << bytes;
    paths.push_back(path);
  }
  const std::string folder = dir.File("a-folder.json");
  fs::create_directory(folder);
  paths.push_back(folder);
  paths.push_back(dir.File("missing.json"));

  const uint64_t version = t->DocumentVersion();
  const std::string path = t->Path(), demos_path = t->DemonstrationsPath();
  const bool dirty = t->Dirty();
  for (const std::string& file : paths) {
    for (const bool demos : {false, true}) {
      const std::string call = std::string(demos ? "OpenDemonstrations(" : "Open(") + file + ")";
      Status s;
      try {
        s = demos ? t->OpenDemonstrations(file) : t->Open(file);
      } catch (const std::exception& e) {
        return AssertionFailure() << call << " threw: " << e.what();
      } catch (...) {
        return AssertionFailure() << call << " threw";
      }
      if (s) return AssertionFailure() << call << " succeeded";
      if (s.error().message.find(file) == std::string::npos)
        return AssertionFailure() << call << ": the message does not name the file: " << s.error().message;
      if (t->DocumentVersion() != version || t->Path() != path || t->DemonstrationsPath() != demos_path ||
          t->Dirty() != dirty)
        return AssertionFailure() << call << " changed the document (" << s.error().message << ")";
    }
  }
  Saved after;
  if (AssertionResult r = SaveAll(*t, dir, "kept-after", &after); !r) return r;
  if (!(before == after)) return AssertionFailure() << "the document saves differently after the corrupt files";
  return AssertionSuccess();
}

}  // namespace apprentice::tasks::conformance
