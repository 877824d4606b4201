#include "bevplan/rolling_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <utility>

#include "angles.hpp"
#include "bevplan/errors.hpp"
#include "bevplan/planner.hpp"

namespace bevplan {

namespace {

using Clock = std::chrono::steady_clock;
using Samples = std::vector<TimedSample>;

/// Seconds of the cycle budget kept back from the search for what follows it (timing the
/// path, checking and stitching it).
constexpr double kAfterSearchReserve = 0.02;
/// Samples behind and ahead of the one due now among which the truck's nearest is looked for:
/// far behind, since a truck that waited is behind the schedule.
constexpr std::size_t kLocateBehind = 600;
constexpr std::size_t kLocateAhead = 60;
/// Metres behind the schedule past which the trajectory is timed again from the truck.
constexpr double kLagToRetime = 2.0;
/// Below this speed (m/s) the truck counts as standing.
constexpr double kStanding = 0.05;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string metres(double m) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f m", m);
  return text;
}

std::string speed(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f m/s", v);
  return text;
}

double gap(const Pose& a, const Pose& b) { return std::hypot(b.x - a.x, b.y - a.y); }

/// The last sample due at or before `t` (the first when none is).
std::size_t due_at(const Samples& s, double t) {
  const auto it = std::upper_bound(s.begin(), s.end(), t,
                                   [](double value, const TimedSample& x) { return value < x.t; });
  return it == s.begin() ? 0 : static_cast<std::size_t>(it - s.begin()) - 1;
}

/// Metres driven from sample i to sample j.
double along(const Samples& s, std::size_t i, std::size_t j) {
  double d = 0.0;
  for (std::size_t k = i; k < j; ++k) d += gap(s[k].pose, s[k + 1].pose);
  return d;
}

/// The first sample at or after `from` where the footprint, moving on from the sample before,
/// collides; nullopt when the trajectory holds.
std::optional<std::size_t> first_blocked(const Samples& s, std::size_t from,
                                         const FootprintChecker& fp,
                                         std::size_t to = std::numeric_limits<std::size_t>::max()) {
  if (s.empty()) return std::nullopt;
  if (fp.collides(s[from].pose)) return from;
  for (std::size_t j = from; j + 1 < s.size() && j < to; ++j) {
    const Pose& a = s[j].pose;
    const Pose& b = s[j + 1].pose;
    if (gap(a, b) == 0.0 && a.yaw == b.yaw) continue;  // a stand
    if (fp.motion_collides(a, b)) return j + 1;
  }
  return std::nullopt;
}

/// `s` from sample `from` on, driven from `speed` (the truck's, at `now`) to rest at sample
/// `stop_at` as late as braking at the vehicle's deceleration allows, never faster than `s`
/// had it nor accelerating harder than the vehicle can. When the truck cannot stop there any
/// more it brakes as hard as it may from now on; `short_of_it` says which.
Samples braking(const Samples& s, std::size_t from, std::size_t stop_at, double now, double speed,
                const VehicleConfig& vehicle, bool& short_of_it) {
  for (std::size_t j = from + 1; j < stop_at; ++j)  // a stand (a cusp) is a stop already
    if (s[j].v == 0.0) stop_at = j;
  std::vector<double> d(stop_at - from + 1, 0.0);  // metres from sample `from`
  for (std::size_t j = from + 1; j <= stop_at; ++j)
    d[j - from] = d[j - 1 - from] + gap(s[j - 1].pose, s[j].pose);
  const double room = d.back();
  short_of_it = speed * speed <= 2.0 * vehicle.max_deceleration * room + 1e-9;
  Samples out;
  TimedSample first = s[from];
  first.t = now;
  first.v = speed;
  out.push_back(first);
  double v = speed, t = now;
  for (std::size_t j = from + 1; j <= stop_at && v > 0.0; ++j) {
    const double step = d[j - from] - d[j - 1 - from];
    if (step == 0.0) break;  // a stand: at rest there already
    const double left = short_of_it ? room - d[j - from] : -d[j - from];
    const double base = short_of_it ? 0.0 : speed * speed;
    const double brake = std::sqrt(std::max(0.0, base + 2.0 * vehicle.max_deceleration * left));
    const double accelerate = std::sqrt(v * v + 2.0 * vehicle.max_acceleration * step);
    // No harder than the truck can brake, even where that is faster than `s` had it (a
    // truck that cannot stop in the room left).
    const double hardest = std::sqrt(std::max(0.0, v * v - 2.0 * vehicle.max_deceleration * step));
    double next = std::max(hardest, std::min({brake, accelerate, s[j].v}));
    if (j == stop_at && hardest < 1e-6) next = 0.0;  // at rest there, rounding aside
    t += 2.0 * step / (v + next);
    TimedSample x = s[j];
    x.t = t;
    x.v = next;
    out.push_back(x);
    v = next;
  }
  if (out.size() == 1) out.back().v = 0.0;  // no room at all: braking where it stands
  return out;
}

/// A planner's path as samples for the speed profile.
std::vector<PathSample> path_of(const PlanResult& r) {
  std::vector<PathSample> path(static_cast<std::size_t>(r.poses.rows()));
  for (Eigen::Index i = 0; i < r.poses.rows(); ++i)
    path[static_cast<std::size_t>(i)] = {
        {r.poses(i, 0), r.poses(i, 1), r.poses(i, 2)}, r.directions(i), r.curvatures(i)};
  return path;
}

/// Where a plan starts: a pose with the speed, wheel angle and gear the truck has there, and
/// when (caller's clock).
struct Start {
  Pose pose;
  double v = 0.0;
  double steering = 0.0;
  int direction = 1;
  double t = 0.0;
  /// Moving, the plan begins with the current trajectory's next metres, driven on as they
  /// were planned: room to slow down for whatever wheel angle the new path needs first, which
  /// the steering rate would not allow at speed. The search starts where they end.
  std::vector<PathSample> lead_in;
};

/// A plan that may be adopted, or why there is none.
struct Attempt {
  Samples samples;  ///< t on the caller's clock
  std::string why;  ///< empty when samples holds a plan
  bool ok() const { return why.empty(); }
};

}  // namespace

