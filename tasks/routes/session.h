#pragma once
// The road-network task in the workbench (docs/routes.md): a city's road graph and its trips as
// one undoable document; a person demonstrates a trip by clicking an origin and waypoints (the
// fastest route joins them); shift-click asks for the predicted routes from an intersection; while
// a trip is being demonstrated the scene shows the posterior over destinations (Ziebart's Bayes
// rule over partition functions); the learned cost per road colours the map. No ImGui here
// (tasks/task.h). UI thread only.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tasks/document.h"
#include "tasks/routes/graph.h"
#include "tasks/routes/path_model.h"
#include "tasks/task.h"

namespace apprentice::tasks::routes {

/// A session on the shipped city with its simulated trips.
std::unique_ptr<Task> MakeRoutesTask();

class RoutesTask final : public Task {
 public:
  struct Doc {
    RoadGraph graph;
    std::vector<Trip> trips;
    uint64_t graph_id = 0, trips_id = 0;
  };

  RoutesTask();

  // ---- Task ----
  std::string Id() const override { return "routes"; }
  std::string DocumentName() const override { return doc_.graph.name; }
  bool Dirty() const override { return versions_.Dirty({doc_.graph_id, doc_.trips_id}); }
  std::string Path() const override { return path_; }
  std::string DemonstrationsPath() const override { return trips_path_; }
  std::vector<TaskPreset> Presets() const override;
  Status OpenPreset(const std::string& id) override;
  Status Open(const std::string& path) override;
  Status Save(const std::string& path) override;
  Status OpenDemonstrations(const std::string& path) override;
  Status SaveDemonstrations(const std::string& path) override;
  /// A road graph (.json) or an OpenStreetMap extract to import (.osm); trips are .json.
  std::vector<std::string> FileExtensions(bool demonstrations) const override {
    return demonstrations ? std::vector<std::string>{".json"} : std::vector<std::string>{".json", ".osm"};
  }
  bool CanUndo() const override { return undo_.CanUndo(); }
  bool CanRedo() const override { return undo_.CanRedo(); }
  std::string UndoLabel() const override { return undo_.UndoLabel(); }
  std::string RedoLabel() const override { return undo_.RedoLabel(); }
  bool Undo() override { return Restore(true); }
  bool Redo() override { return Restore(false); }
  uint64_t DocumentVersion() const override { return versions_.version(); }
  std::optional<uint64_t> ContentHash() const override;
  /// add-simulated-trip (seed: the driver), delete-trip, toggle-construction (seed: the road).
  std::vector<std::string> EditKinds() const override;
  Status ApplyEdit(const std::string& kind, uint64_t seed) override;
  std::array<engine::Vec2, 2> Bounds() const override;
  void Draw(engine::DrawList* out) override;
  SceneOptions Scene() const override { return {3.8f, false}; }  // room for the legend's rows
  std::string Caption() const override;
  std::vector<LegendEntry> Legend(bool learned) const override;
  std::string StatusText() const override;
  void PointerDown(engine::Vec2 p, const KeyInput& keys) override;
  void PointerDrag(engine::Vec2 p, const KeyInput&) override {
    if (drawing_) EditPointerDrag(p);
  }
  void PointerUp(engine::Vec2 p, const KeyInput&) override {
    if (drawing_) EditPointerUp(p);
  }
  void Hover(std::optional<engine::Vec2> p) override { hover_ = p; }
  void Keys(const KeyInput& keys, double dt) override;
  void Tick(double) override {}
  std::vector<std::pair<std::string, std::string>> KeyHelp() const override;
  std::vector<learners::LearnerInfo> Learners() const override;
  Result<learners::BuiltRun> BuildRun(const learners::LearnerInfo& info, const learners::ParamValues& params) override;
  void ShowLearning(const learners::LearnerRun* run, const learners::RecordPtr& record, bool scene_follows,
                    bool refresh) override;
  bool LearningStarted(bool, bool) override { return false; }  // the map's colours show it
  std::optional<Status> Command(const std::vector<std::string>& words, const CommandPaths& paths) override;
  const CommandTable* Commands() const override;
  std::optional<std::string> ExpectValue(const std::string& what) const override;
  engine::Json Report() const override;

  // ---- what scripts and tests do ----
  const RoadGraph& graph() const { return doc_.graph; }
  const std::vector<Trip>& trips() const { return doc_.trips; }
  /// A click of the demonstrating tool at intersection `node`: the first starts a trip, each next
  /// one extends it along the fastest route.
  Status AddWaypoint(int node);
  /// Keeps the trip being demonstrated (one undo step) or discards it.
  Status FinishTrip(bool keep);
  /// The predicted routes from intersection `node` to the likeliest destinations.
  Status PredictFrom(int node);
  /// The weights the map, predictions and posterior use (learned, or set by a script).
  void SetWeights(Eigen::VectorXd theta, std::string label);
  const Eigen::VectorXd& weights() const { return theta_; }
  const std::vector<int>& demonstrating() const { return demo_; }
  /// The destinations (the trips' distinct ones) and their posterior for the trip being shown.
  const std::vector<int>& candidates() const { return candidates_; }
  const std::vector<double>& posterior() const { return posterior_; }
  /// The intersection nearest to `p` in metres (the scene's world units are 10 m: session_draw.cpp).
  int NearestNode(engine::Vec2 p) const;
  std::shared_ptr<const PathModel> Model() const;  // cached per graph

