#include "kinematic_search.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "angles.hpp"
#include "bevplan/errors.hpp"
#include "search_common.hpp"
#include "tree_buffers.hpp"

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
/// Once the two searches have made this many expansions without a path (the heuristic
/// misleads them round an obstacle: each floods the near side of a wall whose end the truck
/// must swing wide round), each tree tries to join the other...
constexpr std::int64_t kJoinAfter = 2000;
/// ...every this many of its expansions...
constexpr int kJoinEvery = 4;
/// ...through the other's nodes near it that promise the cheapest path (cost so far plus the
/// larger of distance and detour), of which it tries this many.
constexpr int kJoinCandidates = 4;
/// Side of the buckets that file a tree's expanded nodes for joining, in planning radii: a
/// node is offered the nodes of its own bucket and the eight round it...
constexpr double kBucketRadii = 1.5;
/// ...and never more buckets than this along a side of the map, which bounds their memory.
constexpr double kMaxBucketsPerSide = 256;
/// After a first path through a junction the searches go on for this share of the expansions
/// made so far (at least kSettleMin more), and the cheapest path found is kept: the first
/// junction round an obstacle is seldom the cheapest one near it. A first path that reaches a
/// tree's root ends the search, as in a one-way Hybrid A*.
constexpr double kSettleShare = 0.25;
constexpr std::int64_t kSettleMin = 64;
/// Heading sectors per bucket, each keeping the node last expanded there: a tree's frontier,
/// which faces the other tree.
constexpr int kSectors = 8;
/// The obstacle heuristics' difference is a lower bound only up to their discretisation: a
/// shot is taken to cross an obstacle when it is shorter than this share of the difference
/// less this many metres.
constexpr double kDetourShare = 0.9;
constexpr double kDetourSlack = 2.0;
/// A tree sealed in at its root (it runs out of bins without a node a body length away, while
/// the other still grows) starts again, once, on a lattice this many times finer in position
/// and heading wherever the body comes within a bin of its margin: there, poses a few
/// centimetres apart differ in what they can still do (a car wiggling out of a parking slot),
/// and a coarse bin keeps only the cheapest of them. Everywhere else the coarse lattice alone
/// is searched.
constexpr int kTightRefinement = 6;
/// The most open-space lattices beyond the base one (see Context::open_lattice).
constexpr int kOpenLattices = KinematicConfig::kMaxOpenSpaceLevels;

constexpr auto wrap = detail::wrap_angle;
int sign(double v) { return v < 0 ? -1 : 1; }

