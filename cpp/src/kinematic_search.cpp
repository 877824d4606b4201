#include "kinematic_search.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "angles.hpp"
#include "bevplan/errors.hpp"
#include "bin_table.hpp"
#include "search_common.hpp"

namespace bevplan {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// The search keeps this much room beyond the footprint margin, so that the verification of its
/// path (which resolves motions to FootprintChecker::kMotionResolution) never rejects it.
constexpr double kSearchSlack = 0.005;
/// The search resolves its own motions to this many metres: a motion that passes within it of
/// the margin counts as a collision.
constexpr double kSearchResolution = 0.01;
/// Shots (cheapest first) checked for collision from one node.
constexpr int kShotCandidates = 3;
/// Expansions each of the two searches makes in its turn.
constexpr int kTurn = 16;
/// A tree sealed in at its root (it runs out of bins without a node a body length away, while
/// the other still grows) starts again, once, on a lattice this many times finer in position
/// and heading wherever the body comes within a bin of its margin: there, poses a few
/// centimetres apart differ in what they can still do (a car wiggling out of a parking slot),
/// and a coarse bin keeps only the cheapest of them. Everywhere else the coarse lattice alone
/// is searched.
constexpr int kTightRefinement = 6;

constexpr auto wrap = detail::wrap_angle;
int sign(double v) { return v < 0 ? -1 : 1; }

/// A stretch of constant gear next to a shot: its direction (0: none) and metres driven.
struct Run {
  int direction = 0;
  double metres = 0.0;
};

/// One motion of the real trajectory: from a pose on a curvature for a signed distance.
struct Motion {
  Pose from;
  double curvature = 0.0;
  double distance = 0.0;
};

/// Drives the segments of `path` from `at` in turn (those of no length skipped), calling
/// `visit(from, curvature, length, to)` for each until it returns false; whether none did.
template <class Visit>
bool drive_segments(Pose at, const CurvePath& path, double radius, const Visit& visit) {
  for (const auto& seg : path.segments) {
    if (std::abs(seg.length) <= 1e-12) continue;
    const double curvature = seg.steer / radius;
    const Pose to = drive(at, curvature, seg.length);
    if (!visit(at, curvature, seg.length, to)) return false;
    at = to;
  }
  return true;
}

/// What both searches share: the query, the settings and the checks.
struct Context {
  const GridView& grid;
  const FootprintChecker& fp;
  const PlannerConfig& config;
  const KinematicConfig& k;
  KinematicSettings s;
  Pose start;
  ResolvedGoal goal;
  Pose target;   ///< where the approach begins (the goal pose without one)
  Run approach;  ///< the straight approach as a run of the real trajectory
  std::vector<double> curvatures;
  CurveCosts costs;

  Context(const GridView& g, const FootprintChecker& f, const PlannerConfig& c, const Pose& from,
          const ResolvedGoal& to)
      : grid(g),
        fp(f),
        config(c),
        k(c.kinematic),
        s(derive_settings(c, g.resolution())),
        start(from),
        goal(to),
        target(to.goal.approach_start()) {
    if (goal.goal.approach_length > 0)
      approach = {goal.goal.approach_direction, goal.goal.approach_length};
    const double kmax = 1.0 / s.radius;
    const int n = std::max(0, k.steering_samples);
    curvatures.push_back(0.0);
    for (int i = n + 1; i >= 1; --i) {
      curvatures.push_back(kmax * i / (n + 1));
      curvatures.push_back(-kmax * i / (n + 1));
    }
    costs = CurveCosts{k.reverse_penalty, k.steer_penalty, s.gear_penalty};
  }

