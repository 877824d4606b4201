#include "bevplan/footprint.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "angles.hpp"
#include "bevplan/curves.hpp"
#include "row_obstacles.hpp"

namespace bevplan {

namespace {
constexpr double kHalfDiagonal = 0.70710678118654757;  // cell centre to corner, in cells
constexpr double kBoundaryEps = 1e-9;                  // points on the boundary are inside
constexpr double kOutlineSpacing = 0.5;                // metres between clearance samples
/// The EDT shortcut covers the body with discs along its axis, each of a piece at most this
/// share of the half width long: the discs then reach only a little beyond the body's sides.
constexpr double kDiscPiece = 0.2;
constexpr int kMaxDiscs = 16;
/// The first subdivision of a motion keeps every point of the body within this many metres of
/// a checked pose, so that the grown test rectangles stay close to the body's own size.
constexpr double kFirstPieceReach = 0.25;
constexpr double kInf = std::numeric_limits<double>::infinity();
/// Poses farther than this many cells from the map are outside it; closer ones convert to int.
constexpr double kFarCells = 1e8;

// Floor, ceil and round for values well inside the int range, without a libm call.
int floor_int(double v) {
  const int i = static_cast<int>(v);
  return i - (v < i);
}
int ceil_int(double v) {
  const int i = static_cast<int>(v);
  return i + (v > i);
}
int round_int(double v) { return floor_int(v + 0.5); }

}  // namespace

FootprintChecker::FootprintChecker(const GridView& grid, const SafetyField& field,
                                   const VehicleConfig& vehicle, double margin)
    : FootprintChecker(grid, vehicle, margin) {
  field_ = &field;
}

FootprintChecker::FootprintChecker(const GridView& grid, const VehicleConfig& vehicle,
                                   double margin)
    : grid_(&grid),
      vehicle_(vehicle),
      margin_(margin),
      rows_(std::make_shared<const RowObstacles>(grid)) {
  const double r = grid.resolution();
  half_length_cells_ = vehicle.body(margin).half_length() / r;
  const BodyRectangle grown = vehicle.body(margin);
  half_width_cells_ = grown.half_width / r;
  centre_offset_ = grown.centre_offset();
  reach_ = grown.reach();
  longest_arm_ = std::max(grown.front, grown.rear);

  // Outline of the body (not grown), in the vehicle frame, about kOutlineSpacing apart.
  const BodyRectangle body = vehicle.body();
  const double x0 = -body.rear, x1 = body.front, y0 = -body.half_width, y1 = body.half_width;
  const double corners[5][2] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}, {x0, y0}};
  for (int side = 0; side < 4; ++side) {
    const double dx = corners[side + 1][0] - corners[side][0];
    const double dy = corners[side + 1][1] - corners[side][1];
    const int pieces =
        std::max(1, static_cast<int>(std::ceil(std::hypot(dx, dy) / kOutlineSpacing)));
    for (int i = 0; i < pieces; ++i) {
      outline_x_.push_back(corners[side][0] + dx * i / pieces);
      outline_y_.push_back(corners[side][1] + dy * i / pieces);
    }
  }
}

FootprintChecker::Placed FootprintChecker::place(const Pose& pose) const {
  const double r = grid_->resolution();
  Placed p;
  p.ux = std::cos(pose.yaw);
  p.uy = std::sin(pose.yaw);
  p.cx = (pose.x + centre_offset_ * p.ux) / r;
  p.cy = (pose.y + centre_offset_ * p.uy) / r;
  p.far = !(std::abs(p.cx) < kFarCells && std::abs(p.cy) < kFarCells);  // NaN is far too
  return p;
}

