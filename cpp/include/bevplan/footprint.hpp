#pragma once
// Footprint collision and clearance of the rectangular vehicle body on the occupancy grid.
//
// Definition used by every check: a pose collides when the centre of any obstacle cell lies
// inside the body rectangle grown by `margin` metres on every side; cells outside the map count
// as obstacles. The EDT answers most poses at once (far from everything: free; an obstacle
// inside the inscribed circle: collision); the rest get an exact scanline test against per-row
// prefix counts of obstacle cells.
#include <cstdint>
#include <vector>

#include "bevplan/grid_view.hpp"
#include "bevplan/safety_field.hpp"
#include "bevplan/vehicle.hpp"

namespace bevplan {

class FootprintChecker {
 public:
  FootprintChecker() = default;
  /// `field` must be the safety field of `grid`; both must outlive the checker.
  FootprintChecker(const GridView& grid, const SafetyField& field, const VehicleConfig& vehicle,
                   double margin);

  /// True when the grown body at `pose` covers an obstacle cell centre or leaves the map.
  bool collides(const Pose& pose) const;
  /// The exact test alone, without the EDT shortcuts (for tests and benchmarks).
  bool collides_exact(const Pose& pose) const;
  /// Distance (m) from the body outline (not grown) to the nearest obstacle cell centre,
  /// sampled along the outline; 0 when the body touches or covers an obstacle.
  double clearance(const Pose& pose) const;

  double margin() const noexcept { return margin_; }
  const VehicleConfig& vehicle() const noexcept { return vehicle_; }

 private:
  /// Centre of the body rectangle for a reference-point pose, in cell units.
  void centre_cells(const Pose& pose, double& col, double& row) const;

  const GridView* grid_ = nullptr;
  const SafetyField* field_ = nullptr;
  VehicleConfig vehicle_;
  double margin_ = 0.0;
  double half_length_cells_ = 0.0;  ///< grown, in cells
  double half_width_cells_ = 0.0;   ///< grown, in cells
  double centre_offset_ = 0.0;      ///< reference point to body centre along the heading (m)
  std::vector<std::int32_t> row_prefix_;  ///< obstacles in row r, columns < c: [r * (cols+1) + c]
  std::vector<double> outline_x_, outline_y_;  ///< outline samples in the vehicle frame (m)
};

}  // namespace bevplan