  double curve_cost(const Pose& from, const Pose& to) const {
    return k.allow_reverse ? reeds_shepp_cost(from, to, s.radius, costs)
                           : dubins_cost(from, to, s.radius, costs);
  }
  std::vector<CurvePath> curve_paths(const Pose& from, const Pose& to) const {
    return k.allow_reverse ? reeds_shepp_paths(from, to, s.radius, costs)
                           : dubins_paths(from, to, s.radius, costs);
  }
  double safety_cost(const Pose& p, double metres) const {
    return safety_cost_at(fp.approximate_clearance(p), metres);
  }
  /// The same, given the body's approximate clearance (m).
  double safety_cost_at(double clearance, double metres) const {
    return k.safety_weight * config.alpha / (clearance + config.eps) * metres;
  }
  /// Whether a pose of this approximate clearance is keyed on the fine lattice.
  bool tight(double clearance) const { return clearance < s.margin + s.bin_size; }
  bool motion_free(const Pose& from, double curvature, double distance) const {
    return !fp.arc_collides(from, curvature, distance, kSearchSlack, kSearchResolution);
  }
  /// The cost of driving a motion (without the steering-change and gear terms).
  double motion_cost(const Pose& from, double curvature, double distance) const {
    const double m = std::abs(distance);
    const int pieces = std::max(1, static_cast<int>(std::ceil(m / s.step)));
    double safety = 0.0;
    for (int i = 1; i <= pieces; ++i)
      safety += safety_cost(drive(from, curvature, distance * i / pieces), m / pieces);
    return m * (distance < 0 ? k.reverse_penalty : 1.0) +
           k.steer_penalty * std::abs(curvature) * s.radius * m + safety;
  }
  /// Whether a path's gear changes keep min_segment apart, given the runs before and after it.
  bool runs_ok(const CurvePath& path, Run before, const Run& after) const {
    const double need = s.min_segment - 1e-9;
    bool cusp = false;
    for (const auto& seg : path.segments) {
      if (std::abs(seg.length) <= 1e-9) continue;
      const int d = sign(seg.length);
      if (before.direction != 0 && d != before.direction) {
        if (before.metres < need) return false;
        before.metres = 0.0;
        cusp = true;
      }
      before.direction = d;
      before.metres += std::abs(seg.length);
    }
    if (after.direction != 0 && after.direction != before.direction)
      return before.metres >= need && after.metres >= need;
    return !cusp || before.metres >= need;
  }
  /// The goal test on the pose after the approach.
  bool within_tolerance(const Pose& p) const {
    const Pose& g = goal.goal.pose;
    const double dx = p.x - g.x, dy = p.y - g.y;
    if (std::hypot(dx, dy) > goal.position_tolerance + 1e-12) return false;
    if (std::abs(wrap(p.yaw - g.yaw)) > goal.heading_tolerance + 1e-12) return false;
    const double along = dx * std::cos(g.yaw) + dy * std::sin(g.yaw);
    const double across = -dx * std::sin(g.yaw) + dy * std::cos(g.yaw);
    if (goal.goal.longitudinal_tolerance &&
        std::abs(along) > *goal.goal.longitudinal_tolerance + 1e-12)
      return false;
    return !(goal.goal.lateral_tolerance &&
             std::abs(across) > *goal.goal.lateral_tolerance + 1e-12);
  }
};

struct Node {
  Pose pose;
  double g = 0.0;
  int parent = -1;
  int direction = 0;        ///< search-time direction of the motion that reached it; 0 at the root
  double curvature = 0;     ///< of that motion
  double run = 0.0;         ///< metres in the current direction
  bool after_cusp = false;  ///< the current run began at a change of gear
  bool closed = false;
  bool keyed = false;  ///< its open-list key holds the full heuristic, not only the obstacle part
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

/// One Hybrid A* tree. The forward tree grows from the start towards the approach start; the
/// backward tree grows from the approach start, driving every motion reversed in time, and its
/// shots come from the start. Everything a tree reports is in real time.
class Tree {
 public:
  enum class Step { Running, Found, Exhausted };

  /// `refine_tight`: key the poses near obstacles on the fine lattice (kTightRefinement).
  Tree(const Context& ctx, bool backward, const ObstacleHeuristic& h, bool refine_tight)
      : ctx_(ctx), backward_(backward), refine_tight_(refine_tight), h_(h) {
    const double r = ctx.grid.resolution();
    bin_cols_ = static_cast<std::int64_t>(std::ceil(ctx.grid.cols() * r / ctx.s.bin_size)) + 2;
    Node root;
    root.pose = backward ? ctx.target : ctx.start;
    if (backward && ctx.approach.direction != 0) {
      root.direction = -ctx.approach.direction;  // the approach, driven backwards
      root.run = ctx.approach.metres;
      root.after_cusp = true;  // nothing before it in search time
    }
    nodes_.push_back(root);
    best_.set(key(root.pose, fine_at(ctx.fp.approximate_clearance(root.pose))), 0);
    push(0);
  }

