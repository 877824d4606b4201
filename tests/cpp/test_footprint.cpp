#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "bevplan/curves.hpp"

#include "bevplan/footprint.hpp"
#include "grid_fixtures.hpp"

using namespace bevplan;

namespace {

/// The definition, written out: any cell centre (including virtual ones outside the map) that
/// is an obstacle and lies inside the grown rectangle.
bool brute_force(const GridView& grid, const VehicleConfig& v, double margin, const Pose& p) {
  const double r = grid.resolution();
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  const double x0 = -v.rear_overhang - margin, x1 = v.length - v.rear_overhang + margin;
  const double y0 = -v.width / 2 - margin, y1 = v.width / 2 + margin;
  const double reach = std::hypot(v.length, v.width) + 2 * margin;
  const int lo_r = static_cast<int>(std::floor((p.y - reach) / r)) - 1;
  const int hi_r = static_cast<int>(std::ceil((p.y + reach) / r)) + 1;
  const int lo_c = static_cast<int>(std::floor((p.x - reach) / r)) - 1;
  const int hi_c = static_cast<int>(std::ceil((p.x + reach) / r)) + 1;
  for (int row = lo_r; row <= hi_r; ++row)
    for (int col = lo_c; col <= hi_c; ++col) {
      const double dx = col * r - p.x, dy = row * r - p.y;
      const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
      const bool inside = lx >= x0 - 1e-9 && lx <= x1 + 1e-9 && ly >= y0 - 1e-9 && ly <= y1 + 1e-9;
      if (inside && (!grid.contains(row, col) || grid.occupied(row, col))) return true;
    }
  return false;
}

/// A 4 m x 2 m vehicle, rear axle 1 m from the rear bumper: easy to reason about by hand.
VehicleConfig small_vehicle() {
  VehicleConfig v;
  v.length = 4.0;
  v.width = 2.0;
  v.wheelbase = 2.5;
  v.rear_overhang = 1.0;
  return v;
}

}  // namespace

TEST(Footprint, MatchesBruteForceOnRandomPoses) {
  std::mt19937 rng(42);
  const int rows = 120, cols = 160;
  std::vector<std::uint8_t> cells(rows * cols, 0);
  std::bernoulli_distribution rock(0.0015);
  for (auto& c : cells) c = rock(rng) ? 1 : 0;
  for (int col = 40; col < 70; ++col) cells[60 * cols + col] = 1;  // a wall too
  const GridView grid(cells, rows, cols, 0.1);
  const SafetyField field(grid, 1.0, 1.0);
  VehicleConfig v;
  v.length = 3.0;
  v.width = 1.6;
  v.wheelbase = 1.8;
  v.rear_overhang = 0.6;
  const FootprintChecker checker(grid, field, v, 0.1);
  const FootprintChecker without_field(grid, v, 0.1);
  std::uniform_real_distribution<double> x(-0.5, 16.5), y(-0.5, 12.5), yaw(-M_PI, M_PI);
  int hits = 0, free_count = 0;
  for (int i = 0; i < 3000; ++i) {
    const Pose p{x(rng), y(rng), yaw(rng)};
    const bool expected = brute_force(grid, v, 0.1, p);
    ASSERT_EQ(checker.collides(p), expected) << "pose " << p.x << " " << p.y << " " << p.yaw;
    ASSERT_EQ(checker.collides_exact(p), expected);
    ASSERT_EQ(without_field.collides(p), expected);
    (expected ? hits : free_count)++;
  }
  EXPECT_GT(hits, 300);
  EXPECT_GT(free_count, 300);
}

TEST(Footprint, AxisAlignedEdgesAreInclusive) {
  // One obstacle exactly on the grown boundary collides; a cell further out does not.
  std::vector<std::uint8_t> cells(100 * 100, 0);
  cells[50 * 100 + 80] = 1;  // obstacle centre at x = 8.0, y = 5.0
  const GridView grid(cells, 100, 100, 0.1);
  const SafetyField field(grid, 1.0, 1.0);
  const VehicleConfig v = small_vehicle();
  const FootprintChecker checker(grid, field, v, 0.1);
  // Front bumper at x = 3 + 4.9 = 7.9; grown by 0.1: reaches 8.0 exactly.
  EXPECT_TRUE(checker.collides({4.9, 5.0, 0.0}));
  EXPECT_FALSE(checker.collides({4.8, 5.0, 0.0}));
}

TEST(Footprint, LeavingTheMapCollides) {
  std::vector<std::uint8_t> cells(100 * 100, 0);
  const GridView grid(cells, 100, 100, 0.1);
  const SafetyField field(grid, 1.0, 1.0);
  const VehicleConfig v = small_vehicle();
  const FootprintChecker checker(grid, field, v, 0.1);
  EXPECT_FALSE(checker.collides({5.0, 5.0, 0.3}));
  EXPECT_TRUE(checker.collides({0.5, 5.0, 0.0}));  // the rear sticks out past x = 0
  EXPECT_TRUE(checker.collides({5.0, 9.5, M_PI / 2}));
}

