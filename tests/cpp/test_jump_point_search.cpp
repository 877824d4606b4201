// Jump point search against the plain A* it replaces: the same optimal length on every map,
// a valid path, and far fewer expansions on open ground.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "grid_astar.hpp"
#include "grid_fixtures.hpp"

using namespace bevplan;
using bevplan::test::TextMap;
using bevplan::test::valid_grid_path;

namespace {

SearchOutcome jps(const GridView& grid, Cell s, Cell g, double tolerance = 0.0,
                  std::int64_t max_exp = 0) {
  JumpPointWorkspace ws;
  SearchLimits limits;
  limits.max_expansions = max_exp;
  return jump_point_search(grid, GridBits(grid), s, g, tolerance, limits, ws);
}

double path_length(const std::vector<Cell>& path, double r) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i)
    length += (path[i].row != path[i - 1].row && path[i].col != path[i - 1].col) ? M_SQRT2 * r : r;
  return length;
}

}  // namespace

TEST(JumpPointSearch, OpenMapIsOneDiagonalAndOneStraightRun) {
  const TextMap map({"..........", "..........", "..........", "..........", ".........."});
  const auto out = jps(map.view(1.0), {0, 0}, {4, 9});
  ASSERT_EQ(out.status, Status::Success);
  EXPECT_NEAR(out.cost, 4 * M_SQRT2 + 5, 1e-12);
  ASSERT_TRUE(valid_grid_path(map.view(1.0), out.path));
  EXPECT_EQ(out.path.size(), 10u);
  // Diagonal first (the canonical order): (0,0) .. (4,4), then east to (4,9).
  EXPECT_EQ(out.path[4], (Cell{4, 4}));
  // The start, then the diagonal cell (4,4) whose east scan sees the goal: two expansions.
  EXPECT_EQ(out.expansions, 2);
}

TEST(JumpPointSearch, TurnsAtTheForcedNeighbourPastAWall) {
  // Heading east along row 0 the wall ends at column 4: (1,4) is free, (1,3) behind it is
  // blocked, so (0,4) is a jump point and the path turns down there.
  const TextMap map({"........", "####....", "........"});
  const auto out = jps(map.view(1.0), {0, 0}, {2, 0});
  ASSERT_EQ(out.status, Status::Success);
  EXPECT_NEAR(out.cost, 10.0, 1e-12);  // 4 east, 2 south, 4 west: the diagonals would cut corners
  EXPECT_TRUE(valid_grid_path(map.view(1.0), out.path));
  EXPECT_EQ(
      out.path,
      (std::vector<Cell>{
          {0, 0}, {0, 1}, {0, 2}, {0, 3}, {0, 4}, {1, 4}, {2, 4}, {2, 3}, {2, 2}, {2, 1}, {2, 0}}));
  // The start, (0,4), and (2,4) (forced going south: (2,3) free, (1,3) blocked), whose west
  // scan holds the goal.
  EXPECT_EQ(out.expansions, 3);
}

TEST(JumpPointSearch, NeverCutsACornerAndReportsNoPath) {
  const TextMap blocked({".#", "#."});
  EXPECT_EQ(jps(blocked.view(), {0, 0}, {1, 1}).status, Status::NoPath);
  const TextMap box({".....", "..###", "..#.#", "..###"});
  const auto out = jps(box.view(), {0, 0}, {2, 3});
  EXPECT_EQ(out.status, Status::NoPath);
  EXPECT_FALSE(out.message.empty());
}

TEST(JumpPointSearch, StartEqualsGoalAndTolerance) {
  const TextMap map({"..........", "..........", ".........."});
  const auto same = jps(map.view(), {1, 1}, {1, 1});
  ASSERT_EQ(same.status, Status::Success);
  EXPECT_EQ(same.path, (std::vector<Cell>{{1, 1}}));
  // 0.3 m of tolerance at 0.1 m: the first goal cell east of (1,0) along the row is (1,6).
  const auto near = jps(map.view(0.1), {1, 0}, {1, 9}, 0.3);
  ASSERT_EQ(near.status, Status::Success);
  EXPECT_EQ(near.path.back(), (Cell{1, 6}));
  EXPECT_NEAR(near.cost, 0.6, 1e-12);
}

