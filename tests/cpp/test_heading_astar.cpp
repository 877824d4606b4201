#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <queue>
#include <random>

#include "grid_fixtures.hpp"
#include "search.hpp"

using namespace bevplan;
using bevplan::test::step_dir;
using bevplan::test::TextMap;
using bevplan::test::valid_grid_path;

namespace {

SearchOutcome run(const TextMap& map, Cell s, Cell g, PlannerConfig config = {}, double r = 0.1) {
  const GridView view = map.view(r);
  const SafetyField field(view, config.alpha, config.eps);
  HeadingWorkspace ws;
  SearchLimits limits;
  limits.max_expansions = config.max_expansions;
  return heading_astar(view, field, config, s, g, limits, ws);
}

/// Independent check: plain Dijkstra over (cell, heading) with the paper's rules written out
/// from the issue text, no heuristic, its own potential.
double dijkstra_cost(const TextMap& map, Cell s, Cell g, const PlannerConfig& c, double r) {
  const GridView view = map.view(r);
  const SafetyField field(view, c.alpha, c.eps);
  const int R = map.rows, C = map.cols;
  const int dr[8] = {0, 1, 1, 1, 0, -1, -1, -1};
  const int dc[8] = {1, 1, 0, -1, -1, -1, 0, 1};
  auto blocked = [&](int y, int x) {
    return y < 0 || x < 0 || y >= R || x >= C || map.cells[y * C + x];
  };
  std::vector<double> dist(static_cast<std::size_t>(R * C * 9),
                           std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
  const int start_state = (s.row * C + s.col) * 9 + 8;  // heading 8 = none
  dist[start_state] = 0;
  pq.push({0.0, start_state});
  while (!pq.empty()) {
    auto [d, st] = pq.top();
    pq.pop();
    if (d > dist[st]) continue;
    const int cell = st / 9, h = st % 9, y = cell / C, x = cell % C;
    if (y == g.row && x == g.col) return d;
    for (int k = 0; k < 8; ++k) {
      int delta = 0;
      if (h != 8) delta = std::min(std::abs(h - k), 8 - std::abs(h - k));
      if (delta * 45.0 > c.max_steer_diff_deg + 1e-9) continue;
      const int ny = y + dr[k], nx = x + dc[k];
      if (blocked(ny, nx)) continue;
      if (dr[k] != 0 && dc[k] != 0 && (blocked(y + dr[k], x) || blocked(y, x + dc[k]))) continue;
      const double len = (dr[k] != 0 && dc[k] != 0) ? std::sqrt(2.0) * r : r;
      const double dd = field.distance_at(ny, nx);
      const double pot = std::isinf(dd) ? 0.0 : c.alpha / (dd * r + c.eps);
      const double nd = d + len + c.steer_weight * delta + pot;
      const int ns = (ny * C + nx) * 9 + k;
      if (nd < dist[ns]) {
        dist[ns] = nd;
        pq.push({nd, ns});
      }
    }
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace

TEST(HeadingAStar, CostIsLengthPlusPotentialOnAStraightLine) {
  const TextMap map({"....#"});
  const auto out = run(map, {0, 0}, {0, 3});
  ASSERT_EQ(out.status, Status::Success);
  // Three straight steps into cells at distance 3, 2, 1 from the obstacle.
  const double expected = 0.3 + 1 / 1.3 + 1 / 1.2 + 1 / 1.1;
  EXPECT_NEAR(out.cost, expected, 1e-6);
  EXPECT_EQ(out.path, (std::vector<Cell>{{0, 0}, {0, 1}, {0, 2}, {0, 3}}));
}

TEST(HeadingAStar, OneTurnCostsTheSteeringPenalty) {
  const TextMap map({"...", "...", "..."});
  const auto out = run(map, {0, 0}, {1, 2});
  ASSERT_EQ(out.status, Status::Success);
  EXPECT_NEAR(out.cost, 0.1 + 0.1 * std::sqrt(2.0) + 0.5, 1e-12);  // no obstacle: no potential
  EXPECT_EQ(out.path.size(), 3u);
}

TEST(HeadingAStar, ZeroSteeringLimitAllowsOnlyStraightLines) {
  const TextMap map({"...", "...", "..."});
  PlannerConfig config;
  config.max_steer_diff_deg = 0.0;
  EXPECT_EQ(run(map, {0, 0}, {2, 2}, config).status, Status::Success);
  const auto out = run(map, {0, 0}, {1, 2}, config);
  EXPECT_EQ(out.status, Status::NoPath);
  EXPECT_EQ(out.message,
            "goal is not reachable from start under the steering limit of 0 degrees per step "
            "(headings change in steps of 45 degrees, so a limit below 45 allows no turn)");
  config.max_steer_diff_deg = 45.0;  // one turn of 45 degrees may now come at each step
  EXPECT_EQ(run(map, {0, 0}, {1, 2}, config).status, Status::Success);
}

TEST(HeadingAStar, PruningForbidsRightAngleTurnsInACorner) {
  // An L-shaped corridor one cell wide: the only way round is a 90-degree turn at (0,2),
  // which the 45-degree limit prunes; a wider corner lets the path cut in at 45 degrees.
  const TextMap narrow({"...", "##.", "##."});
  const auto pruned = run(narrow, {0, 0}, {2, 2});
  EXPECT_EQ(pruned.status, Status::NoPath);
  EXPECT_EQ(pruned.message,  // a limit that allows turns: no word about steps of 45 degrees
            "goal is not reachable from start under the steering limit of 45 degrees per step");
  const TextMap wide({"....", "....", "##..", "##.."});
  const auto out = run(wide, {0, 0}, {3, 3});
  ASSERT_EQ(out.status, Status::Success);
  EXPECT_TRUE(valid_grid_path(wide.view(), out.path));
  for (std::size_t i = 2; i < out.path.size(); ++i) {
    const int a = step_dir(out.path[i - 2], out.path[i - 1]);
    const int b = step_dir(out.path[i - 1], out.path[i]);
    EXPECT_LE(moves::heading_delta(a, b), 1) << "step " << i;
  }
}

TEST(HeadingAStar, MatchesIndependentDijkstraOnRandomMaps) {
  std::mt19937 rng(1234);
  int solved = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const int rows = 4 + static_cast<int>(rng() % 10), cols = 4 + static_cast<int>(rng() % 10);
    std::vector<std::string> lines(rows, std::string(cols, '.'));
    const double density = (rng() % 35) / 100.0;
    for (auto& line : lines)
      for (auto& ch : line) ch = (rng() % 1000) < density * 1000 ? '#' : '.';
    lines[0][0] = '.';
    lines[rows - 1][cols - 1] = '.';
    const TextMap map(lines);
    PlannerConfig config;
    config.alpha = 0.5 + (rng() % 20) / 10.0;
    config.steer_weight = (rng() % 10) / 10.0;
    config.max_steer_diff_deg = (trial % 3 == 0) ? 90.0 : 45.0;
    const double r = (trial % 2 == 0) ? 0.1 : 0.25;
    const auto out = run(map, {0, 0}, {rows - 1, cols - 1}, config, r);
    const double expected = dijkstra_cost(map, {0, 0}, {rows - 1, cols - 1}, config, r);
    if (std::isinf(expected)) {
      EXPECT_EQ(out.status, Status::NoPath) << "trial " << trial;
      continue;
    }
    ASSERT_EQ(out.status, Status::Success) << "trial " << trial;
    // The planner keeps the potential in float32, as OpenCV's EDT is.
    EXPECT_NEAR(out.cost, expected, 1e-6 * expected) << "trial " << trial;
    EXPECT_TRUE(valid_grid_path(map.view(r), out.path)) << "trial " << trial;
    ++solved;
  }
  EXPECT_GT(solved, 60);
}

TEST(HeadingAStar, MaxExpansionsGivesTimeout) {
  const TextMap map({"..........", "..........", ".........."});
  PlannerConfig config;
  config.max_expansions = 2;
  const auto out = run(map, {0, 0}, {2, 9}, config);
  EXPECT_EQ(out.status, Status::Timeout);
  EXPECT_EQ(out.expansions, 2);
}

TEST(HeadingAStar, GoalToleranceAcceptsNearbyCell) {
  const TextMap map({"..........", "..........", ".........."});
  PlannerConfig config;
  config.goal_tolerance = 0.2;
  const auto out = run(map, {1, 0}, {1, 9}, config);
  ASSERT_EQ(out.status, Status::Success);
  const Cell end = out.path.back();
  EXPECT_LE(std::hypot(end.row - 1, end.col - 9), 2.0 + 1e-9);
}

// --- Two threads: on maps of 2^20 cells or more the relaxed search starts on a helper thread.

namespace {

/// A winding road, 81 cells wide, across a 1024 x 1024 map (2^20 cells, the threshold). With
/// `spur`, a dead end also leaves the start straight towards the goal: it draws in a search
/// that knows only the distance to the goal, not one that knows the road.
struct BigRoad {
  static constexpr int kSide = 1024;
  std::vector<std::uint8_t> cells = std::vector<std::uint8_t>(kSide * kSide, 1);
  explicit BigRoad(bool spur = false) {
    for (int col = 0; col < kSide; ++col) {
      const int centre = kSide / 2 + static_cast<int>(300.0 * std::sin(col / 130.0));
      for (int row = centre - 40; row <= centre + 40; ++row) cells[row * kSide + col] = 0;
    }
    if (spur)
      for (int row = kSide / 2 - 7; row <= kSide / 2 + 7; ++row)
        for (int col = 0; col < 400; ++col) cells[row * kSide + col] = 0;
  }
  GridView view() const { return GridView(cells, kSide, kSide, 0.1); }
  static Cell at(int col) {
    return {kSide / 2 + static_cast<int>(300.0 * std::sin(col / 130.0)), col};
  }
};

SearchOutcome run_big(const BigRoad& road, HeadingWorkspace& ws, Cell s, Cell g, int threads,
                      SearchLimits limits = {}, double tolerance = 0.0) {
  const GridView view = road.view();
  const SafetyField field(view, 1.0, 1.0);
  PlannerConfig config;
  config.search_threads = threads;
  config.goal_tolerance = tolerance;
  return heading_astar(view, field, config, s, g, limits, ws);
}

struct OneAndTwo {
  SearchOutcome one, two;
};

/// The same query on one thread and on two: both must succeed, with the same cost.
OneAndTwo on_one_and_two_threads(const BigRoad& road, Cell s, Cell g, double tolerance = 0.0) {
  HeadingWorkspace ws;
  OneAndTwo r{run_big(road, ws, s, g, 1, {}, tolerance), run_big(road, ws, s, g, 2, {}, tolerance)};
  EXPECT_EQ(r.one.status, Status::Success);
  EXPECT_EQ(r.two.status, Status::Success);
  EXPECT_NEAR(r.two.cost, r.one.cost, 1e-6 * r.one.cost);
  return r;
}

}  // namespace

TEST(HeadingAStarTwoThreads, SameCostAsOneThreadAndRepeatable) {
  const BigRoad road;
  HeadingWorkspace ws;  // reused by every run, as a planner reuses it
  const Cell s = BigRoad::at(2), g = BigRoad::at(1020);
  const SearchOutcome one = run_big(road, ws, s, g, 1);
  const SearchOutcome two = run_big(road, ws, s, g, 2);
  const SearchOutcome again = run_big(road, ws, s, g, 2);
  ASSERT_EQ(one.status, Status::Success);
  ASSERT_EQ(two.status, Status::Success);
  EXPECT_NEAR(two.cost, one.cost, 1e-6 * one.cost);
  EXPECT_TRUE(valid_grid_path(road.view(), two.path));
  // The switch comes at the same point every time: the same expansions, the same path.
  EXPECT_EQ(again.expansions, two.expansions);
  EXPECT_EQ(again.path.size(), two.path.size());
  for (std::size_t i = 0; i < two.path.size() && i < again.path.size(); ++i)
    ASSERT_TRUE(again.path[i] == two.path[i]) << "cell " << i;
}

TEST(HeadingAStarTwoThreads, TheFirstPhaseRunsWithoutTheRelaxedCostToGo) {
  // On the road with a dead end towards the goal, the first phase (distance to the goal only)
  // explores the dead end, which the relaxed cost-to-go rules out: more expansions than one
  // thread, for the same cost. Were the helper not started, the counts would be equal.
  const OneAndTwo r = on_one_and_two_threads(BigRoad(true), BigRoad::at(2), BigRoad::at(1020));
  EXPECT_GT(r.two.expansions, r.one.expansions);
}

TEST(HeadingAStarTwoThreads, SameCostWithAGoalTolerance) {
  on_one_and_two_threads(BigRoad(), BigRoad::at(5), BigRoad::at(900), 1.0);
}

TEST(HeadingAStarTwoThreads, AGoalReachedBeforeTheHelperIsDoneIsStillTheBest) {
  const OneAndTwo r = on_one_and_two_threads(BigRoad(), BigRoad::at(500), BigRoad::at(520));
  EXPECT_LT(r.two.expansions, 16384);  // within the first round: the helper was still running
}

TEST(HeadingAStarTwoThreads, BudgetsStopTheFirstPhase) {
  const BigRoad road;
  HeadingWorkspace ws;
  const Cell s = BigRoad::at(2), g = BigRoad::at(1020);
  SearchLimits few;
  few.max_expansions = 5000;
  const SearchOutcome counted = run_big(road, ws, s, g, 2, few);
  EXPECT_EQ(counted.status, Status::Timeout);
  EXPECT_EQ(counted.expansions, 5000);
  SearchLimits now;
  now.deadline = std::chrono::steady_clock::now();
  const SearchOutcome timed = run_big(road, ws, s, g, 2, now);
  EXPECT_EQ(timed.status, Status::Timeout);
  // The workspace is still good after searches that stopped with the helper running.
  EXPECT_EQ(run_big(road, ws, s, g, 2).status, Status::Success);
}

TEST(HeadingAStarTwoThreads, AnUnreachableGoalIsNoPath) {
  BigRoad road;
  // Wall the road off across its whole width at column 600.
  for (int row = 0; row < BigRoad::kSide; ++row) road.cells[row * BigRoad::kSide + 600] = 1;
  HeadingWorkspace ws;
  const std::string disconnected =
      "goal is not reachable from start: no path of free cells joins them (8-connected moves "
      "that do not cut corners)";
  for (const int threads : {1, 2}) {
    const SearchOutcome r = run_big(road, ws, BigRoad::at(2), BigRoad::at(1020), threads);
    EXPECT_EQ(r.status, Status::NoPath) << threads;
    EXPECT_EQ(r.message, disconnected) << threads;
  }
  // Walled in near the start: the search runs dry in its first round, while the helper is still
  // busy on the far side, and a flood fill from the start tells why.
  BigRoad pocket;
  const Cell s = BigRoad::at(300);
  for (int row = s.row - 60; row <= s.row + 60; ++row) {  // across the road's 81 rows
    pocket.cells[row * BigRoad::kSide + s.col - 3] = 1;
    pocket.cells[row * BigRoad::kSide + s.col + 3] = 1;
  }
  const SearchOutcome walled = run_big(pocket, ws, s, BigRoad::at(1020), 2);
  EXPECT_EQ(walled.status, Status::NoPath);
  EXPECT_LT(walled.expansions, 16384);  // within the first round: the flood fill's case
  EXPECT_EQ(walled.message, disconnected);
  // Reachable but for the steering limit: the steering is named.
  PlannerConfig straight;
  straight.search_threads = 2;
  straight.max_steer_diff_deg = 0.0;
  const BigRoad open_road;
  const GridView view = open_road.view();
  const SafetyField field(view, 1.0, 1.0);
  const SearchOutcome bent =
      heading_astar(view, field, straight, BigRoad::at(2), BigRoad::at(1020), {}, ws);
  EXPECT_EQ(bent.status, Status::NoPath);
  EXPECT_NE(bent.message.find("under the steering limit of 0 degrees"), std::string::npos)
      << bent.message;
}

TEST(HeadingAStarTwoThreads, RunsAheadOfTheHelperOnlySoFar) {
  // An open map cut in two by a wall: the helper's relaxed search floods the goal's half before
  // it can tell that the start is cut off, while the forward search, with nothing to guide it,
  // fills the start's half. It stops running ahead at half an expansion a cell and waits.
  constexpr int kSide = BigRoad::kSide;
  std::vector<std::uint8_t> cells(kSide * kSide, 0);
  for (int row = 0; row < kSide; ++row) cells[row * kSide + kSide / 2] = 1;
  const GridView view(cells, kSide, kSide, 0.1);
  const SafetyField field(view, 1.0, 1.0);
  PlannerConfig config;
  config.search_threads = 2;
  HeadingWorkspace ws;
  const Cell s{kSide / 2, 10}, g{kSide / 2, kSide - 10};
  const SearchOutcome r = heading_astar(view, field, config, s, g, {}, ws);
  EXPECT_EQ(r.status, Status::NoPath);
  EXPECT_LE(r.expansions, kSide * kSide / 2 + 16384);  // to the end of the round that passed it
}

TEST(HeadingAStar, NoPathSaysWhetherTheMapOrTheSteeringLimitIsWhy) {
  // A wall across the room: no path of free cells; the 45-degree limit in a one-cell corner.
  const TextMap split({"..#..", "..#..", "..#.."});
  const auto apart = run(split, {0, 0}, {2, 4});
  EXPECT_EQ(apart.status, Status::NoPath);
  EXPECT_EQ(apart.message,
            "goal is not reachable from start: no path of free cells joins them (8-connected "
            "moves that do not cut corners)");
}

TEST(HeadingWorkspace, RecordsAreCacheLineAligned) {
  // calloc gives 16-byte alignment; the table aligns its records to their own (64 bytes), so a
  // record is one cache line and not two.
  for (std::size_t cells : {1u, 100u, 1u << 20}) {
    HeadingWorkspace ws;
    ws.begin(cells);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(&ws[0]) % alignof(HeadingNode), 0u) << cells;
    EXPECT_EQ(ws.touch_forward(cells - 1).stamp, ws.query());  // the last record is inside
  }
}
