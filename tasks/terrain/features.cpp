#include "tasks/terrain/features.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace apprentice::tasks::terrain {
namespace {

// scales: a feature is min(1, raw / scale)
constexpr double kSlopeScale = 1.0;     // rise over run (1 = 45°)
constexpr double kRoughScale = 0.03;    // m
constexpr double kBumpScale = 0.05;     // m
constexpr double kRangeScale = 0.10;    // m
constexpr double kDropScale = 0.10;     // m
constexpr double kBodyScale = 0.15;     // m
constexpr double kCurvScale = 0.05;     // m
constexpr double kEdgeJump = 0.03;      // m between 4-neighbours makes an edge cell

float Clip01(double v) { return static_cast<float>(std::clamp(v, 0.0, 1.0)); }

// summed-area table with a zero border: S(i, j) = Σ_{i' < i, j' < j} v
struct Integral {
  int w = 0, h = 0;
  std::vector<double> s;
  template <typename Get>
  void Build(int width, int height, Get&& get) {
    w = width;
    h = height;
    s.assign(static_cast<size_t>(w + 1) * (h + 1), 0.0);
    for (int j = 0; j < h; ++j) {
      double row = 0;
      for (int i = 0; i < w; ++i) {
        row += get(i, j);
        s[Idx(i + 1, j + 1)] = s[Idx(i + 1, j)] + row;
      }
    }
  }
  size_t Idx(int i, int j) const { return static_cast<size_t>(i + (w + 1) * j); }
  // mean over the window [i − r, i + r] × [j − r, j + r] clipped to the map
  double Mean(int i, int j, int r) const {
    const int i0 = std::max(0, i - r), j0 = std::max(0, j - r);
    const int i1 = std::min(w, i + r + 1), j1 = std::min(h, j + r + 1);
    const double sum = s[Idx(i1, j1)] - s[Idx(i0, j1)] - s[Idx(i1, j0)] + s[Idx(i0, j0)];
    return sum / ((i1 - i0) * (j1 - j0));
  }
};

// separable running max (sign = +1) or min (sign = −1) over a (2r+1)² window, clipped
std::vector<float> MaxFilter(const std::vector<float>& v, int w, int h, int r, float sign) {
  std::vector<float> tmp(v.size()), out(v.size());
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      float best = -std::numeric_limits<float>::infinity();
      for (int k = std::max(0, i - r); k <= std::min(w - 1, i + r); ++k) best = std::max(best, sign * v[static_cast<size_t>(k + w * j)]);
      tmp[static_cast<size_t>(i + w * j)] = best;
    }
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      float best = -std::numeric_limits<float>::infinity();
      for (int k = std::max(0, j - r); k <= std::min(h - 1, j + r); ++k) best = std::max(best, tmp[static_cast<size_t>(i + w * k)]);
      out[static_cast<size_t>(i + w * j)] = sign * best;
    }
  return out;
}

// 3-4 chamfer distance (in cells) to the nearest cell with mask set, capped
std::vector<float> ChamferDistance(const std::vector<uint8_t>& mask, int w, int h, float cap) {
  std::vector<float> d(mask.size());
  for (size_t k = 0; k < mask.size(); ++k) d[k] = mask[k] ? 0.0f : 3.0f * cap;
  auto at = [&](int i, int j) -> float& { return d[static_cast<size_t>(i + w * j)]; };
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      float& v = at(i, j);
      if (i > 0) v = std::min(v, at(i - 1, j) + 3);
      if (j > 0) v = std::min(v, at(i, j - 1) + 3);
      if (i > 0 && j > 0) v = std::min(v, at(i - 1, j - 1) + 4);
      if (i + 1 < w && j > 0) v = std::min(v, at(i + 1, j - 1) + 4);
    }
  for (int j = h - 1; j >= 0; --j)
    for (int i = w - 1; i >= 0; --i) {
      float& v = at(i, j);
      if (i + 1 < w) v = std::min(v, at(i + 1, j) + 3);
      if (j + 1 < h) v = std::min(v, at(i, j + 1) + 3);
      if (i + 1 < w && j + 1 < h) v = std::min(v, at(i + 1, j + 1) + 4);
      if (i > 0 && j + 1 < h) v = std::min(v, at(i - 1, j + 1) + 4);
    }
  for (float& v : d) v = std::min(cap, v / 3.0f);
  return d;
}

}  // namespace

const std::vector<std::string>& FeatureNames() {
  static const std::vector<std::string> kNames = {
      "bias",     "slope_r1", "slope_r3", "slope_r7", "rough_r1", "rough_r3", "rough_r7",
      "bump_r1",  "bump_r3",  "bump_r7",  "pit_r1",   "pit_r3",   "pit_r7",   "range_r1",
      "range_r3", "range_r7", "edge_d2",  "edge_d4",  "edge_d8",  "edge_d16", "drop_r5",
      "above_body", "below_body", "curvature_r3", "max_slope_r3", "turning"};
  return kNames;
}

