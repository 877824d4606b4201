#include "bevplan/kinematic_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "search_common.hpp"

namespace bevplan {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double wrap(double a) {
  a = std::fmod(a + M_PI, 2 * M_PI);
  if (a < 0) a += 2 * M_PI;
  return a - M_PI;
}

struct Node {
  Pose pose;
  double g = 0.0;
  int parent = -1;
  int direction = 0;     ///< of the motion that reached it; 0 at the start
  double curvature = 0;  ///< of that motion
  double run = 0.0;      ///< metres driven in the current direction
  bool closed = false;
};

struct Open {
  double f;
  double g;
  int node;
};

bool worse(const Open& a, const Open& b) {
  if (a.f != b.f) return a.f > b.f;
  return a.g < b.g;
}

class HybridAStar {
 public:
  HybridAStar(const GridView& grid, const FootprintChecker& footprint, ObstacleHeuristic& h,
              const PlannerConfig& config, const Pose& goal)
      : grid_(grid), fp_(footprint), obstacle_h_(h), cfg_(config), k_(config.kinematic),
        goal_(goal), radius_(planning_radius(config)), kmax_(1.0 / radius_),
        step_(primitive_length(config, grid.resolution())) {
    const int n = std::max(0, k_.steering_samples);
    curvatures_.push_back(0.0);
    for (int i = n + 1; i >= 1; --i) {
      curvatures_.push_back(kmax_ * i / (n + 1));
      curvatures_.push_back(-kmax_ * i / (n + 1));
    }
    obstacle_h_.set_goal(goal.x, goal.y);
  }

  KinematicOutcome run(const Pose& start, const SearchLimits& limits);

 private:
  std::uint64_t key(const Pose& p) const {
    const double r = grid_.resolution();
    const auto row = static_cast<std::int64_t>(std::lround(p.y / r));
    const auto col = static_cast<std::int64_t>(std::lround(p.x / r));
    double t = std::fmod(p.yaw, 2 * M_PI);
    if (t < 0) t += 2 * M_PI;
    const int bins = k_.heading_bins;
    const auto bin = static_cast<std::int64_t>(std::lround(t / (2 * M_PI / bins))) % bins;
    return static_cast<std::uint64_t>((row * grid_.cols() + col) * bins + bin);
  }
  double curve_length(const Pose& from) const {
    const CurvePath path = k_.allow_reverse ? reeds_shepp_shortest(from, goal_, radius_)
                                            : dubins_shortest(from, goal_, radius_);
    return path.length;
  }
  double heuristic(const Pose& p) const {
    return k_.heuristic_weight * std::max(obstacle_h_(p.x, p.y), curve_length(p));
  }
  bool at_goal(const Pose& p) const {
    return std::hypot(p.x - goal_.x, p.y - goal_.y) <= k_.goal_position_tolerance &&
           std::abs(wrap(p.yaw - goal_.yaw)) <= k_.goal_heading_tolerance_deg * M_PI / 180.0;
  }
  double safety_cost(const Pose& p, double metres) const {
    return k_.safety_weight * cfg_.alpha / (fp_.clearance(p) + cfg_.eps) * metres;
  }
  /// Every pose along the arc, at most collision_step apart, is collision-free.
  bool arc_free(const Pose& from, double curvature, double distance) const {
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(distance) / k_.collision_step)));
    for (int i = 1; i <= n; ++i)
      if (fp_.collides(drive(from, curvature, distance * i / n))) return false;
    return true;
  }
  bool try_analytic(int node, KinematicOutcome& out);
  void reconstruct(int node, KinematicOutcome& out) const;

  const GridView& grid_;
  const FootprintChecker& fp_;
  ObstacleHeuristic& obstacle_h_;
  const PlannerConfig& cfg_;
  const KinematicConfig& k_;
  Pose goal_;
  double radius_, kmax_, step_;
  std::vector<double> curvatures_;
  std::vector<Node> nodes_;
  std::vector<PathSample> shot_;
};

bool HybridAStar::try_analytic(int index, KinematicOutcome& out) {
  const Node& node = nodes_[index];
  const CurvePath path = k_.allow_reverse ? reeds_shepp_shortest(node.pose, goal_, radius_)
                                          : dubins_shortest(node.pose, goal_, radius_);
  if (!path.valid() || path.length > k_.analytic_max_length) return false;
  // Gear changes inside the shot must respect the minimum segment length between cusps.
  double run = node.run;
  int direction = node.direction;
  bool cusp = false;
  for (const auto& seg : path.segments) {
    if (std::abs(seg.length) < 1e-9) continue;
    const int d = seg.length < 0 ? -1 : 1;
    if (direction != 0 && d != direction) {
      if (run < k_.min_segment_length - 1e-9) return false;
      run = 0.0;
      cusp = true;
    }
    direction = d;
    run += std::abs(seg.length);
  }
  // A shot that changes gear also drives at least the minimum after its last cusp.
  if (cusp && run < k_.min_segment_length - 1e-9) return false;
  std::vector<PathSample> samples = sample_path(node.pose, path, radius_, k_.collision_step);
  for (std::size_t i = 1; i < samples.size(); ++i)
    if (fp_.collides(samples[i].pose)) return false;
  double cost = node.g;
  int prev_dir = node.direction;
  for (const auto& seg : path.segments) {
    const double m = std::abs(seg.length);
    const int d = seg.length < 0 ? -1 : 1;
    cost += m * (d < 0 ? k_.reverse_penalty : 1.0) + k_.steer_penalty * std::abs(seg.steer) * m;
    if (prev_dir != 0 && d != prev_dir && m > 1e-9) cost += k_.gear_switch_penalty;
    if (m > 1e-9) prev_dir = d;
  }
  for (std::size_t i = 1; i < samples.size(); ++i)
    cost += safety_cost(samples[i].pose, k_.collision_step);
  shot_ = std::move(samples);
  out.cost = cost;
  out.analytic = true;
  return true;
}

