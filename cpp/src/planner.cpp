#include "bevplan/planner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bevplan/errors.hpp"
#include "grid_bits.hpp"
#include "kinematic_search.hpp"
#include "path_clearance.hpp"
#include "row_obstacles.hpp"
#include "search.hpp"

namespace bevplan {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string describe(const Cell& c) {
  return "(" + std::to_string(c.row) + ", " + std::to_string(c.col) + ")";
}

std::vector<std::uint8_t> copy_rows(const GridView& grid) {
  if (grid.data() == nullptr || grid.rows() <= 0 || grid.cols() <= 0)
    throw InvalidMap("planner needs a non-empty grid view");
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(grid.cell_count()));
  for (int row = 0; row < grid.rows(); ++row)
    std::copy_n(grid.data() + static_cast<std::ptrdiff_t>(row) * grid.row_stride(), grid.cols(),
                cells.begin() + static_cast<std::ptrdiff_t>(row) * grid.cols());
  return cells;
}

/// A query stopped by Planner::cancel() stops as if out of time; it is reported as cancelled.
PlanResult cancelled_or(PlanResult result, const SearchLimits& limits) {
  if (result.status == Status::Timeout && limits.cancelled()) {
    result.status = Status::Cancelled;
    result.message = "cancelled by Planner::cancel()";
  }
  return result;
}

/// Rows of a grid path copied between reads of the clock (a path can have millions of cells).
constexpr Eigen::Index kRowsBetweenClockReads = Eigen::Index{1} << 16;

/// The grid search's outcome as a PlanResult; past the budget (or cancelled) while a long path
/// is copied, a Timeout without it.
PlanResult grid_result(SearchOutcome&& outcome, double resolution, const SearchLimits& limits) {
  PlanResult result;
  result.status = outcome.status;
  result.message = std::move(outcome.message);
  result.cost = outcome.cost;
  result.expansions = outcome.expansions;
  const auto n = static_cast<Eigen::Index>(outcome.path.size());
  result.cells.resize(n, 2);
  result.points.resize(n, 2);
  int* cells = result.cells.data();  // row-major: row i is (2i, 2i + 1)
  double* points = result.points.data();
  for (Eigen::Index i = 0; i < n; ++i) {
    if (i % kRowsBetweenClockReads == kRowsBetweenClockReads - 1 && limits.expired()) {
      PlanResult cut;
      cut.status = Status::Timeout;
      cut.message = "max_planning_time ran out while the path of " + std::to_string(n) +
                    " cells was copied out";
      cut.expansions = outcome.expansions;
      return cut;
    }
    const Cell& c = outcome.path[static_cast<std::size_t>(i)];
    cells[2 * i] = c.row;
    cells[2 * i + 1] = c.col;
    points[2 * i] = c.col * resolution;
    points[2 * i + 1] = c.row * resolution;
  }
  return result;
}

PlanResult kinematic_result(KinematicOutcome&& outcome, double resolution,
                            const VehicleConfig& vehicle) {
  PlanResult result;
  result.status = outcome.status;
  result.message = std::move(outcome.message);
  result.cost = outcome.cost;
  result.expansions = outcome.expansions;
  result.analytic = outcome.analytic;
  const auto n = static_cast<Eigen::Index>(outcome.samples.size());
  result.poses.resize(n, 3);
  result.directions.resize(n);
  result.curvatures.resize(n);
  result.points.resize(n, 2);
  std::vector<Cell> cells;
  for (Eigen::Index i = 0; i < n; ++i) {
    const PathSample& s = outcome.samples[static_cast<std::size_t>(i)];
    result.poses.row(i) << s.pose.x, s.pose.y, s.pose.yaw;
    result.points.row(i) << s.pose.x, s.pose.y;
    result.directions(i) = s.direction;
    result.curvatures(i) = s.curvature;
    const Cell c{static_cast<int>(std::lround(s.pose.y / resolution)),
                 static_cast<int>(std::lround(s.pose.x / resolution))};
    if (cells.empty() || cells.back() != c) cells.push_back(c);
  }
  result.cells.resize(static_cast<Eigen::Index>(cells.size()), 2);
  for (std::size_t i = 0; i < cells.size(); ++i)
    result.cells.row(static_cast<Eigen::Index>(i)) << cells[i].row, cells[i].col;
  if (result.ok()) result.speed_profile = time_parameterize(outcome.samples, vehicle);
  return result;
}

}  // namespace