void VehicleState::validate() const {
  if (!(std::isfinite(x) && std::isfinite(y) && std::isfinite(yaw)))
    throw OutOfBounds("state pose must be finite");
  if (std::abs(yaw) > kMaxAbsYaw)
    throw OutOfBounds("state yaw " + shown(yaw) + " rad is not a heading");
  if (!(std::isfinite(v) && v >= 0.0))
    throw InvalidConfig("state.v must be finite and >= 0 m/s, got " + shown(v));
  if (!std::isfinite(steering)) throw InvalidConfig("state.steering must be finite");
  if (direction != 1 && direction != -1)
    throw InvalidConfig("state.direction must be +1 or -1, got " + std::to_string(direction));
}

const char* to_string(RollingEvent event) noexcept {
  switch (event) {
    case RollingEvent::Kept:
      return "Kept";
    case RollingEvent::Replanned:
      return "Replanned";
    case RollingEvent::Stopping:
      return "Stopping";
    case RollingEvent::Arrived:
      return "Arrived";
    case RollingEvent::Failed:
      return "Failed";
  }
  return "Unknown";
}

void RollingOptions::validate() const {
  const auto require = [](bool ok, const char* name, double value, const char* rule) {
    if (!ok)
      throw InvalidConfig(std::string("options.") + name + " must be " + rule + ", got " +
                          shown(value));
  };
  require(std::isfinite(cycle_budget) && cycle_budget > 0.0 && cycle_budget <= 60.0, "cycle_budget",
          cycle_budget, "in (0, 60] s");
  require(std::isfinite(commit_time) && commit_time >= 0.0 && commit_time <= 60.0, "commit_time",
          commit_time, "in [0, 60] s");
  require(std::isfinite(off_track_distance) && off_track_distance > 0.0, "off_track_distance",
          off_track_distance, "finite and > 0 m");
  require(std::isfinite(replan_period) && replan_period > 0.0, "replan_period", replan_period,
          "finite and > 0 s");
  require(std::isfinite(hysteresis) && hysteresis >= 0.0 && hysteresis < 1.0, "hysteresis",
          hysteresis, "in [0, 1)");
  require(!std::isnan(sensing_range) && sensing_range > 0.0, "sensing_range", sensing_range,
          "> 0 m");
  require(confirm_updates >= 1 && confirm_updates <= 100, "confirm_updates", confirm_updates,
          "in [1, 100]");
  require(std::isfinite(start_release) && start_release >= 0.0, "start_release", start_release,
          "finite and >= 0 m");
}

struct RollingPlanner::State {
  PlannerConfig config;
  PlannerConfig relaxed_config;  ///< the same with no footprint margin: a start inside it
  RollingOptions options;
  VehicleConfig timing_vehicle;  ///< the vehicle with its speeds capped by sensing_range
  Goal goal;
  std::vector<Pose> route;
  bool goal_changed = true;
  Samples trajectory;  ///< being driven; t on the caller's clock
  bool stopping = false;
  Samples held;  ///< while stopping: the trajectory as planned, driven on if the way clears
  double last_plan_at = -std::numeric_limits<double>::infinity();

  // The grid planned on, kept to know whether the next one differs.
  std::vector<std::uint8_t> cells;
  int rows = 0;
  int cols = 0;
  double resolution = 0.0;
  std::vector<std::uint8_t> seen;  ///< consecutive updates each cell was occupied (confirmation)
  std::unique_ptr<Planner> planner;
  std::unique_ptr<Planner> relaxed;
  /// With primitives half as long from the start: where the coarse pass is exhausted and the
  /// finer one (which a query tries only after it) does not finish within a cycle, the next
  /// cycles search the finer lattice alone, with the whole budget.
  std::unique_ptr<Planner> fine;
  bool try_fine = false;