int FootprintChecker::edt_verdict(const Placed& placed, double a, double b) const {
  // The rectangle is covered by discs along its axis: when no obstacle centre lies in any of
  // them (EDT at the nearest cell, less half a cell diagonal) the pose is free; an obstacle in a
  // disc round an axis point that fits inside the body is a collision.
  if (placed.far) return -1;
  if (field_ == nullptr) return 0;
  const int discs = std::clamp(ceil_int(a / (kDiscPiece * b)), 1, kMaxDiscs);
  const double piece = a / discs;
  const double disc = std::sqrt(piece * piece + b * b);
  const double step_x = 2 * piece * placed.ux, step_y = 2 * piece * placed.uy;
  double along = -a + piece;
  double px = placed.cx + placed.ux * along, py = placed.cy + placed.uy * along;
  const int rows = grid_->rows(), cols = grid_->cols();
  const float* distance = field_->distance().ptr<float>();
  const std::size_t stride = field_->distance().step1();
  for (int i = 0; i < discs; ++i, along += 2 * piece, px += step_x, py += step_y) {
    const int nc = round_int(px), nr = round_int(py);
    // An axis point outside the map: the rectangle covers the virtual cell centre beside it.
    if (nr < 0 || nc < 0 || nr >= rows || nc >= cols) return b > kHalfDiagonal ? -1 : 0;
    const double d = distance[static_cast<std::size_t>(nr) * stride + static_cast<std::size_t>(nc)];
    const double inner = std::min(b, a - std::abs(along));  // largest disc inside the rectangle
    if (d + kHalfDiagonal < inner) return -1;
    const bool inside_map =
        px - disc > -1.0 && py - disc > -1.0 && px + disc < cols && py + disc < rows;
    if (!inside_map || d - kHalfDiagonal <= disc) return 0;
  }
  return 1;
}

bool FootprintChecker::surely_free(const Pose& pose, double extra) const {
  const double r = grid_->resolution();
  return edt_verdict(place(pose), half_length_cells_ + extra / r, half_width_cells_ + extra / r) >
         0;
}

bool FootprintChecker::collides(const Pose& pose, double extra) const {
  const double r = grid_->resolution();
  const Placed placed = place(pose);
  const int verdict =
      edt_verdict(placed, half_length_cells_ + extra / r, half_width_cells_ + extra / r);
  return verdict == 0 ? exact_hit(placed, extra) : verdict < 0;
}

bool FootprintChecker::collides_exact(const Pose& pose, double extra) const {
  return exact_hit(place(pose), extra);
}

bool FootprintChecker::exact_hit(const Placed& placed, double extra, Sweep sweep) const {
  if (placed.far) return true;
  const double cx = placed.cx, cy = placed.cy, ux = placed.ux, uy = placed.uy;
  const double a = half_length_cells_ + (extra + sweep.along) / grid_->resolution();
  const double b = half_width_cells_ + (extra + sweep.across) / grid_->resolution();
  const double row_reach = a * std::abs(uy) + b * std::abs(ux);
  const int row_lo = ceil_int(cy - row_reach - kBoundaryEps);
  const int row_hi = floor_int(cy + row_reach + kBoundaryEps);
  const int rows = grid_->rows(), cols = grid_->cols();
  // On row cy + dy the rectangle spans offsets x - cx in [lo, hi], the overlap of the slabs
  // |(t, dy).u| <= a and |(t, dy).v| <= b. Each slab's ends move linearly with dy; a slab
  // parallel to the rows holds every t, or none once dy leaves it.
  struct Slab {
    double lo0, hi0, step;  // ends at dy = 0 and their change per row
    double along, half;     // for a slab parallel to the rows: |dy * along| <= half
    bool parallel;
  };
  const auto slab = [](double across, double along, double half) {
    if (std::abs(across) <= 1e-12) return Slab{-kInf, kInf, 0.0, along, half, true};
    const double p = -half / across, q = half / across;
    return Slab{std::min(p, q), std::max(p, q), -along / across, along, half, false};
  };
  const Slab s1 = slab(ux, uy, a), s2 = slab(-uy, ux, b);
  for (int row = row_lo; row <= row_hi; ++row) {
    const double dy = row - cy;
    if ((s1.parallel && std::abs(dy * s1.along) > s1.half + kBoundaryEps) ||
        (s2.parallel && std::abs(dy * s2.along) > s2.half + kBoundaryEps))
      continue;
    const double lo = std::max(s1.lo0 + dy * s1.step, s2.lo0 + dy * s2.step);
    const double hi = std::min(s1.hi0 + dy * s1.step, s2.hi0 + dy * s2.step);
    const int col_lo = ceil_int(cx + lo - kBoundaryEps), col_hi = floor_int(cx + hi + kBoundaryEps);
    if (col_lo > col_hi) continue;
    if (row < 0 || row >= rows || col_lo < 0 || col_hi >= cols) return true;  // leaves the map
    if (rows_->next(row, col_lo) <= col_hi) return true;
  }
  return false;
}