TEST(Footprint, ClearanceIsTheExactDistanceToTheGrownBody) {
  std::vector<std::uint8_t> cells(100 * 100, 0);
  cells[70 * 100 + 60] = 1;  // obstacle at x = 6.0, y = 7.0
  const GridView grid(cells, 100, 100, 0.1);
  const SafetyField field(grid, 1.0, 1.0);
  const VehicleConfig v = small_vehicle();
  const FootprintChecker checker(grid, field, v, 0.1);
  // Body from x = 4 to 8 and y = 4 to 6, grown to y = 6.1: the obstacle is 0.9 m beyond it.
  EXPECT_NEAR(checker.clearance({5.0, 5.0, 0.0}), 0.9, 1e-9);
  // Beyond the grown corner (8.1, 6.1): the obstacle at (8.5, 7.0) is at hypot(0.4, 0.9).
  cells[70 * 100 + 60] = 0;
  cells[70 * 100 + 85] = 1;
  const FootprintChecker moved(grid, field, v, 0.1);
  EXPECT_NEAR(moved.clearance({5.0, 5.0, 0.0}), std::hypot(0.4, 0.9), 1e-9);
  // Cells outside the map are obstacles: the nearest is the virtual row y = -0.1.
  EXPECT_NEAR(moved.clearance({5.0, 1.5, 0.0}), 1.5 - 1.1 + 0.1, 1e-9);
  EXPECT_EQ(moved.clearance({8.0, 7.0, 0.0}), 0.0);                     // covers the obstacle
  EXPECT_NEAR(moved.clearance({5.0, 5.0, 0.0}, 0.2, 0.3), 0.3, 1e-12);  // capped
}

namespace {

/// Distance from the grown rectangle to the nearest obstacle centre, by brute force over every
/// cell centre of the map and a band of virtual cells round it.
double brute_clearance(const GridView& grid, const VehicleConfig& v, double margin, const Pose& p) {
  const double r = grid.resolution();
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  const double x0 = -v.rear_overhang - margin, x1 = v.length - v.rear_overhang + margin;
  const double y0 = -v.width / 2 - margin, y1 = v.width / 2 + margin;
  double best = std::numeric_limits<double>::infinity();
  for (int row = -2; row <= grid.rows() + 1; ++row)
    for (int col = -2; col <= grid.cols() + 1; ++col) {
      if (grid.contains(row, col) && !grid.occupied(row, col)) continue;
      const double dx = col * r - p.x, dy = row * r - p.y;
      const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
      const double ex = std::max({x0 - lx, lx - x1, 0.0}), ey = std::max({y0 - ly, ly - y1, 0.0});
      best = std::min(best, std::hypot(ex, ey));
    }
  return best;
}

struct RockField {
  static constexpr int kRows = 90, kCols = 120;
  std::vector<std::uint8_t> cells;
  explicit RockField(std::mt19937& rng) : cells(kRows * kCols, 0) {
    std::bernoulli_distribution rock(0.0015);
    for (auto& cell : cells) cell = rock(rng) ? 1 : 0;
    for (int col = 30; col < 60; ++col) cells[45 * kCols + col] = 1;  // a wall
  }
  GridView view() const { return GridView(cells, kRows, kCols, 0.1); }
};

VehicleConfig car() {
  VehicleConfig v;
  v.length = 3.0;
  v.width = 1.6;
  v.wheelbase = 1.8;
  v.rear_overhang = 0.6;
  return v;
}

}  // namespace

TEST(Footprint, ClearanceMatchesBruteForceOnRandomPoses) {
  std::mt19937 rng(7);
  const RockField map(rng);
  const GridView grid = map.view();
  const SafetyField field(grid, 1.0, 1.0);
  const VehicleConfig v = car();
  const FootprintChecker checker(grid, field, v, 0.1);
  const FootprintChecker without_field(grid, v, 0.1);
  std::uniform_real_distribution<double> x(0.5, 11.5), y(0.5, 8.5), yaw(-M_PI, M_PI);
  int positive = 0;
  for (int i = 0; i < 4000; ++i) {
    const Pose p{x(rng), y(rng), yaw(rng)};
    const double expected = checker.collides(p) ? 0.0 : brute_clearance(grid, v, 0.1, p);
    ASSERT_NEAR(checker.clearance(p), expected, 1e-9) << p.x << " " << p.y << " " << p.yaw;
    ASSERT_NEAR(without_field.clearance(p), expected, 1e-9);
    ASSERT_NEAR(without_field.approximate_clearance(p), checker.approximate_clearance(p), 1e-5);
    // Capped: the scans stop early, the answer is the same below the cap.
    ASSERT_NEAR(checker.clearance(p, 0.0, 0.3), std::min(expected, 0.3), 1e-9);
    positive += expected > 0;
  }
  EXPECT_GT(positive, 200);
}