  Goal target;  ///< what this cycle plans to: the goal, or a route pose inside the grid
  bool target_is_goal = true;

  State(const PlannerConfig& c, const RollingOptions& o) : config(c), options(o) {
    config.validate();
    options.validate();
    if (config.profile != Profile::Kinematic)
      throw InvalidConfig("the rolling planner drives the truck: it needs the kinematic profile");
    if (options.commit_time == 0.0) options.commit_time = 2.0 * options.cycle_budget;
    options.commit_time = std::max(options.commit_time, options.cycle_budget);
    if (options.start_release == 0.0) options.start_release = config.vehicle.length;
    relaxed_config = config;
    relaxed_config.kinematic.footprint_margin = 0.0;
    timing_vehicle = config.vehicle;
    if (std::isfinite(options.sensing_range)) {
      // Brake to rest within what was sensed, the body's front and margin kept clear of it.
      const double room = std::max(
          0.0, options.sensing_range - config.vehicle.length - config.kinematic.footprint_margin);
      const double cap = std::max(0.1, std::sqrt(2.0 * config.vehicle.max_deceleration * room));
      timing_vehicle.max_speed = std::min(timing_vehicle.max_speed, cap);
      timing_vehicle.max_reverse_speed = std::min(timing_vehicle.max_reverse_speed, cap);
    }
  }

  /// The grid this cycle plans on (with confirmation, the cells seen often enough) and the
  /// planner for it, rebuilt only when it differs from the last one.
  void take_grid(const GridView& grid, const Pose& truck) {
    const auto n = static_cast<std::size_t>(grid.cell_count());
    std::vector<std::uint8_t> now(n);
    for (int r = 0; r < grid.rows(); ++r)
      for (int c = 0; c < grid.cols(); ++c)
        now[static_cast<std::size_t>(r) * grid.cols() + c] = grid.occupied(r, c) ? 1 : 0;
    clear_body(now, grid, truck);
    const bool same_shape = grid.rows() == rows && grid.cols() == cols;
    if (options.confirm_updates > 1) {
      // On a grid of a new shape (the first one too) what is seen is taken as confirmed.
      if (!same_shape) seen.assign(n, 0);
      const auto full = static_cast<std::uint8_t>(options.confirm_updates);
      for (std::size_t i = 0; i < n; ++i) {
        seen[i] = now[i] ? (same_shape ? std::min<std::uint8_t>(full, seen[i] + 1) : full) : 0;
        now[i] = seen[i] >= full ? 1 : 0;
      }
    }
    if (same_shape && grid.resolution() == resolution && planner && now == cells) return;
    cells = std::move(now);
    rows = grid.rows();
    cols = grid.cols();
    resolution = grid.resolution();
    const GridView view(cells, rows, cols, resolution);
    planner = std::make_unique<Planner>(view, config);
    relaxed.reset();
    fine.reset();
  }

  /// Cells under the truck's own body (no margin) are its own: nothing else can be there, so
  /// a detection there is a false one (dust, a return off the truck itself) and is dropped.
  void clear_body(std::vector<std::uint8_t>& cells_now, const GridView& grid,
                  const Pose& truck) const {
    const VehicleConfig& v = config.vehicle;
    const double front = v.length - v.rear_overhang, rear = v.rear_overhang, side = v.width / 2;
    const double c = std::cos(truck.yaw), s = std::sin(truck.yaw), r = grid.resolution();
    const double reach = std::hypot(std::max(front, rear), side);
    const int r0 = std::max(0, static_cast<int>(std::floor((truck.y - reach) / r)));
    const int r1 = std::min(grid.rows() - 1, static_cast<int>(std::ceil((truck.y + reach) / r)));
    const int c0 = std::max(0, static_cast<int>(std::floor((truck.x - reach) / r)));
    const int c1 = std::min(grid.cols() - 1, static_cast<int>(std::ceil((truck.x + reach) / r)));
    for (int row = r0; row <= r1; ++row)
      for (int col = c0; col <= c1; ++col) {
        const double dx = col * r - truck.x, dy = row * r - truck.y;
        const double along = c * dx + s * dy, across = -s * dx + c * dy;
        if (along >= -rear && along <= front && std::abs(across) <= side)
          cells_now[static_cast<std::size_t>(row) * grid.cols() + col] = 0;
      }
  }

  const Planner& relaxed_planner() {
    if (!relaxed)
      relaxed = std::make_unique<Planner>(GridView(cells, rows, cols, resolution), relaxed_config);
    return *relaxed;
  }

  bool inside(const Pose& p) const {
    return p.x >= 0 && p.y >= 0 && p.x < cols * resolution && p.y < rows * resolution;
  }