// A pose whose clearance is c keeps every pose within |t - tm| <= c / rate of it free, so each
// checked pose certifies a stretch round it and only the rest is searched further, down to
// pieces whose spread is `resolution`. Cheaper tests first try to certify a whole piece: the body
// grown by the spread, which holds every pose of the piece, and the body grown by the piece's
// sweep, which along a wall is much narrower.
//
// The motion collides when any piece does, whatever the order they are looked at in: they are
// taken breadth first, so that a collision in the middle of the motion is met before the pieces
// on either side of it are certified to the last detail.
template <class PoseAt, class SweepOf>
bool FootprintChecker::motion_hits(const PoseAt& pose_at, const SweepOf& sweep_of, double rate,
                                   double extra, double resolution) const {
  const double r = grid_->resolution();
  const auto grown = [&](const Placed& placed, Sweep by) {
    return edt_verdict(placed, half_length_cells_ + (extra + by.along) / r,
                       half_width_cells_ + (extra + by.across) / r) > 0;
  };
  struct Piece {
    double t0, t1;
  };
  std::vector<Piece> pieces;
  // What one piece's pose tells: it is free, it collides, or the parts of it its clearance
  // leaves uncertified go back in the queue.
  const auto look_at = [&](const Piece piece) -> bool {
    const double t0 = piece.t0, t1 = piece.t1;
    const double tm = 0.5 * (t0 + t1), spread = 0.5 * (t1 - t0) * rate;
    if (spread <= 1e-12) return false;  // covered by the stretches certified round it
    const Pose p = pose_at(tm);
    const Placed placed = place(p);
    const Sweep round{spread, spread};
    if (grown(placed, round)) return false;
    // The sweep is grown by the resolution too: a piece it certifies keeps that clearance
    // throughout, so the search below would have certified it as well, and every answer is
    // the one the pieces alone give.
    const Sweep swept = sweep_of(0.5 * (t1 - t0), placed.ux, placed.uy);
    const Sweep narrow{std::min(swept.along, spread) + resolution,
                       std::min(swept.across, spread) + resolution};
    const bool narrower = narrow.along < spread || narrow.across < spread;
    if (narrower && (grown(placed, narrow) || !exact_hit(placed, extra, narrow))) return false;
    // The rectangle grown by the spread: with no obstacle centre in it the piece is free. This
    // test reads half what the clearance does. When it holds the narrow one, which found an
    // obstacle, it would find one too.
    const bool holds_narrow = narrower && narrow.along <= spread && narrow.across <= spread;
    if (!holds_narrow && !exact_hit(placed, extra, round)) return false;
    // The clearance comes back capped at the spread; rounding may leave it a hair below.
    const double c = clearance(p, extra, spread);
    if (c >= spread * (1.0 - 1e-9)) return false;
    if (c <= 0.0 || spread <= resolution) return true;
    const double certified = c / rate;
    pieces.push_back({t0, tm - certified});
    pieces.push_back({tm + certified, t1});
    return false;
  };
  // A motion that collides mostly does so at its end (a primitive driven into the edge of the
  // road): one test there answers what the pieces would reach only after certifying all those
  // before it.
  if (collides(pose_at(1.0), extra)) return true;
  const int first = std::max(1, ceil_int(rate / (2 * kFirstPieceReach)));
  pieces.reserve(static_cast<std::size_t>(first));
  for (int i = 0; i < first; ++i)
    pieces.push_back({static_cast<double>(i) / first, static_cast<double>(i + 1) / first});
  for (std::size_t next = 0; next < pieces.size(); ++next)
    if (look_at(pieces[next])) return true;  // a copy: look_at may grow the queue
  return false;
}

