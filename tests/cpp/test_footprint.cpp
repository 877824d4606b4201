#include <gtest/gtest.h>

#include <cmath>
#include <random>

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
  const GridView grid(cells.data(), rows, cols, 0.1);
  const SafetyField field(grid, 1.0, 1.0);
  VehicleConfig v;
  v.length = 3.0;
  v.width = 1.6;
  v.wheelbase = 1.8;
  v.rear_overhang = 0.6;
  const FootprintChecker checker(grid, field, v, 0.1);
  std::uniform_real_distribution<double> x(-0.5, 16.5), y(-0.5, 12.5), yaw(-M_PI, M_PI);
  int hits = 0, free_count = 0;
  for (int i = 0; i < 3000; ++i) {
    const Pose p{x(rng), y(rng), yaw(rng)};
    const bool expected = brute_force(grid, v, 0.1, p);
    ASSERT_EQ(checker.collides(p), expected) << "pose " << p.x << " " << p.y << " " << p.yaw;
    ASSERT_EQ(checker.collides_exact(p), expected);
    (expected ? hits : free_count)++;
  }
  EXPECT_GT(hits, 300);
  EXPECT_GT(free_count, 300);
}

TEST(Footprint, AxisAlignedEdgesAreInclusive) {
  // One obstacle exactly on the grown boundary collides; a cell further out does not.
  std::vector<std::uint8_t> cells(100 * 100, 0);
  cells[50 * 100 + 80] = 1;  // obstacle centre at x = 8.0, y = 5.0
  const GridView grid(cells.data(), 100, 100, 0.1);
  const SafetyField field(grid, 1.0, 1.0);
  const VehicleConfig v = small_vehicle();
  const FootprintChecker checker(grid, field, v, 0.1);
  // Front bumper at x = 3 + 4.9 = 7.9; grown by 0.1: reaches 8.0 exactly.
  EXPECT_TRUE(checker.collides({4.9, 5.0, 0.0}));
  EXPECT_FALSE(checker.collides({4.8, 5.0, 0.0}));
}

TEST(Footprint, LeavingTheMapCollides) {
  std::vector<std::uint8_t> cells(100 * 100, 0);
  const GridView grid(cells.data(), 100, 100, 0.1);
  const SafetyField field(grid, 1.0, 1.0);
  const VehicleConfig v = small_vehicle();
  const FootprintChecker checker(grid, field, v, 0.1);
  EXPECT_FALSE(checker.collides({5.0, 5.0, 0.3}));
  EXPECT_TRUE(checker.collides({0.5, 5.0, 0.0}));  // the rear sticks out past x = 0
  EXPECT_TRUE(checker.collides({5.0, 9.5, M_PI / 2}));
}

TEST(Footprint, ClearanceFromTheOutline) {
  std::vector<std::uint8_t> cells(100 * 100, 0);
  cells[70 * 100 + 60] = 1;  // obstacle at x = 6.0, y = 7.0
  const GridView grid(cells.data(), 100, 100, 0.1);
  const SafetyField field(grid, 1.0, 1.0);
  const VehicleConfig v = small_vehicle();
  const FootprintChecker checker(grid, field, v, 0.1);
  // Body from x = 4 to 8 and y = 4 to 6: the obstacle is 1 m beyond its side at x = 6.
  EXPECT_NEAR(checker.clearance({5.0, 5.0, 0.0}), 1.0, 1e-6);
  EXPECT_LT(checker.clearance({5.0, 5.5, 0.0}), 0.6);
}