  /// What to aim at this cycle: the goal when it lies in the grid (or without a route), else
  /// the farthest route pose ahead of the truck whose footprint is free in the grid.
  void choose_target(const VehicleState& state) {
    const Goal before = target;
    const bool was_goal = target_is_goal;
    if (route.empty() || inside(goal.pose)) {
      target = goal;
      target_is_goal = true;
    } else {
      std::size_t nearest = 0;
      for (std::size_t i = 1; i < route.size(); ++i)
        if (gap(route[i], state.pose()) < gap(route[nearest], state.pose())) nearest = i;
      std::optional<std::size_t> best;
      for (std::size_t i = nearest; i < route.size(); ++i)
        if (inside(route[i]) && !planner->footprint().collides(route[i])) best = i;
      target_is_goal = false;
      if (best) target = Goal(route[*best]);
      // Re-aim only when the truck has come within half the way to the current target: a
      // target that moves on every cycle would replan on every cycle.
      const bool near = gap(before.pose, state.pose()) < 0.5 * gap(target.pose, state.pose());
      if (!was_goal && !goal_changed && !near && inside(before.pose) &&
          !planner->footprint().collides(before.pose))
        target = before;
    }
    const bool moved = gap(before.pose, target.pose) > 1e-9 ||
                       std::abs(detail::wrap_angle(before.pose.yaw - target.pose.yaw)) > 1e-9;
    if (moved || was_goal != target_is_goal) goal_changed = true;
  }

  /// A plan from `start` to this cycle's target, timed from the start's speed and wheel angle,
  /// within `budget` seconds.
  /// `aim` instead of this cycle's target, the path then running on along `tail` (a detour
  /// that rejoins the current trajectory).
  Attempt plan_from(const Start& start, double budget, const Goal* aim = nullptr,
                    const std::vector<PathSample>* tail = nullptr) {
    const double search_budget = std::max(0.0, budget - kAfterSearchReserve);
    const Pose from = start.lead_in.empty() ? start.pose : start.lead_in.back().pose;
    const Planner& searcher = try_fine ? fine_planner() : *planner;
    PlanResult r;
    try {
      r = searcher.plan_pose(from, aim != nullptr ? *aim : target, search_budget);
    } catch (const Occupied&) {
      if (planner->footprint().collides(from)) return plan_out_of_margin(start, search_budget);
      return {{}, "the goal is covered on this grid"};
    } catch (const OutOfBounds& e) {
      return {{}, e.what()};
    }
    // A plan the budget cut short is tried on the other lattice next (see `fine`).
    if (r.status == Status::Timeout) try_fine = !try_fine;
    if (r.status != Status::Success) return {{}, r.message};
    return timed(r, start, tail);
  }

  const Planner& fine_planner() {
    if (!fine) {
      PlannerConfig finer = config;
      const double step = derive_settings(config, resolution).step;
      finer.kinematic.step_length = std::max(0.5 * step, 1.5 * M_SQRT2 * resolution);
      fine = std::make_unique<Planner>(GridView(cells, rows, cols, resolution), finer);
    }
    return *fine;
  }

  /// The truck within footprint_margin of something (a new detection, tracking error): a plan
  /// with no margin, taken only if the true body is clear and the plan keeps the full margin
  /// past start_release.
  Attempt plan_out_of_margin(const Start& start, double budget) {
    const Planner& loose = relaxed_planner();
    const Pose from = start.lead_in.empty() ? start.pose : start.lead_in.back().pose;
    if (loose.footprint().collides(from))
      return {{}, "the truck's body touches an obstacle on this grid"};
    PlanResult r;
    try {
      r = loose.plan_pose(from, target, budget);
    } catch (const InvalidInput& e) {
      return {{}, e.what()};
    }
    if (r.status != Status::Success) return {{}, r.message};
    double s = 0.0;
    const FootprintChecker& strict = planner->footprint();
    for (Eigen::Index i = 1; i < r.poses.rows(); ++i) {
      const Pose a{r.poses(i - 1, 0), r.poses(i - 1, 1), r.poses(i - 1, 2)};
      const Pose b{r.poses(i, 0), r.poses(i, 1), r.poses(i, 2)};
      s += gap(a, b);
      if (s > options.start_release && strict.motion_collides(a, b))
        return {{},
                "the way out of the margin keeps inside it past " + metres(options.start_release)};
    }
    return timed(r, start);
  }

  Attempt timed(const PlanResult& r, const Start& start,
                const std::vector<PathSample>* tail = nullptr) const {
    std::vector<PathSample> path = start.lead_in;
    const std::vector<PathSample> planned = path_of(r);
    path.insert(path.end(), planned.begin() + (path.empty() ? 0 : 1), planned.end());
    if (tail != nullptr) path.insert(path.end(), tail->begin(), tail->end());
    SpeedProfileOptions o;
    o.initial_speed = start.v;
    o.initial_steering = start.steering;
    o.initial_direction = start.direction;
    SpeedProfile profile = time_parameterize(path, timing_vehicle, o);
    if (!profile.reachable)
      return {{}, "the new path cannot be joined at " + speed(start.v) + " and this wheel angle"};
    for (TimedSample& x : profile.samples) x.t += start.t;
    return {std::move(profile.samples), ""};
  }
};