void HybridAStar::reconstruct(int index, KinematicOutcome& out) const {
  std::vector<int> chain;
  for (int i = index; i >= 0; i = nodes_[i].parent) chain.push_back(i);
  std::reverse(chain.begin(), chain.end());
  const PathSample first = chain.size() > 1
                               ? PathSample{{}, nodes_[chain[1]].direction, nodes_[chain[1]].curvature}
                               : (!shot_.empty() ? shot_.front() : PathSample{});
  out.samples.push_back({nodes_[chain[0]].pose, first.direction, first.curvature});
  for (std::size_t c = 1; c < chain.size(); ++c) {
    const Node& from = nodes_[chain[c - 1]];
    const Node& to = nodes_[chain[c]];
    const double distance = to.direction * step_;
    const int n = std::max(1, static_cast<int>(std::ceil(step_ / k_.collision_step)));
    for (int i = 1; i <= n; ++i)
      out.samples.push_back({drive(from.pose, to.curvature, distance * i / n), to.direction, to.curvature});
  }
  for (std::size_t i = 1; i < shot_.size(); ++i) out.samples.push_back(shot_[i]);
}

KinematicOutcome HybridAStar::run(const Pose& start, const SearchLimits& limits) {
  KinematicOutcome out;
  detail::LimitCheck limit(limits, 1);  // an expansion costs tens of microseconds
  std::unordered_map<std::uint64_t, int> best;
  std::vector<Open> open;
  const auto push = [&](int node) {
    const double h = heuristic(nodes_[node].pose);
    if (!std::isfinite(h)) return;  // the goal cannot be reached from here
    open.push_back({nodes_[node].g + h, nodes_[node].g, node});
    std::push_heap(open.begin(), open.end(), worse);
  };
  nodes_.push_back(Node{start, 0.0, -1, 0, 0.0, 0.0, false});
  best[key(start)] = 0;
  push(0);

  while (!open.empty()) {
    std::pop_heap(open.begin(), open.end(), worse);
    const Open top = open.back();
    open.pop_back();
    if (nodes_[top.node].closed || top.g > nodes_[top.node].g) continue;
    const int index = top.node;
    if (at_goal(nodes_[index].pose)) {
      out.status = Status::Success;
      out.cost = nodes_[index].g;
      reconstruct(index, out);
      out.expansions = limit.expansions();
      return out;
    }
    if (limit.stopped(out)) return out;
    nodes_[index].closed = true;
    // Shots to the goal: every few expansions far away, every expansion close by.
    const Node node = nodes_[index];
    const double distance = std::hypot(node.pose.x - goal_.x, node.pose.y - goal_.y);
    const auto every = std::max<std::int64_t>(1, static_cast<std::int64_t>(distance / 10.0));
    if (distance <= k_.analytic_max_length && limit.expansions() % every == 0 &&
        try_analytic(index, out)) {
      out.status = Status::Success;
      reconstruct(index, out);
      out.expansions = limit.expansions();
      return out;
    }
    for (int direction : {1, -1}) {
      if (direction < 0 && !k_.allow_reverse) continue;
      const bool gear_change = node.direction != 0 && direction != node.direction;
      if (gear_change && node.run < k_.min_segment_length - 1e-9) continue;
      for (double curvature : curvatures_) {
        const double distance_signed = direction * step_;
        if (!arc_free(node.pose, curvature, distance_signed)) continue;
        const Pose end = drive(node.pose, curvature, distance_signed);
        double g = node.g + step_ * (direction < 0 ? k_.reverse_penalty : 1.0) +
                   k_.steer_penalty * std::abs(curvature) / kmax_ * step_ +
                   safety_cost(end, step_);
        if (node.direction != 0)
          g += k_.steer_change_penalty * std::abs(curvature - node.curvature) / kmax_;
        if (gear_change) g += k_.gear_switch_penalty;
        const std::uint64_t k = key(end);
        const auto found = best.find(k);
        if (found != best.end()) {
          Node& other = nodes_[found->second];
          if (other.closed || other.g <= g) continue;
          other.closed = true;  // superseded: its open-list entry is skipped
        }
        const double run = gear_change ? step_ : node.run + step_;
        nodes_.push_back(Node{end, g, index, direction, curvature, run, false});
        const int child = static_cast<int>(nodes_.size()) - 1;
        best[k] = child;
        push(child);
      }
    }
  }
  out.status = Status::NoPath;
  out.message = "no collision-free drivable path: every reachable pose bin was expanded";
  out.expansions = limit.expansions();
  return out;
}

}  // namespace

double planning_radius(const PlannerConfig& config) {
  return config.vehicle.min_turning_radius() / config.kinematic.steer_fraction;
}

double primitive_length(const PlannerConfig& config, double resolution) {
  if (config.kinematic.step_length > 0) return config.kinematic.step_length;
  const double one_bin = planning_radius(config) * 2 * M_PI / config.kinematic.heading_bins;
  return std::max(one_bin, 1.5 * M_SQRT2 * resolution);
}

KinematicOutcome kinematic_search(const GridView& grid, const FootprintChecker& footprint,
                                  ObstacleHeuristic& heuristic, const PlannerConfig& config,
                                  const Pose& start, const Pose& goal, const SearchLimits& limits) {
  HybridAStar search(grid, footprint, heuristic, config, goal);
  return search.run(start, limits);
}

}  // namespace bevplan
