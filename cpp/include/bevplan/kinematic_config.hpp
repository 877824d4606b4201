#pragma once
// Settings of the kinematic (Hybrid A*) profile. The settings left unset are derived from the
// vehicle (see KinematicSettings), so that one configuration serves a city car and a haul truck.
#include <optional>

namespace bevplan {

struct KinematicConfig {
  static constexpr int kMaxHeadingBins = 720;  ///< the finest heading_bins accepted
  int heading_bins = 72;                       ///< heading discretisation of the state bins
  int steering_samples = 1;  ///< steering values per side besides full lock (0 = full lock only)
  static constexpr int kMaxOpenSpaceLevels = 4;  ///< the most open_space_levels accepted
  int open_space_levels = 3;     ///< times the primitive and the bin may double where the body is
                                 ///< farther from every obstacle than the longer primitive is long
                                 ///< (0: the same lattice everywhere)
  double steer_fraction = 0.85;  ///< the search steers at most this share of full lock, leaving
                                 ///< headroom so that the smoothed curve stays within 1/R
  std::optional<double> step_length;  ///< primitive arc length (m); unset: one heading bin at the
                                      ///< tightest planning turn, at least 1.5 cell diagonals.
                                      ///< Shorter than a bin's diagonal, or turning less than
                                      ///< half a heading bin, it holds the search in its bins
  std::optional<double> bin_size;     ///< side (m) of a state bin; unset: half a primitive, at
                                      ///< least a cell
  bool allow_reverse = false;
  double reverse_penalty = 2.0;  ///< reverse metres cost this many times forward metres
  std::optional<double> gear_switch_penalty;  ///< cost of each change between forward and
                                              ///< reverse; unset: the wheelbase, in metres
  std::optional<double> min_segment_length;   ///< metres driven before the gear may change
                                              ///< again; unset: half the wheelbase
  double steer_penalty = 0.2;                 ///< cost per metre at full lock (scaled by |steer|)
  double steer_change_penalty = 0.5;  ///< cost per full-lock change of the steering between steps
  double safety_weight = 1.0;         ///< cost per metre of alpha / (clearance + eps)
  double footprint_margin = 0.1;      ///< metres the body is grown on every side for collision
  double goal_position_tolerance = 0.5;     ///< metres, for a goal that does not set its own
  double goal_heading_tolerance_deg = 5.0;  ///< degrees, for a goal that does not set its own
  double heuristic_weight = 2.0;  ///< f = g + w h: above 1 trades path cost (at most w times
                                  ///< the best binned path) for far fewer expansions
  std::optional<double> analytic_max_length;  ///< longest Dubins / Reeds-Shepp shot tried (m);
                                              ///< unset: 8 turning radii, at least 30 m
  double collision_step = 0.1;  ///< largest gap (m) between samples of the returned path
  double stop_penalty = 10.0;   ///< seconds a stop inside a manoeuvre counts for in its
                                ///< execution cost (execution time + stop_penalty x stops)

  /// Throws InvalidConfig naming the first bad value.
  void validate() const;
};

}  // namespace bevplan