Eigen::VectorXd FootholdFeatures::Weighted(int i, int j) const {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(kNumWeights);
  v.head(kNumFootFeatures) = At(i, j);
  return v;
}

FootholdFeatures ComputeFootholdFeatures(const HeightMap& map) {
  const int w = map.width, h = map.height;
  const size_t n = static_cast<size_t>(w) * h;
  FootholdFeatures f;
  f.width = w;
  f.height = h;
  f.psi.resize(kNumFootFeatures, static_cast<Eigen::Index>(n));
  const double cs = map.cell_size;
  Integral ih, ih2;
  ih.Build(w, h, [&](int i, int j) { return static_cast<double>(map.At(i, j)); });
  ih2.Build(w, h, [&](int i, int j) { return static_cast<double>(map.At(i, j)) * map.At(i, j); });
  constexpr int kRadii[3] = {1, 3, 7};

  // smoothed surfaces at each radius, and the radius-1 slope (for the max filter)
  std::vector<std::vector<float>> mean(3, std::vector<float>(n));
  for (int r = 0; r < 3; ++r)
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) mean[static_cast<size_t>(r)][static_cast<size_t>(i + w * j)] = static_cast<float>(ih.Mean(i, j, kRadii[r]));
  auto slope_at = [&](const std::vector<float>& m, int i, int j, int r) {
    const int ia = std::max(0, i - r), ib = std::min(w - 1, i + r);
    const int ja = std::max(0, j - r), jb = std::min(h - 1, j + r);
    const double dx = ib > ia ? (m[static_cast<size_t>(ib + w * j)] - m[static_cast<size_t>(ia + w * j)]) / ((ib - ia) * cs) : 0.0;
    const double dy = jb > ja ? (m[static_cast<size_t>(i + w * jb)] - m[static_cast<size_t>(i + w * ja)]) / ((jb - ja) * cs) : 0.0;
    return std::hypot(dx, dy);
  };
  std::vector<float> slope1(n);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) slope1[static_cast<size_t>(i + w * j)] = static_cast<float>(slope_at(mean[0], i, j, 1));
  const std::vector<float> max_slope3 = MaxFilter(slope1, w, h, 3, 1.0f);
  std::vector<std::vector<float>> hi(3), lo(3);
  for (int r = 0; r < 3; ++r) {
    hi[static_cast<size_t>(r)] = MaxFilter(map.heights, w, h, kRadii[r], 1.0f);
    lo[static_cast<size_t>(r)] = MaxFilter(map.heights, w, h, kRadii[r], -1.0f);
  }
  const std::vector<float> lo5 = MaxFilter(map.heights, w, h, 5, -1.0f);

  // edges: a jump of more than kEdgeJump to a 4-neighbour
  std::vector<uint8_t> edge(n, 0);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const float v = map.At(i, j);
      if ((i + 1 < w && std::abs(map.At(i + 1, j) - v) > kEdgeJump) || (i > 0 && std::abs(map.At(i - 1, j) - v) > kEdgeJump) ||
          (j + 1 < h && std::abs(map.At(i, j + 1) - v) > kEdgeJump) || (j > 0 && std::abs(map.At(i, j - 1) - v) > kEdgeJump))
        edge[static_cast<size_t>(i + w * j)] = 1;
    }
  f.edge_distance = ChamferDistance(edge, w, h, 64.0f);

  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const size_t k = static_cast<size_t>(i + w * j);
      auto col = f.psi.col(static_cast<Eigen::Index>(k));
      const double z = map.At(i, j);
      col[kBias] = 1.0f;
      for (int r = 0; r < 3; ++r) {
        const auto& m = mean[static_cast<size_t>(r)];
        const double mu = m[k];
        const double var = std::max(0.0, ih2.Mean(i, j, kRadii[r]) - ih.Mean(i, j, kRadii[r]) * ih.Mean(i, j, kRadii[r]));
        col[kSlope1 + r] = Clip01(slope_at(m, i, j, kRadii[r]) / kSlopeScale);
        col[kRough1 + r] = Clip01(std::sqrt(var) / kRoughScale);
        col[kBump1 + r] = Clip01((z - mu) / kBumpScale);
        col[kPit1 + r] = Clip01((mu - z) / kBumpScale);
        col[kRange1 + r] = Clip01((hi[static_cast<size_t>(r)][k] - lo[static_cast<size_t>(r)][k]) / kRangeScale);
      }
      const double d = f.edge_distance[k];
      col[kEdge2] = Clip01(1.0 - d / 2.0);
      col[kEdge4] = Clip01(1.0 - d / 4.0);
      col[kEdge8] = Clip01(1.0 - d / 8.0);
      col[kEdge16] = Clip01(1.0 - d / 16.0);
      col[kDrop5] = Clip01((z - lo5[k]) / kDropScale);
      const double body = ih.Mean(i, j, 15);
      col[kAboveBody] = Clip01((z - body) / kBodyScale);
      col[kBelowBody] = Clip01((body - z) / kBodyScale);
      const auto& m1 = mean[0];
      auto m1c = [&](int a, int b) { return static_cast<double>(m1[static_cast<size_t>(std::clamp(a, 0, w - 1) + w * std::clamp(b, 0, h - 1))]); };
      const double lap = m1c(i + 3, j) + m1c(i - 3, j) + m1c(i, j + 3) + m1c(i, j - 3) - 4.0 * m1[k];
      col[kCurvature] = Clip01(std::abs(lap) / kCurvScale);
      col[kMaxSlope3] = Clip01(max_slope3[k] / kSlopeScale);
    }
  return f;
}