RollingPlanner::RollingPlanner(const PlannerConfig& config, const Goal& goal,
                               const RollingOptions& options)
    : state_(std::make_unique<State>(config, options)) {
  set_goal(goal);
}

RollingPlanner::RollingPlanner(const PlannerConfig& config, const Route& route,
                               const RollingOptions& options)
    : state_(std::make_unique<State>(config, options)) {
  set_route(route);
}

RollingPlanner::RollingPlanner(RollingPlanner&&) noexcept = default;
RollingPlanner& RollingPlanner::operator=(RollingPlanner&&) noexcept = default;
RollingPlanner::~RollingPlanner() = default;

const PlannerConfig& RollingPlanner::config() const noexcept { return state_->config; }
const RollingOptions& RollingPlanner::options() const noexcept { return state_->options; }

void RollingPlanner::set_goal(const Goal& goal) {
  goal.validate();
  state_->goal = goal;
  state_->route.clear();
  state_->target = goal;
  state_->goal_changed = true;
}

void RollingPlanner::set_route(const Route& route) {
  route.goal.validate();
  for (const Pose& p : route.poses)
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw)))
      throw OutOfBounds("route poses must be finite");
  state_->goal = route.goal;
  state_->route = route.poses;
  state_->target = route.goal;
  state_->goal_changed = true;
}

namespace detail {

/// One update's decision, made in steps that each may end it.
class RollingCycle {
 public:
  RollingCycle(RollingPlanner::State& s, const VehicleState& state, double now)
      : s_(s), state_(state), now_(now), t0_(Clock::now()) {}

  RollingStep run(const GridView& grid) {
    s_.take_grid(grid, state_.pose());
    s_.choose_target(state_);
    if (arrived()) return finish(RollingEvent::Arrived, "at the goal", standing());
    if (s_.trajectory.empty()) return first_plan();
    now_index_ = due_at(s_.trajectory, now_);
    const auto [nearest, off] = locate();
    nearest_ = nearest;
    if (off > s_.options.off_track_distance) return from_state(metres(off) + " off the trajectory");
    if (!s_.stopping && nearest + 1 < now_index_ &&
        along(s_.trajectory, nearest, now_index_) > kLagToRetime) {
      // The truck is behind the schedule (it waited, or it is slower than planned): the same
      // path, timed from where it is.
      if (std::optional<Samples> again = retimed(s_.trajectory, nearest)) {
        const std::string lag = metres(along(s_.trajectory, nearest, now_index_));
        s_.trajectory = std::move(*again);
        now_index_ = 0;
        return finish(RollingEvent::Replanned, "re-timed: " + lag + " behind the schedule",
                      s_.trajectory);
      }
    }
    if (s_.target_is_goal && now_ >= s_.trajectory.back().t && state_.v <= kStanding &&
        !s_.stopping)  // driven to its end, yet not within the goal's tolerances
      return from_state("the trajectory ended short of the goal");
    if (const auto blocked = blocked_ahead(s_.trajectory, nearest))
      return around(*blocked, nearest);
    if (s_.stopping) return on_again();
    if (s_.goal_changed) return improve("goal changed", true);
    if (now_ - s_.last_plan_at >= s_.options.replan_period) return improve("", false);
    return finish(RollingEvent::Kept, "the trajectory holds", ahead());
  }

 private:
  using State = RollingPlanner::State;

  double left() const { return s_.options.cycle_budget - since(t0_); }

  RollingStep finish(RollingEvent event, std::string reason, Samples trajectory) {
    RollingStep step;
    step.event = event;
    step.reason = std::move(reason);
    step.trajectory = std::move(trajectory);
    step.planning_time = since(t0_);
    return step;
  }

  /// The current trajectory from the sample due now on, or from the truck's nearest if the
  /// truck is behind it: what lies between is still to be driven.
  std::size_t first_ahead() const {
    return std::min({now_index_, nearest_, s_.trajectory.size() - 1});
  }

  Samples ahead() const {
    const std::size_t from = first_ahead();
    return Samples(s_.trajectory.begin() + static_cast<std::ptrdiff_t>(from), s_.trajectory.end());
  }

  Samples standing() const {
    TimedSample x;
    x.pose = state_.pose();
    x.direction = state_.direction;
    x.t = now_;
    x.steering = state_.steering;
    return {x};
  }

