// The terrain session: the height map document and its files, drawn hill-shaded.
// (The skeleton the terrain GUI grows from: painting, labelling, learning.)

#include "gui/sessions/terrain_session.h"

#include "gui/task_registry.h"
#include "tasks/terrain/presets.h"
#include "tasks/terrain/terrain.h"

namespace apprentice::gui {

namespace tr = tasks::terrain;

namespace {

class TerrainSession final : public TaskSession {
 public:
  TerrainSession() { (void)OpenPreset("training"); }

  std::string Id() const override { return "terrain"; }
  std::string DocumentName() const override { return map_.name; }
  bool Dirty() const override { return false; }
  std::string Path() const override { return path_; }
  std::string DemonstrationsPath() const override { return ""; }
  std::vector<TaskPreset> Presets() const override {
    std::vector<TaskPreset> out;
    for (const std::string& name : tr::PresetNames()) out.push_back({name, name});
    return out;
  }
  Status OpenPreset(const std::string& id) override { return Open(AssetPath("terrain/" + id + ".json")); }
  Status Open(const std::string& path) override {
    Result<tr::HeightMap> map = tr::LoadTerrain(path);
    if (!map) return map.error();
    map_ = std::move(*map);
    path_ = path;
    ++version_;
    return Status::Ok();
  }
  Status Save(const std::string& path) override {
    if (Status s = tr::SaveTerrain(path, map_); !s) return s;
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
    return {engine::Vec2{0, 0}, engine::Vec2{static_cast<float>(map_.width), static_cast<float>(map_.height)}};
  }
  void Draw(engine::DrawList* out) override { tr::DrawHeightField(map_, version_, out); }
  std::string Caption() const override { return map_.name; }
  std::string StatusText() const override { return ""; }
  void PointerDown(engine::Vec2, const KeyInput&) override {}
  void PointerDrag(engine::Vec2, const KeyInput&) override {}
  void PointerUp(engine::Vec2, const KeyInput&) override {}
  void Hover(std::optional<engine::Vec2>) override {}
  void Keys(const KeyInput&, double) override {}
  void Tick(double) override {}
  std::vector<learners::LearnerInfo> Learners() const override { return learners::Learners(); }
  Result<BuiltRun> BuildRun(const learners::LearnerInfo&, const learners::ParamValues&) override {
    return Error{"learning on the terrain is not wired yet"};
  }
  std::optional<Status> Command(const std::vector<std::string>&, const CommandPaths&) override { return std::nullopt; }
  engine::Json Report() const override { return engine::Json{{"terrain", map_.name}}; }

 private:
  tr::HeightMap map_;
  std::string path_;
  uint64_t version_ = 1;
};

}  // namespace

std::unique_ptr<TaskSession> MakeTerrainSession() { return std::make_unique<TerrainSession>(); }

}  // namespace apprentice::gui
