// The kinematic search's obstacle heuristic: exact values on an open map, impassable blocks, and
// a second implementation (a per-cell scan and Bellman-Ford over the blocks) on random maps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "bevplan/safety_field.hpp"
#include "grid_fixtures.hpp"
#include "moves.hpp"
#include "obstacle_heuristic.hpp"

using namespace bevplan;
using bevplan::test::TextMap;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kOctileOverEuclid = 1.0823922002923940;

struct Weights {
  double alpha = 1.0, eps = 0.5, safety_weight = 2.0, reference_clearance = 0.35,
         body_inradius = 0.2;
};

ObstacleHeuristic make(const GridView& grid, const SafetyField& field, int block,
                       const Weights& w) {
  return ObstacleHeuristic(grid, field, block, w.alpha, w.eps, w.safety_weight,
                           w.reference_clearance, w.body_inradius);
}

/// The heuristic as its documentation states it, computed the plain way: every cell of a block
/// scanned for the largest clearance a pose's reference point can have there, then Bellman-Ford
/// over the blocks until nothing changes.
class Reference {
 public:
  Reference(const GridView& grid, const SafetyField& field, int block, const Weights& w)
      : block_(block), r_(grid.resolution()) {
    rows_ = (grid.rows() + block - 1) / block;
    cols_ = (grid.cols() + block - 1) / block;
    best_.assign(static_cast<std::size_t>(rows_) * cols_, -1.0);
    const double needed = w.reference_clearance - 0.5 * M_SQRT2 * r_;
    for (int row = 0; row < grid.rows(); ++row)
      for (int col = 0; col < grid.cols(); ++col) {
        const double clearance = static_cast<double>(field.distance_at(row, col)) * r_;
        if (grid.occupied(row, col) || clearance < needed) continue;
        double& best = best_[static_cast<std::size_t>(row / block) * cols_ + col / block];
        best = std::max(best, clearance);
      }
    per_metre_.assign(best_.size(), kInf);
    for (std::size_t b = 0; b < best_.size(); ++b)
      if (best_[b] >= 0.0)
        per_metre_[b] =
            1.0 + w.safety_weight * w.alpha /
                      (std::max(0.0, best_[b] + 0.5 * M_SQRT2 * r_ - w.body_inradius) + w.eps);
  }

  void set_goal(double x, double y) {
    const int goal = block_of(x, y);
    cost_.assign(best_.size(), kInf);
    cost_[static_cast<std::size_t>(goal)] = 0.0;
    const double side = block_ * r_;
    for (bool changed = true; changed;) {
      changed = false;
      for (int b = 0; b < rows_ * cols_; ++b) {
        if (!std::isfinite(cost_[b])) continue;
        for (int dir = 0; dir < moves::kCount; ++dir) {
          const int nr = b / cols_ + moves::kRow[dir], nc = b % cols_ + moves::kCol[dir];
          if (nr < 0 || nc < 0 || nr >= rows_ || nc >= cols_) continue;
          const int nb = nr * cols_ + nc;
          if (!std::isfinite(per_metre_[nb])) continue;
          const double step =
              moves::length_cells(dir) * side * std::min(per_metre_[b], per_metre_[nb]);
          if (cost_[b] + step < cost_[nb] - 1e-12) {
            cost_[nb] = cost_[b] + step;
            changed = true;
          }
        }
      }
    }
  }

  double operator()(double x, double y) const {
    const double c = cost_[static_cast<std::size_t>(block_of(x, y))];
    if (!std::isfinite(c)) return kInf;
    return std::max(0.0, c / kOctileOverEuclid - 2.0 * M_SQRT2 * block_ * r_);
  }

 private:
  int block_of(double x, double y) const {
    const int row = static_cast<int>(std::lround(y / r_)) / block_;
    const int col = static_cast<int>(std::lround(x / r_)) / block_;
    return row * cols_ + col;
  }
  int rows_ = 0, cols_ = 0, block_ = 1;
  double r_ = 1.0;
  std::vector<double> best_, per_metre_, cost_;
};

}  // namespace

