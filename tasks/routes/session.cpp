// The road-network task (session.h): the graph + trips document with whole-snapshot undo, its
// files, presets and edits, learning runs, script commands and the report. The scene, the
// pointer and the predictions are in session_draw.cpp.

#include "tasks/routes/session.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "engine/hash.h"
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

// Points are in metres; an intersection argument is the one nearest the point, a road one the
// road within 50 m of it (the drawing commands are in session_edit.cpp).
CommandTable RoutesTask::BuildCommandTable() {
  CommandTable t;
  t.set_unknown_hint(" (docs/routes.md)");
  const ArgSpec x = ArgSpec::Number("X", -1e8, 1e8), y = ArgSpec::Number("Y", -1e8, 1e8);
  auto node = [this](const CommandArgs& a, const std::string& xn, const std::string& yn) -> Result<int> {
    const int n = NearestNode({static_cast<float>(a.Number(xn)), static_cast<float>(a.Number(yn))});
    if (n < 0) return Error{a.spec().name + ": the graph has no intersections"};
    return n;
  };
  auto road = [this](const CommandArgs& a) -> Result<int> {
    const int r = NearestRoad({static_cast<float>(a.Number("X")), static_cast<float>(a.Number("Y"))}, 50.0);
    if (r < 0) return Error{a.spec().name + ": no road within 50 m of (" + a.Word("X") + ", " + a.Word("Y") + ")"};
    return r;
  };
  t.Add({"routes-waypoint", {x, y}, "extend the trip being demonstrated to the intersection nearest (X, Y)",
         [node, this](const CommandArgs& a) -> Status {
           Result<int> n = node(a, "X", "Y");
           return n ? AddWaypoint(*n) : Status{n.error()};
         }});
  t.Add({"routes-predict", {x, y}, "predict the routes from the intersection nearest (X, Y)", [node, this](const CommandArgs& a) -> Status {
           Result<int> n = node(a, "X", "Y");
           return n ? PredictFrom(*n) : Status{n.error()};
         }});
  t.Add({"routes-finish", {ArgSpec::Choice("END", {"keep", "discard"}).Optional("keep")}, "end the trip being demonstrated",
         [this](const CommandArgs& a) { return FinishTrip(a.Word("END") == "keep"); }});
  t.Add({"routes-weights", {ArgSpec::Choice("WEIGHTS", {"hidden", "time", "learn"})},
         "colour the roads by the drivers' hidden weights, travel time, or weights learned now from the trips",
         [this](const CommandArgs& a) -> Status {
           const std::string& w = a.Word("WEIGHTS");
           if (w == "hidden") return SetWeights(HiddenWeights(), "the drivers' hidden weights"), Status::Ok();
           if (w == "time") return SetWeights(TimeWeights(), "time-based"), Status::Ok();
           if (doc_.trips.empty()) return Error{"routes-weights learn: no trips"};
           auto learner = MakeRouteLearner("routes-maxent", {}, Model(), doc_.trips, kHorizon);
           if (!learner) return learner.error();
           if (Status s = learners::RunToCompletion(**learner, std::stop_token()); !s) return s;
           SetWeights((*learner)->Learned().weights, "routes-maxent (learned)");
           learned_ = true;
           return Status::Ok();
         }});
  t.Add({"routes-draw", {ArgSpec::OnOff()}, "drawing mode: click adds an intersection, drag a road",
         [this](const CommandArgs& a) { return SetDrawing(a.On("on|off")), Status::Ok(); }});
  t.Add({"routes-node", {x, y}, "add an intersection at (X, Y)",
         [this](const CommandArgs& a) { return AddIntersection(a.Number("X"), a.Number("Y")); }});
  t.Add({"routes-road",
         {ArgSpec::Number("X1", -1e8, 1e8), ArgSpec::Number("Y1", -1e8, 1e8), ArgSpec::Number("X2", -1e8, 1e8),
          ArgSpec::Number("Y2", -1e8, 1e8), ArgSpec::Choice("WAY", {"two-way", "one-way"}).Optional("two-way")},
         "add a road between the intersections nearest the two points", [node, this](const CommandArgs& a) -> Status {
           Result<int> from = node(a, "X1", "Y1"), to = node(a, "X2", "Y2");
           if (!from) return from.error();
           if (!to) return to.error();
           return AddRoad(*from, *to, a.Word("WAY") == "one-way");
         }});
  t.Add({"routes-set", {x, y, ArgSpec::Choice("PROPERTY", {"type", "speed", "lanes"}), ArgSpec::Word("VALUE")},
         "set the type (highway|arterial|street|ramp), speed (km/h) or lanes of the road nearest (X, Y)",
         [road, this](const CommandArgs& a) -> Status {
           Result<int> r = road(a);
           if (!r) return r.error();
           const std::string& property = a.Word("PROPERTY");
           if (property == "type") {
             RoadType type;
             if (!RoadTypeFromName(a.Word("VALUE"), &type)) return Error{"routes-set: type highway, arterial, street or ramp"};
             return SetRoad(*r, type, std::nullopt, std::nullopt);
           }
           Result<ArgValue> v = ParseArg(property == "speed" ? ArgSpec::Positive("speed") : ArgSpec::Int("lanes", 1, 16), a.Word("VALUE"));
           if (!v) return Error{"routes-set: " + v.error().message};
           if (property == "speed") return SetRoad(*r, std::nullopt, v->number, std::nullopt);
           return SetRoad(*r, std::nullopt, std::nullopt, v->integer);
         }});
  t.Add({"routes-one-way", {x, y}, "make the road nearest (X, Y) one-way, or two-way again", [road, this](const CommandArgs& a) -> Status {
           Result<int> r = road(a);
           return r ? ToggleOneWay(*r) : Status{r.error()};
         }});
  t.Add({"routes-delete-road", {x, y}, "delete the road nearest (X, Y), both directions", [road, this](const CommandArgs& a) -> Status {
           Result<int> r = road(a);
           if (!r) return r.error();
           std::vector<int> both = {*r};
           if (const int twin = TwinOf(*r); twin >= 0) both.push_back(twin);
           return DeleteRoads(both, "delete road " + std::to_string(*r));
         }});
  return t;
}