TEST(JumpPointSearch, MaxExpansionsGivesTimeout) {
  const TextMap map({"..#.......", "..#..#....", ".....#...."});
  const auto out = jps(map.view(), {0, 0}, {0, 9}, 0.0, 2);
  EXPECT_EQ(out.status, Status::Timeout);
  EXPECT_EQ(out.expansions, 2);
  EXPECT_NE(out.message.find("max_expansions"), std::string::npos);
}

TEST(JumpPointSearch, DeadlineStopsALongScan) {
  // An open 4000 x 4000 map and a walled-off goal: the start's diagonal scan alone reads 32
  // million cells (milliseconds even 64 at a time), and must stop at the deadline inside that
  // first expansion. Without the check inside the scan, the expansion would finish, no jump
  // point would be found on the open map, and the search would answer NoPath instead; with it,
  // the search stops during expansion 1 (or at expansion 0, if the clock has already passed).
  const int n = 4000;
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(n) * n, 0);
  for (int i = n - 3; i < n; ++i) cells[static_cast<std::size_t>(n - 3) * n + i] = 1;
  for (int i = n - 3; i < n; ++i) cells[static_cast<std::size_t>(i) * n + n - 3] = 1;
  const GridView grid(cells, n, n, 0.1);
  JumpPointWorkspace ws;
  const GridBits bits(grid);
  jump_point_search(grid, bits, {0, 0}, {0, 0}, 0.0, {}, ws);  // allocate the buffers off the clock
  SearchLimits limits;
  limits.deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(1);
  const auto out = jump_point_search(grid, bits, {0, 0}, {n - 1, n - 1}, 0.0, limits, ws);
  EXPECT_EQ(out.status, Status::Timeout);
  EXPECT_LE(out.expansions, 1);
  EXPECT_NE(out.message.find("max_planning_time"), std::string::npos);
}

TEST(JumpPointSearch, SameOptimalLengthAsPlainAStarOnRandomMaps) {
  const char* env = std::getenv("BEVPLAN_SWEEP_COUNT");
  const long count = env ? std::strtol(env, nullptr, 10) * 4 : 2000;
  std::mt19937 rng(7);
  JumpPointWorkspace jps_ws;
  GridWorkspace astar_ws;  // reused across queries, as in a planner
  long solved = 0;
  std::int64_t jps_expansions = 0, astar_expansions = 0;
  for (long trial = 0; trial < count; ++trial) {
    const int rows = 1 + static_cast<int>(rng() % 48), cols = 1 + static_cast<int>(rng() % 48);
    const int density = static_cast<int>(rng() % 45);
    std::vector<std::uint8_t> cells(static_cast<std::size_t>(rows) * cols);
    for (auto& c : cells) c = static_cast<int>(rng() % 100) < density ? 1 : 0;
    const Cell s{static_cast<int>(rng() % rows), static_cast<int>(rng() % cols)};
    const Cell g{static_cast<int>(rng() % rows), static_cast<int>(rng() % cols)};
    cells[s.row * cols + s.col] = 0;
    cells[g.row * cols + g.col] = 0;
    const double r = 0.05 + (rng() % 100) / 100.0;
    const double tolerance = (trial % 4 == 0) ? (rng() % 40) / 10.0 * r : 0.0;
    const GridView grid(cells, rows, cols, r);
    const auto a = grid_astar(grid, s, g, tolerance, {}, astar_ws);
    const auto j = jump_point_search(grid, GridBits(grid), s, g, tolerance, {}, jps_ws);
    ASSERT_EQ(a.status, j.status) << "trial " << trial;
    if (a.status != Status::Success) continue;
    ++solved;
    ASSERT_NEAR(j.cost, a.cost, 1e-6 * (1 + a.cost)) << "trial " << trial;
    ASSERT_TRUE(valid_grid_path(grid, j.path)) << "trial " << trial;
    ASSERT_EQ(j.path.front(), s);
    const double dr = j.path.back().row - g.row, dc = j.path.back().col - g.col;
    ASSERT_LE(std::hypot(dr, dc) * r, tolerance + 1e-9) << "trial " << trial;
    ASSERT_NEAR(path_length(j.path, r), j.cost, 1e-9 * (1 + j.cost));
    jps_expansions += j.expansions;
    astar_expansions += a.expansions;
  }
  EXPECT_GT(solved, count / 3);
  EXPECT_LT(jps_expansions, astar_expansions / 2);
}