  Step expand_one();
  bool refines_tight() const { return refine_tight_; }
  /// The farthest (m) a node of the tree lies from its root.
  double reach() const { return reach_; }
  /// The real trajectory of the path found, and its cost.
  std::vector<Motion> motions() const;
  double cost() const { return cost_; }
  bool analytic() const { return !shot_.segments.empty(); }

 private:
  /// Whether this tree keys a pose of this approximate clearance on the fine lattice.
  bool fine_at(double clearance) const { return refine_tight_ && ctx_.tight(clearance); }
  /// The state bin of a pose, on the fine lattice (keys < 0) or the coarse one (keys >= 0).
  std::int64_t key(const Pose& p, bool fine) const {
    const int refine = fine ? kTightRefinement : 1;
    const double half = 0.5 * ctx_.grid.resolution(), bin = ctx_.s.bin_size / refine;
    const auto row = static_cast<std::int64_t>(std::floor((p.y + half) / bin)) + 1;
    const auto col = static_cast<std::int64_t>(std::floor((p.x + half) / bin)) + 1;
    const int bins = ctx_.k.heading_bins * refine;
    const double t = detail::wrap_positive(p.yaw);
    const auto heading = static_cast<std::int64_t>(std::lround(t / (2 * M_PI / bins))) % bins;
    const std::int64_t k = (row * bin_cols_ * refine + col) * bins + heading;
    return fine ? -1 - k : k;
  }
  /// The curve half of the heuristic: the obstacle-free Dubins / Reeds-Shepp cost.
  double curve_heuristic(const Pose& p) const {
    return backward_ ? ctx_.curve_cost(ctx_.start, p) : ctx_.curve_cost(p, ctx_.target);
  }
  /// A node enters the open list keyed by the cheap obstacle half of the heuristic; when it
  /// comes up, the curve half is added and it goes back in, so that the curve is computed only
  /// for the nodes that come near expansion (both halves are lower bounds, and so is their max).
  void push(int index, double h) {
    if (!std::isfinite(h)) return;  // the target cannot be reached from here
    open_.push_back({nodes_[index].g + ctx_.k.heuristic_weight * h, nodes_[index].g, index});
    std::push_heap(open_.begin(), open_.end(), worse);
  }
  void push(int index) { push(index, h_(nodes_[index].pose.x, nodes_[index].pose.y)); }
  /// The real direction of a search-time motion.
  int real(int search_direction) const { return backward_ ? -search_direction : search_direction; }
  bool arrives(int index);
  bool try_shot(int index);
  /// Whether every segment of a shot driven from `at` is free, and what driving it costs.
  bool shot_free(Pose at, const CurvePath& path) const;
  double shot_cost(Pose at, const CurvePath& path) const;
  void expand(int index);