TEST(Footprint, MinClearanceIsTheSmallestOfTheClearances) {
  std::mt19937 rng(11);
  const RockField map(rng);
  const GridView grid = map.view();
  const SafetyField field(grid, 1.0, 1.0);
  const FootprintChecker checker(grid, field, car(), 0.1);
  const FootprintChecker without_field(grid, car(), 0.1);
  std::uniform_real_distribution<double> x(0.5, 11.5), y(0.5, 8.5), yaw(-M_PI, M_PI);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Pose> poses(1 + trial % 40);
    double expected = std::numeric_limits<double>::infinity();
    for (Pose& p : poses) {
      p = {x(rng), y(rng), yaw(rng)};
      expected = std::min(expected, checker.clearance(p));
    }
    ASSERT_NEAR(checker.min_clearance(poses), expected, 1e-9) << trial;
    ASSERT_NEAR(without_field.min_clearance(poses), expected, 1e-9) << trial;
  }
  EXPECT_EQ(checker.min_clearance({}), std::numeric_limits<double>::infinity());
}

namespace {

void expect_motion_checks_match_dense_sampling(bool with_field) {
  // A motion is reported free only if no pose of it collides; reported colliding only if some
  // pose of it comes within kMotionResolution of colliding. Checked against 2,000 samples each.
  std::mt19937 rng(11);
  const RockField map(rng);
  const GridView grid = map.view();
  const SafetyField field(grid, 1.0, 1.0);
  const VehicleConfig v = car();
  const FootprintChecker checker =
      with_field ? FootprintChecker(grid, field, v, 0.1) : FootprintChecker(grid, v, 0.1);
  std::uniform_real_distribution<double> x(2.0, 10.0), y(2.0, 7.0), yaw(-M_PI, M_PI);
  std::uniform_real_distribution<double> step(-0.6, 0.6), turn(-0.5, 0.5), kappa(-0.6, 0.6);
  int hits = 0, misses = 0;
  for (int i = 0; i < 1500; ++i) {
    const Pose a{x(rng), y(rng), yaw(rng)};
    if (checker.collides(a)) continue;
    const Pose b{a.x + step(rng), a.y + step(rng), a.yaw + turn(rng)};
    const double k = kappa(rng), d = step(rng);
    bool dense_hit = false, dense_near = false, arc_hit = false, arc_near = false;
    for (int j = 0; j <= 2000; ++j) {
      const double t = j / 2000.0;
      const Pose q{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y),
                   a.yaw + t * std::remainder(b.yaw - a.yaw, 2 * M_PI)};
      dense_hit |= checker.collides(q);
      dense_near |= checker.collides(q, 2 * FootprintChecker::kMotionResolution);
      const Pose on_arc = drive(a, k, t * d);
      arc_hit |= checker.collides(on_arc);
      arc_near |= checker.collides(on_arc, 0.02);
    }
    const bool reported = checker.motion_collides(a, b);
    if (dense_hit) EXPECT_TRUE(reported) << "missed a collision, motion " << i;
    if (reported) EXPECT_TRUE(dense_near) << "no pose within the resolution, motion " << i;
    const bool arc_reported = checker.arc_collides(a, k, d, 0.0, 0.01);
    if (arc_hit) EXPECT_TRUE(arc_reported) << "missed a collision, arc " << i;
    if (arc_reported) EXPECT_TRUE(arc_near) << "no pose within the resolution, arc " << i;
    (reported ? hits : misses)++;
  }
  EXPECT_GT(hits, 40);
  EXPECT_GT(misses, 40);
}

}  // namespace

TEST(Footprint, MotionChecksCatchWhatDenseSamplingFinds) {
  expect_motion_checks_match_dense_sampling(true);
}

TEST(Footprint, MotionChecksWithoutTheFieldCatchWhatDenseSamplingFinds) {
  expect_motion_checks_match_dense_sampling(false);
}

TEST(Footprint, FarAndNonFinitePosesCollideWithoutReadingTheMap) {
  std::vector<std::uint8_t> cells(50 * 50, 0);
  const GridView grid(cells, 50, 50, 0.1);
  const SafetyField field(grid, 1.0, 1.0);
  const FootprintChecker checker(grid, field, small_vehicle(), 0.1);
  for (const Pose& p : {Pose{1e300, 2.0, 0.0}, Pose{2.0, -1e12, 0.0}, Pose{NAN, 2.0, 0.0},
                        Pose{2.0, 2.0, INFINITY}}) {
    EXPECT_TRUE(checker.collides(p));
    EXPECT_EQ(checker.clearance(p), 0.0);
  }
}

