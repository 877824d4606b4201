#pragma once
// One planner holds a map view and its safety field and answers many queries.
#include <atomic>
#include <chrono>
#include <mutex>

#include <memory>
#include <vector>

#include "bevplan/config.hpp"
#include "bevplan/footprint.hpp"
#include "bevplan/goal.hpp"
#include "bevplan/grid_view.hpp"
#include "bevplan/kinematic_search.hpp"
#include "bevplan/obstacle_heuristic.hpp"
#include "bevplan/plan_result.hpp"
#include "bevplan/safety_field.hpp"
#include "bevplan/search.hpp"

namespace bevplan {

class Planner {
 public:
  /// Validates the config, copies the grid (every query then sees the map as it was here, however
  /// the caller's buffer changes) and builds the safety field. Throws InvalidConfig or InvalidMap.
  explicit Planner(const GridView& grid, const PlannerConfig& config = {});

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

  /// The planner's own copy of the map, taken at construction.
  const GridView& grid() const noexcept { return grid_; }
  /// Stops every query of this planner running (or waiting for its turn) now: each returns
  /// Status::Cancelled within about a millisecond. Queries that start later are not affected.
  /// Safe to call from any thread, also from a signal handler's thread.
  void cancel() const noexcept;
  const PlannerConfig& config() const noexcept { return config_; }
  const SafetyField& field() const noexcept { return field_; }
  /// The footprint checker of the vehicle (built on first use for the grid profiles).
  const FootprintChecker& footprint() const;
  double field_time_s() const noexcept { return field_time_s_; }

 private:
  void check_endpoint(const Cell& cell, const char* name) const;
  Cell cell_of(const Pose& pose, const char* name) const;
  SearchLimits limits_from_now() const;
  PlanResult finish(SearchOutcome&& outcome, std::chrono::steady_clock::time_point t0) const;
  PlanResult finish(KinematicOutcome&& outcome, std::chrono::steady_clock::time_point t0) const;
  void check_pose(const Pose& pose, const char* name) const;

  std::vector<std::uint8_t> cells_;  // the snapshot, rows contiguous
  GridView grid_;                    // views cells_
  PlannerConfig config_;
  SafetyField field_;
  GridBits bits_;  // astar only: the free cells as bit lines for jump point search
  double field_time_s_ = 0.0;
  mutable std::atomic<std::uint64_t> cancel_epoch_{0};
  mutable std::mutex workspace_mutex_;
  mutable PaperWorkspace paper_workspace_;
  mutable JumpPointWorkspace jump_workspace_;
  mutable std::once_flag footprint_once_;
  mutable std::unique_ptr<FootprintChecker> footprint_;  // points into grid_ and field_
  mutable KinematicHeuristics heuristics_;  // cached per goal and start, guarded by the mutex
};

}  // namespace bevplan
