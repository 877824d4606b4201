// Vehicle-software style use of the installed library, no Python: plan a haul truck (the
// kinematic profile) along a road with a rock, then the paper's grid profile on the same map.
#include <bevplan/bevplan.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

int main() {
  const double r = 0.2;              // metres per cell
  const int rows = 250, cols = 500;  // 50 m x 100 m
  std::vector<std::uint8_t> cells(rows * cols, 0);
  for (int row = 0; row < rows; ++row)
    for (int col = 0; col < cols; ++col) {
      const double x = col * r, y = row * r;
      const bool off_road = y < 8.0 || y > 42.0;
      const bool rock = x > 35.0 && x < 45.0 && y < 26.0;
      cells[row * cols + col] = (off_road || rock) ? 1 : 0;
    }
  const bevplan::GridView grid(cells, rows, cols, r);  // borrows the buffer

  bevplan::PlannerConfig config;
  config.profile = bevplan::Profile::Kinematic;  // the default truck: 10.5 m x 6.5 m, R ~ 10.3 m
  const bevplan::Planner truck(grid, config);
  const bevplan::PlanResult drive = truck.plan_pose({8.0, 16.0, 0.0}, {85.0, 34.0, 0.0});
  if (!drive.ok()) {
    std::printf("kinematic: %s (%s)\n", bevplan::to_string(drive.status), drive.message.c_str());
    return 1;
  }
  int collisions = 0;
  double sharpest = 0.0;
  for (Eigen::Index i = 0; i < drive.poses.rows(); ++i) {
    collisions +=
        truck.footprint().collides({drive.poses(i, 0), drive.poses(i, 1), drive.poses(i, 2)});
    sharpest = std::max(sharpest, std::abs(drive.curvatures(i)));
  }
  std::printf(
      "kinematic: %s, %lld poses, cost %.2f, %lld expansions, footprint collisions %d, "
      "max curvature %.4f <= 1/R = %.4f\n",
      bevplan::to_string(drive.status), static_cast<long long>(drive.poses.rows()), drive.cost,
      static_cast<long long>(drive.expansions), collisions, sharpest,
      config.vehicle.max_curvature());

  config.profile = bevplan::Profile::Paper;
  const bevplan::Planner grid_planner(grid, config);
  const bevplan::PlanResult path = grid_planner.plan({80, 40}, {170, 425});
  std::printf("paper: %s, %d cells, cost %.3f\n", bevplan::to_string(path.status),
              static_cast<int>(path.cells.rows()), path.cost);
  return collisions == 0 && path.ok() ? 0 : 1;
}