  bool arrived() const {
    if (!s_.target_is_goal || state_.v > kStanding) return false;
    const Goal& g = s_.goal;
    const double tolerance =
        g.position_tolerance.value_or(s_.config.kinematic.goal_position_tolerance);
    const double heading =
        g.heading_tolerance_deg.value_or(s_.config.kinematic.goal_heading_tolerance_deg) * M_PI /
        180.0;
    const bool done = s_.trajectory.empty() || now_ >= s_.trajectory.back().t;
    return done && gap(state_.pose(), g.pose) <= tolerance + 0.5 * s_.options.off_track_distance &&
           std::abs(detail::wrap_angle(state_.yaw - g.pose.yaw)) <= heading + 0.05;
  }

  /// The sample nearest the truck around the one due now, and how far the truck is from it.
  std::pair<std::size_t, double> locate() const {
    const Samples& t = s_.trajectory;
    const std::size_t lo = now_index_ > kLocateBehind ? now_index_ - kLocateBehind : 0;
    const std::size_t hi = std::min(t.size(), now_index_ + kLocateAhead + 1);
    std::size_t best = now_index_;
    double off = std::numeric_limits<double>::infinity();
    for (std::size_t i = lo; i < hi; ++i) {
      if (t[i].direction != t[now_index_].direction) continue;
      const double d = gap(t[i].pose, state_.pose());
      if (d < off) {
        off = d;
        best = i;
      }
    }
    return {std::min(best, now_index_), off};
  }

  /// Where a replan joins the current trajectory: commit_time from now, or the next stand
  /// (a cusp) if one comes first.
  std::size_t commit_index() const {
    const Samples& t = s_.trajectory;
    std::size_t c = std::min(due_at(t, now_ + s_.options.commit_time), t.size() - 1);
    for (std::size_t i = now_index_ + 1; i <= c; ++i)
      if (t[i].v == 0.0) return i;
    // Not where the truck barely moves (a crawl to turn the wheels): a plan starting there
    // could neither count it as standing nor as rolling on. On to where it stops or rolls.
    while (c + 1 < t.size() && t[c].v > 0.0 && t[c].v <= kStanding) ++c;
    return c;
  }

  /// A plan's start at sample i of the current trajectory, with the lead-in a truck moving
  /// there needs: the metres it takes to brake to rest, stopping short of sample `limit`.
  Start start_at(std::size_t i, std::size_t limit) const {
    const Samples& t = s_.trajectory;
    const TimedSample& x = t[i];
    Start start{x.pose, x.v, x.steering, x.direction, x.t, {}};
    if (x.v <= kStanding) return start;
    const double room = x.v * x.v / (2.0 * s_.config.vehicle.max_deceleration) + 1.0;
    const double wheelbase = s_.config.vehicle.wheelbase;
    double d = 0.0;
    for (std::size_t j = i; j < t.size() && j < limit && t[j].direction == x.direction; ++j) {
      if (j > i) d += gap(t[j - 1].pose, t[j].pose);
      start.lead_in.push_back({t[j].pose, t[j].direction, std::tan(t[j].steering) / wheelbase});
      if (d >= room || t[j].v == 0.0) break;
    }
    if (start.lead_in.size() < 2) start.lead_in.clear();
    return start;
  }

  /// The committed part (from the sample due now to `c`) followed by `plan`, which starts at
  /// sample c with its speed and wheel angle.
  Samples stitched(std::size_t c, Samples plan) const {
    Samples out(s_.trajectory.begin() + static_cast<std::ptrdiff_t>(std::min(first_ahead(), c)),
                s_.trajectory.begin() + static_cast<std::ptrdiff_t>(c) + 1);
    out.insert(out.end(), plan.begin() + 1, plan.end());
    return out;
  }

  RollingStep adopt(Samples trajectory, std::string reason) {
    s_.trajectory = std::move(trajectory);
    s_.held.clear();
    s_.stopping = false;
    s_.goal_changed = false;
    s_.last_plan_at = now_;
    return finish(RollingEvent::Replanned, std::move(reason), s_.trajectory);
  }

  RollingStep first_plan() {
    const Attempt a = s_.plan_from(
        {state_.pose(), state_.v, state_.steering, state_.direction, now_, {}}, left());
    if (!a.ok()) return finish(RollingEvent::Failed, "no plan: " + a.why, {});
    return adopt(a.samples, "first plan");
  }

  /// Replanned from the truck's own state (it is off the trajectory).
  RollingStep from_state(const std::string& why) {
    const double v = state_.v <= kStanding ? 0.0 : state_.v;  // as good as standing
    const Attempt a =
        s_.plan_from({state_.pose(), v, state_.steering, state_.direction, now_, {}}, left());
    if (a.ok()) return adopt(a.samples, why);
    return stop(why + "; no plan from there: " + a.why, s_.trajectory.size() - 1);
  }

