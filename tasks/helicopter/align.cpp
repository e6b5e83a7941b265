#include "tasks/helicopter/align.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>

namespace apprentice::tasks::helicopter {

double AlignmentDistance(const State& a, const State& b) {
  const double dx = a[0] - b[0], dz = a[1] - b[1], dt = 2.0 * (a[2] - b[2]);
  return dx * dx + dz * dz + dt * dt;
}

namespace {

// the DTW recursion and backtrack, inlined for any distance (std::function per cell is slow)
template <typename Dist>
Warp Dtw(int n, int m, const Dist& dist) {
  Warp w;
  if (n <= 0 || m <= 0) return w;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> D(static_cast<size_t>(n) * m, inf);
  auto at = [&](int i, int j) -> double& { return D[static_cast<size_t>(i) * m + j]; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      double best = i == 0 && j == 0 ? 0.0 : inf;
      if (i > 0) best = std::min(best, at(i - 1, j));
      if (j > 0) best = std::min(best, at(i, j - 1));
      if (i > 0 && j > 0) best = std::min(best, at(i - 1, j - 1));
      at(i, j) = best + dist(i, j);
    }
  w.cost = at(n - 1, m - 1);
  // back from the end, preferring the diagonal on ties
  int i = n - 1, j = m - 1;
  w.path.push_back({i, j});
  while (i > 0 || j > 0) {
    if (i == 0) --j;
    else if (j == 0) --i;
    else {
      const double d = at(i - 1, j - 1), up = at(i - 1, j), left = at(i, j - 1);
      if (d <= up && d <= left) --i, --j;
      else if (up <= left) --i;
      else --j;
    }
    w.path.push_back({i, j});
  }
  std::reverse(w.path.begin(), w.path.end());
  return w;
}

}  // namespace

Warp DynamicTimeWarp(int n, int m, const std::function<double(int, int)>& dist) { return Dtw(n, m, dist); }

Warp AlignStates(const std::vector<State>& a, const std::vector<State>& b) {
  return Dtw(static_cast<int>(a.size()), static_cast<int>(b.size()), [&](int i, int j) {
    return AlignmentDistance(a[static_cast<size_t>(i)], b[static_cast<size_t>(j)]);
  });
}

AlignedError AlignedRms(const std::vector<State>& a, const std::vector<State>& b) {
  const Warp w = AlignStates(a, b);
  AlignedError e;
  if (w.path.empty()) return e;
  for (auto [i, j] : w.path) {
    const State d = a[static_cast<size_t>(i)] - b[static_cast<size_t>(j)];
    e.position += d.head<2>().squaredNorm(), e.pitch += d[2] * d[2];
  }
  e.position = std::sqrt(e.position / w.path.size()), e.pitch = std::sqrt(e.pitch / w.path.size());
  return e;
}

Result<IntendedTrajectory> LearnIntendedTrajectory(const std::vector<Flight>& flights, int iterations,
                                                   const std::function<bool(int done, int total)>& aligned) {
  if (flights.size() < 2) return Error{"at least two flights of the manoeuvre are needed to learn what was intended (" +
                                       std::to_string(flights.size()) + " given)"};
  const int K = static_cast<int>(flights.size());
  std::vector<int> order(static_cast<size_t>(K));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return flights[static_cast<size_t>(a)].Size() < flights[static_cast<size_t>(b)].Size(); });
  IntendedTrajectory out;
  out.reference_flight = order[static_cast<size_t>(K / 2)];
  const Flight& ref = flights[static_cast<size_t>(out.reference_flight)];
  out.states = ref.states, out.controls = ref.controls;
  const int N = ref.Size();
  for (int it = 0; it < std::max(1, iterations); ++it) {
    std::vector<std::vector<State>> xs(static_cast<size_t>(K), std::vector<State>(static_cast<size_t>(N), State::Zero()));
    std::vector<std::vector<Controls>> us(static_cast<size_t>(K), std::vector<Controls>(static_cast<size_t>(N), Controls::Zero()));
    out.aligned_index.assign(static_cast<size_t>(K), std::vector<int>(static_cast<size_t>(N), -1));
    for (int k = 0; k < K; ++k) {
      const Flight& f = flights[static_cast<size_t>(k)];
      const Warp w = AlignStates(out.states, f.states);
      std::vector<int> count(static_cast<size_t>(N), 0);
      for (auto [i, j] : w.path) {
        xs[static_cast<size_t>(k)][static_cast<size_t>(i)] += f.states[static_cast<size_t>(j)];
        us[static_cast<size_t>(k)][static_cast<size_t>(i)] += f.controls[static_cast<size_t>(j)];
        if (count[static_cast<size_t>(i)]++ == 0) out.aligned_index[static_cast<size_t>(k)][static_cast<size_t>(i)] = j;
      }
      if (aligned && !aligned(it * K + k + 1, std::max(1, iterations) * K)) return Error{"cancelled"};
      for (int i = 0; i < N; ++i) {
        xs[static_cast<size_t>(k)][static_cast<size_t>(i)] /= count[static_cast<size_t>(i)];
        us[static_cast<size_t>(k)][static_cast<size_t>(i)] /= count[static_cast<size_t>(i)];
      }
    }
    out.state_variance.assign(static_cast<size_t>(N), State::Zero());
    out.control_variance.assign(static_cast<size_t>(N), Controls::Zero());
    for (int i = 0; i < N; ++i) {
      State mx = State::Zero();
      Controls mu = Controls::Zero();
      for (int k = 0; k < K; ++k) mx += xs[static_cast<size_t>(k)][static_cast<size_t>(i)], mu += us[static_cast<size_t>(k)][static_cast<size_t>(i)];
      mx /= K, mu /= K;
      for (int k = 0; k < K; ++k) {
        out.state_variance[static_cast<size_t>(i)] += (xs[static_cast<size_t>(k)][static_cast<size_t>(i)] - mx).cwiseAbs2() / K;
        out.control_variance[static_cast<size_t>(i)] += (us[static_cast<size_t>(k)][static_cast<size_t>(i)] - mu).cwiseAbs2() / K;
      }
      out.states[static_cast<size_t>(i)] = mx, out.controls[static_cast<size_t>(i)] = mu;
    }
  }
  return out;
}

}  // namespace apprentice::tasks::helicopter
