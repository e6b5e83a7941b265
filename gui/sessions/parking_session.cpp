// The parking-lot session: the lot document and its files, drawn with tasks/parking_lot/lot_draw.
// (The skeleton the parking-lot GUI grows from: editing, driving, learning.)

#include "gui/sessions/parking_session.h"

#include "gui/task_registry.h"
#include "tasks/parking_lot/lot_draw.h"

namespace apprentice::gui {

namespace pk = tasks::parking;

namespace {

class ParkingSession final : public TaskSession {
 public:
  ParkingSession() { (void)OpenPreset("training"); }

  std::string Id() const override { return "parking-lot"; }
  std::string DocumentName() const override { return lot_.name; }
  bool Dirty() const override { return false; }
  std::string Path() const override { return path_; }
  std::string DemonstrationsPath() const override { return ""; }
  std::vector<TaskPreset> Presets() const override {
    return {{"training", "Training lot"}, {"test-aisle", "Test lot: aisle"}, {"test-angled", "Test lot: angled"},
            {"test-behind", "Test lot: behind"}};
  }
  Status OpenPreset(const std::string& id) override {
    Result<pk::Lot> lot = pk::LoadLot(AssetPath("parking_lot/" + id + ".json"));
    if (!lot) return lot.error();
    lot_ = std::move(*lot);
    path_.clear();
    ++version_;
    return Status::Ok();
  }
  Status Open(const std::string& path) override {
    Result<pk::Lot> lot = pk::LoadLot(path);
    if (!lot) return lot.error();
    lot_ = std::move(*lot);
    path_ = path;
    ++version_;
    return Status::Ok();
  }
  Status Save(const std::string& path) override {
    if (Status s = pk::SaveLot(path, lot_); !s) return s;
    path_ = path;
    return Status::Ok();
  }
  Status OpenDemonstrations(const std::string&) override { return Error{"not yet"}; }
  Status SaveDemonstrations(const std::string&) override { return Error{"not yet"}; }
  bool CanUndo() const override { return false; }
  bool CanRedo() const override { return false; }
  std::string UndoLabel() const override { return ""; }
  std::string RedoLabel() const override { return ""; }
  bool Undo() override { return false; }
  bool Redo() override { return false; }
  uint64_t DocumentVersion() const override { return version_; }

  std::array<engine::Vec2, 2> Bounds() const override {
    const auto b = lot_.Bounds();
    return {engine::Vec2{static_cast<float>(b[0].x()), static_cast<float>(b[0].y())},
            engine::Vec2{static_cast<float>(b[1].x()), static_cast<float>(b[1].y())}};
  }
  void Draw(engine::DrawList* out) override { pk::DrawLot(lot_, out); }
  std::string Caption() const override { return lot_.name; }
  std::string StatusText() const override { return ""; }
  void PointerDown(engine::Vec2, const KeyInput&) override {}
  void PointerDrag(engine::Vec2, const KeyInput&) override {}
  void PointerUp(engine::Vec2, const KeyInput&) override {}
  void Hover(std::optional<engine::Vec2>) override {}
  void Keys(const KeyInput&, double) override {}
  void Tick(double) override {}
  std::vector<learners::LearnerInfo> Learners() const override { return learners::Learners(); }
  Result<BuiltRun> BuildRun(const learners::LearnerInfo&, const learners::ParamValues&) override {
    return Error{"learning in the parking lot is not wired yet"};
  }
  std::optional<Status> Command(const std::vector<std::string>&, const CommandPaths&) override { return std::nullopt; }
  engine::Json Report() const override { return engine::Json{{"lot", lot_.name}}; }

 private:
  pk::Lot lot_;
  std::string path_;
  uint64_t version_ = 1;
};

}  // namespace

std::unique_ptr<TaskSession> MakeParkingSession() { return std::make_unique<ParkingSession>(); }

}  // namespace apprentice::gui
