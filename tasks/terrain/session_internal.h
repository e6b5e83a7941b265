#pragma once
// What the terrain task's session files (session*.cpp) share: helpers, constants and the types
// its runs keep. Internal to tasks/terrain/.

#include "tasks/terrain/session.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <utility>
#include "engine/input.h"
#include "tasks/terrain/features.h"
#include "tasks/terrain/hal_learners.h"
#include "tasks/terrain/presets.h"

namespace apprentice::tasks::terrain {


namespace tr = tasks::terrain;
namespace ln = learners;
using engine::PackRgba;
using engine::Vec2;

namespace detail {


struct ToolInfo {
  TerrainTool tool;
  const char* name;
  int key;
};
inline constexpr ToolInfo kTools[] = {
    {TerrainTool::kRaise, "raise", 'R'},  {TerrainTool::kLower, "lower", 'E'},  {TerrainTool::kFlatten, "flatten", 'F'},
    {TerrainTool::kSmooth, "smooth", 'M'}, {TerrainTool::kNoise, "noise", 'O'}, {TerrainTool::kStep, "step", 'T'},
    {TerrainTool::kStairs, "stairs", 'Y'}, {TerrainTool::kRamp, "ramp", 'U'},   {TerrainTool::kRocks, "rocks", 'B'},
    {TerrainTool::kGap, "gap", 'G'},       {TerrainTool::kPath, "path", 'P'},   {TerrainTool::kLabel, "label", 'J'},
    {TerrainTool::kCross, "cross", 'X'},
};

inline std::string Fixed(double v, int digits = 2) {
  if (std::abs(v) < 0.5 * std::pow(10.0, -digits)) v = 0.0;  // no "-0.00"
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

inline bool EndsWith(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  std::string tail = s.substr(s.size() - suffix.size());
  std::transform(tail.begin(), tail.end(), tail.begin(), [](unsigned char c) { return std::tolower(c); });
  return tail == suffix;
}

// A circle as a closed polyline in cell units (the brush preview)
inline engine::Polyline Circle(Vec2 c, float r, uint32_t color, float width) {
  engine::Polyline p;
  p.color = color;
  p.width = width;
  p.closed = true;
  for (int k = 0; k < 48; ++k) {
    const double a = 2 * std::numbers::pi * k / 48;
    p.points.push_back({c.x + r * static_cast<float>(std::cos(a)), c.y + r * static_cast<float>(std::sin(a))});
  }
  return p;
}


// What the run keeps alive: the model its problem points into.
struct RunData {
  std::shared_ptr<const tr::TerrainModel> model;
};

// HalLearner, publishing its best weights after every iteration into the session's LearnedBox
// (the run's snapshot is gone once the Learn tab's run is reset; the box is not).
class PublishingLearner final : public ln::Learner {
 public:
  PublishingLearner(std::unique_ptr<tr::HalLearner> inner, std::string id, std::string terrain,
                    std::shared_ptr<LearnedBox> box)
      : inner_(std::move(inner)), id_(std::move(id)), terrain_(std::move(terrain)), box_(std::move(box)) {}
  std::string Name() const override { return id_; }
  Result<std::shared_ptr<const ln::IterationRecord>> Step(std::stop_token stop) override {
    auto r = inner_->Step(stop);
    if (r) box_->Set({id_, inner_->BestWeights(), static_cast<int>(inner_->History().size()), terrain_});
    return r;
  }
  bool Done() const override { return inner_->Done(); }
  const std::vector<std::shared_ptr<const ln::IterationRecord>>& History() const override { return inner_->History(); }
  ln::LearnedResult Learned() const override { return inner_->Learned(); }

 private:
  std::unique_ptr<tr::HalLearner> inner_;
  std::string id_, terrain_;
  std::shared_ptr<LearnedBox> box_;
};


}  // namespace detail

}  // namespace apprentice::tasks::terrain
