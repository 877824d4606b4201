// Plans across a small map with a wall and prints the path: the smallest complete use of the
// installed library.
#include <bevplan/bevplan.hpp>

#include <cstdio>
#include <vector>

int main() {
  const int rows = 20, cols = 30;
  std::vector<std::uint8_t> cells(rows * cols, 0);
  for (int r = 0; r < 14; ++r) cells[r * cols + 15] = 1;  // a wall with a gap at the bottom

  const bevplan::GridView grid(cells.data(), rows, cols, 0.1);
  bevplan::PlannerConfig config;  // the paper's profile and weights
  const bevplan::Planner planner(grid, config);
  const bevplan::PlanResult result = planner.plan({2, 2}, {2, 27});
  if (!result.ok()) {
    std::printf("no plan: %s (%s)\n", bevplan::to_string(result.status), result.message.c_str());
    return 1;
  }
  std::printf("status %s, %d cells, cost %.4f, %lld expansions\n", bevplan::to_string(result.status),
              static_cast<int>(result.cells.rows()), result.cost,
              static_cast<long long>(result.expansions));
  for (Eigen::Index i = 0; i < result.points.rows(); i += 5)
    std::printf("  x=%.2f m y=%.2f m\n", result.points(i, 0), result.points(i, 1));
  return 0;
}
