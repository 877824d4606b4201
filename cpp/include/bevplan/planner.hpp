#pragma once
// One planner holds a snapshot of a map and its safety field and answers many queries.
#include <memory>

#include "bevplan/config.hpp"
#include "bevplan/footprint.hpp"
#include "bevplan/goal.hpp"
#include "bevplan/grid_view.hpp"
#include "bevplan/plan_result.hpp"
#include "bevplan/safety_field.hpp"

namespace bevplan {

class Planner {
 public:
  /// Validates the config, copies the grid (every query then sees the map as it was here, however
  /// the caller's buffer changes) and builds what its profile searches with: the safety field
  /// (paper, kinematic), the bit lines of the free cells (astar). Throws InvalidConfig or
  /// InvalidMap.
  explicit Planner(const GridView& grid, const PlannerConfig& config = {});
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  /// Plans from `start` to `goal` (row, col). Throws OutOfBounds or Occupied for a bad start or
  /// goal; every other outcome is a Status. Safe to call from several threads: calls on one
  /// planner take turns on its buffers, separate planners run in parallel.
  PlanResult plan(Cell start, Cell goal) const;  // astar and paper
  /// Plans between poses in the grid frame (metres, x = col * r, y = row * r). The kinematic
  /// profile needs poses and honours the goal's tolerances and approach; the grid profiles use
  /// the cells containing the positions (and refuse an approach). Throws OutOfBounds for a pose
  /// outside the map, Occupied for a cell on an obstacle or (kinematic) a footprint that
  /// collides, InvalidConfig for a bad goal setting.
  PlanResult plan_pose(const Pose& start, const Goal& goal) const;
  /// The same to a goal pose with the configured tolerances.
  PlanResult plan_pose(const Pose& start, const Pose& goal) const {
    return plan_pose(start, Goal(goal));
  }
  /// plan and plan_pose within this query's own budget instead of config().max_planning_time:
  /// seconds >= 0 (0: the search stops at its first look at the clock; kUnlimitedTime or more:
  /// no limit), what is left of a control cycle for instance. Throws InvalidConfig for a
  /// negative or non-finite budget.
  PlanResult plan(Cell start, Cell goal, double max_planning_time) const;
  PlanResult plan_pose(const Pose& start, const Goal& goal, double max_planning_time) const;
  /// Stops every query of this planner running (or waiting for its turn) now: each returns
  /// Status::Cancelled within about a millisecond. Queries that start later are not affected.
  /// Safe to call from any thread.
  void cancel() const noexcept;

  /// The planner's own copy of the map, taken at construction.
  const GridView& grid() const noexcept;
  const PlannerConfig& config() const noexcept;
  /// The safety field (built on first use for astar, which does not search with it).
  const SafetyField& field() const;
  /// The footprint checker of the vehicle (built on first use for the grid profiles).
  const FootprintChecker& footprint() const;
  /// The smallest distance (m) to an obstacle along the polyline through `points` (x, y in
  /// metres): the EDT interpolated bilinearly between cell centres, at the vertices and at most
  /// half a cell apart between them; +inf on a map without obstacles. astar reads the exact
  /// distances from the footprint's row tables instead of building the field. Throws
  /// InvalidInput for a point that is not finite or lies more than a map's size off the map.
  double min_clearance_along(const PointMatrix& points) const;
  /// The settings the kinematic search runs with (the unset ones derived from the vehicle).
  KinematicSettings kinematic_settings() const;
  /// Seconds the constructor spent on the map (field, tables, heuristic set-up).
  double field_time_s() const noexcept;

 private:
  struct State;  // the map, its field and the searches' reusable buffers (planner.cpp)
  std::unique_ptr<State> state_;
};

}  // namespace bevplan
