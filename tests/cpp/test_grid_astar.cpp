#include <gtest/gtest.h>

#include <cmath>

#include "grid_astar.hpp"
#include "grid_fixtures.hpp"

using namespace bevplan;
using bevplan::test::TextMap;
using bevplan::test::valid_grid_path;

namespace {
SearchOutcome run(const TextMap& map, Cell s, Cell g, double r = 0.1, std::int64_t max_exp = 0) {
  GridWorkspace ws;
  SearchLimits limits;
  limits.max_expansions = max_exp;
  return grid_astar(map.view(r), s, g, 0.0, limits, ws);
}
}  // namespace

TEST(GridAStar, DiagonalOnEmptyMap) {
  const TextMap map({".....", ".....", ".....", ".....", "....."});
  const auto out = run(map, {0, 0}, {4, 4});
  ASSERT_EQ(out.status, Status::Success);
  EXPECT_NEAR(out.cost, 4 * std::sqrt(2.0) * 0.1, 1e-12);
  ASSERT_EQ(out.path.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(out.path[i], (Cell{i, i}));
  // Octile heuristic is exact on an empty map: only the diagonal is expanded.
  EXPECT_EQ(out.expansions, 4);
}

TEST(GridAStar, NeverCutsACorner) {
  const TextMap blocked({".#", "#."});
  EXPECT_EQ(run(blocked, {0, 0}, {1, 1}).status, Status::NoPath);
  const TextMap one({".#", ".."});
  const auto out = run(one, {0, 0}, {1, 1});
  ASSERT_EQ(out.status, Status::Success);
  EXPECT_NEAR(out.cost, 0.2, 1e-12);
  EXPECT_EQ(out.path, (std::vector<Cell>{{0, 0}, {1, 0}, {1, 1}}));
}

TEST(GridAStar, AroundAWallThroughTheGap) {
  const TextMap map({"......", "####..", "......"});
  const auto out = run(map, {0, 0}, {2, 0}, 1.0);
  ASSERT_EQ(out.status, Status::Success);
  // The diagonals past the wall's end would cut its corner, so: 4 east, 2 south, 4 west.
  EXPECT_NEAR(out.cost, 10.0, 1e-12);
  EXPECT_TRUE(valid_grid_path(map.view(1.0), out.path));
  EXPECT_EQ(out.path.front(), (Cell{0, 0}));
  EXPECT_EQ(out.path.back(), (Cell{2, 0}));
}

TEST(GridAStar, EnclosedGoalIsNoPath) {
  const TextMap map({".....", "..###", "..#.#", "..###"});
  const auto out = run(map, {0, 0}, {2, 3});
  EXPECT_EQ(out.status, Status::NoPath);
  EXPECT_FALSE(out.message.empty());
  // Every free cell outside the box is expanded once: 20 cells - 8 walls - 1 goal.
  EXPECT_EQ(out.expansions, 11);
}

TEST(GridAStar, MaxExpansionsGivesTimeout) {
  const TextMap map({"..........", "..........", ".........."});
  const auto out = run(map, {0, 0}, {2, 9}, 0.1, 3);
  EXPECT_EQ(out.status, Status::Timeout);
  EXPECT_EQ(out.expansions, 3);
  EXPECT_NE(out.message.find("max_expansions"), std::string::npos);
}

TEST(GridAStar, StartEqualsGoal) {
  const TextMap map({"..", ".."});
  const auto out = run(map, {1, 1}, {1, 1});
  ASSERT_EQ(out.status, Status::Success);
  EXPECT_EQ(out.cost, 0.0);
  EXPECT_EQ(out.path, (std::vector<Cell>{{1, 1}}));
}

TEST(GridAStar, GoalToleranceStopsEarly) {
  const TextMap map({"..........", "..........", ".........."});
  GridWorkspace ws;
  const auto out = grid_astar(map.view(0.1), {1, 0}, {1, 9}, 0.3, {}, ws);
  ASSERT_EQ(out.status, Status::Success);
  EXPECT_EQ(out.path.back(), (Cell{1, 6}));
  EXPECT_NEAR(out.cost, 0.6, 1e-12);
}

TEST(GridAStar, WorkspaceStaysCorrectWhenItsQueryCounterWraps) {
  // Records are stamped with a 16-bit query number. A first query touches every cell, trivial
  // ones that touch only the centre follow, then the first query again. After 65,534 or 65,535
  // trivial queries the last one would carry the first one's stamp, had the counter wrapped
  // without a fresh table (skipping 0, or not): it would read the first query's closed records
  // as its own and answer NoPath or a wrong path.
  const TextMap map({"...", "...", "..."});
  for (int trivial : {65534, 65535}) {
    GridWorkspace ws;
    const auto first = grid_astar(map.view(), {0, 0}, {2, 2}, 0.0, {}, ws);
    ASSERT_EQ(first.status, Status::Success);
    for (int i = 0; i < trivial; ++i) grid_astar(map.view(), {1, 1}, {1, 1}, 0.0, {}, ws);
    const auto last = grid_astar(map.view(), {0, 0}, {2, 2}, 0.0, {}, ws);
    ASSERT_EQ(last.status, Status::Success) << trivial;
    EXPECT_EQ(last.cost, first.cost) << trivial;
    EXPECT_EQ(last.path, first.path) << trivial;
  }
}
