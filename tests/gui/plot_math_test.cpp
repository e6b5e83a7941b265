// The learning plots' mathematics (gui/views/plot_math.h) against hand-derived values.

#include "gui/views/plot_math.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace apprentice::gui::plot {
namespace {

std::vector<Eigen::Vector2d> Points(std::initializer_list<std::pair<double, double>> xy) {
  std::vector<Eigen::Vector2d> out;
  for (auto [x, y] : xy) out.emplace_back(x, y);
  return out;
}

// equal to 1e-12 relative
void ExpectValues(const std::vector<double>& actual, const std::vector<double>& expected) {
  ASSERT_EQ(actual.size(), expected.size());
  for (size_t i = 0; i < actual.size(); ++i) EXPECT_NEAR(actual[i], expected[i], 1e-12 * std::abs(expected[i])) << i;
}

TEST(ConvexHull, SquareWithInteriorAndEdgePoints) {
  // corners at indices 1, 3, 4, 6; (0.5, 0.5) and (0.2, 0.7) inside; (0.5, 0) and (1, 0.5) on edges
  const auto p = Points({{0.5, 0.5}, {0, 0}, {0.5, 0}, {1, 0}, {1, 1}, {1, 0.5}, {0, 1}, {0.2, 0.7}});
  // counter-clockwise from the lowest-x, lowest-y corner: (0,0), (1,0), (1,1), (0,1)
  EXPECT_EQ(ConvexHull(p), (std::vector<int>{1, 3, 4, 6}));
}

TEST(ConvexHull, TriangleIsCounterClockwiseWhateverTheInputOrder) {
  EXPECT_EQ(ConvexHull(Points({{2, 0}, {0, 0}, {1, 3}})), (std::vector<int>{1, 0, 2}));
  EXPECT_EQ(ConvexHull(Points({{1, 3}, {2, 0}, {0, 0}})), (std::vector<int>{2, 1, 0}));
}

TEST(ConvexHull, CollinearPointsGiveTheTwoEnds) {
  EXPECT_EQ(ConvexHull(Points({{1, 1}, {0, 0}, {3, 3}, {2, 2}})), (std::vector<int>{1, 2}));
  // vertical line: ends are the lowest and highest y
  EXPECT_EQ(ConvexHull(Points({{0, 2}, {0, -1}, {0, 5}})), (std::vector<int>{1, 2}));
}

TEST(ConvexHull, DuplicatesAndTinyInputs) {
  EXPECT_TRUE(ConvexHull({}).empty());
  EXPECT_EQ(ConvexHull(Points({{3, 4}})), (std::vector<int>{0}));
  EXPECT_EQ(ConvexHull(Points({{3, 4}, {3, 4}, {3, 4}})), (std::vector<int>{0}));
  EXPECT_EQ(ConvexHull(Points({{1, 0}, {0, 0}, {1, 0}})), (std::vector<int>{1, 0}));
  // a square listed twice: each corner once, the first index of the duplicates
  const auto p = Points({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}, {1, 0}, {1, 1}, {0, 1}});
  EXPECT_EQ(ConvexHull(p), (std::vector<int>{0, 1, 2, 3}));
}

TEST(Pca, PointsOnALineHaveAllTheirVarianceOnPc1) {
  // x = (1, 2, 3) + t (1, 1, 0) / √2·√2: direction (1, 1, 0)/√2
  std::vector<Eigen::VectorXd> pts;
  for (double t : {-2.0, 0.0, 1.0, 4.0}) pts.push_back(Eigen::Vector3d(1 + t, 2 + t, 3));
  const Pca2 pca = FitPca2(pts);
  EXPECT_NEAR(pca.Explained()[0], 1.0, 1e-12);
  EXPECT_NEAR(pca.Explained()[1], 0.0, 1e-12);
  // mean t = 0.75; variance of t = (2.75² + 0.75² + 0.25² + 3.25²)/4 = 4.6875; along the unit
  // direction the coordinate is √2·t, so the eigenvalue is 2·4.6875
  EXPECT_NEAR(pca.variance[0], 9.375, 1e-12);
  EXPECT_NEAR(pca.total_variance, 9.375, 1e-12);
  const double r = 1.0 / std::sqrt(2.0);
  EXPECT_NEAR(std::abs(pca.axes(0, 0)), r, 1e-12);
  EXPECT_NEAR(std::abs(pca.axes(1, 0)), r, 1e-12);
  EXPECT_NEAR(pca.axes(2, 0), 0.0, 1e-12);
  // the projections are √2·(t − 0.75) up to the sign convention
  const double s = pca.axes(0, 0) > 0 ? 1.0 : -1.0;
  EXPECT_NEAR(pca.Project(pts[3])[0], s * std::sqrt(2.0) * 3.25, 1e-12);
  EXPECT_NEAR(pca.Project(pts[3])[1], 0.0, 1e-12);
}