  const Context& ctx_;
  bool backward_;
  bool refine_tight_;
  const ObstacleHeuristic& h_;
  std::int64_t bin_cols_ = 0;
  std::vector<Node> nodes_;
  std::vector<Open> open_;
  detail::BinTable best_;
  std::int64_t expanded_ = 0;
  double reach_ = 0.0;
  int found_ = -1;
  CurvePath shot_;
  double cost_ = 0.0;
};

/// The forward tree's goal test: the approach from here is free and ends within tolerance.
bool Tree::arrives(int index) {
  const Node& n = nodes_[index];
  const Run& approach = ctx_.approach;
  const Pose end =
      approach.direction ? drive(n.pose, 0.0, approach.direction * approach.metres) : n.pose;
  if (!ctx_.within_tolerance(end)) return false;
  if (n.after_cusp && n.run < ctx_.s.min_segment - 1e-9) return false;
  if (approach.direction == 0) return true;
  if (n.direction != 0 && n.direction != approach.direction &&
      (n.run < ctx_.s.min_segment - 1e-9 || approach.metres < ctx_.s.min_segment - 1e-9))
    return false;
  return ctx_.motion_free(n.pose, 0.0, approach.direction * approach.metres);
}

bool Tree::try_shot(int index) {
  const Node& n = nodes_[index];
  // Shots run in real time: forward from the node to the target, backward from the start to
  // the node, whose tree then drives the real path on to the goal.
  const Pose from = backward_ ? ctx_.start : n.pose;
  const Pose to = backward_ ? n.pose : ctx_.target;
  const Run here{real(n.direction), n.run};
  const Run before = backward_ ? Run{} : here;
  const Run after = backward_ ? here : ctx_.approach;
  int checked = 0;
  for (CurvePath& path : ctx_.curve_paths(from, to)) {
    if (path.length > ctx_.s.shot_max_length || !ctx_.runs_ok(path, before, after)) continue;
    if (++checked > kShotCandidates) return false;
    // Most shots collide: their costs are summed only once every segment is found free.
    if (!shot_free(from, path)) continue;
    shot_ = std::move(path);
    cost_ = n.g + shot_cost(from, shot_);
    // Gear changes inside the shot and where it meets the tree.
    Run run = before;
    for (const auto& seg : shot_.segments) {
      if (std::abs(seg.length) <= 1e-12) continue;
      if (run.direction != 0 && sign(seg.length) != run.direction) cost_ += ctx_.s.gear_penalty;
      run.direction = sign(seg.length);
    }
    if (after.direction != 0 && run.direction != 0 && after.direction != run.direction)
      cost_ += ctx_.s.gear_penalty;
    return true;
  }
  return false;
}

bool Tree::shot_free(Pose at, const CurvePath& path) const {
  // A segment's check tests its end pose first: all the ends are tested before any segment is
  // followed through, so that a shot blocked at a later end costs no check of the segments
  // before it. The answer is the segments' own.
  return drive_segments(at, path, ctx_.s.radius,
                        [&](const Pose&, double, double, const Pose& to) {
                          return !ctx_.fp.collides(to, kSearchSlack);
                        }) &&
         drive_segments(at, path, ctx_.s.radius,
                        [&](const Pose& from, double curvature, double length, const Pose&) {
                          return ctx_.motion_free(from, curvature, length);
                        });
}

double Tree::shot_cost(Pose at, const CurvePath& path) const {
  double cost = 0.0;
  drive_segments(at, path, ctx_.s.radius,
                 [&](const Pose& from, double curvature, double length, const Pose&) {
                   cost += ctx_.motion_cost(from, curvature, length);
                   return true;
                 });
  return cost;
}

void Tree::expand(int index) {
  const Node node = nodes_[index];
  const KinematicConfig& k = ctx_.k;
  const double step = ctx_.s.step;
  for (int real_direction : {1, -1}) {
    if (real_direction < 0 && !k.allow_reverse) continue;
    const int direction = backward_ ? -real_direction : real_direction;
    const bool gear_change = node.direction != 0 && direction != node.direction;
    if (gear_change && node.run < ctx_.s.min_segment - 1e-9) continue;
    for (double curvature : ctx_.curvatures) {
      const double distance = direction * step;
      const Pose end = drive(node.pose, curvature, distance);
      // A motion is kept only if it is free, reaches a bin not yet expanded, and arrives
      // cheaper than the bin's node: the cheap tests go first, the collision check last.
      // The clearance is read before the bin's tests only where it picks the lattice.
      std::optional<double> clearance;
      if (refine_tight_) clearance = ctx_.fp.approximate_clearance(end);
      const std::int64_t bin = key(end, clearance && fine_at(*clearance));
      const int* const found = best_.find(bin);
      Node* const other = found != nullptr ? &nodes_[*found] : nullptr;
      if (other != nullptr && other->closed) continue;
      if (!clearance) clearance = ctx_.fp.approximate_clearance(end);
      double g = node.g + step * (real_direction < 0 ? k.reverse_penalty : 1.0) +
                 k.steer_penalty * std::abs(curvature) * ctx_.s.radius * step +
                 ctx_.safety_cost_at(*clearance, step);
      if (node.direction != 0)
        g += k.steer_change_penalty * std::abs(curvature - node.curvature) * ctx_.s.radius;
      if (gear_change) g += ctx_.s.gear_penalty;
      if (other != nullptr && other->g <= g) continue;
      if (!ctx_.motion_free(node.pose, curvature, distance)) continue;
      if (other != nullptr) other->closed = true;  // superseded: its open-list entry is skipped
      Node child{end,
                 g,
                 index,
                 direction,
                 curvature,
                 gear_change ? step : node.run + step,
                 gear_change || node.after_cusp,
                 false};
      nodes_.push_back(child);
      const Pose& root = nodes_.front().pose;
      reach_ = std::max(reach_, std::hypot(end.x - root.x, end.y - root.y));
      const int c = static_cast<int>(nodes_.size()) - 1;
      best_.set(bin, c);
      push(c);
    }
  }
}

Tree::Step Tree::expand_one() {
  while (!open_.empty()) {
    std::pop_heap(open_.begin(), open_.end(), worse);
    const Open top = open_.back();
    open_.pop_back();
    if (nodes_[top.node].closed || top.g > nodes_[top.node].g) continue;
    const int index = top.node;
    if (!nodes_[index].keyed) {
      nodes_[index].keyed = true;
      const double obstacle = (top.f - top.g) / ctx_.k.heuristic_weight;
      push(index, std::max(obstacle, curve_heuristic(nodes_[index].pose)));
      continue;
    }
    if (!backward_ && arrives(index)) {
      found_ = index;
      cost_ = nodes_[index].g;
      return Step::Found;
    }
    nodes_[index].closed = true;
    // Shots: every expansion close to the target, every few farther away.
    const Pose& p = nodes_[index].pose;
    const Pose& aim = backward_ ? ctx_.start : ctx_.target;
    const double distance = std::hypot(p.x - aim.x, p.y - aim.y);
    const auto every =
        std::max<std::int64_t>(1, static_cast<std::int64_t>(distance / (2 * ctx_.s.radius)));
    if (distance <= ctx_.s.shot_max_length && expanded_++ % every == 0 && try_shot(index)) {
      found_ = index;
      return Step::Found;
    }
    expand(index);
    return Step::Running;
  }
  return Step::Exhausted;
}

std::vector<Motion> Tree::motions() const {
  std::vector<Motion> out;
  std::vector<int> chain;
  for (int i = found_; i >= 0; i = nodes_[i].parent) chain.push_back(i);  // found .. root
  const auto shot = [&](Pose at) {
    drive_segments(at, shot_, ctx_.s.radius,
                   [&](const Pose& from, double curvature, double length, const Pose&) {
                     out.push_back({from, curvature, length});
                     return true;
                   });
  };
  if (!backward_) {
    for (std::size_t c = chain.size() - 1; c-- > 0;) {
      const Node& to = nodes_[chain[c]];
      out.push_back({nodes_[to.parent].pose, to.curvature, to.direction * ctx_.s.step});
    }
    shot(nodes_[found_].pose);
  } else {
    shot(ctx_.start);
    for (std::size_t c = 0; c + 1 < chain.size(); ++c) {
      const Node& from = nodes_[chain[c]];  // driven from here back to its parent
      out.push_back({from.pose, from.curvature, -from.direction * ctx_.s.step});
    }
  }
  if (ctx_.approach.direction != 0) {
    const Pose from = out.empty()
                          ? (backward_ ? ctx_.target : nodes_[found_].pose)
                          : drive(out.back().from, out.back().curvature, out.back().distance);
    out.push_back({from, 0.0, ctx_.approach.direction * ctx_.approach.metres});
  }
  return out;
}

/// The motions sampled at most `step` apart; each sample carries the direction and curvature of
/// the motion arriving at it (the first: leaving it).
std::vector<PathSample> sample(const Pose& start, const std::vector<Motion>& motions, double step) {
  std::vector<PathSample> out;
  const PathSample first{start, motions.empty() ? 1 : sign(motions.front().distance),
                         motions.empty() ? 0.0 : motions.front().curvature};
  out.push_back(first);
  for (const Motion& m : motions) {
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(m.distance) / step - 1e-9)));
    for (int i = 1; i <= n; ++i)
      out.push_back(
          {drive(m.from, m.curvature, m.distance * i / n), sign(m.distance), m.curvature});
  }
  return out;
}