const CommandTable* RoutesTask::Commands() const {
  if (!commands_) commands_ = std::make_unique<CommandTable>(const_cast<RoutesTask*>(this)->BuildCommandTable());
  return commands_.get();
}

std::optional<Status> RoutesTask::Command(const std::vector<std::string>& words, const CommandPaths& paths) {
  if (!Commands()->Find(words)) return std::nullopt;
  return Commands()->Dispatch(words, paths);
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

std::optional<uint64_t> RoutesTask::ContentHash() const {
  // what Save and SaveDemonstrations write, field by field (a city of 10^5 roads would take
  // a noticeable time to serialise on every edit)
  engine::Fnv1a h;
  const RoadGraph& g = doc_.graph;
  h.AddBytes(g.name);
  h.AddWord(g.nodes.size());
  for (const Intersection& n : g.nodes) h.AddDouble(n.x), h.AddDouble(n.y);
  h.AddWord(g.roads.size());
  for (const Road& r : g.roads) {
    h.AddWord(static_cast<uint64_t>(r.from)), h.AddWord(static_cast<uint64_t>(r.to));
    h.AddWord(static_cast<uint64_t>(r.type)), h.AddDouble(r.length), h.AddDouble(r.speed);
    h.AddWord(static_cast<uint64_t>(r.lanes)), h.AddWord(static_cast<uint64_t>(r.accidents));
    h.AddWord(r.construction), h.AddDouble(r.congestion), h.AddDouble(r.rush_hour);
    h.AddWord(r.shape.size());
    for (const Intersection& p : r.shape) h.AddDouble(p.x), h.AddDouble(p.y);
  }
  h.AddWord(g.banned_turns.size());
  for (const auto& [a, b] : g.banned_turns) h.AddWord(static_cast<uint64_t>(a)), h.AddWord(static_cast<uint64_t>(b));
  h.AddWord(doc_.trips.size());
  for (const Trip& t : doc_.trips) {
    h.AddBytes(t.driver);
    h.AddWord(t.roads.size());
    for (int r : t.roads) h.AddWord(static_cast<uint64_t>(r));
  }
  return h.Value();
}

}  // namespace apprentice::tasks::routes