const FootholdFeatures& FeatureCache::Get(const HeightMap& map, uint64_t revision) {
  if (!valid_ || revision != revision_ || features_.width != map.width || features_.height != map.height) {
    features_ = ComputeFootholdFeatures(map);
    revision_ = revision;
    valid_ = true;
  }
  return features_;
}

int BodyGrid::CellOf(Point p) const {
  const int a = std::clamp(static_cast<int>(std::floor(p.x / spacing)), 0, width - 1);
  const int b = std::clamp(static_cast<int>(std::floor(p.y / spacing)), 0, height - 1);
  return Index(a, b);
}

BodyGrid ComputeBodyGrid(const HeightMap& map, const FootholdFeatures& f, int stride, int footprint) {
  BodyGrid g;
  g.stride = stride;
  g.spacing = stride * map.cell_size;
  g.width = map.width / stride;
  g.height = map.height / stride;
  g.phi.resize(kNumFootFeatures, g.width * g.height);
  Integral in;
  for (int k = 0; k < kNumFootFeatures; ++k) {
    in.Build(f.width, f.height, [&](int i, int j) { return static_cast<double>(f.psi(k, i + f.width * j)); });
    for (int b = 0; b < g.height; ++b)
      for (int a = 0; a < g.width; ++a)
        g.phi(k, g.Index(a, b)) = in.Mean(a * stride + stride / 2, b * stride + stride / 2, footprint);
  }
  return g;
}

Eigen::VectorXd PathFeatures(const BodyGrid& g, const LatticePath& path) {
  Eigen::VectorXd phi = Eigen::VectorXd::Zero(kNumWeights);
  double last_heading = 0;
  for (size_t k = 1; k < path.size(); ++k) {
    const int da = path[k] % g.width - path[k - 1] % g.width, db = path[k] / g.width - path[k - 1] / g.width;
    const double len = g.spacing * std::hypot(da, db);
    phi.head(kNumFootFeatures) += len * g.phi.col(path[k]);
    const double heading = std::atan2(db, da);
    if (k > 1) {
      double turn = std::abs(heading - last_heading);
      if (turn > std::numbers::pi) turn = 2 * std::numbers::pi - turn;
      phi[kTurn] += turn;
    }
    last_heading = heading;
  }
  return phi;
}

LatticePath RasterizePath(const BodyGrid& g, const std::vector<Point>& line) {
  LatticePath path;
  auto add = [&](Point p) {
    const int c = g.CellOf(p);
    if (!path.empty() && path.back() == c) return;
    // keep 8-connectivity: insert the corner cell when a sample jumped two axes at once by > 1
    if (!path.empty()) {
      int a0 = path.back() % g.width, b0 = path.back() / g.width;
      const int a1 = c % g.width, b1 = c / g.width;
      while (std::abs(a1 - a0) > 1 || std::abs(b1 - b0) > 1) {
        a0 += (a1 > a0) - (a1 < a0);
        b0 += (b1 > b0) - (b1 < b0);
        path.push_back(g.Index(a0, b0));
      }
    }
    path.push_back(c);
  };
  if (line.empty()) return path;
  add(line[0]);
  for (size_t k = 1; k < line.size(); ++k) {
    const Point a = line[k - 1], b = line[k];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const int n = std::max(1, static_cast<int>(std::ceil(len / (g.spacing * 0.25))));
    for (int s = 1; s <= n; ++s) add({a.x + (b.x - a.x) * s / n, a.y + (b.y - a.y) * s / n});
  }
  return path;
}

}  // namespace apprentice::tasks::terrain