/// What a planner holds: its copy of the map, the field, and the searches' buffers, reused by
/// every query (calls take turns on them under the mutex).
struct Planner::State {
  std::vector<std::uint8_t> cells;  // the snapshot, rows contiguous
  GridView grid;                    // views cells
  PlannerConfig config;
  std::once_flag field_once;
  SafetyField field_;  // through field(): astar builds it only when asked
  GridBits bits;       // astar only: the free cells as bit lines for jump point search
  double field_time_s = 0.0;
  std::atomic<std::uint64_t> cancel_epoch{0};
  std::mutex workspace_mutex;
  HeadingWorkspace heading_workspace;
  JumpPointWorkspace jump_workspace;
  std::once_flag footprint_once;
  std::unique_ptr<FootprintChecker> footprint;  // points into grid and field
  KinematicHeuristics heuristics;               // cached per goal and start
  detail::KinematicBuffers kinematic_buffers;   // the trees' storage, reused

  State(const GridView& view, const PlannerConfig& cfg)
      : cells(copy_rows(view)),
        grid(cells, view.rows(), view.cols(), view.resolution()),
        config(cfg) {}

  const SafetyField& field() {
    std::call_once(field_once, [this] { field_ = SafetyField(grid, config.alpha, config.eps); });
    return field_;
  }

  const FootprintChecker& checker() {
    // The grid profiles build it only if asked. astar's checks it without the EDT shortcut:
    // the exact tests of one trajectory's poses cost less than a field astar does not need.
    std::call_once(footprint_once, [this] {
      const double margin = config.kinematic.footprint_margin;
      footprint = config.profile == Profile::AStar
                      ? std::make_unique<FootprintChecker>(grid, config.vehicle, margin)
                      : std::make_unique<FootprintChecker>(grid, field(), config.vehicle, margin);
    });
    return *footprint;
  }

