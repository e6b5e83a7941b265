// The helicopter task (session.h): the document with whole-snapshot undo, files, presets, edits,
// keyboard flying, the imitation capabilities, script commands and the report. The scene is in
// session_draw.cpp.

#include "tasks/helicopter/session.h"

#include <chrono>
#include <cmath>

#include "engine/hash.h"
#include "tasks/helicopter/pilot.h"
#include "tasks/imitation_run.h"

namespace apprentice::tasks::helicopter {

std::unique_ptr<Task> MakeHelicopterTask() { return std::make_unique<HelicopterTask>(); }

HelicopterTask::HelicopterTask() {
  if (Status s = OpenPreset("flip"); !s) Say(s.error().message, true);
}

HelicopterTask::~HelicopterTask() = default;

void HelicopterTask::Say(std::string text, bool error) {
  message_ = std::move(text), message_error_ = error;
  if (host().say) host().say(message_, error);
}

std::vector<TaskPreset> HelicopterTask::Presets() const {
  std::vector<TaskPreset> out;
  for (const std::string& m : ManoeuvreNames()) out.push_back({m, ManoeuvreLabel(m) + ": the teacher's five flights"});
  return out;
}

void HelicopterTask::ReplaceDocument(Doc doc) {
  mode_ = Mode::kReplay, flying_.reset(), replay_t_ = 0;
  doc.world_id = versions_.NewId(), doc.flights_id = versions_.NewId();
  doc_ = std::move(doc);
  versions_.Saved({doc_.world_id, doc_.flights_id});
  undo_.Clear();
  versions_.Changed();
  RequestLearning();
  if (host().document_changed) host().document_changed();
}

Status HelicopterTask::OpenPreset(const std::string& id) {
  if (!KnownManoeuvre(id)) return Error{"no helicopter preset \"" + id + "\" (flip, loop, tumble, nose-in-funnel, tail-in-funnel)"};
  Result<std::vector<Flight>> flights = LoadFlights(AssetPath("helicopter/flights-" + id + ".json"));
  if (!flights) return flights.error();
  Doc doc;
  doc.airfield.name = id;
  doc.airfield.manoeuvre = id;
  doc.flights = std::move(*flights);
  ReplaceDocument(std::move(doc));
  path_.clear(), demos_path_.clear();
  Say("opened the preset " + id);
  return Status::Ok();
}

Status HelicopterTask::Open(const std::string& path) {
  Result<Airfield> a = LoadAirfield(path);
  if (!a) return a.error();
  Doc doc;
  doc.airfield = std::move(*a);
  ReplaceDocument(std::move(doc));
  path_ = path, demos_path_.clear();
  Say("opened " + path);
  return Status::Ok();
}

Status HelicopterTask::Save(const std::string& path) {
  if (Status s = SaveAirfield(path, doc_.airfield); !s) return s;
  path_ = path;
  versions_.SavedWorld(doc_.world_id);
  Say("saved the airfield to " + path);
  return Status::Ok();
}

Status HelicopterTask::OpenDemonstrations(const std::string& path) {
  Result<std::vector<Flight>> flights = LoadFlights(path);
  if (!flights) return flights.error();
  (void)EndFlying(false);
  Doc before = doc_;
  doc_.flights = std::move(*flights);
  Commit(std::move(before), "open flights", false, true);
  demos_path_ = path;
  versions_.SavedDemos(doc_.flights_id);
  return Status::Ok();
}

Status HelicopterTask::SaveDemonstrations(const std::string& path) {
  if (doc_.flights.empty()) return Error{"no flights to save: add a teacher flight or fly one (F)"};
  if (Status s = SaveFlights(path, doc_.flights); !s) return s;
  demos_path_ = path;
  versions_.SavedDemos(doc_.flights_id);
  Say("saved " + std::to_string(doc_.flights.size()) + " flight(s) to " + path);
  return Status::Ok();
}

void HelicopterTask::Commit(Doc before, std::string label, bool world, bool flights) {
  if (world) doc_.world_id = versions_.NewId();
  if (flights) doc_.flights_id = versions_.NewId();
  Say(label);
  undo_.Push(std::move(before), std::move(label));
  versions_.Changed();
  RequestLearning();
  if (host().document_changed) host().document_changed();
}

bool HelicopterTask::Restore(bool undo) {
  if (!(undo ? undo_.CanUndo() : undo_.CanRedo()) || mode_ == Mode::kFlying) return false;
  auto restored = undo ? undo_.Undo(std::move(doc_)) : undo_.Redo(std::move(doc_));
  doc_ = std::move(restored->first);
  versions_.Changed();
  RequestLearning();
  if (host().document_changed) host().document_changed();
  Say((undo ? "undid " : "redid ") + restored->second);
  return true;
}

Status HelicopterTask::ApplyEdit(const std::string& kind, uint64_t seed) {
  if (kind == "add-teacher-flight") return AddTeacherFlight(10000 + seed);
  if (kind == "delete-flight") {
    if (doc_.flights.empty()) return Error{"no flight to delete"};
    return DeleteFlight(static_cast<int>(seed % doc_.flights.size()));
  }
  if (kind == "gust") {
    Doc before = doc_;
    double& g = doc_.airfield.gust;
    g = seed % 2 == 0 && g >= 0.2 ? g - 0.2 : g + 0.2;
    g = Quantize(g);
    Commit(std::move(before), "gusts of " + std::to_string(g).substr(0, 4) + " m/s", true, false);
    return Status::Ok();
  }
  return Error{"helicopter: no edit \"" + kind + "\" (add-teacher-flight, delete-flight, gust)"};
}

Status HelicopterTask::AddTeacherFlight(uint64_t seed) {
  if (mode_ == Mode::kFlying) return Error{"finish the flight first (Enter keeps it, Escape discards it)"};
  Doc before = doc_;
  doc_.flights.push_back(TeacherFlight(doc_.airfield.manoeuvre, seed, doc_.airfield.gust));
  Commit(std::move(before), "add a teacher's " + ManoeuvreLabel(doc_.airfield.manoeuvre) + " (seed " + std::to_string(seed) + ")",
         false, true);
  return Status::Ok();
}

Status HelicopterTask::DeleteFlight(int i) {
  if (i < 0 || i >= static_cast<int>(doc_.flights.size()))
    return Error{"no flight " + std::to_string(i + 1) + " (1.." + std::to_string(doc_.flights.size()) + ")"};
  Doc before = doc_;
  doc_.flights.erase(doc_.flights.begin() + i);
  Commit(std::move(before), "delete flight " + std::to_string(i + 1), false, true);
  return Status::Ok();
}

Status HelicopterTask::SetManoeuvre(const std::string& id) {
  if (!KnownManoeuvre(id)) return Error{"no manoeuvre \"" + id + "\" (flip, loop, tumble, nose-in-funnel, tail-in-funnel)"};
  Doc before = doc_;
  doc_.airfield.manoeuvre = id;
  Commit(std::move(before), "manoeuvre " + ManoeuvreLabel(id), true, false);
  return Status::Ok();
}

// ---- learning on the worker ----

void HelicopterTask::RequestLearning() const {
  if (request_id_ != 0 && requested_version_ == versions_.version()) return;  // learning it, learnt it or cancelled it
  requested_version_ = versions_.version();
  cancelled_ = false;
  auto progress = std::make_shared<Progress>();
  progress_ = progress;
  // the job owns copies of what it reads: the UI may edit the document meanwhile
  request_id_ = worker_.Request([flights = doc_.flights, airfield = doc_.airfield, progress, version = requested_version_](
                                    uint64_t, std::stop_token stop) -> std::shared_ptr<const LearnedDoc> {
    LearnControl control;
    control.stop = stop;
    control.progress = [&progress](double fraction, const char* stage) {
      std::lock_guard lock(progress->mutex);
      progress->fraction = fraction, progress->stage = stage;
    };
    auto out = std::make_shared<LearnedDoc>();
    out->version = version;
    out->thread = std::this_thread::get_id();
    out->result = LearnManoeuvre(flights, airfield, Vehicle{}, control);
    if (stop.stop_requested()) return nullptr;  // superseded or cancelled: publish nothing
    return out;
  });
}

void HelicopterTask::PollLearning() const {
  if (std::shared_ptr<const LearnedDoc> latest = worker_.Latest(); latest != learned_) learned_ = std::move(latest);
}

const Apprenticeship* HelicopterTask::Ready() const {
  PollLearning();
  return learned_ && learned_->version == versions_.version() && learned_->result ? &*learned_->result : nullptr;
}

bool HelicopterTask::Learning() const {
  PollLearning();
  return !cancelled_ && request_id_ != 0 && requested_version_ == versions_.version() &&
         !(learned_ && learned_->version == versions_.version());
}

std::pair<double, std::string> HelicopterTask::LearningProgress() const {
  if (!progress_) return {0.0, ""};
  std::lock_guard lock(progress_->mutex);
  return {progress_->fraction, progress_->stage};
}

void HelicopterTask::CancelLearning() {
  if (!Learning()) return;
  // an empty job supersedes the one in progress, whose stop_token is requested; it publishes nothing
  worker_.Request([](uint64_t, std::stop_token) { return std::shared_ptr<const LearnedDoc>(); });
  cancelled_ = true;
  Say("learning cancelled: L learns again", false);
}

void HelicopterTask::StartLearning() {
  if (Learning() || Ready()) return;
  request_id_ = 0;  // the same version again
  RequestLearning();
  Say("learning the " + ManoeuvreLabel(doc_.airfield.manoeuvre) + "…");
}

std::thread::id HelicopterTask::LearningThread() const {
  PollLearning();
  return learned_ && learned_->version == versions_.version() ? learned_->thread : std::thread::id{};
}

const Result<Apprenticeship>& HelicopterTask::Learned() const {
  PollLearning();
  if (!(learned_ && learned_->version == versions_.version())) {
    if (cancelled_) request_id_ = 0;  // a caller that needs the result learns again
    RequestLearning();
    worker_.WaitFor(request_id_, std::chrono::seconds(600));
    PollLearning();
  }
  if (learned_ && learned_->version == versions_.version()) return learned_->result;
  not_learned_ = Error{"the helicopter's learning did not finish within 600 s"};
  return not_learned_;
}

const Apprenticeship* HelicopterTask::Capability() const {
  if (Hosted()) return Ready();
  const Result<Apprenticeship>& a = Learned();
  return a ? &*a : nullptr;
}

bool HelicopterTask::WaitForBackground(double seconds) {
  RequestLearning();
  if (cancelled_ || request_id_ == 0) return true;
  const bool ok = worker_.WaitFor(request_id_, std::chrono::duration<double>(seconds));
  PollLearning();
  return ok;
}

void HelicopterTask::AdvanceLive() {
  const Apprenticeship* a = Ready();
  if (!a) return live_.reset();
  const int goal = std::min(ReplayStep(), a->target.Size() - 1);
  if (!live_ || live_->of != learned_ || goal < live_->t) {
    live_.reset();
    live_.emplace(LiveFlight{learned_, Simulator(Vehicle{}, a->target.states.front(), Gusts{doc_.airfield.gust, 1.0}, doc_.airfield.test_seed),
                             a->Controller(), Flight{}, 0});
    live_->flight.manoeuvre = a->manoeuvre, live_->flight.pilot = "scripted", live_->flight.seed = doc_.airfield.test_seed;
  }
  for (LiveFlight& f = *live_; f.t < goal && !f.sim.crashed(); ++f.t) {
    const Controls u = f.controller.Act(f.t, f.sim.state());
    f.flight.states.push_back(f.sim.state()), f.flight.controls.push_back(u);
    f.sim.Step(u);
  }
}

// ---- flying ----

Status HelicopterTask::BeginFlying() {
  if (mode_ == Mode::kFlying) return Status::Ok();
  State start = State::Zero();
  start[1] = 10.0;
  if (const Apprenticeship* a = Capability()) start = a->target.states.front();
  flying_.emplace(Vehicle{}, start, Gusts{doc_.airfield.gust, 1.0}, 7000 + doc_.flights.size());
  recording_ = Flight{};
  recording_.manoeuvre = doc_.airfield.manoeuvre, recording_.pilot = "keyboard", recording_.seed = 7000 + doc_.flights.size();
  mode_ = Mode::kFlying, accumulator_ = 0;
  Say("flying: arrows or W/A/S/D, Enter keeps the flight, Escape discards it");
  return Status::Ok();
}

Status HelicopterTask::EndFlying(bool keep) {
  if (mode_ != Mode::kFlying) return Status::Ok();
  mode_ = Mode::kReplay;
  flying_.reset();
  if (!keep) return Say("discarded the flight"), Status::Ok();
  if (recording_.Size() < 2) return Error{"the flight is too short to keep"};
  QuantizeFlight(&recording_);
  Doc before = doc_;
  doc_.flights.push_back(std::move(recording_));
  Commit(std::move(before), "keep the keyboard flight", false, true);
  return Status::Ok();
}

void HelicopterTask::Keys(const KeyInput& keys, double dt) {
  (void)dt;
  if (mode_ != Mode::kFlying) {
    if (keys.Pressed('V')) view_ = view_ == View::kAirfield ? View::kAligned : View::kAirfield;
    if (keys.Pressed('L')) StartLearning();
    if (keys.Pressed(engine::keys::kEscape) && Learning()) return CancelLearning();
  }
  if (keys.Pressed('F') && mode_ != Mode::kFlying) (void)BeginFlying();
  if (mode_ != Mode::kFlying) return;
  if (keys.Pressed(engine::keys::kEnter) || keys.Pressed(engine::keys::kKeypadEnter)) {
    if (Status s = EndFlying(true); !s) Say(s.error().message, true);
    return;
  }
  if (keys.Pressed(engine::keys::kEscape)) return (void)EndFlying(false);
  keys_controls_ = ControlsFromKeys(keys);
}

void HelicopterTask::Tick(double dt) {
  RequestLearning();
  if (mode_ == Mode::kFlying && flying_) {
    accumulator_ += dt * kRateHz;
    for (; accumulator_ >= 1.0 && !flying_->crashed(); accumulator_ -= 1.0) {
      recording_.states.push_back(flying_->state()), recording_.controls.push_back(keys_controls_);
      flying_->Step(keys_controls_);
    }
    if (flying_->crashed()) Say("crashed: Enter keeps the flight so far, Escape discards it", true);
    return;
  }
  const Apprenticeship* a = Ready();
  if (!a) return;
  replay_t_ += dt * kRateHz;
  if (replay_t_ >= a->target.Size()) replay_t_ = 0;
  AdvanceLive();  // the controller in the loop: its steps up to the replay's
}

std::vector<std::pair<std::string, std::string>> HelicopterTask::KeyHelp() const {
  std::vector<std::pair<std::string, std::string>> k = {{"F", "fly the helicopter (from the target's start)"}};
  for (auto& row : human_.KeyHelp()) k.push_back(row);
  k.push_back({"Enter / Escape", "keep / discard the flight"});
  k.push_back({"V", "airfield / aligned demonstrations"});
  k.push_back({"Escape / L", "cancel the learning / learn again"});
  return k;
}

// ---- learning and imitation ----

std::vector<learners::LearnerInfo> HelicopterTask::Learners() const {
  learners::Capabilities c;
  c.has_environment = true;
  std::vector<learners::LearnerInfo> out;
  for (const learners::LearnerInfo& l : learners::DefaultRegistry().Offered(c))
    if (l.requirements.environment && (l.id == "bc" || l.id == "dagger")) out.push_back(l);
  return out;
}

Result<learners::BuiltRun> HelicopterTask::BuildRun(const learners::LearnerInfo& info, const learners::ParamValues& params) {
  if (!Capability()) {
    if (Learning()) return Error{"the helicopter is still learning (" + LearningProgress().second + "): wait for it"};
    if (cancelled_) return Error{"the helicopter's learning was cancelled: press L to learn again"};
    if (const Result<Apprenticeship>& a = Learned(); !a) return a.error();
  }
  // a linear policy (ridge regression on the deviation, the phase and u*): the LQR expert is
  // linear in the deviation, and it fits in milliseconds where the default MLP takes seconds
  ImitationRunOptions options;
  imitation::PolicySpec linear;
  linear.kind = "linear-softmax";
  options.policy = linear;
  return BuildImitationRun(*this, info, params, versions_.version(), std::move(options));
}

std::unique_ptr<imitation::Environment> HelicopterTask::MakeEnvironment() const {
  const Apprenticeship* a = Capability();
  if (!a) return nullptr;
  return std::make_unique<HelicopterEnvironment>(std::make_shared<const IntendedTrajectory>(a->target), doc_.airfield.gust);
}

std::unique_ptr<imitation::Expert> HelicopterTask::MakeExpert() const {
  const Apprenticeship* a = Capability();
  if (!a) return nullptr;
  return std::make_unique<HelicopterExpert>(a->Controller());
}

const imitation::HumanControl* HelicopterTask::Human() const { return Capability() ? &human_ : nullptr; }

// ---- scripts and the report ----

CommandTable HelicopterTask::BuildCommandTable() {
  CommandTable t;
  t.set_unknown_hint(" (docs/helicopter.md)");
  t.Add({"manoeuvre", {ArgSpec::Choice("NAME", ManoeuvreNames())}, "open the teacher's flights of a manoeuvre",
         [this](const CommandArgs& a) { return SetManoeuvre(a.Word("NAME")); }});
  t.Add({"replay-step", {ArgSpec::Int("STEP", 0, 100000)}, "show step STEP of the learned flight (waits for the learning)",
         [this](const CommandArgs& a) -> Status {
           // a script's step is on the learned clock: wait for the learning, so frames repeat exactly
           if (const Result<Apprenticeship>& learned = Learned(); !learned) return learned.error();
           SetReplayStep(a.Int("STEP"));
           AdvanceLive();
           return Status::Ok();
         }});
  t.Add({"view", {ArgSpec::Choice("VIEW", {"airfield", "aligned"})}, "the airfield, or x, z and θ against time as flown and aligned",
         [this](const CommandArgs& a) {
           view_ = a.Word("VIEW") == "aligned" ? View::kAligned : View::kAirfield;
           return Status::Ok();
         }});
  // two names, not "learn start|cancel": the host's own "learn …" commands (learn rate, …) stay its own
  t.Add({"learn start", {}, "learn the manoeuvre again on the worker", [this](const CommandArgs&) {
           StartLearning();
           return Status::Ok();
         }});
  t.Add({"learn cancel", {}, "cancel the learning on the worker", [this](const CommandArgs&) -> Status {
           if (!Learning()) return Error{"learn cancel: the helicopter is not learning"};
           CancelLearning();
           return Status::Ok();
         }});
  t.Add({"teacher-flight", {ArgSpec::Int("SEED", 0, 1000000000)}, "add a flight of the scripted teacher, its gusts drawn from SEED",
         [this](const CommandArgs& a) { return AddTeacherFlight(static_cast<uint64_t>(a.Int("SEED"))); }});
  return t;
}

const CommandTable* HelicopterTask::Commands() const {
  if (!commands_) commands_ = std::make_unique<CommandTable>(const_cast<HelicopterTask*>(this)->BuildCommandTable());
  return commands_.get();
}

std::optional<Status> HelicopterTask::Command(const std::vector<std::string>& words, const CommandPaths& paths) {
  if (!Commands()->Find(words)) return std::nullopt;
  return Commands()->Dispatch(words, paths);
}

std::optional<std::string> HelicopterTask::ExpectValue(const std::string& what) const {
  if (what == "demos") return std::to_string(doc_.flights.size());
  if (what == "undo") return undo_.UndoLabel();
  if (what == "mode") return mode_ == Mode::kFlying ? "flying" : "replay";
  if (what == "manoeuvre") return doc_.airfield.manoeuvre;
  if (what == "learning") return Learning() ? "learning" : cancelled_ ? "cancelled" : Ready() ? "ready" : "failed";
  if (what == "view") return view_ == View::kAligned ? "aligned" : "airfield";
  return std::nullopt;
}

engine::Json HelicopterTask::Report() const {
  using engine::Json;
  Json out{{"airfield", doc_.airfield.name}, {"manoeuvre", doc_.airfield.manoeuvre}, {"flights", doc_.flights.size()}};
  const Result<Apprenticeship>& a = Learned();
  if (!a) {
    out["learning"] = a.error().message;
    return out;
  }
  out["model_rms_held_out"] = Json::array({a->held_out.rms[0], a->held_out.rms[1], a->held_out.rms[2]});
  out["controller"] = "receding-horizon iLQR on the learned model";
  out["tracking_rms"] = Json{{"position_m", a->error.position}, {"pitch_rad", a->error.pitch}, {"completed", a->error.completed}};
  out["tracking_rms_tvlqr"] = Json{{"position_m", a->error_tvlqr.position}, {"pitch_rad", a->error_tvlqr.pitch}, {"completed", a->error_tvlqr.completed}};
  out["live_step"] = LiveStep();
  out["view"] = view_ == View::kAligned ? "aligned" : "airfield";
  out["best_demonstration_aligned_rms"] = Json{{"position_m", a->best_aligned.position}, {"pitch_rad", a->best_aligned.pitch}};
  return out;
}

std::optional<uint64_t> HelicopterTask::ContentHash() const {
  // what Save and SaveDemonstrations write (an airfield and a few flights: small)
  engine::Fnv1a h;
  h.AddBytes(AirfieldToJson(doc_.airfield).dump());
  h.AddBytes(FlightsToJson(doc_.flights).dump());
  return h.Value();
}

}  // namespace apprentice::tasks::helicopter