// A point at (a, b) from the reference point (|a| <= arm, |b| <= half_width) turns to within
// arm (1 - cos) + half_width sin along the axis and arm sin + half_width (1 - cos) across it,
// with 1 - cos <= turn² / 2 and sin <= turn.
FootprintChecker::Sweep FootprintChecker::turning_sweep(double along, double across, double turn,
                                                        double arm, double half_width) {
  const double bend = 0.5 * turn * turn;
  return {along + arm * bend + half_width * turn, across + arm * turn + half_width * bend};
}

bool FootprintChecker::motion_collides(const Pose& a, const Pose& b, double extra) const {
  const double dx = b.x - a.x, dy = b.y - a.y, dyaw = detail::wrap_angle(b.yaw - a.yaw);
  const auto pose_at = [&](double t) { return Pose{a.x + t * dx, a.y + t * dy, a.yaw + t * dyaw}; };
  const double arm = longest_arm_ + extra,
               half_width = half_width_cells_ * grid_->resolution() + extra;
  // The reference point moves h (dx, dy) either way; its parts along and across the middle
  // pose's axis (ux, uy).
  const auto sweep_of = [&](double h, double ux, double uy) {
    return turning_sweep(h * std::abs(dx * ux + dy * uy), h * std::abs(dy * ux - dx * uy),
                         h * std::abs(dyaw), arm, half_width);
  };
  const double rate = std::hypot(dx, dy) + std::abs(dyaw) * (reach_ + extra);
  return motion_hits(pose_at, sweep_of, rate, extra, kMotionResolution);
}

bool FootprintChecker::arc_collides(const Pose& from, double curvature, double distance,
                                    double extra, double resolution) const {
  const auto pose_at = [&](double t) { return drive(from, curvature, t * distance); };
  const double arm = longest_arm_ + extra,
               half_width = half_width_cells_ * grid_->resolution() + extra;
  // Over s metres of arc the reference point moves |sin(k s) / k| <= s along the middle
  // pose's axis and (1 - cos(k s)) / |k| <= s * |k s| / 2 across it, and turns by |k s|.
  const auto sweep_of = [&](double h, double, double) {
    const double s = h * std::abs(distance), turn = s * std::abs(curvature);
    return turning_sweep(s, 0.5 * s * turn, turn, arm, half_width);
  };
  const double rate = std::abs(distance) * (1.0 + std::abs(curvature) * (reach_ + extra));
  return motion_hits(pose_at, sweep_of, rate, extra, resolution);
}

namespace {

/// The rectangle of a placed pose seen from the rows of the grid (all in cells): where each row
/// crosses it, and the squared distance from it to a cell centre.
struct RowView {
  double cx, cy, ux, uy, a, b;
  double lo1, hi1, s1, lo2, hi2, s2, limit;

  RowView(double cx_, double cy_, double ux_, double uy_, double a_, double b_)
      : cx(cx_), cy(cy_), a(a_), b(b_) {
    // Tiny axis components stand in for zero: the slab ends then lie far outside the map.
    ux = std::abs(ux_) < 1e-12 ? std::copysign(1e-12, ux_) : ux_;
    uy = std::abs(uy_) < 1e-12 ? std::copysign(1e-12, uy_) : uy_;
    // Offsets t = x - cx on row cy + dy inside both slabs |(t, dy).u| <= a and |(t, dy).v| <= b;
    // each slab's ends move linearly with dy.
    lo1 = std::min(-a / ux, a / ux), hi1 = std::max(-a / ux, a / ux), s1 = -uy / ux;
    lo2 = std::min(b / uy, -b / uy), hi2 = std::max(b / uy, -b / uy), s2 = ux / uy;
    limit = a + b + 1.0;
  }
  double reach() const { return a * std::abs(uy) + b * std::abs(ux); }
  double squared(double col, double dy) const {
    const double px = col - cx;
    const double lx = std::max(std::abs(px * ux + dy * uy) - a, 0.0);
    const double ly = std::max(std::abs(dy * ux - px * uy) - b, 0.0);
    return lx * lx + ly * ly;
  }
};

}  // namespace