  /// A query's limits: `budget` seconds from now (at 0, the first look at the clock stops it).
  SearchLimits limits_from_now(double budget) const {
    if (!(std::isfinite(budget) && budget >= 0.0))
      throw InvalidConfig("a query's max_planning_time must be finite and >= 0 seconds, got " +
                          shown(budget));
    SearchLimits limits;
    limits.max_expansions = config.max_expansions;
    // A budget beyond kUnlimitedTime is no limit: the clock's nanoseconds would overflow.
    if (budget < kUnlimitedTime)
      limits.deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(budget));
    limits.cancel = &cancel_epoch;
    limits.cancel_epoch = cancel_epoch.load();
    return limits;
  }

  void check_endpoint(const Cell& cell, const char* name) const {
    if (!grid.contains(cell))
      throw OutOfBounds(std::string(name) + " " + describe(cell) + " is outside the " +
                        std::to_string(grid.rows()) + " x " + std::to_string(grid.cols()) + " map");
    if (grid.occupied(cell))
      throw Occupied(std::string(name) + " " + describe(cell) + " is on an obstacle cell");
  }

  Cell cell_of(const Pose& pose, const char* name) const {
    if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.yaw))
      throw OutOfBounds(std::string(name) + " pose is not finite");
    if (std::abs(pose.yaw) > kMaxAbsYaw)
      throw OutOfBounds(std::string(name) + " yaw " + shown(pose.yaw) +
                        " rad is not a heading: it must be within +-" + shown(kMaxAbsYaw) +
                        " rad (wrap it first)");
    const double r = grid.resolution();
    const double row = std::round(pose.y / r), col = std::round(pose.x / r);
    if (row < 0 || col < 0 || row >= grid.rows() || col >= grid.cols())
      throw OutOfBounds(std::string(name) + " (" + shown(pose.x) + ", " + shown(pose.y) +
                        ") m is outside the " + shown(grid.cols() * r) + " x " +
                        shown(grid.rows() * r) + " m map");
    return Cell{static_cast<int>(row), static_cast<int>(col)};
  }

  /// A search that expanded every bin it reached may still have missed a path: a bin keeps
  /// only its cheapest pose, which in a narrow passage can be one that cannot go on. Unless
  /// the primitive length was set, one more pass with primitives (and so bins and the
  /// shortest run between gear changes) half as long searches what the first pruned, within
  /// what is left of the same budget. A limit that stops that pass (or leaves it nothing) is
  /// a Timeout, not a NoPath: the map may hold a path the finer pass had not reached yet.
  KinematicOutcome finer_pass(KinematicOutcome first, const Pose& start, const ResolvedGoal& goal,
                              SearchLimits limits) {
    if (config.kinematic.step_length) return first;
    const auto metres = [](double m) {
      char text[32];
      std::snprintf(text, sizeof text, "%.2f m", m);
      return std::string(text);
    };
    const double step = derive_settings(config, grid.resolution()).step;
    PlannerConfig finer = config;
    finer.kinematic.step_length = std::max(0.5 * step, 1.5 * M_SQRT2 * grid.resolution());
    if (*finer.kinematic.step_length >= step) return first;
    const std::string first_pass = "a first pass with primitives of " + metres(step) +
                                   " expanded every bin it reached (" +
                                   std::to_string(first.expansions) + " expansions)";
    if (limits.max_expansions > 0) {
      if (first.expansions >= limits.max_expansions) {
        first.status = Status::Timeout;
        first.exhausted = false;
        first.message = "max_expansions reached: " + first_pass + ", leaving none for a finer pass";
        return first;
      }
      limits.max_expansions -= first.expansions;
    }
    KinematicOutcome second = kinematic_search(grid, checker(), heuristics, kinematic_buffers,
                                               finer, start, goal, limits);
    if (second.exhausted) {
      second.message += " (so did a first pass with primitives of " + metres(step) + ")";
    } else if (second.status == Status::Timeout) {
      const bool counted = limits.max_expansions > 0 && second.expansions >= limits.max_expansions;
      second.message = std::string(counted ? "max_expansions" : "max_planning_time") +
                       " reached: " + first_pass +
                       " without reaching the goal, and a finer pass with primitives of " +
                       metres(*finer.kinematic.step_length) + " had expanded " +
                       std::to_string(second.expansions);
    }
    second.expansions += first.expansions;
    return second;
  }

  /// The grid profiles plan to a cell within config.goal_tolerance: a goal asking for more
  /// than that is refused, not silently dropped.
  void check_grid_goal(const Goal& goal) const {
    if (goal.approach_length > 0)
      throw InvalidConfig("goal.approach_length needs the kinematic profile");
    const std::pair<const std::optional<double>*, const char*> kinematic_only[] = {
        {&goal.position_tolerance, "position_tolerance"},
        {&goal.heading_tolerance_deg, "heading_tolerance_deg"},
        {&goal.longitudinal_tolerance, "longitudinal_tolerance"},
        {&goal.lateral_tolerance, "lateral_tolerance"}};
    for (const auto& [value, name] : kinematic_only)
      if (value->has_value())
        throw InvalidConfig(std::string("goal.") + name +
                            " needs the kinematic profile (the grid profiles end within "
                            "goal_tolerance cells of the goal cell)");
  }

  /// An approach longer than the map's diagonal would leave the map whatever its heading: it
  /// is refused before any work sized by its length.
  void check_approach(const Goal& goal) const {
    const double r = grid.resolution();
    const double diagonal = std::hypot(grid.rows() * r, grid.cols() * r);
    if (goal.approach_length > diagonal)
      throw InvalidConfig("goal.approach_length " + shown(goal.approach_length) +
                          " m is longer than the map's diagonal (" + shown(diagonal) + " m)");
  }

  void check_pose(const Pose& pose, const char* name) {
    check_endpoint(cell_of(pose, name), name);
    if (checker().collides(pose))
      throw Occupied(std::string(name) +
                     " pose: the vehicle footprint (grown by footprint_margin) covers an "
                     "obstacle or leaves the map");
  }
};

Planner::Planner(const GridView& grid, const PlannerConfig& config)
    : state_(std::make_unique<State>(grid, config)) {
  State& s = *state_;
  s.config.validate();
  const auto t0 = Clock::now();
  // Jump point search reads only the bit lines; the others search with the field.
  if (s.config.profile == Profile::AStar)
    s.bits = GridBits(s.grid);
  else
    s.field();
  if (s.config.profile == Profile::Kinematic) {
    s.checker();
    // Coarse blocks of about half a metre: fine enough for a truck-sized body.
    const int block = std::max(1, static_cast<int>(std::lround(0.5 / s.grid.resolution())));
    // Every point of the body, the rear axle centre included, lies at least this far inside it.
    const double inradius = s.config.vehicle.body().inradius();
    s.heuristics.to_goal = ObstacleHeuristic(
        s.grid, s.field(), block, s.config.alpha, s.config.eps, s.config.kinematic.safety_weight,
        inradius + s.config.kinematic.footprint_margin, inradius);
    s.heuristics.to_start = s.heuristics.to_goal;
  }
  s.field_time_s = seconds_since(t0);
}

Planner::~Planner() = default;

const GridView& Planner::grid() const noexcept { return state_->grid; }
const PlannerConfig& Planner::config() const noexcept { return state_->config; }
const SafetyField& Planner::field() const { return state_->field(); }
double Planner::field_time_s() const noexcept { return state_->field_time_s; }
const FootprintChecker& Planner::footprint() const { return state_->checker(); }

