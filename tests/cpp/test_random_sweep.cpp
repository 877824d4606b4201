// A seeded sweep over random maps, sizes, resolutions and queries for every grid profile; its
// count, seed and largest side come from BEVPLAN_SWEEP_COUNT / BEVPLAN_SWEEP_SEED /
// BEVPLAN_SWEEP_MAX_SIDE on the command line, so that `make test` runs a short batch and
// `make stress` a long one. Every success must be a valid path, every failure a
// status with a reason, and a path must exist exactly when a breadth-first search over the same
// moves (for `paper`: the same (row, col, heading) states with its pruning) reaches the goal.
#include <gtest/gtest.h>

#include <cstdlib>
#include <queue>
#include <random>

#include "bevplan/bevplan.hpp"
#include "grid_fixtures.hpp"

using namespace bevplan;

namespace {

long env_or(const char* name, long fallback) {
  const char* v = std::getenv(name);
  return v ? std::strtol(v, nullptr, 10) : fallback;
}

/// Breadth-first reachability over (cell, heading) states; heading 8 = none (the start).
bool reachable(const GridView& grid, Cell s, Cell g, bool headings, double max_steer_deg) {
  const int cols = grid.cols();
  const int per = headings ? 9 : 1;
  std::vector<char> seen(static_cast<std::size_t>(grid.cell_count()) * per, 0);
  std::queue<std::pair<Cell, int>> q;
  q.push({s, headings ? 8 : 0});
  seen[static_cast<std::size_t>(s.row * cols + s.col) * per + (headings ? 8 : 0)] = 1;
  while (!q.empty()) {
    auto [c, h] = q.front();
    q.pop();
    if (c == g) return true;
    for (int d = 0; d < 8; ++d) {
      if (headings && h != 8 && moves::heading_delta(h, d) * 45.0 > max_steer_deg + 1e-9) continue;
      if (!moves::can_move(grid, c.row, c.col, d)) continue;
      const Cell n{c.row + moves::kRow[d], c.col + moves::kCol[d]};
      const int nh = headings ? d : 0;
      auto& flag = seen[static_cast<std::size_t>(n.row * cols + n.col) * per + nh];
      if (!flag) {
        flag = 1;
        q.push({n, nh});
      }
    }
  }
  return false;
}

}  // namespace

TEST(RandomSweep, GridProfilesAreValidAndCompleteExactlyWhenReachable) {
  const long count = env_or("BEVPLAN_SWEEP_COUNT", 300);
  const long max_side = env_or("BEVPLAN_SWEEP_MAX_SIDE", 40);
  std::mt19937 rng(static_cast<unsigned>(env_or("BEVPLAN_SWEEP_SEED", 2026)));
  long successes = 0;
  for (long trial = 0; trial < count; ++trial) {
    // Mostly small maps, some up to max_side.
    const long side = (trial % 10 == 0) ? max_side : std::min<long>(max_side, 40);
    const int rows = 1 + static_cast<int>(rng() % side), cols = 1 + static_cast<int>(rng() % side);
    const double density = (rng() % 61) / 100.0;
    const double resolution = 0.05 + (rng() % 100) / 100.0;
    std::vector<std::uint8_t> cells(static_cast<std::size_t>(rows) * cols);
    for (auto& c : cells) c = (rng() % 1000) < density * 1000 ? 1 : 0;
    const Cell s{static_cast<int>(rng() % rows), static_cast<int>(rng() % cols)};
    const Cell g{static_cast<int>(rng() % rows), static_cast<int>(rng() % cols)};
    cells[s.row * cols + s.col] = 0;
    cells[g.row * cols + g.col] = 0;
    const GridView grid(cells, rows, cols, resolution);
    for (Profile profile : {Profile::AStar, Profile::Paper}) {
      PlannerConfig config;
      config.profile = profile;
      config.max_steer_diff_deg = (trial % 3 == 0) ? 90.0 : 45.0;
      const Planner planner(grid, config);
      const PlanResult r = planner.plan(s, g);
      const bool expect =
          reachable(grid, s, g, profile == Profile::Paper, config.max_steer_diff_deg);
      ASSERT_NE(r.status, Status::Timeout) << "trial " << trial;
      ASSERT_EQ(r.status == Status::Success, expect)
          << "trial " << trial << " profile " << to_string(profile);
      if (!r.ok()) {
        EXPECT_FALSE(r.message.empty());
        continue;
      }
      ++successes;
      std::vector<Cell> path;
      for (Eigen::Index i = 0; i < r.cells.rows(); ++i)
        path.push_back({r.cells(i, 0), r.cells(i, 1)});
      ASSERT_TRUE(test::valid_grid_path(grid, path)) << "trial " << trial;
      ASSERT_EQ(path.front(), s);
      ASSERT_EQ(path.back(), g);
      if (profile == Profile::Paper)
        for (std::size_t i = 2; i < path.size(); ++i)
          ASSERT_LE(moves::heading_delta(test::step_dir(path[i - 2], path[i - 1]),
                                         test::step_dir(path[i - 1], path[i])) *
                        45.0,
                    config.max_steer_diff_deg + 1e-9);
      // Deterministic: the same query gives the same answer, bit for bit.
      const PlanResult again = planner.plan(s, g);
      ASSERT_EQ(again.cost, r.cost);
      ASSERT_EQ(again.cells, r.cells);
    }
  }
  EXPECT_GT(successes, count / 5);
}