TEST(ObstacleHeuristic, OnAnOpenMapItIsTheScaledOctileDistanceInBlocks) {
  const std::vector<std::uint8_t> cells(40 * 60, 0);
  const GridView grid(cells, 40, 60, 0.1);
  const SafetyField field(grid, 1.0, 0.5);
  ObstacleHeuristic h = make(grid, field, 5, Weights{});
  ASSERT_TRUE(h.set_goal(0.2, 0.2));  // block (0, 0)
  // (5.7, 1.7) m is in block (3, 11): 3 diagonal and 8 straight blocks of 0.5 m, at a cost of
  // 1 a metre (no obstacle, so no safety cost).
  const double cost = (3 * M_SQRT2 + 8) * 0.5;
  EXPECT_NEAR(h(5.7, 1.7), cost / kOctileOverEuclid - 2 * M_SQRT2 * 0.5, 1e-12);
  EXPECT_EQ(h(0.2, 0.2), 0.0);
  EXPECT_EQ(h(-3.0, 1.0), kInf);  // off the map
  // Never more than the straight-line distance, the least any motion can cost here.
  for (int row = 0; row < 40; row += 3)
    for (int col = 0; col < 60; col += 3) {
      const double x = col * 0.1, y = row * 0.1;
      EXPECT_LE(h(x, y), std::hypot(x - 0.2, y - 0.2)) << x << ", " << y;
    }
}

TEST(ObstacleHeuristic, ACorridorNarrowerThanTheBodyIsImpassable) {
  // A wall six cells thick across the map, with a gap two cells wide. No cell of the blocks
  // of columns 20-24 is the 0.28 m a reference point needs from the wall (the heuristic may
  // step from block to block through a wall thinner than a block, which only lowers it).
  std::vector<std::string> lines(30, std::string(40, '.'));
  for (int row = 0; row < 30; ++row)
    for (int col = 18; col < 24; ++col)
      if (row < 14 || row > 15) lines[row][col] = '#';
  const TextMap map(lines);
  const GridView grid = map.view(0.1);
  const SafetyField field(grid, 1.0, 0.5);
  ObstacleHeuristic h = make(grid, field, 5, Weights{});
  ASSERT_TRUE(h.set_goal(0.5, 1.5));
  EXPECT_EQ(h(3.5, 1.5), kInf);
  EXPECT_LT(h(1.5, 1.5), kInf);
}

TEST(ObstacleHeuristic, MatchesAPlainScanAndBellmanFordOnRandomMaps) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 30; ++trial) {
    const int rows = 30 + static_cast<int>(rng() % 40), cols = 30 + static_cast<int>(rng() % 40);
    const int block = 1 + static_cast<int>(rng() % 5);
    const double r = trial % 2 == 0 ? 0.1 : 0.05;
    std::vector<std::uint8_t> cells(static_cast<std::size_t>(rows) * cols, 0);
    std::bernoulli_distribution rock(0.04 + 0.01 * (trial % 5));
    for (auto& c : cells) c = rock(rng) ? 1 : 0;
    const GridView grid(cells, rows, cols, r);
    const SafetyField field(grid, 1.0, 0.5);
    Weights w;
    w.reference_clearance = 0.1 + 0.02 * (trial % 7);
    ObstacleHeuristic h = make(grid, field, block, w);
    Reference reference(grid, field, block, w);
    const double gx = (rng() % cols) * r, gy = (rng() % rows) * r;
    ASSERT_TRUE(h.set_goal(gx, gy));
    reference.set_goal(gx, gy);
    for (int row = 0; row < rows; ++row)
      for (int col = 0; col < cols; ++col) {
        const double x = col * r, y = row * r, expected = reference(x, y);
        if (std::isinf(expected))
          ASSERT_EQ(h(x, y), kInf) << "trial " << trial << " cell " << row << "," << col;
        else
          ASSERT_NEAR(h(x, y), expected, 1e-9)
              << "trial " << trial << " cell " << row << "," << col;
      }
  }
}