namespace {

/// The motion check without its shortcuts: pieces certified by the body grown by their spread,
/// or by the clearance of their middle pose, down to `resolution` (FootprintChecker's rule).
template <class PoseAt>
bool plain_subdivision(const FootprintChecker& fp, const PoseAt& pose_at, double rate,
                       double resolution) {
  const std::function<bool(double, double)> piece = [&](double t0, double t1) {
    const double tm = 0.5 * (t0 + t1), spread = 0.5 * (t1 - t0) * rate;
    if (spread <= 1e-12) return false;
    const Pose p = pose_at(tm);
    if (fp.surely_free(p, spread) || !fp.collides_exact(p, spread)) return false;
    const double c = fp.clearance(p, 0.0, spread);
    if (c >= spread * (1.0 - 1e-9)) return false;
    if (c <= 0.0 || spread <= resolution) return true;
    return piece(t0, tm - c / rate) || piece(tm + c / rate, t1);
  };
  const int pieces = std::max(1, static_cast<int>(std::ceil(rate / 0.5)));
  for (int i = 0; i < pieces; ++i)
    if (piece(static_cast<double>(i) / pieces, static_cast<double>(i + 1) / pieces)) return true;
  return false;
}

}  // namespace

TEST(Footprint, MotionChecksAnswerAsThePlainSubdivisionDoes) {
  // The shortcuts (the end pose first, the piece's sweep) only save work: every answer, near
  // misses within the resolution included, is the subdivision's. Random motions among rocks,
  // and motions along a wall 0-3 cm off it, where the sweep certifies what the spread cannot.
  std::mt19937 rng(5);
  const RockField rocks(rng);
  RockField wall = rocks;
  for (int row = 0; row < RockField::kRows; ++row)
    for (int col = 0; col < RockField::kCols; ++col)
      wall.cells[row * RockField::kCols + col] = row == 45 && col >= 30 && col < 60;
  const VehicleConfig v = car();
  const double half_width = v.width / 2 + 0.1;
  std::uniform_real_distribution<double> x(2.0, 10.0), y(2.0, 7.0), yaw(-M_PI, M_PI);
  std::uniform_real_distribution<double> along(2.5, 5.5), gap(0.0, 0.03), heading(-0.004, 0.004);
  std::uniform_real_distribution<double> step(-1.5, 1.5), drift(-0.01, 0.01), kappa(-0.01, 0.01);
  for (const bool by_wall : {false, true}) {
    const GridView grid = (by_wall ? wall : rocks).view();
    const SafetyField field(grid, 1.0, 1.0);
    for (const bool with_field : {true, false}) {
      const FootprintChecker fp =
          with_field ? FootprintChecker(grid, field, v, 0.1) : FootprintChecker(grid, v, 0.1);
      int near_misses = 0, hits = 0;
      for (int i = 0; i < 1500; ++i) {
        const Pose a = by_wall ? Pose{along(rng), 4.5 - half_width - gap(rng), heading(rng)}
                               : Pose{x(rng), y(rng), yaw(rng)};
        if (fp.collides(a)) continue;
        const double k = by_wall ? kappa(rng) : 50 * kappa(rng), d = step(rng);
        const auto on_arc = [&](double t) { return drive(a, k, t * d); };
        const double arc_rate = std::abs(d) * (1.0 + std::abs(k) * fp.reach());
        const bool arc = fp.arc_collides(a, k, d, 0.0, 0.01);
        ASSERT_EQ(arc, plain_subdivision(fp, on_arc, arc_rate, 0.01)) << by_wall << " arc " << i;
        const Pose b{a.x + step(rng), a.y + drift(rng), a.yaw + drift(rng)};
        const double dx = b.x - a.x, dy = b.y - a.y, dyaw = b.yaw - a.yaw;
        const auto on_line = [&](double t) {
          return Pose{a.x + t * dx, a.y + t * dy, a.yaw + t * dyaw};
        };
        const double line_rate = std::hypot(dx, dy) + std::abs(dyaw) * fp.reach();
        const bool line = fp.motion_collides(a, b);
        ASSERT_EQ(line,
                  plain_subdivision(fp, on_line, line_rate, FootprintChecker::kMotionResolution))
            << by_wall << " motion " << i;
        // Reported, though no pose of the motion collides: it came within the resolution.
        const auto dense_hit = [&](const auto& pose_at) {
          for (int j = 0; j <= 400; ++j)
            if (fp.collides(pose_at(j / 400.0))) return true;
          return false;
        };
        hits += arc + line;
        near_misses += (arc && !dense_hit(on_arc)) + (line && !dense_hit(on_line));
      }
      EXPECT_GT(hits, 100) << by_wall << with_field;
      if (by_wall) EXPECT_GT(near_misses, 20) << with_field;
    }
  }
}