double approach_cost(const Context& ctx) {
  if (ctx.approach.direction == 0) return 0.0;
  return ctx.motion_cost(ctx.target, 0.0, ctx.approach.direction * ctx.approach.metres);
}

/// `v` with `digits` decimals; a number too large for that reads as shown() has it ("1e+300").
std::string fixed(double v, int digits = 2) {
  if (!(std::abs(v) < 1e9)) return shown(v);
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

/// Why a search with a short step_length may find nothing: a primitive shorter than a bin's
/// diagonal can end in the bin it left, and one that turns less than half a heading bin mostly
/// ends in the bin of the straight primitive from the same pose, where the cheaper straight is
/// kept. The derived step leaves its bin and turns one heading bin (the finer pass's half a
/// bin). Empty when neither applies.
std::string short_primitive_hint(const KinematicSettings& s) {
  const double heading_bin = 2 * M_PI / s.heading_bins;
  const double turn = s.step / s.radius;  // a full-lock primitive's heading change
  const bool stays = s.step < M_SQRT2 * s.bin_size * (1.0 - 1e-9);
  const bool straightens = turn < 0.5 * heading_bin * (1.0 - 1e-9);
  if (!stays && !straightens) return "";
  std::string why = ". Its primitives of " + fixed(s.step) + " m";
  if (stays)
    why += " are shorter than a " + fixed(s.bin_size) +
           " m bin's diagonal, so a move can end in the bin it left";
  if (stays && straightens) why += ", and";
  if (straightens)
    why += " turn only " + fixed(turn / heading_bin) +
           " of a heading bin at the planning turn, so a turn mostly ends in the bin of the "
           "straight move, which keeps the cheaper straight";
  const double enough = std::max(M_SQRT2 * s.bin_size, 0.5 * heading_bin * s.radius);
  return why + ": a step_length of at least " + fixed(enough) + " m lets the search move on";
}

/// The NoPath of a pass in which the tree from one end (`t`: 0 start, 1 goal) expanded every
/// bin it reached while the other still grew.
KinematicOutcome& sealed_in(KinematicOutcome& out, const Tree& tree, int t, const Context& ctx,
                            std::int64_t expansions) {
  const char* end = t == 0 ? "start" : "goal";
  const double reach = tree.reach();
  out.status = Status::NoPath;
  out.exhausted = true;
  out.expansions = expansions;
  out.message = std::string("no drivable path found: the search ") +
                (t == 0 ? "from the start" : "back from the goal") +
                " expanded every bin it reached" +
                (tree.refines_tight() ? ", on the finer lattice near obstacles too, " : ", ") +
                (reach > 0 ? "none more than " + fixed(reach) + " m from the " + end
                           : std::string("without a free move from the ") + end) +
                ": the " + end + " is sealed in under these limits: " + ctx.s.describe() +
                ". A smaller footprint_margin, or a shorter step_length and min_segment_length, "
                "may free it" +
                short_primitive_hint(ctx.s);
  return out;
}

}  // namespace