  /// The trajectory is blocked at sample b: a plan round it from the committed point, else
  /// braking to rest short of it.
  RollingStep around(std::size_t b, std::size_t from) {
    const std::string where = "blocked " + metres(along(s_.trajectory, from, b)) + " ahead";
    const std::size_t c = commit_index();
    if (c < b) {
      const Start start = start_at(c, b);
      if (const auto k = rejoin(b)) {
        // A short detour back onto the trajectory beyond the block is searched first: far
        // cheaper than the whole way, which the next improvement may still find.
        Goal back(s_.trajectory[*k].pose);
        back.position_tolerance = 0.02;
        back.heading_tolerance_deg = 0.5;
        std::vector<PathSample> tail;
        const double wheelbase = s_.config.vehicle.wheelbase;
        for (std::size_t i = *k + 1; i < s_.trajectory.size(); ++i) {
          const TimedSample& x = s_.trajectory[i];
          if (gap(x.pose, s_.trajectory[i - 1].pose) > 0.0 || x.direction != tail.back().direction)
            tail.push_back({x.pose, x.direction, std::tan(x.steering) / wheelbase});
        }
        const Attempt a = s_.plan_from(start, 0.5 * left(), &back, &tail);
        if (a.ok()) return adopt(stitched(c, a.samples), where + ", round it and back");
      }
      const Attempt a = s_.plan_from(start, left());
      if (a.ok()) return adopt(stitched(c, a.samples), where);
      return stop(where + "; no way round it this cycle: " + a.why, b);
    }
    if (state_.v <= kStanding) {  // at rest already: plan from where the truck stands
      const Attempt a =
          s_.plan_from({state_.pose(), 0.0, state_.steering, state_.direction, now_, {}}, left());
      if (a.ok()) return adopt(a.samples, where);
      return stop(where + "; no way round it this cycle: " + a.why, b);
    }
    return stop(where + ", within the committed part", b);
  }

  /// The first blocked sample of trajectory `t` from `from` on. Within start_release of the
  /// truck the true body (no margin) is what must be clear: the truck may be inside the margin
  /// of a new detection there, and braking would not take it out; past it, the grown body.
  std::optional<std::size_t> blocked_ahead(const Samples& t, std::size_t from) {
    const auto strict = first_blocked(t, from, s_.planner->footprint());
    if (!strict || along(t, from, *strict) > s_.options.start_release) return strict;
    std::size_t release = from;
    for (double d = 0.0; release + 1 < t.size() && d < s_.options.start_release; ++release)
      d += gap(t[release].pose, t[release + 1].pose);
    if (const auto body = first_blocked(t, from, s_.relaxed_planner().footprint(), release))
      return body;
    return first_blocked(t, release, s_.planner->footprint());
  }

  /// Where a detour round a block at sample b may rejoin the trajectory: the first sample a
  /// body length and more beyond it, in the same gear, from which the rest of the trajectory
  /// holds on this grid.
  std::optional<std::size_t> rejoin(std::size_t b) const {
    const Samples& t = s_.trajectory;
    const double beyond = s_.config.vehicle.length + 5.0;
    double d = 0.0;
    for (std::size_t k = b + 1; k + 1 < t.size(); ++k) {
      d += gap(t[k - 1].pose, t[k].pose);
      if (t[k].direction != t[b].direction) return std::nullopt;
      if (d < beyond) continue;
      const auto next = first_blocked(t, k, s_.planner->footprint());
      if (!next) return k;
      // Blocked further on as well (a cluster of rocks): beyond that block, then.
      k = *next;
      d = 0.0;
    }
    return std::nullopt;
  }

  /// Braking to rest along the trajectory short of sample `limit` (whose motion is blocked),
  /// as late as the truck can, so that a detection gone by the next cycle costs little speed.
  /// The trajectory as planned is held, to be driven on when the way clears.
  RollingStep stop(const std::string& why, std::size_t limit) {
    const std::size_t from = std::min(nearest_, s_.trajectory.size() - 1);
    const std::size_t last = std::min(limit, s_.trajectory.size() - 1);
    const std::size_t stop_at = last > from ? std::max(from, last - 1) : from;
    bool short_of_it = true;
    Samples brake =
        braking(s_.trajectory, from, stop_at, now_, state_.v, s_.config.vehicle, short_of_it);
    if (!s_.stopping) s_.held = s_.trajectory;
    s_.trajectory = brake;
    s_.stopping = true;
    return finish(RollingEvent::Stopping, why + (short_of_it ? "" : " (cannot stop before it)"),
                  std::move(brake));
  }

  /// The held trajectory driven on from the truck's state when its way is clear again: the
  /// same path, timed afresh from where the truck is and how fast it goes.
  std::optional<Samples> resumed() {
    const Samples& held = s_.held;
    if (held.empty()) return std::nullopt;
    std::size_t nearest = 0;
    double off = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < held.size(); ++i) {
      const double d = gap(held[i].pose, state_.pose());
      if (held[i].direction == state_.direction && d < off) {
        off = d;
        nearest = i;
      }
    }
    if (off > s_.options.off_track_distance || blocked_ahead(held, nearest)) return std::nullopt;
    return retimed(held, nearest);
  }

