#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "bevplan/point_motion.hpp"

using namespace bevplan;

namespace {

constexpr double kR = 0.1;

/// A rows x cols map at 0.1 m with obstacles at `cells` (row, col).
std::vector<std::uint8_t> cells_with(int rows, int cols, const std::vector<Cell>& obstacles) {
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(rows) * cols, 0);
  for (const Cell& c : obstacles) cells[static_cast<std::size_t>(c.row) * cols + c.col] = 1;
  return cells;
}

/// The centre of cell (row, col), in metres.
Eigen::Vector2d centre(double row, double col) { return {col * kR, row * kR}; }

/// An independent answer: the closed segment clipped against every obstacle cell's closed
/// square in turn (Liang-Barsky), each grown by the same 1e-9 cells, and its ends inside the
/// map by more than that.
bool clipped_against_every_cell(const GridView& grid, const Eigen::Vector2d& a,
                                const Eigen::Vector2d& b) {
  const Eigen::Vector2d p = a / kR + Eigen::Vector2d::Constant(0.5);
  const Eigen::Vector2d d = b / kR + Eigen::Vector2d::Constant(0.5) - p;
  const Eigen::Vector2d q = p + d;
  constexpr double kTouch = 1e-9;
  for (const Eigen::Vector2d& e : {p, q})
    if (!(e.x() > kTouch && e.y() > kTouch && e.x() < grid.cols() - kTouch &&
          e.y() < grid.rows() - kTouch))
      return true;
  for (int row = 0; row < grid.rows(); ++row)
    for (int col = 0; col < grid.cols(); ++col) {
      if (!grid.occupied(row, col)) continue;
      double t0 = 0.0, t1 = 1.0;
      bool meets = true;
      for (int axis = 0; axis < 2 && meets; ++axis) {
        const double lo = (axis == 0 ? col : row) - kTouch, hi = lo + 1.0 + 2 * kTouch;
        if (d[axis] == 0.0) {
          meets = p[axis] >= lo && p[axis] <= hi;
          continue;
        }
        const double ta = (lo - p[axis]) / d[axis], tb = (hi - p[axis]) / d[axis];
        t0 = std::max(t0, std::min(ta, tb));
        t1 = std::min(t1, std::max(ta, tb));
        meets = t0 <= t1;
      }
      if (meets) return true;
    }
  return false;
}

}  // namespace

TEST(PointMotion, TouchingAnObstacleCellCollidesAndPassingBesideItDoesNot) {
  const auto cells = cells_with(5, 5, {{2, 2}});
  const GridView grid(cells, 5, 5, kR);
  // Along row 1's centre line, half a cell from the obstacle's edge: free.
  EXPECT_FALSE(point_motion_collides(grid, centre(1, 0), centre(1, 4)));
  // Along the edge between rows 1 and 2: it touches the obstacle.
  EXPECT_TRUE(point_motion_collides(grid, centre(1.5, 0), centre(1.5, 4)));
  EXPECT_FALSE(point_motion_collides(grid, centre(1.5, 0), centre(1.5, 1.49)));
  // Through the obstacle, and ending in it.
  EXPECT_TRUE(point_motion_collides(grid, centre(0, 2), centre(4, 2)));
  EXPECT_TRUE(point_motion_collides(grid, centre(0, 0), centre(2, 2)));
  // A diagonal step between cell centres touches the cells beside its corner: (2, 2) here ...
  EXPECT_TRUE(point_motion_collides(grid, centre(1, 2), centre(2, 3)));
  // ... but not this one, whose side cells are (1, 0) and (2, 1).
  EXPECT_FALSE(point_motion_collides(grid, centre(1, 1), centre(2, 0)));
  // Chords between the free cells (1, 2) and (2, 1): one clips the obstacle's corner by a hair,
  // one passes through the corner point, one misses it by a hair.
  EXPECT_TRUE(point_motion_collides(grid, centre(1, 2.001), centre(2, 1.001)));
  EXPECT_TRUE(point_motion_collides(grid, centre(1, 2), centre(2, 1)));
  EXPECT_FALSE(point_motion_collides(grid, centre(1, 1.999), centre(2, 0.999)));
}

TEST(PointMotion, APointAloneAndTheMapsEdge) {
  const auto cells = cells_with(5, 5, {{2, 2}});
  const GridView grid(cells, 5, 5, kR);
  EXPECT_TRUE(point_motion_collides(grid, centre(2, 2), centre(2, 2)));
  EXPECT_FALSE(point_motion_collides(grid, centre(0, 0), centre(0, 0)));
  EXPECT_TRUE(point_motion_collides(grid, centre(0, 0), centre(0, -0.6)));  // off the map
  EXPECT_TRUE(point_motion_collides(grid, centre(4, 4), centre(4, 4.5)));   // on its edge
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(point_motion_collides(grid, {nan, 0.1}, centre(0, 0)));
  EXPECT_TRUE(point_motion_collides(grid, centre(0, 0), {0.1, 1e300}));
}

TEST(PointMotion, AnswersAsClippingAgainstEveryCellDoes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> across(-0.05, 1.25), step(-0.15, 0.15);
  std::bernoulli_distribution rock(0.2);
  int hits = 0;
  for (int map = 0; map < 20; ++map) {
    std::vector<std::uint8_t> cells(12 * 12);
    for (auto& c : cells) c = rock(rng);
    const GridView grid(cells, 12, 12, kR);
    for (int i = 0; i < 500; ++i) {
      const Eigen::Vector2d a(across(rng), across(rng));
      // Short motions, as between samples, and long ones across the map.
      const Eigen::Vector2d b = i % 2 ? Eigen::Vector2d(across(rng), across(rng))
                                      : Eigen::Vector2d(a + Eigen::Vector2d(step(rng), step(rng)));
      const bool expected = clipped_against_every_cell(grid, a, b);
      ASSERT_EQ(point_motion_collides(grid, a, b), expected)
          << a.transpose() << " " << b.transpose();
      hits += expected;
    }
  }
  EXPECT_GT(hits, 2000);  // both answers are well represented
  EXPECT_LT(hits, 8000);
}
