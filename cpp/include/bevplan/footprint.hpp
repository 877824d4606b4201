#pragma once
// Footprint collision and clearance of the rectangular vehicle body on the occupancy grid, at a
// pose and along a continuous motion.
//
// Definition used by every check: a pose collides when the centre of any obstacle cell lies
// inside the body rectangle grown by `margin` metres on every side; cells outside the map count
// as obstacles. A motion collides when any pose of it does, not only its samples: between two
// poses the motion is the linear interpolation of x, y and yaw (for the search's own arcs, the
// arc itself), and it is checked by bounding how far any point of the body moves.
#include <limits>
#include <memory>
#include <vector>

#include "bevplan/grid_view.hpp"
#include "bevplan/safety_field.hpp"
#include "bevplan/vehicle.hpp"

namespace bevplan {

class RowObstacles;

class FootprintChecker {
 public:
  /// Largest distance (m) the body may pass closer to an obstacle than the margin and still be
  /// reported free by motion_collides: the recursion stops once every point of the body is
  /// known to within this distance, and then calls the motion a collision.
  static constexpr double kMotionResolution = 0.002;

  FootprintChecker() = default;
  /// `field` must be the safety field of `grid`; both must outlive the checker.
  FootprintChecker(const GridView& grid, const SafetyField& field, const VehicleConfig& vehicle,
                   double margin);
  /// A checker without the EDT shortcut: every answer comes from the exact tests, which for the
  /// poses of a trajectory cost less than building the field. `grid` must outlive it.
  FootprintChecker(const GridView& grid, const VehicleConfig& vehicle, double margin);

  /// True when the body grown by margin + `extra` at `pose` covers an obstacle cell centre or
  /// leaves the map.
  bool collides(const Pose& pose, double extra = 0.0) const;
  /// The exact test alone, without the EDT shortcut.
  bool collides_exact(const Pose& pose, double extra = 0.0) const;

  /// True when some pose of the straight-line interpolation from `a` to `b` (x, y and the
  /// shorter turn of yaw) collides with the body grown by margin + `extra`. Motions that pass
  /// within kMotionResolution of that are reported as collisions too.
  bool motion_collides(const Pose& a, const Pose& b, double extra = 0.0) const;
  /// The same for the arc driven from `from` on `curvature` for `distance` metres (negative:
  /// reverse), checked down to `resolution` metres.
  bool arc_collides(const Pose& from, double curvature, double distance, double extra,
                    double resolution) const;

  /// Exact distance (m) from the body rectangle grown by margin + `extra` to the nearest obstacle
  /// cell centre (cells outside the map included); 0 when the pose collides. A distance above
  /// `cap` is reported as `cap` (less work).
  double clearance(const Pose& pose, double extra = 0.0,
                   double cap = std::numeric_limits<double>::infinity()) const;
  /// The smallest clearance() over `poses` (+inf for none): each pose is only asked whether it
  /// comes nearer than the best so far, which the EDT shortcut answers for most.
  double min_clearance(const std::vector<Pose>& poses) const;
  /// The EDT shortcut alone: true when the body grown by margin + `extra` is certainly free
  /// (never without the field).
  bool surely_free(const Pose& pose, double extra) const;
  /// A fast estimate of the distance (m) from the body outline (not grown) to the nearest
  /// obstacle, from the EDT at outline samples: what the search's safety cost reads (without
  /// the field, the same distances from the row tables).
  double approximate_clearance(const Pose& pose) const;

  /// Largest distance (m) from the reference point to a point of the grown rectangle: a turn by
  /// dyaw moves no point of the body farther than |dyaw| * reach().
  double reach() const noexcept { return reach_; }
  double margin() const noexcept { return margin_; }
  /// The per-row obstacle tables the exact tests read, for the library's own point clearances
  /// (the type is internal to it).
  const RowObstacles& row_obstacles() const noexcept { return *rows_; }
  const VehicleConfig& vehicle() const noexcept { return vehicle_; }

 private:
  /// The body rectangle of a reference-point pose: centre (cells) and axis.
  struct Placed {
    double cx, cy, ux, uy;
    bool far;  ///< so far outside the map (or not finite) that it cannot be placed on it
  };
  /// How far (m) any point of the body may get from where it is at a pose over a piece of a
  /// motion round that pose: along the body's axis and across it.
  struct Sweep {
    double along, across;
  };
  Placed place(const Pose& pose) const;
  /// The EDT shortcut: +1 surely free, -1 surely colliding, 0 undecided.
  int edt_verdict(const Placed& placed, double a, double b) const;
  /// The exact test of the body grown by margin + `extra` and then by the sweep.
  bool exact_hit(const Placed& placed, double extra, Sweep sweep = {0.0, 0.0}) const;
  /// The sweep of a body that turns by at most `turn` (rad) while its reference point moves at
  /// most `along` metres along the middle pose's axis and `across` metres across it; `arm` and
  /// `half_width` bound the grown body's points from the reference point (m).
  static Sweep turning_sweep(double along, double across, double turn, double arm,
                             double half_width);
  /// Whether some pose of a motion collides: `pose_at(t)` for t in [0, 1], `sweep_of(h, ux, uy)`
  /// the sweep of the poses within h of a pose whose axis is (ux, uy), round that pose, and
  /// `rate`, how far (m) any point of the body moves per unit of t.
  template <class PoseAt, class SweepOf>
  bool motion_hits(const PoseAt& pose_at, const SweepOf& sweep_of, double rate, double extra,
                   double resolution) const;

  const GridView* grid_ = nullptr;
  const SafetyField* field_ = nullptr;  ///< null: no EDT shortcut
  VehicleConfig vehicle_;
  double margin_ = 0.0;
  double half_length_cells_ = 0.0;  ///< grown, in cells
  double half_width_cells_ = 0.0;   ///< grown, in cells
  double centre_offset_ = 0.0;      ///< reference point to body centre along the heading (m)
  double reach_ = 0.0;
  double longest_arm_ = 0.0;  ///< reference point to the farther end of the grown body (m)
  std::shared_ptr<const RowObstacles> rows_;
  std::vector<double> outline_x_, outline_y_;  ///< outline samples in the vehicle frame (m)
};

}  // namespace bevplan