std::string KinematicSettings::describe() const {
  return "turning radius " + fixed(radius) + " m, " +
         (reverse ? "forward and reverse with at least " + fixed(min_segment) +
                        " m between gear changes"
                  : std::string("forward only")) +
         ", primitives of " + fixed(step) + " m, bins of " + fixed(bin_size) + " m x " +
         std::to_string(heading_bins) + " headings, footprint margin " + fixed(margin) + " m";
}

KinematicSettings derive_settings(const PlannerConfig& config, double resolution) {
  const KinematicConfig& k = config.kinematic;
  const VehicleConfig& v = config.vehicle;
  KinematicSettings s;
  s.radius = planning_radius(config);
  s.step = primitive_length(config, resolution);
  s.bin_size = k.bin_size.value_or(std::max(resolution, 0.5 * s.step));
  s.min_segment = k.min_segment_length.value_or(s.step);
  s.gear_penalty = k.gear_switch_penalty.value_or(v.wheelbase);
  s.shot_max_length = k.analytic_max_length.value_or(std::max(30.0, 8.0 * s.radius));
  s.reverse = k.allow_reverse;
  s.heading_bins = k.heading_bins;
  s.margin = k.footprint_margin;
  return s;
}

double planning_radius(const PlannerConfig& config) {
  return config.vehicle.min_turning_radius() / config.kinematic.steer_fraction;
}