double FootprintChecker::clearance(const Pose& pose, double extra, double cap) const {
  const Placed placed = place(pose);
  if (placed.far) return 0.0;
  const double r = grid_->resolution();
  const RowView v(placed.cx, placed.cy, placed.ux, placed.uy, half_length_cells_ + extra / r,
                  half_width_cells_ + extra / r);
  const double y_lo = v.cy - v.reach(), y_hi = v.cy + v.reach();
  // The corners with the smallest and the largest y: the nearest points to rows beyond them.
  const double x_bottom = v.cx + (v.uy > 0 ? -v.a : v.a) * v.ux + (v.ux > 0 ? v.b : -v.b) * v.uy;
  const double x_top = 2 * v.cx - x_bottom;
  const int rows = grid_->rows(), cols = grid_->cols();
  // Along a row the distance to a convex set is convex, smallest on the stretch [x_left,
  // x_right] where the row crosses the rectangle (or below its nearest corner): only the first
  // obstacle on either side of the stretch, or one inside it (distance 0), can be nearest.
  // Outside the map every cell centre is an obstacle.
  double best = (cap / r) * (cap / r);
  const auto visit = [&](int row, double x_left, double x_right) {
    int right = ceil_int(x_left), left = floor_int(x_right);
    if (row >= 0 && row < rows) {
      if (right >= 0 && right < cols) right = rows_->next(row, right);
      if (left >= 0 && left < cols) left = rows_->previous(row, left);
    }
    const double dy = row - v.cy;
    best = std::min(best, std::min(v.squared(right, dy), v.squared(left, dy)));
  };
  const int first = std::max(-1, ceil_int(y_lo)), last = std::min(rows, floor_int(y_hi));
  for (int row = first; row <= last && best > 0.0; ++row) {
    const double dy = row - v.cy;
    double lo = std::max(std::max(v.lo1 + dy * v.s1, v.lo2 + dy * v.s2), -v.limit);
    double hi = std::min(std::min(v.hi1 + dy * v.s1, v.hi2 + dy * v.s2), v.limit);
    if (lo > hi) lo = hi = 0.5 * (lo + hi);
    visit(row, v.cx + lo, v.cx + hi);
  }
  // Rows beyond the rectangle's extent, outwards, while they could still hold a nearer obstacle.
  for (int row = first - 1; row >= -1 && (y_lo - row) * (y_lo - row) < best; --row)
    visit(row, x_bottom, x_bottom);
  for (int row = last + 1; row <= rows && (row - y_hi) * (row - y_hi) < best; ++row)
    visit(row, x_top, x_top);
  return std::sqrt(best) * r;
}

double FootprintChecker::min_clearance(const std::vector<Pose>& poses) const {
  double best = kInf;
  for (const Pose& pose : poses) {
    if (best <= 0.0) break;
    if (std::isfinite(best) && surely_free(pose, best)) continue;
    best = std::min(best, clearance(pose, 0.0, best));
  }
  return best;
}

double FootprintChecker::approximate_clearance(const Pose& pose) const {
  const double r = grid_->resolution();
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  double best = kInf;
  for (std::size_t i = 0; i < outline_x_.size(); ++i) {
    const double x = pose.x + c * outline_x_[i] - s * outline_y_[i];
    const double y = pose.y + s * outline_x_[i] + c * outline_y_[i];
    if (!(std::abs(x / r) < kFarCells && std::abs(y / r) < kFarCells)) return 0.0;
    const int col = round_int(x / r), row = round_int(y / r);
    if (!grid_->contains(row, col)) return 0.0;
    const double cells =
        field_ != nullptr ? field_->distance_at(row, col) : rows_->distance(row, col, kInf);
    best = std::min(best, cells * r);
  }
  return best;
}

}  // namespace bevplan