double Planner::min_clearance_along(const PointMatrix& points) const {
  State& s = *state_;
  const int rows = s.grid.rows(), cols = s.grid.cols();
  const double r = s.grid.resolution();
  // Points a map's size off the map would only read its edge, at a cost that grows with the
  // distance: such a polyline is not one of this map's paths.
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const double col = points(i, 0) / r, row = points(i, 1) / r;
    if (!(std::abs(col - 0.5 * cols) <= 1.5 * cols && std::abs(row - 0.5 * rows) <= 1.5 * rows))
      throw OutOfBounds(
          "point " + std::to_string(i) +
          " of the polyline is not finite or lies more than a map's size off the map");
  }
  if (s.config.profile == Profile::AStar) {
    const RowObstacles& tables = s.checker().row_obstacles();
    const auto exact = [&](int row, int col, double cap) { return tables.distance(row, col, cap); };
    return detail::min_clearance_along(points, rows, cols, r,
                                       detail::RecentDistances<decltype(exact)>(exact));
  }
  const SafetyField& field = s.field();
  const auto read = [&](int row, int col, double) {
    return static_cast<double>(field.distance_at(row, col));
  };
  return detail::min_clearance_along(points, rows, cols, r, read);
}
void Planner::cancel() const noexcept { state_->cancel_epoch.fetch_add(1); }

KinematicSettings Planner::kinematic_settings() const {
  return derive_settings(state_->config, state_->grid.resolution());
}

PlanResult Planner::plan(Cell start, Cell goal) const {
  return plan(start, goal, state_->config.max_planning_time);
}

PlanResult Planner::plan(Cell start, Cell goal, double max_planning_time) const {
  State& s = *state_;
  if (s.config.profile == Profile::Kinematic)
    throw InvalidConfig("the kinematic profile plans between poses (x, y, yaw): use plan_pose");
  s.check_endpoint(start, "start");
  s.check_endpoint(goal, "goal");
  const auto t0 = Clock::now();
  const SearchLimits limits = s.limits_from_now(max_planning_time);  // waiting counts too
  SearchOutcome outcome;
  {
    const std::lock_guard<std::mutex> lock(s.workspace_mutex);
    outcome =
        s.config.profile == Profile::AStar
            ? jump_point_search(s.grid, s.bits, start, goal, s.config.goal_tolerance, limits,
                                s.jump_workspace)
            : heading_astar(s.grid, s.field(), s.config, start, goal, limits, s.heading_workspace);
  }
  PlanResult result = grid_result(std::move(outcome), s.grid.resolution(), limits);
  result.timings = {s.field_time_s, seconds_since(t0)};
  return cancelled_or(std::move(result), limits);
}

PlanResult Planner::plan_pose(const Pose& start, const Goal& goal) const {
  return plan_pose(start, goal, state_->config.max_planning_time);
}

PlanResult Planner::plan_pose(const Pose& start, const Goal& goal, double max_planning_time) const {
  State& s = *state_;
  goal.validate();
  const Cell start_cell = s.cell_of(start, "start");
  const Cell goal_cell = s.cell_of(goal.pose, "goal");
  if (s.config.profile != Profile::Kinematic) {
    s.check_grid_goal(goal);
    return plan(start_cell, goal_cell, max_planning_time);
  }
  s.check_approach(goal);
  s.check_pose(start, "start");
  s.check_pose(goal.pose, "goal");
  const KinematicConfig& k = s.config.kinematic;
  const ResolvedGoal resolved{
      goal, goal.position_tolerance.value_or(k.goal_position_tolerance),
      goal.heading_tolerance_deg.value_or(k.goal_heading_tolerance_deg) * M_PI / 180.0};
  const auto t0 = Clock::now();
  const SearchLimits limits = s.limits_from_now(max_planning_time);
  KinematicOutcome outcome;
  {
    const std::lock_guard<std::mutex> lock(s.workspace_mutex);
    outcome = kinematic_search(s.grid, s.checker(), s.heuristics, s.kinematic_buffers, s.config,
                               start, resolved, limits);
    if (outcome.exhausted) outcome = s.finer_pass(std::move(outcome), start, resolved, limits);
  }
  PlanResult result = kinematic_result(std::move(outcome), s.grid.resolution(), s.config.vehicle);
  result.timings = {s.field_time_s, seconds_since(t0)};
  return cancelled_or(std::move(result), limits);
}

}  // namespace bevplan