  /// `t` from sample `from` on, the same path timed afresh from the truck's state and now.
  std::optional<Samples> retimed(const Samples& t, std::size_t from) const {
    std::vector<PathSample> path;
    for (std::size_t i = from; i < t.size(); ++i)
      path.push_back(
          {t[i].pose, t[i].direction, std::tan(t[i].steering) / s_.config.vehicle.wheelbase});
    if (path.size() < 2) return std::nullopt;
    SpeedProfileOptions o;
    o.initial_speed = state_.v;
    o.initial_steering = state_.steering;
    o.initial_direction = state_.direction;
    SpeedProfile profile = time_parameterize(path, s_.timing_vehicle, o);
    if (!profile.reachable) return std::nullopt;
    for (TimedSample& x : profile.samples) x.t += now_;
    return profile.samples;
  }

  /// Stopping or stopped: a plan from the committed point of the braking trajectory (from
  /// where the truck stands, once at rest), else braking on.
  RollingStep on_again() {
    if (std::optional<Samples> again = resumed()) {
      s_.held.clear();
      return adopt(std::move(*again), "the way is clear again");
    }
    const bool at_rest = state_.v <= kStanding;
    const Start start = at_rest
                            ? Start{state_.pose(), 0.0, state_.steering, state_.direction, now_, {}}
                            : start_at(commit_index(), s_.trajectory.size());
    const Attempt a = s_.plan_from(start, left());
    if (a.ok()) return adopt(at_rest ? a.samples : stitched(commit_index(), a.samples), "on again");
    return finish(RollingEvent::Stopping, (at_rest ? "stopped: " : "stopping: ") + a.why,
                  at_rest ? standing() : ahead());
  }

  /// A plan from the committed point, adopted when `must` or when it arrives hysteresis
  /// sooner than the current one.
  RollingStep improve(const std::string& why, bool must) {
    const std::size_t c = commit_index();
    const Attempt a = s_.plan_from(start_at(c, s_.trajectory.size()), left());
    s_.last_plan_at = now_;
    if (!a.ok()) {
      if (must && s_.goal_changed)
        return finish(RollingEvent::Kept, "kept: the new goal found no plan yet: " + a.why,
                      ahead());
      return finish(RollingEvent::Kept, "the trajectory holds", ahead());
    }
    const double current = s_.trajectory.back().t - s_.trajectory[c].t;
    const double proposed = a.samples.back().t - a.samples.front().t;
    if (must) return adopt(stitched(c, a.samples), why);
    if (proposed < (1.0 - s_.options.hysteresis) * current) {
      char text[64];
      std::snprintf(text, sizeof text, "a path %.0f %% sooner",
                    100.0 * (current - proposed) / current);
      return adopt(stitched(c, a.samples), text);
    }
    return finish(RollingEvent::Kept, "the trajectory holds", ahead());
  }

  State& s_;
  const VehicleState& state_;
  double now_;

 public:
  /// The planner's poses (state, goal, route, trajectory) moved by (dx, dy): into the grid's
  /// frame and back.
  static void move_all(State& s, std::vector<TimedSample>* step, double dx, double dy) {
    if (dx == 0.0 && dy == 0.0) return;
    const auto move = [dx, dy](Pose& p) {
      p.x += dx;
      p.y += dy;
    };
    move(s.goal.pose);
    move(s.target.pose);
    for (TimedSample& x : s.held) move(x.pose);
    for (Pose& p : s.route) move(p);
    for (TimedSample& x : s.trajectory) move(x.pose);
    if (step != nullptr)
      for (TimedSample& x : *step) move(x.pose);
  }

 private:
  Clock::time_point t0_;
  std::size_t now_index_ = 0;
  std::size_t nearest_ = 0;  ///< the trajectory's sample nearest the truck
};

}  // namespace detail

RollingStep RollingPlanner::update(const GridView& grid, const VehicleState& state, double now) {
  return update(grid, state, now, Pose{});
}

RollingStep RollingPlanner::update(const GridView& grid, const VehicleState& state, double now,
                                   const Pose& origin) {
  state.validate();
  if (!std::isfinite(now)) throw InvalidConfig("now must be a finite time in seconds");
  if (!(std::isfinite(origin.x) && std::isfinite(origin.y)) || origin.yaw != 0.0)
    throw InvalidConfig("origin must be a finite (x, y) translation without rotation");
  VehicleState local = state;
  local.x -= origin.x;
  local.y -= origin.y;
  detail::RollingCycle::move_all(*state_, nullptr, -origin.x, -origin.y);
  RollingStep step;
  try {
    step = detail::RollingCycle(*state_, local, now).run(grid);
  } catch (...) {
    detail::RollingCycle::move_all(*state_, nullptr, origin.x, origin.y);
    throw;
  }
  detail::RollingCycle::move_all(*state_, &step.trajectory, origin.x, origin.y);
  return step;
}

}  // namespace bevplan