  // ---- drawing the map (session_edit.cpp); each edit one undo step ----
  /// E: the pointer edits the map (true) or demonstrates trips.
  void SetDrawing(bool on);
  bool drawing() const { return drawing_; }
  Status AddIntersection(double x, double y);  ///< metres
  /// A road from → to with the drawing settings (type, speed, lanes: the last road set's), and
  /// its twin to → from unless one-way (or there already).
  Status AddRoad(int from, int to, bool one_way);
  /// Sets a road and its twin (the road back, when two-way); unset values stay.
  Status SetRoad(int road, std::optional<RoadType> type, std::optional<double> kmh, std::optional<int> lanes);
  /// Removes the twin of a two-way road, or adds one to a one-way road.
  Status ToggleOneWay(int road);
  /// Deletes roads; the trips keep their roads' new numbers, a trip on a deleted road goes too.
  Status DeleteRoads(std::vector<int> roads, const std::string& label);
  /// The road (its centre line) within `reach` metres of `metres`, nearest; −1: none.
  int NearestRoad(engine::Vec2 metres, double reach) const;
  /// The road back (to → from) of `road`, −1: none.
  int TwinOf(int road) const;
  int selected_road() const { return selected_road_; }
  static constexpr int kHorizon = 40;

 private:
  void Say(std::string text, bool error = false);
  void Commit(Doc before, std::string label, bool graph_changed, bool trips_changed);
  bool Restore(bool undo);
  void ReplaceDocument(Doc doc);
  void ClearScene();
  void UpdatePosterior();
  std::vector<int> FastestRoute(int from_node, int to_node) const;
  int NodeWithin(engine::Vec2 metres, double reach) const;
  void EditPointerDown(engine::Vec2 world);
  void EditPointerDrag(engine::Vec2 world);
  void EditPointerUp(engine::Vec2 world);
  void EditKeys(const KeyInput& keys);
  void DrawEditing(engine::DrawList* out) const;

  Doc doc_;
  UndoStack<Doc> undo_;
  DocumentVersions versions_;
  std::string path_, trips_path_, message_;
  bool message_error_ = false;
  std::optional<engine::Vec2> hover_;

  mutable std::shared_ptr<const PathModel> model_;
  mutable uint64_t model_graph_id_ = 0;
  Eigen::VectorXd theta_;
  std::string weights_label_ = "time-based";
  bool learned_ = false;

  int demo_start_ = -1;            // the first clicked intersection
  std::vector<int> demo_;          // the trip being demonstrated (roads)
  int predict_node_ = -1;
  std::vector<std::vector<int>> predicted_;  // routes to the likeliest destinations
  std::vector<double> predicted_p_;
  // the map's roads, drawn again only when the graph or the weights change
  engine::DrawList roads_layer_;
  uint64_t roads_layer_graph_ = 0;
  Eigen::VectorXd roads_layer_theta_;
  double cost_lo_ = 0.0, cost_hi_ = 1.0;  // the colour scale's ends (cost per km)
  std::vector<int> continuation_;  // the trip being demonstrated: its predicted rest
  std::vector<int> candidates_;
  std::vector<double> prior_, posterior_;
  // the backward passes toward the candidates: they depend on the weights, the graph and the
  // candidates, not on the trip, so a click reuses them (the 50 ms target on 10⁵ roads); one is
  // made only once a trip starts within the horizon's reach of its candidate (an empty one: not yet)
  std::vector<Backward> backs_;
  std::shared_ptr<const PathModel> backs_model_;
  Eigen::VectorXd backs_theta_;
  std::vector<int> backs_candidates_;
  // the roads leaving each intersection (CSR) for the fastest leg, per model
  mutable std::shared_ptr<const PathModel> out_model_;
  mutable std::vector<int> out_offsets_, out_roads_;
  CommandTable BuildCommandTable();
  mutable std::unique_ptr<CommandTable> commands_;  // built on first use (its handlers capture this)
  // drawing the map
  bool drawing_ = false;
  int drag_from_ = -1, drag_road_ = -1;  // the intersection a press took, or the road it hit
  std::optional<engine::Vec2> drag_to_;  // metres
  int selected_road_ = -1;
  RoadType draw_type_ = RoadType::kStreet;
  double draw_kmh_ = 40.0;
  int draw_lanes_ = 1;
  bool draw_one_way_ = false;
};

}  // namespace apprentice::tasks::routes
