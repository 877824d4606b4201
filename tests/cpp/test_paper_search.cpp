#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <queue>
#include <random>

#include "bevplan/search.hpp"
#include "grid_fixtures.hpp"

using namespace bevplan;
using bevplan::test::step_dir;
using bevplan::test::TextMap;
using bevplan::test::valid_grid_path;

namespace {

SearchOutcome run(const TextMap& map, Cell s, Cell g, PlannerConfig config = {},
                  double r = 0.1) {
  const GridView view = map.view(r);
  const SafetyField field(view, config.alpha, config.eps);
  PaperWorkspace ws;
  SearchLimits limits;
  limits.max_expansions = config.max_expansions;
  return paper_search(view, field, config, s, g, limits, ws);
}

/// Independent check: plain Dijkstra over (cell, heading) with the paper's rules written out
/// from the issue text, no heuristic, its own potential.
double dijkstra_cost(const TextMap& map, Cell s, Cell g, const PlannerConfig& c, double r) {
  const GridView view = map.view(r);
  const SafetyField field(view, c.alpha, c.eps);
  const int R = map.rows, C = map.cols;
  const int dr[8] = {0, 1, 1, 1, 0, -1, -1, -1};
  const int dc[8] = {1, 1, 0, -1, -1, -1, 0, 1};
  auto blocked = [&](int y, int x) { return y < 0 || x < 0 || y >= R || x >= C || map.cells[y * C + x]; };
  std::vector<double> dist(static_cast<std::size_t>(R * C * 9), std::numeric_limits<double>::infinity());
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

TEST(PaperSearch, CostIsLengthPlusPotentialOnAStraightLine) {
  const TextMap map({"....#"});
  const auto out = run(map, {0, 0}, {0, 3});
  ASSERT_EQ(out.status, Status::Success);
  // Three straight steps into cells at distance 3, 2, 1 from the obstacle.
  const double expected = 0.3 + 1 / 1.3 + 1 / 1.2 + 1 / 1.1;
  EXPECT_NEAR(out.cost, expected, 1e-6);
  EXPECT_EQ(out.path, (std::vector<Cell>{{0, 0}, {0, 1}, {0, 2}, {0, 3}}));
}

TEST(PaperSearch, OneTurnCostsTheSteeringPenalty) {
  const TextMap map({"...", "...", "..."});
  const auto out = run(map, {0, 0}, {1, 2});
  ASSERT_EQ(out.status, Status::Success);
  EXPECT_NEAR(out.cost, 0.1 + 0.1 * std::sqrt(2.0) + 0.5, 1e-12);  // no obstacle: no potential
  EXPECT_EQ(out.path.size(), 3u);
}

TEST(PaperSearch, ZeroSteeringLimitAllowsOnlyStraightLines) {
  const TextMap map({"...", "...", "..."});
  PlannerConfig config;
  config.max_steer_diff_deg = 0.0;
  EXPECT_EQ(run(map, {0, 0}, {2, 2}, config).status, Status::Success);
  const auto out = run(map, {0, 0}, {1, 2}, config);
  EXPECT_EQ(out.status, Status::NoPath);
  EXPECT_NE(out.message.find("steering"), std::string::npos);
}

TEST(PaperSearch, PruningForbidsRightAngleTurnsInACorner) {
  // An L-shaped corridor one cell wide: the only way round is a 90-degree turn at (0,2),
  // which the 45-degree limit prunes; a wider corner lets the path cut in at 45 degrees.
  const TextMap narrow({"...", "##.", "##."});
  EXPECT_EQ(run(narrow, {0, 0}, {2, 2}).status, Status::NoPath);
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

TEST(PaperSearch, MatchesIndependentDijkstraOnRandomMaps) {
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

TEST(PaperSearch, MaxExpansionsGivesTimeout) {
  const TextMap map({"..........", "..........", ".........."});
  PlannerConfig config;
  config.max_expansions = 2;
  const auto out = run(map, {0, 0}, {2, 9}, config);
  EXPECT_EQ(out.status, Status::Timeout);
  EXPECT_EQ(out.expansions, 2);
}

TEST(PaperSearch, GoalToleranceAcceptsNearbyCell) {
  const TextMap map({"..........", "..........", ".........."});
  PlannerConfig config;
  config.goal_tolerance = 0.2;
  const auto out = run(map, {1, 0}, {1, 9}, config);
  ASSERT_EQ(out.status, Status::Success);
  const Cell end = out.path.back();
  EXPECT_LE(std::hypot(end.row - 1, end.col - 9), 2.0 + 1e-9);
}
