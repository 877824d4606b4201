#pragma once
// One planner holds a map view and its safety field and answers many queries.
#include <mutex>

#include "bevplan/config.hpp"
#include "bevplan/grid_view.hpp"
#include "bevplan/plan_result.hpp"
#include "bevplan/safety_field.hpp"
#include "bevplan/search.hpp"

namespace bevplan {

class Planner {
 public:
  /// Validates the config and builds the safety field. Throws InvalidConfig or InvalidMap.
  explicit Planner(const GridView& grid, const PlannerConfig& config = {});

  /// Plans from `start` to `goal` (row, col). Throws OutOfBounds or Occupied for a bad start or
  /// goal; every other outcome is a Status. Safe to call from several threads: calls on one
  /// planner take turns on its buffers, separate planners run in parallel.
  PlanResult plan(Cell start, Cell goal) const;

  const GridView& grid() const noexcept { return grid_; }
  const PlannerConfig& config() const noexcept { return config_; }
  const SafetyField& field() const noexcept { return field_; }
  double field_time_s() const noexcept { return field_time_s_; }

 private:
  void check_endpoint(const Cell& cell, const char* name) const;

  GridView grid_;
  PlannerConfig config_;
  SafetyField field_;
  double field_time_s_ = 0.0;
  mutable std::mutex workspace_mutex_;
  mutable SearchWorkspace workspace_;
};

}  // namespace bevplan