double primitive_length(const PlannerConfig& config, double resolution) {
  if (config.kinematic.step_length) return *config.kinematic.step_length;
  const double one_bin = planning_radius(config) * 2 * M_PI / config.kinematic.heading_bins;
  return std::max(one_bin, 1.5 * M_SQRT2 * resolution);
}

KinematicOutcome kinematic_search(const GridView& grid, const FootprintChecker& footprint,
                                  KinematicHeuristics& heuristics, const PlannerConfig& config,
                                  const Pose& start, const ResolvedGoal& goal,
                                  const SearchLimits& limits) {
  KinematicOutcome out;
  const Context ctx(grid, footprint, config, start, goal);
  if (ctx.approach.direction != 0 &&
      !ctx.motion_free(ctx.target, 0.0, ctx.approach.direction * ctx.approach.metres)) {
    out.message = "the straight approach of " + fixed(ctx.approach.metres) + " m " +
                  (ctx.approach.direction < 0 ? "reversing" : "driving forward") +
                  " onto the goal is blocked: the footprint collides along it";
    return out;
  }
  if (!heuristics.to_goal.set_goal(ctx.target.x, ctx.target.y, limits) ||
      !heuristics.to_start.set_goal(start.x, start.y, limits)) {
    out.status = Status::Timeout;
    out.message = "max_planning_time ran out while building the obstacle heuristic";
    return out;
  }
  if (!std::isfinite(heuristics.to_goal(start.x, start.y))) {
    out.message =
        "no passage wide enough for the vehicle (its inscribed circle grown by the "
        "footprint margin) connects the start to the goal";
    return out;
  }
  const ObstacleHeuristic* tree_heuristic[2] = {&heuristics.to_goal, &heuristics.to_start};
  std::optional<Tree> trees[2];
  for (int t = 0; t < 2; ++t) trees[t].emplace(ctx, t == 1, *tree_heuristic[t], false);
  bool active[2] = {true, true};
  detail::LimitCheck limit(limits, 1);  // an expansion checks many footprints
  while (active[0] || active[1]) {
    for (int t = 0; t < 2; ++t) {
      for (int i = 0; i < kTurn && active[t]; ++i) {
        if (limit.stopped(out)) return out;
        const Tree::Step step = trees[t]->expand_one();
        if (step == Tree::Step::Exhausted) {
          // Sealed in at its root while the other tree still grows: the fine lattice, once.
          active[t] = active[1 - t] && !trees[t]->refines_tight() &&
                      trees[t]->reach() < config.vehicle.length;
          if (active[t]) {
            trees[t].emplace(ctx, t == 1, *tree_heuristic[t], true);
          } else if (active[1 - t] && trees[t]->refines_tight()) {
            // Sealed in on the fine lattice as well: this end cannot get a body length away on
            // any lattice this pass searches, so the other tree, however far it grows, would
            // meet nothing. (A tree that did get away but ran out of bins proves less: its
            // bins may have pruned the way on, which the other tree can still find.)
            return sealed_in(out, *trees[t], t, ctx, limit.expansions());
          }
        }
        if (step != Tree::Step::Found) continue;
        out.status = Status::Success;
        out.samples = sample(start, trees[t]->motions(), config.kinematic.collision_step);
        out.cost = trees[t]->cost() + approach_cost(ctx);
        out.analytic = trees[t]->analytic();
        out.expansions = limit.expansions();
        return out;
      }
    }
  }
  out.status = Status::NoPath;
  out.exhausted = true;
  out.message =
      "no drivable path found: the searches from the start and back from the goal "
      "expanded every reachable bin under these limits: " +
      ctx.s.describe() +
      ". The binning and the limits prune motions; a finer bin_size, a shorter "
      "min_segment_length" +
      std::string(config.kinematic.allow_reverse ? "" : ", allow_reverse") +
      " or a smaller footprint_margin may find one" + short_primitive_hint(ctx.s);
  out.expansions = limit.expansions();
  return out;
}

}  // namespace bevplan