TEST(Pca, AxesAreOrthonormalAndTheVarianceSplitIsExact) {
  // an axis-aligned cross in R^3: variance 4 on x (±2) and 1 on y (±1), none on z
  std::vector<Eigen::VectorXd> pts = {Eigen::Vector3d(2, 0, 5), Eigen::Vector3d(-2, 0, 5), Eigen::Vector3d(0, 1, 5),
                                      Eigen::Vector3d(0, -1, 5)};
  const Pca2 pca = FitPca2(pts);
  // covariance diag(8/4, 2/4, 0) = diag(2, 0.5, 0): PC1 = x with 80 %, PC2 = y with 20 %
  EXPECT_NEAR(pca.variance[0], 2.0, 1e-12);
  EXPECT_NEAR(pca.variance[1], 0.5, 1e-12);
  EXPECT_NEAR(pca.Explained()[0], 0.8, 1e-12);
  EXPECT_NEAR(pca.Explained()[1], 0.2, 1e-12);
  EXPECT_NEAR((pca.axes.transpose() * pca.axes - Eigen::Matrix2d::Identity()).norm(), 0.0, 1e-12);
  // no anchor: the largest component of each axis is positive
  EXPECT_NEAR(pca.axes(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(pca.axes(1, 1), 1.0, 1e-12);
  EXPECT_NEAR((pca.mean - Eigen::Vector3d(0, 0, 5)).norm(), 0.0, 1e-12);
}

TEST(Pca, TheAnchorDecidesTheSignAndPointOrderDoesNot) {
  std::vector<Eigen::VectorXd> pts = {Eigen::Vector3d(2, 0, 5), Eigen::Vector3d(-2, 0, 5), Eigen::Vector3d(0, 1, 5),
                                      Eigen::Vector3d(0, -1, 5), Eigen::Vector3d(-1.5, -0.5, 5)};
  const Eigen::VectorXd anchor = Eigen::Vector3d(-1.5, -0.5, 5);  // the "expert": left and below the centre
  const Pca2 a = FitPca2(pts, anchor);
  const Eigen::Vector2d pa = a.Project(anchor);
  EXPECT_GT(pa[0], 0.0);
  EXPECT_GT(pa[1], 0.0);
  // every permutation of the points gives the same axes and the same picture
  std::sort(pts.begin(), pts.end(), [](const auto& u, const auto& v) { return u[0] + 0.1 * u[1] < v[0] + 0.1 * v[1]; });
  do {
    const Pca2 b = FitPca2(pts, anchor);
    EXPECT_NEAR((b.axes - a.axes).norm(), 0.0, 1e-9);
    EXPECT_NEAR((b.Project(pts[0]) - a.Project(pts[0])).norm(), 0.0, 1e-9);
  } while (std::next_permutation(pts.begin(), pts.end(), [](const auto& u, const auto& v) {
    return u[0] + 0.1 * u[1] < v[0] + 0.1 * v[1];
  }));
  // without an anchor, the same rule holds for a mirrored copy of the data: the largest
  // component is positive whichever way the solver returned the eigenvector
  std::vector<Eigen::VectorXd> mirrored;
  for (const auto& p : pts) mirrored.push_back(Eigen::Vector3d(-p[0], -p[1], p[2]));
  const Pca2 m = FitPca2(mirrored);
  EXPECT_GT(m.axes.col(0).maxCoeff(), 0.0);
  EXPECT_GE(m.axes.col(0).maxCoeff(), -m.axes.col(0).minCoeff());
}

TEST(Pca, DegenerateInputs) {
  // one point: zero variance, the first two coordinate axes, the point at the origin
  const Pca2 one = FitPca2({Eigen::Vector3d(1, 2, 3)});
  EXPECT_EQ(one.Explained(), Eigen::Vector2d::Zero());
  EXPECT_EQ(one.Project(Eigen::Vector3d(1, 2, 3)), Eigen::Vector2d::Zero());
  EXPECT_EQ(one.Project(Eigen::Vector3d(2, 2, 3)), Eigen::Vector2d(1, 0));
  // one feature: PC2 is a zero axis
  const Pca2 line = FitPca2({Eigen::VectorXd::Constant(1, 0.0), Eigen::VectorXd::Constant(1, 2.0)});
  EXPECT_NEAR(line.Explained()[0], 1.0, 1e-12);
  EXPECT_EQ(line.Project(Eigen::VectorXd::Constant(1, 2.0)), Eigen::Vector2d(1, 0));
}

TEST(Ticks, NiceStepsAreOneTwoFiveTimesAPowerOfTen) {
  EXPECT_NEAR(NiceStep(1.0, 5), 0.2, 1e-15);
  EXPECT_NEAR(NiceStep(10.0, 4), 2.0, 1e-15);     // 2.5 → 2
  EXPECT_NEAR(NiceStep(0.03, 3), 0.01, 1e-15);
  EXPECT_NEAR(NiceStep(700.0, 2), 500.0, 1e-12);  // 350 → 5·10²
  EXPECT_EQ(NiceStep(0.0, 4), 1.0);               // degenerate
}

TEST(Ticks, NiceTicksInsideTheRange) {
  const auto t = NiceTicks({-0.13, 0.47}, 5);  // step 0.1 (0.12 → 0.1)
  ASSERT_EQ(t.size(), 6u);
  EXPECT_NEAR(t.front(), -0.1, 1e-15);
  EXPECT_NEAR(t.back(), 0.4, 1e-15);
  EXPECT_EQ(t[1], 0.0);  // an exact zero, so its label is "0"
  EXPECT_EQ(NiceTicks({0, 1}, 5), (std::vector<double>{0, 0.2, 0.4, 0.6000000000000001, 0.8, 1}));
  EXPECT_EQ(FormatTick(0.6000000000000001, 0.2), "0.6");
  EXPECT_EQ(FormatTick(-1e-17, 0.05), "0.00");
  EXPECT_EQ(FormatTick(-0.05, 0.05), "-0.05");
  EXPECT_EQ(FormatTick(1500, 500), "1500");
  EXPECT_EQ(FormatTick(0.5, 0.5), "0.5");  // one decimal for steps in [0.1, 1)
  EXPECT_EQ(FormatTick(0.002, 0.001), "0.002");
}

// issue 20: a short convergence plot (about 90 px) asked for 2 ticks and showed one
TEST(Ticks, AtLeastTwoTicksOnAShortAxis) {
  // target 2 on [0.1, 0.9]: step 0.5 leaves only 0.5 inside; the step halves until two fit
  const auto t = NiceTicks({0.1, 0.9}, 2);
  ASSERT_GE(t.size(), 2u);
  EXPECT_GE(t.front(), 0.1 - 1e-12);
  EXPECT_LE(t.back(), 0.9 + 1e-12);
  EXPECT_EQ(NiceTicks({0, 1}, 2), (std::vector<double>{0, 0.5, 1}));  // already two: unchanged
  // a log axis under a decade: 1, 2, 5 give one tick (0.5), 1, 2, 3, 5 give two
  ExpectValues(LogTicks(0.27, 0.9), {0.3, 0.5});
  ExpectValues(LogTicks(0.25, 0.45), {0.25, 0.45});  // only 0.3 of them: the ends
  // narrower than one digit step: the ends
  ExpectValues(LogTicks(0.31, 0.38), {0.31, 0.38});
  EXPECT_EQ(LogTicks(0.5, 0.5).size(), 1u);  // no span: the one value
}

TEST(Ticks, LogTicks) {
  // five decades: the powers of ten
  ExpectValues(LogTicks(3e-5, 0.7), {1e-4, 1e-3, 1e-2, 1e-1});
  // under three decades: 1, 2, 5 per decade
  ExpectValues(LogTicks(0.15, 30), {0.2, 0.5, 1, 2, 5, 10, 20});
  // twenty decades, at most 8 ticks: every third power
  const auto many = LogTicks(1e-16, 1e4, 8);
  ExpectValues(many, {1e-16, 1e-13, 1e-10, 1e-7, 1e-4, 1e-1, 1e2});
  EXPECT_TRUE(LogTicks(0.0, 1.0).empty());
  EXPECT_EQ(FormatLogTick(1e-3), "1e-3");
  EXPECT_EQ(FormatLogTick(0.05), "0.05");
  EXPECT_EQ(FormatLogTick(2), "2");
  EXPECT_EQ(FormatLogTick(1e5), "1e5");
  EXPECT_EQ(FormatLogTick(2e-5), "2e-5");
}

TEST(Ranges, DataRangePaddingAndEqualAspect) {
  const Range r = DataRange({3.0, NAN, -1.0, INFINITY, 2.0});
  EXPECT_EQ(r.lo, -1.0);
  EXPECT_EQ(r.hi, 3.0);
  const Range p = Padded(r, 0.05);
  EXPECT_DOUBLE_EQ(p.lo, -1.2);
  EXPECT_DOUBLE_EQ(p.hi, 3.2);
  // a single value: ±max(10 %, half the minimum span)
  const Range single = Padded(DataRange({5.0}), 0.0, 0.2);
  EXPECT_DOUBLE_EQ(single.lo, 4.5);
  EXPECT_DOUBLE_EQ(single.hi, 5.5);
  const Range zero = Padded(DataRange({0.0}), 0.0, 0.2);
  EXPECT_DOUBLE_EQ(zero.lo, -0.1);
  EXPECT_DOUBLE_EQ(zero.hi, 0.1);
  EXPECT_EQ(DataRange({}).hi, 1.0);
  // x spans 4 units over 400 px (0.01/px), y 1 unit over 200 px (0.005/px): y widens to 2 units
  Range x{0, 4}, y{1, 2};
  EqualAspect(x, y, 400, 200);
  EXPECT_DOUBLE_EQ(x.lo, 0.0);
  EXPECT_DOUBLE_EQ(x.hi, 4.0);
  EXPECT_DOUBLE_EQ(y.lo, 0.5);
  EXPECT_DOUBLE_EQ(y.hi, 2.5);
  // and the other way round
  Range x2{0, 1}, y2{0, 4};
  EqualAspect(x2, y2, 400, 200);
  EXPECT_DOUBLE_EQ(x2.lo, -3.5);
  EXPECT_DOUBLE_EQ(x2.hi, 4.5);
  EXPECT_DOUBLE_EQ(y2.Span(), 4.0);
  EXPECT_DOUBLE_EQ(SmallestPositive({0.0, -3.0, 0.02, 1e-3, NAN}), 1e-3);
  EXPECT_EQ(SmallestPositive({0.0, -1.0}), 0.0);
}

TEST(NearestHullPoint, FullDimensionalFootOfTheMargin) {
  // the unit square's corners in the z = 0 plane of R^3; the target above (2, 0.5, 1): the nearest
  // hull point is the edge point (1, 0.5, 0), at distance √2
  const std::vector<Eigen::VectorXd> square = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0),
                                               Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(0, 1, 0)};
  auto foot = NearestHullPoint(square, Eigen::Vector3d(2, 0.5, 1));
  ASSERT_TRUE(foot.ok()) << foot.error().message;
  EXPECT_NEAR((*foot - Eigen::Vector3d(1, 0.5, 0)).norm(), 0.0, 1e-9);
  // above the interior: straight down; a single point: itself
  foot = NearestHullPoint(square, Eigen::Vector3d(0.25, 0.75, -3));
  ASSERT_TRUE(foot.ok());
  EXPECT_NEAR((*foot - Eigen::Vector3d(0.25, 0.75, 0)).norm(), 0.0, 1e-9);
  foot = NearestHullPoint({Eigen::Vector3d(1, 2, 3)}, Eigen::Vector3d(0, 0, 0));
  ASSERT_TRUE(foot.ok());
  EXPECT_EQ(*foot, Eigen::Vector3d(1, 2, 3));
  EXPECT_FALSE(NearestHullPoint({}, Eigen::Vector3d(0, 0, 0)).ok());
  EXPECT_FALSE(NearestHullPoint(square, Eigen::Vector2d(0, 0)).ok());
}

}  // namespace
}  // namespace apprentice::gui::plot