/// A stretch of constant gear next to a shot: its direction (0: none) and metres driven.
struct Run {
  int direction = 0;
  double metres = 0.0;
  bool cusp = false;  ///< a gear change bounds it at its far end (where a run before a shot
                      ///< began, or where one after it ends)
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
  /// The primitive length of lattice `lattice` (0: the base one; the fine lattice drives the
  /// base primitives).
  double step_at(int lattice) const { return s.step * (1 << std::max(0, lattice)); }
  /// The coarsest lattice for a pose of this approximate clearance: lattice k has bins and
  /// primitives 2^k times the base ones, and is used where the grown body is farther from every
  /// obstacle than its primitive is long. Open ground is crossed in a few long moves while a
  /// tight place keeps the short ones; every motion is still checked in full.
  int open_lattice(double clearance) const {
    int lattice = 0;
    while (lattice < k.open_space_levels && clearance - s.margin >= step_at(lattice + 1)) ++lattice;
    return lattice;
  }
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
  /// Whether a path's gear changes keep min_segment apart, given the runs before and after it:
  /// every run with a gear change at either end is at least min_segment long.
  bool runs_ok(const CurvePath& path, Run before, const Run& after) const {
    const double need = s.min_segment - 1e-9;
    for (const auto& seg : path.segments) {
      if (std::abs(seg.length) <= 1e-9) continue;
      const int d = sign(seg.length);
      if (before.direction != 0 && d != before.direction) {
        if (before.metres < need) return false;
        before = {d, 0.0, true};
      }
      before.direction = d;
      before.metres += std::abs(seg.length);
    }
    if (after.direction == 0) return !before.cusp || before.metres >= need;
    if (after.direction != before.direction) return before.metres >= need && after.metres >= need;
    return !(before.cusp || after.cusp) || before.metres + after.metres >= need;
  }
  /// What driving `path` from `at` costs, with its gear changes inside and where it meets the
  /// runs before and after it.
  double shot_cost(Pose at, const CurvePath& path, const Run& before, const Run& after) const {
    double cost = 0.0;
    drive_segments(at, path, s.radius,
                   [&](const Pose& from, double curvature, double length, const Pose&) {
                     cost += motion_cost(from, curvature, length);
                     return true;
                   });
    Run run = before;
    for (const auto& seg : path.segments) {
      if (std::abs(seg.length) <= 1e-12) continue;
      if (run.direction != 0 && sign(seg.length) != run.direction) cost += s.gear_penalty;
      run.direction = sign(seg.length);
    }
    if (after.direction != 0 && run.direction != 0 && after.direction != run.direction)
      cost += s.gear_penalty;
    return cost;
  }
  /// Whether every segment of a shot driven from `at` is free.
  bool shot_free(Pose at, const CurvePath& path) const {
    // A segment's check tests its end pose first: all the ends are tested before any segment
    // is followed through, so that a shot blocked at a later end costs no check of the
    // segments before it. The answer is the segments' own.
    return drive_segments(at, path, s.radius,
                          [&](const Pose&, double, double, const Pose& to) {
                            return !fp.collides(to, kSearchSlack);
                          }) &&
           drive_segments(at, path, s.radius,
                          [&](const Pose& from, double curvature, double length, const Pose&) {
                            return motion_free(from, curvature, length);
                          });
  }
  /// The cheapest of the first kShotCandidates shots from `from` to `to` that keep the runs
  /// and are free; empty when none is.
  std::optional<CurvePath> free_shot(const Pose& from, const Pose& to, const Run& before,
                                     const Run& after) const {
    int checked = 0;
    for (CurvePath& path : curve_paths(from, to)) {
      if (path.length > s.shot_max_length || !runs_ok(path, before, after)) continue;
      if (++checked > kShotCandidates) break;
      // Most shots collide: their costs are summed only once every segment is found free.
      if (shot_free(from, path)) return std::move(path);
    }
    return std::nullopt;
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

using Node = detail::TreeNode;
using Open = detail::OpenEntry;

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
  Tree(const Context& ctx, bool backward, const ObstacleHeuristic& h, bool refine_tight,
       detail::TreeBuffers& buffers)
      : ctx_(ctx),
        backward_(backward),
        refine_tight_(refine_tight),
        h_(h),
        nodes_(buffers.nodes),
        open_(buffers.open),
        best_(buffers.best),
        buckets_(buffers.buckets) {
    buffers.clear();
    const double r = ctx.grid.resolution();
    for (int lattice = -1; lattice <= kOpenLattices; ++lattice)
      bin_cols_[lattice + 1] =
          static_cast<std::int64_t>(std::ceil(ctx.grid.cols() * r / bin_at(lattice))) + 2;
    Node root;
    root.pose = backward ? ctx.target : ctx.start;
    if (backward && ctx.approach.direction != 0) {
      root.direction = -ctx.approach.direction;  // the approach, driven backwards
      root.run = ctx.approach.metres;
      root.after_cusp = true;  // nothing before it in search time
    }
    root.lattice = lattice_at(ctx.fp.approximate_clearance(root.pose));
    const double extent = std::max(ctx.grid.rows(), ctx.grid.cols()) * r;
    bucket_size_ = std::max(kBucketRadii * ctx.s.radius, extent / kMaxBucketsPerSide);
    bucket_rows_ = static_cast<int>(std::ceil(ctx.grid.rows() * r / bucket_size_)) + 1;
    bucket_cols_ = static_cast<int>(std::ceil(ctx.grid.cols() * r / bucket_size_)) + 1;
    buckets_.assign(static_cast<std::size_t>(bucket_rows_) * bucket_cols_ * kSectors, -1);
    nodes_.push_back(root);
    best_.set(key(root.pose, root.lattice), 0);
    push(0);
  }

  Step expand_one();
  bool refines_tight() const { return refine_tight_; }
  const ObstacleHeuristic& heuristic() const { return h_; }
  const Node& node(int index) const { return nodes_[index]; }
  /// The node the last expand_one() expanded (-1 before any).
  int last() const { return last_; }
  /// The run a node stands in, in real time: the gear the truck drives there and the metres
  /// of it driven (forward tree) or still to drive (backward tree) before a change.
  Run run_at(int index) const {
    const Node& n = nodes_[index];
    return {real(n.direction), n.run, n.after_cusp};
  }
  /// The real trajectory between the root and a node: root to node in the forward tree, node
  /// to root (the target) in the backward one.
  void chain(int index, std::vector<Motion>& out) const;
  /// Calls visit(index) for the node last expanded in each heading sector of the buckets round
  /// (x, y).
  template <class Visit>
  void near(double x, double y, const Visit& visit) const {
    const int b = bucket_of(x, y);
    if (b < 0) return;
    const int row = b / bucket_cols_, col = b % bucket_cols_;
    for (int r = std::max(0, row - 1); r <= std::min(bucket_rows_ - 1, row + 1); ++r)
      for (int c = std::max(0, col - 1); c <= std::min(bucket_cols_ - 1, col + 1); ++c)
        for (int sector = 0; sector < kSectors; ++sector) {
          const int index = buckets_[(r * bucket_cols_ + c) * kSectors + sector];
          if (index >= 0) visit(index);
        }
  }
  /// The farthest (m) a node of the tree lies from its root.
  double reach() const { return reach_; }
  /// The real trajectory of the path found, and its cost.
  std::vector<Motion> motions() const;
  double cost() const { return cost_; }
  bool analytic() const { return !shot_.segments.empty(); }

 private:
  /// The lattice this tree keys a pose of this approximate clearance on: the fine one (-1)
  /// near obstacles when it refines them, else the coarsest open one the clearance allows.
  int lattice_at(double clearance) const {
    if (refine_tight_ && ctx_.tight(clearance)) return -1;
    return ctx_.open_lattice(clearance);
  }
  /// Whether a pose's lattice depends on its clearance in this tree.
  bool lattice_varies() const { return refine_tight_ || ctx_.k.open_space_levels > 0; }
  /// The side (m) of a position bin on a lattice.
  double bin_at(int lattice) const {
    return lattice < 0 ? ctx_.s.bin_size / kTightRefinement : ctx_.s.bin_size * (1 << lattice);
  }
  /// The state bin of a pose on a lattice; the lattices' keys never meet.
  std::int64_t key(const Pose& p, int lattice) const {
    const double half = 0.5 * ctx_.grid.resolution(), bin = bin_at(lattice);
    const auto row = static_cast<std::int64_t>(std::floor((p.y + half) / bin)) + 1;
    const auto col = static_cast<std::int64_t>(std::floor((p.x + half) / bin)) + 1;
    const int bins = ctx_.k.heading_bins * (lattice < 0 ? kTightRefinement : 1);
    const double t = detail::wrap_positive(p.yaw);
    const auto heading = static_cast<std::int64_t>(std::lround(t / (2 * M_PI / bins))) % bins;
    const std::int64_t k = (row * bin_cols_[lattice + 1] + col) * bins + heading;
    return k * (kOpenLattices + 2) + lattice + 1;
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
  void expand(int index);
  /// Files an expanded node under its place and heading sector, in place of the one there.
  void record(int index);
  /// The bucket of a position, or -1 off the map.
  int bucket_of(double x, double y) const;

  const Context& ctx_;
  bool backward_;
  bool refine_tight_;
  const ObstacleHeuristic& h_;
  std::int64_t bin_cols_[kOpenLattices + 2] = {};  ///< per lattice, the fine one first
  std::vector<Node>& nodes_;
  std::vector<Open>& open_;
  detail::BinTable& best_;
  std::int64_t expanded_ = 0;
  double reach_ = 0.0;
  int found_ = -1;
  int last_ = -1;
  double bucket_size_ = 1.0;
  int bucket_rows_ = 0, bucket_cols_ = 0;
  std::vector<int>& buckets_;  ///< per bucket and heading sector, the node last expanded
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
  const Run before = backward_ ? Run{} : run_at(index);
  const Run after = backward_ ? run_at(index) : ctx_.approach;
  std::optional<CurvePath> shot = ctx_.free_shot(from, to, before, after);
  if (!shot) return false;
  shot_ = std::move(*shot);
  cost_ = n.g + ctx_.shot_cost(from, shot_, before, after);
  return true;
}

void Tree::expand(int index) {
  const Node node = nodes_[index];
  const KinematicConfig& k = ctx_.k;
  const double step = ctx_.step_at(node.lattice);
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
      if (lattice_varies()) clearance = ctx_.fp.approximate_clearance(end);
      const int lattice = clearance ? lattice_at(*clearance) : 0;
      const std::int64_t bin = key(end, lattice);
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
      Node child;
      child.pose = end;
      child.g = g;
      child.parent = index;
      child.direction = direction;
      child.curvature = curvature;
      child.distance = distance;
      child.lattice = lattice;
      child.run = gear_change ? step : node.run + step;
      child.after_cusp = gear_change || node.after_cusp;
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
    last_ = index;
    record(index);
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

void Tree::record(int index) {
  const Node& n = nodes_[index];
  const int b = bucket_of(n.pose.x, n.pose.y);
  if (b < 0) return;
  const auto sector = static_cast<int>(detail::wrap_positive(n.pose.yaw) / (2 * M_PI) * kSectors);
  buckets_[static_cast<std::size_t>(b) * kSectors + std::min(sector, kSectors - 1)] = index;
}

int Tree::bucket_of(double x, double y) const {
  const double row = std::floor(y / bucket_size_), col = std::floor(x / bucket_size_);
  if (!(row >= 0 && col >= 0 && row < bucket_rows_ && col < bucket_cols_)) return -1;
  return static_cast<int>(row) * bucket_cols_ + static_cast<int>(col);
}

void Tree::chain(int index, std::vector<Motion>& out) const {
  std::vector<int> nodes;
  for (int i = index; i >= 0; i = nodes_[i].parent) nodes.push_back(i);  // index .. root
  if (!backward_) {
    for (std::size_t c = nodes.size() - 1; c-- > 0;) {
      const Node& to = nodes_[nodes[c]];
      out.push_back({nodes_[to.parent].pose, to.curvature, to.distance});
    }
  } else {
    for (std::size_t c = 0; c + 1 < nodes.size(); ++c) {
      const Node& from = nodes_[nodes[c]];  // driven from here back to its parent
      out.push_back({from.pose, from.curvature, -from.distance});
    }
  }
}

/// Appends the motions of `shot` driven from `at`.
void append_shot(const Context& ctx, Pose at, const CurvePath& shot, std::vector<Motion>& out) {
  drive_segments(at, shot, ctx.s.radius,
                 [&](const Pose& from, double curvature, double length, const Pose&) {
                   out.push_back({from, curvature, length});
                   return true;
                 });
}

/// Appends the straight approach onto the goal, from where `out` ends (`from` when empty).
void append_approach(const Context& ctx, const Pose& from, std::vector<Motion>& out) {
  if (ctx.approach.direction == 0) return;
  const Pose at =
      out.empty() ? from : drive(out.back().from, out.back().curvature, out.back().distance);
  out.push_back({at, 0.0, ctx.approach.direction * ctx.approach.metres});
}

std::vector<Motion> Tree::motions() const {
  std::vector<Motion> out;
  if (!backward_) {
    chain(found_, out);
    append_shot(ctx_, nodes_[found_].pose, shot_, out);
    append_approach(ctx_, nodes_[found_].pose, out);
  } else {
    append_shot(ctx_, ctx_.start, shot_, out);
    chain(found_, out);
    append_approach(ctx_, ctx_.target, out);
  }
  return out;
}

/// A path found, and what it costs.
struct Found {
  std::vector<Motion> motions;
  double cost = kInf;
  bool analytic = false;
};

/// A path through both trees: the forward tree's path to one of its nodes, a shot, and the
/// backward tree's path from one of its nodes to the target.
struct Junction {
  int forward = -1;
  int backward = -1;
  CurvePath shot;
  double cost = 0.0;
};

/// Tries to join the node the tree `t` last expanded to the other tree's frontier near it, the
/// most promising nodes first: the two trees, grown towards each other round an obstacle, meet
/// there long before either reaches the other's root.
std::optional<Junction> join(const Context& ctx, const std::optional<Tree> (&trees)[2], int t) {
  const Tree& mine = *trees[t];
  const Tree& other = *trees[1 - t];
  const int index = mine.last();
  if (index < 0) return std::nullopt;
  const Node& here = mine.node(index);
  // The two obstacle heuristics bound the cost between two places from below (as the
  // difference of their costs to the goal, or to the start): a candidate that must go round an
  // obstacle to be reached ranks by that, and a shot shorter than it would cross the obstacle.
  const ObstacleHeuristic& to_goal = trees[0]->heuristic();
  const ObstacleHeuristic& to_start = trees[1]->heuristic();
  const auto apart = [&](const Pose& a, const Pose& b) {
    return std::max(std::abs(to_goal(a.x, a.y) - to_goal(b.x, b.y)),
                    std::abs(to_start(a.x, a.y) - to_start(b.x, b.y)));
  };
  struct Candidate {
    double score = 0.0;
    double apart = 0.0;
    int index = -1;
  };
  // near() offers at most a node per sector of nine buckets: held on the stack, a join made
  // every few expansions allocates nothing.
  std::array<Candidate, 9 * kSectors> candidates;
  std::size_t count = 0;
  other.near(here.pose.x, here.pose.y, [&](int o) {
    const Node& n = other.node(o);
    const double d = std::hypot(n.pose.x - here.pose.x, n.pose.y - here.pose.y);
    const double around = apart(here.pose, n.pose);
    if (d <= ctx.s.shot_max_length && around <= ctx.s.shot_max_length)
      candidates[count++] = {n.g + std::max(d, around), around, o};
  });
  const auto end = candidates.begin() + static_cast<std::ptrdiff_t>(count);
  std::sort(candidates.begin(), end,
            [](const Candidate& a, const Candidate& b) { return a.score < b.score; });
  int tried = 0;
  for (auto it = candidates.begin(); it != end && tried < kJoinCandidates; ++it) {
    const Candidate& c = *it;
    Junction j;
    j.forward = t == 0 ? index : c.index;
    j.backward = t == 0 ? c.index : index;
    const Tree& fwd = *trees[0];
    const Tree& bwd = *trees[1];
    const Pose& from = fwd.node(j.forward).pose;
    const Pose& to = bwd.node(j.backward).pose;
    if (ctx.curve_cost(from, to) < kDetourShare * c.apart - kDetourSlack) continue;
    ++tried;
    const Run before = fwd.run_at(j.forward), after = bwd.run_at(j.backward);
    std::optional<CurvePath> shot = ctx.free_shot(from, to, before, after);
    if (!shot) continue;
    j.shot = std::move(*shot);
    j.cost =
        fwd.node(j.forward).g + ctx.shot_cost(from, j.shot, before, after) + bwd.node(j.backward).g;
    return j;
  }
  return std::nullopt;
}

std::vector<Motion> junction_motions(const Context& ctx, const std::optional<Tree> (&trees)[2],
                                     const Junction& j) {
  std::vector<Motion> out;
  trees[0]->chain(j.forward, out);
  append_shot(ctx, trees[0]->node(j.forward).pose, j.shot, out);
  trees[1]->chain(j.backward, out);
  append_approach(ctx, ctx.target, out);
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

/// The two trees grown in turns, and the cheapest path they have found.
class Bidirectional {
 public:
  Bidirectional(const Context& ctx, const KinematicHeuristics& heuristics,
                detail::KinematicBuffers& buffers, const SearchLimits& limits,
                KinematicOutcome& out)
      : ctx_(ctx),
        heuristic_{&heuristics.to_goal, &heuristics.to_start},
        buffers_(buffers),
        limits_(limits),
        limit_(limits, 1),  // an expansion checks many footprints
        out_(out) {
    for (int t = 0; t < 2; ++t) plant(t, false);
  }

  /// Grows the trees until a path is settled on, the limits stop them or neither can grow.
  KinematicOutcome& run() {
    while (active_[0] || active_[1])
      for (int t = 0; t < 2; ++t)
        for (int i = 0; i < kTurn && active_[t]; ++i)
          if (!expand(t, i)) return out_;
    return best_ ? success() : exhausted();
  }

 private:
  /// One expansion of tree `t`, the `i`th of its turn; false when the search has ended (out_
  /// then holds its outcome).
  bool expand(int t, int i) {
    if (best_ && limit_.expansions() >= settle_until_) {
      success();
      return false;
    }
    if (limit_.stopped(out_)) {
      if (best_ && !limits_.cancelled()) success();
      return false;
    }
    const Tree::Step step = trees_[t]->expand_one();
    if (step == Tree::Step::Exhausted && sealed_in_for_good(t)) {
      if (best_)
        success();
      else
        sealed_in(out_, *trees_[t], t, ctx_, limit_.expansions());
      return false;
    }
    if (step == Tree::Step::Running && i % kJoinEvery == 0 && limit_.expansions() >= kJoinAfter)
      if (std::optional<Junction> j = join(ctx_, trees_, t))
        offer({junction_motions(ctx_, trees_, *j), j->cost, false}, true);
    if (step == Tree::Step::Found)
      offer({trees_[t]->motions(), trees_[t]->cost(), trees_[t]->analytic()}, false);
    return true;
  }

  /// Tree `t` ran out of bins: whether its end is sealed in on every lattice this pass tries.
  bool sealed_in_for_good(int t) {
    // Sealed in at its root while the other tree still grows: the fine lattice, once.
    active_[t] = active_[1 - t] && !trees_[t]->refines_tight() &&
                 trees_[t]->reach() < ctx_.config.vehicle.length;
    if (active_[t]) {
      plant(t, true);
      return false;
    }
    // Sealed in on the fine lattice as well: this end cannot get a body length away on any
    // lattice this pass searches, so the other tree, however far it grows, would meet nothing.
    // (A tree that did get away but ran out of bins proves less: its bins may have pruned the
    // way on, which the other tree can still find.)
    return active_[1 - t] && trees_[t]->refines_tight();
  }

  /// Starts tree `t` afresh at its root, in its buffers.
  void plant(int t, bool refine_tight) {
    trees_[t].reset();  // a tree's buffers are cleared only once it is gone
    trees_[t].emplace(ctx_, t == 1, *heuristic_[t], refine_tight, buffers_.trees[t]);
  }

  /// A path found; the search ends with the cheapest when it is not a junction, or once the
  /// settling after the first junction is over.
  void offer(Found found, bool junction) {
    if (!best_) {
      const auto share = static_cast<std::int64_t>(kSettleShare * limit_.expansions());
      settle_until_ = limit_.expansions() + (junction ? std::max(kSettleMin, share) : 0);
    }
    if (!best_ || found.cost < best_->cost) best_ = std::move(found);
  }

  KinematicOutcome& success() {
    out_.status = Status::Success;
    out_.message.clear();
    out_.samples = sample(ctx_.start, best_->motions, ctx_.k.collision_step);
    out_.cost = best_->cost + approach_cost(ctx_);
    out_.analytic = best_->analytic;
    out_.expansions = limit_.expansions();
    return out_;
  }

  KinematicOutcome& exhausted() {
    out_.status = Status::NoPath;
    out_.exhausted = true;
    out_.message =
        "no drivable path found: the searches from the start and back from the goal "
        "expanded every reachable bin under these limits: " +
        ctx_.s.describe() +
        ". The binning and the limits prune motions; a finer bin_size, a shorter "
        "min_segment_length" +
        std::string(ctx_.k.allow_reverse ? "" : ", allow_reverse") +
        " or a smaller footprint_margin may find one" + short_primitive_hint(ctx_.s);
    out_.expansions = limit_.expansions();
    return out_;
  }

  const Context& ctx_;
  const ObstacleHeuristic* heuristic_[2];
  detail::KinematicBuffers& buffers_;
  const SearchLimits& limits_;
  detail::LimitCheck limit_;
  KinematicOutcome& out_;
  std::optional<Tree> trees_[2];
  bool active_[2] = {true, true};
  std::optional<Found> best_;
  std::int64_t settle_until_ = std::numeric_limits<std::int64_t>::max();
};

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
                                  KinematicHeuristics& heuristics,
                                  detail::KinematicBuffers& buffers, const PlannerConfig& config,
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
  return Bidirectional(ctx, heuristics, buffers, limits, out).run();
}

}  // namespace bevplan
