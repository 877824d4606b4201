#pragma once
// Settings of the kinematic (Hybrid A*) profile.

namespace bevplan {

struct KinematicConfig {
  int heading_bins = 72;              ///< heading discretisation of the state bins
  int steering_samples = 1;           ///< steering values per side besides full lock (0 = full lock only)
  double steer_fraction = 0.85;       ///< the search steers at most this share of full lock, leaving
                                      ///< headroom so that the smoothed curve stays within 1/R
  double step_length = 0.0;           ///< primitive arc length (m); 0 = one heading bin at full lock
  bool allow_reverse = false;
  double reverse_penalty = 2.0;       ///< reverse metres cost this many times forward metres
  double gear_switch_penalty = 10.0;  ///< cost of each change between forward and reverse
  double min_segment_length = 3.0;    ///< metres driven before the gear may change again
  double steer_penalty = 0.2;         ///< cost per metre at full lock (scaled by |steer|)
  double steer_change_penalty = 0.5;  ///< cost per full-lock change of the steering between steps
  double safety_weight = 1.0;         ///< cost per metre of alpha / (clearance + eps)
  double footprint_margin = 0.1;      ///< metres the body is grown on every side for collision
  double goal_position_tolerance = 0.5;     ///< metres
  double goal_heading_tolerance_deg = 5.0;  ///< degrees
  double heuristic_weight = 1.5;      ///< f = g + w h: above 1 trades path cost (at most w times
                                      ///< the best binned path) for far fewer expansions
  double analytic_max_length = 60.0;  ///< longest Dubins / Reeds-Shepp shot tried (m)
  double collision_step = 0.1;        ///< largest gap (m) between footprint checks along a motion

  /// Throws InvalidConfig naming the first bad value.
  void validate() const;
};

}  // namespace bevplan
