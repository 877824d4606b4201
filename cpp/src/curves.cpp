// Dubins and Reeds-Shepp shortest paths. The Reeds-Shepp formulas follow Reeds & Shepp (1990),
// "Optimal paths for a car that goes both forwards and backwards", sections 8.1-8.11, in the
// normalised form (unit radius, start at the origin) also used by OMPL. Every candidate is
// integrated and kept only if it really ends at the goal, so a formula slip cannot return a
// wrong path.
#include "bevplan/curves.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "angles.hpp"

namespace bevplan {

namespace {

constexpr double kPi = M_PI;
constexpr double kTwoPi = 2 * M_PI;
constexpr double kZero = 10 * std::numeric_limits<double>::epsilon();
constexpr double kInf = std::numeric_limits<double>::infinity();

using detail::wrap_positive;
constexpr auto wrap = detail::wrap_angle;

void polar(double x, double y, double& r, double& theta) {
  r = std::hypot(x, y);
  theta = std::atan2(y, x);
}

/// The goal in the start's frame, scaled to a unit turning radius.
void relative(const Pose& s, const Pose& g, double radius, double& x, double& y, double& phi) {
  const double dx = g.x - s.x, dy = g.y - s.y, c = std::cos(s.yaw), sn = std::sin(s.yaw);
  x = (c * dx + sn * dy) / radius;
  y = (-sn * dx + c * dy) / radius;
  phi = wrap(g.yaw - s.yaw);
}

/// A candidate word at unit radius: up to five pieces (steering letter, signed length).
struct Word {
  std::array<int, 5> steer{};
  std::array<double, 5> length{};
  int pieces = 0;
};

/// Cost of a word scaled to `radius` under `costs`.
double word_cost(const Word& w, double radius, const CurveCosts& costs) {
  double total = 0.0;
  int direction = 0;
  for (int i = 0; i < w.pieces; ++i) {
    const double m = std::abs(w.length[i]) * radius;
    if (m <= 1e-12) continue;
    const int d = w.length[i] < 0 ? -1 : 1;
    total += m * (d < 0 ? costs.reverse : 1.0) + (w.steer[i] != 0 ? costs.turn * m : 0.0);
    if (direction != 0 && d != direction) total += costs.cusp;
    direction = d;
  }
  return total;
}

/// The candidate words of one query (at most 4 symmetries of 12 Reeds-Shepp families, or the 8
/// Dubins words), kept without allocating.
class Best {
 public:
  void offer(std::initializer_list<int> steer, std::initializer_list<double> lengths) {
    if (count_ == words_.size()) return;
    Word& w = words_[count_++];
    auto s = steer.begin();
    for (double l : lengths) {
      w.steer[w.pieces] = *s++;
      w.length[w.pieces++] = l;
    }
  }
  double lowest_cost(double radius, const CurveCosts& costs) const {
    double best = kInf;
    for (std::size_t i = 0; i < count_; ++i)
      best = std::min(best, word_cost(words_[i], radius, costs));
    return best;
  }
  /// The candidates that, integrated, really reach the goal, cheapest first.
  std::vector<CurvePath> paths(const Pose& start, const Pose& goal, double radius,
                               const CurveCosts& costs) const {
    std::array<std::pair<double, std::size_t>, kMaxWords> order;
    for (std::size_t i = 0; i < count_; ++i) order[i] = {word_cost(words_[i], radius, costs), i};
    std::sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(count_));
    std::vector<CurvePath> out;
    for (std::size_t k = 0; k < count_; ++k) {
      const Word& w = words_[order[k].second];
      CurvePath c;
      c.length = 0.0;
      Pose p = start;
      for (int i = 0; i < w.pieces; ++i) {
        c.segments.push_back({w.steer[i], w.length[i] * radius});
        c.length += std::abs(w.length[i]) * radius;
        p = drive(p, w.steer[i] / radius, w.length[i] * radius);
      }
      if (std::hypot(p.x - goal.x, p.y - goal.y) < 1e-6 * std::max(1.0, radius) &&
          std::abs(wrap(p.yaw - goal.yaw)) < 1e-6)
        out.push_back(std::move(c));
    }
    return out;
  }

 private:
  static constexpr std::size_t kMaxWords = 64;
  std::array<Word, kMaxWords> words_;
  std::size_t count_ = 0;
};

constexpr int L = 1, S = 0, R = -1;

// ---- Reeds-Shepp families (unit radius, start at the origin facing +x) ---------------------

void tau_omega(double u, double v, double xi, double eta, double phi, double& tau, double& omega) {
  const double delta = wrap(u - v), A = std::sin(u) - std::sin(delta);
  const double B = std::cos(u) - std::cos(delta) - 1.0;
  const double t1 = std::atan2(eta * A - xi * B, xi * A + eta * B);
  const double t2 = 2.0 * (std::cos(delta) - std::cos(v) - std::cos(u)) + 3.0;
  tau = t2 < 0 ? wrap(t1 + kPi) : wrap(t1);
  omega = wrap(tau - u + v - phi);
}

bool LpSpLp(double x, double y, double phi, double& t, double& u, double& v) {  // 8.1
  polar(x - std::sin(phi), y - 1.0 + std::cos(phi), u, t);
  if (t >= -kZero) {
    v = wrap(phi - t);
    if (v >= -kZero) return true;
  }
  return false;
}

bool LpSpRp(double x, double y, double phi, double& t, double& u, double& v) {  // 8.2
  double t1, u1;
  polar(x + std::sin(phi), y - 1.0 - std::cos(phi), u1, t1);
  u1 = u1 * u1;
  if (u1 >= 4.0) {
    u = std::sqrt(u1 - 4.0);
    const double theta = std::atan2(2.0, u);
    t = wrap(t1 + theta);
    v = wrap(t - phi);
    return t >= -kZero && v >= -kZero;
  }
  return false;
}

bool LpRmL(double x, double y, double phi, double& t, double& u, double& v) {  // 8.3
  const double xi = x - std::sin(phi), eta = y - 1.0 + std::cos(phi);
  double u1, theta;
  polar(xi, eta, u1, theta);
  if (u1 <= 4.0) {
    u = -2.0 * std::asin(0.25 * u1);
    t = wrap(theta + 0.5 * u + kPi);
    v = wrap(phi - t + u);
    return t >= -kZero && u <= kZero;
  }
  return false;
}

bool LpRupLumRm(double x, double y, double phi, double& t, double& u, double& v) {  // 8.7
  const double xi = x + std::sin(phi), eta = y - 1.0 - std::cos(phi);
  const double rho = 0.25 * (2.0 + std::sqrt(xi * xi + eta * eta));
  if (rho <= 1.0) {
    u = std::acos(rho);
    tau_omega(u, -u, xi, eta, phi, t, v);
    return t >= -kZero && v <= kZero;
  }
  return false;
}

bool LpRumLumRp(double x, double y, double phi, double& t, double& u, double& v) {  // 8.8
  const double xi = x + std::sin(phi), eta = y - 1.0 - std::cos(phi);
  const double rho = (20.0 - xi * xi - eta * eta) / 16.0;
  if (rho >= 0 && rho <= 1) {
    u = -std::acos(rho);
    if (u >= -0.5 * kPi) {
      tau_omega(u, u, xi, eta, phi, t, v);
      return t >= -kZero && v >= -kZero;
    }
  }
  return false;
}

bool LpRmSmLm(double x, double y, double phi, double& t, double& u, double& v) {  // 8.9
  const double xi = x - std::sin(phi), eta = y - 1.0 + std::cos(phi);
  double rho, theta;
  polar(xi, eta, rho, theta);
  if (rho >= 2.0) {
    const double r = std::sqrt(rho * rho - 4.0);
    u = 2.0 - r;
    t = wrap(theta + std::atan2(r, -2.0));
    v = wrap(phi - 0.5 * kPi - t);
    return t >= -kZero && u <= kZero && v <= kZero;
  }
  return false;
}

bool LpRmSmRm(double x, double y, double phi, double& t, double& u, double& v) {  // 8.10
  const double xi = x + std::sin(phi), eta = y - 1.0 - std::cos(phi);
  double rho, theta;
  polar(-eta, xi, rho, theta);
  if (rho >= 2.0) {
    t = theta;
    u = 2.0 - rho;
    v = wrap(t + 0.5 * kPi - phi);
    return t >= -kZero && u <= kZero && v <= kZero;
  }
  return false;
}

bool LpRmSLmRp(double x, double y, double phi, double& t, double& u, double& v) {  // 8.11
  const double xi = x + std::sin(phi), eta = y - 1.0 - std::cos(phi);
  double rho, theta;
  polar(xi, eta, rho, theta);
  if (rho >= 2.0) {
    u = 4.0 - std::sqrt(rho * rho - 4.0);
    if (u <= kZero) {
      t = wrap(std::atan2((4.0 - u) * xi - 2.0 * eta, -2.0 * xi + (u - 4.0) * eta));
      v = wrap(t - phi);
      return t >= -kZero && v >= -kZero;
    }
  }
  return false;
}

/// Tries a family under the four symmetries: as is, time-flipped (x -> -x, phi -> -phi, all
/// lengths negated), reflected (y -> -y, phi -> -phi, L <-> R) and both.
template <typename Family, typename Emit>
void symmetries(double x, double y, double phi, Family family, Emit emit) {
  double t, u, v;
  if (family(x, y, phi, t, u, v)) emit(1, 1, t, u, v);
  if (family(-x, y, -phi, t, u, v)) emit(-1, 1, t, u, v);
  if (family(x, -y, -phi, t, u, v)) emit(1, -1, t, u, v);
  if (family(-x, -y, phi, t, u, v)) emit(-1, -1, t, u, v);
}

void reeds_shepp_candidates(double x, double y, double phi, Best& best) {
  const double h = 0.5 * kPi;
  // CSC
  symmetries(x, y, phi, LpSpLp, [&](int f, int m, double t, double u, double v) {
    best.offer({m * L, S, m * L}, {f * t, f * u, f * v});
  });
  symmetries(x, y, phi, LpSpRp, [&](int f, int m, double t, double u, double v) {
    best.offer({m * L, S, m * R}, {f * t, f * u, f * v});
  });
  // CCC, forwards and backwards
  symmetries(x, y, phi, LpRmL, [&](int f, int m, double t, double u, double v) {
    best.offer({m * L, m * R, m * L}, {f * t, f * u, f * v});
  });
  const double xb = x * std::cos(phi) + y * std::sin(phi);
  const double yb = x * std::sin(phi) - y * std::cos(phi);
  symmetries(xb, yb, phi, LpRmL, [&](int f, int m, double t, double u, double v) {
    best.offer({m * L, m * R, m * L}, {f * v, f * u, f * t});
  });
  // CCCC
  symmetries(x, y, phi, LpRupLumRm, [&](int f, int m, double t, double u, double v) {
    best.offer({m * L, m * R, m * L, m * R}, {f * t, f * u, -f * u, f * v});
  });
  symmetries(x, y, phi, LpRumLumRp, [&](int f, int m, double t, double u, double v) {
    best.offer({m * L, m * R, m * L, m * R}, {f * t, f * u, f * u, f * v});
  });
  // CCSC, forwards and backwards
  symmetries(x, y, phi, LpRmSmLm, [&](int f, int m, double t, double u, double v) {
    best.offer({m * L, m * R, S, m * L}, {f * t, -f * h, f * u, f * v});
  });
  symmetries(x, y, phi, LpRmSmRm, [&](int f, int m, double t, double u, double v) {
    best.offer({m * L, m * R, S, m * R}, {f * t, -f * h, f * u, f * v});
  });
  symmetries(xb, yb, phi, LpRmSmLm, [&](int f, int m, double t, double u, double v) {
    best.offer({m * L, S, m * R, m * L}, {f * v, f * u, -f * h, f * t});
  });
  symmetries(xb, yb, phi, LpRmSmRm, [&](int f, int m, double t, double u, double v) {
    best.offer({m * R, S, m * R, m * L}, {f * v, f * u, -f * h, f * t});
  });
  // CCSCC
  symmetries(x, y, phi, LpRmSLmRp, [&](int f, int m, double t, double u, double v) {
    best.offer({m * L, m * R, S, m * L, m * R}, {f * t, -f * h, f * u, -f * h, f * v});
  });
}

// ---- Dubins words (Shkel & Lumelsky 2001), unit radius ---------------------------------------

void dubins_candidates(double d, double alpha, double beta, Best& best) {
  const double sa = std::sin(alpha), sb = std::sin(beta), ca = std::cos(alpha), cb = std::cos(beta);
  const double cab = std::cos(alpha - beta);
  double p2 = 2 + d * d - 2 * cab + 2 * d * (sa - sb);  // LSL
  if (p2 >= 0) {
    const double tmp = std::atan2(cb - ca, d + sa - sb);
    best.offer({L, S, L}, {wrap_positive(tmp - alpha), std::sqrt(p2), wrap_positive(beta - tmp)});
  }
  if (std::abs(p2) < 1e-12)
    best.offer({L}, {wrap_positive(beta - alpha)});  // one circle: atan2(0, 0)
  p2 = 2 + d * d - 2 * cab + 2 * d * (sb - sa);      // RSR
  if (p2 >= 0) {
    const double tmp = std::atan2(ca - cb, d - sa + sb);
    best.offer({R, S, R}, {wrap_positive(alpha - tmp), std::sqrt(p2), wrap_positive(tmp - beta)});
  }
  if (std::abs(p2) < 1e-12) best.offer({R}, {wrap_positive(alpha - beta)});
  p2 = -2 + d * d + 2 * cab + 2 * d * (sa + sb);  // LSR
  if (p2 >= 0) {
    const double p = std::sqrt(p2);
    const double tmp = std::atan2(-ca - cb, d + sa + sb) - std::atan2(-2.0, p);
    best.offer({L, S, R}, {wrap_positive(tmp - alpha), p, wrap_positive(tmp - beta)});
  }
  p2 = -2 + d * d + 2 * cab - 2 * d * (sa + sb);  // RSL
  if (p2 >= 0) {
    const double p = std::sqrt(p2);
    const double tmp = std::atan2(ca + cb, d - sa - sb) - std::atan2(2.0, p);
    best.offer({R, S, L}, {wrap_positive(alpha - tmp), p, wrap_positive(beta - tmp)});
  }
  double tmp = (6.0 - d * d + 2 * cab + 2 * d * (sa - sb)) / 8.0;  // RLR
  if (std::abs(tmp) <= 1) {
    const double p = wrap_positive(kTwoPi - std::acos(tmp));
    const double t = wrap_positive(alpha - std::atan2(ca - cb, d - sa + sb) + p / 2.0);
    best.offer({R, L, R}, {t, p, wrap_positive(alpha - beta - t + p)});
  }
  tmp = (6.0 - d * d + 2 * cab + 2 * d * (sb - sa)) / 8.0;  // LRL
  if (std::abs(tmp) <= 1) {
    const double p = wrap_positive(kTwoPi - std::acos(tmp));
    const double t = wrap_positive(-alpha - std::atan2(ca - cb, d + sa - sb) + p / 2.0);
    best.offer({L, R, L}, {t, p, wrap_positive(beta - alpha - t + p)});
  }
}

}  // namespace

bool CurvePath::valid() const { return std::isfinite(length); }

Pose drive(const Pose& from, double curvature, double distance) {
  Pose to;
  to.yaw = from.yaw + curvature * distance;
  if (std::abs(curvature) < 1e-12) {
    to.x = from.x + distance * std::cos(from.yaw);
    to.y = from.y + distance * std::sin(from.yaw);
  } else {
    to.x = from.x + (std::sin(to.yaw) - std::sin(from.yaw)) / curvature;
    to.y = from.y - (std::cos(to.yaw) - std::cos(from.yaw)) / curvature;
  }
  to.yaw = wrap(to.yaw);
  return to;
}

namespace {

void dubins_words(const Pose& start, const Pose& goal, double radius, Best& best) {
  const double dx = goal.x - start.x, dy = goal.y - start.y;
  const double d = std::hypot(dx, dy) / radius;
  const double theta = d > 0 ? std::atan2(dy, dx) : 0.0;
  dubins_candidates(d, wrap_positive(start.yaw - theta), wrap_positive(goal.yaw - theta), best);
}

void reeds_shepp_words(const Pose& start, const Pose& goal, double radius, Best& best) {
  double x, y, phi;
  relative(start, goal, radius, x, y, phi);
  reeds_shepp_candidates(x, y, phi, best);
}

CurvePath first_or_none(std::vector<CurvePath>&& paths) {
  return paths.empty() ? CurvePath{{}, kInf} : std::move(paths.front());
}

}  // namespace

double path_cost(const CurvePath& path, const CurveCosts& costs) {
  Word w;
  for (const auto& seg : path.segments) {
    if (w.pieces == 5) break;
    w.steer[w.pieces] = seg.steer;
    w.length[w.pieces++] = seg.length;
  }
  return path.valid() ? word_cost(w, 1.0, costs) : kInf;
}

double dubins_cost(const Pose& start, const Pose& goal, double radius, const CurveCosts& costs) {
  Best best;
  dubins_words(start, goal, radius, best);
  return best.lowest_cost(radius, costs);
}

double reeds_shepp_cost(const Pose& start, const Pose& goal, double radius,
                        const CurveCosts& costs) {
  Best best;
  reeds_shepp_words(start, goal, radius, best);
  return best.lowest_cost(radius, costs);
}

std::vector<CurvePath> dubins_paths(const Pose& start, const Pose& goal, double radius,
                                    const CurveCosts& costs) {
  Best best;
  dubins_words(start, goal, radius, best);
  return best.paths(start, goal, radius, costs);
}

std::vector<CurvePath> reeds_shepp_paths(const Pose& start, const Pose& goal, double radius,
                                         const CurveCosts& costs) {
  Best best;
  reeds_shepp_words(start, goal, radius, best);
  return best.paths(start, goal, radius, costs);
}

CurvePath dubins_shortest(const Pose& start, const Pose& goal, double radius) {
  return first_or_none(dubins_paths(start, goal, radius, CurveCosts{}));
}

CurvePath reeds_shepp_shortest(const Pose& start, const Pose& goal, double radius) {
  return first_or_none(reeds_shepp_paths(start, goal, radius, CurveCosts{}));
}

std::vector<PathSample> sample_path(const Pose& start, const CurvePath& path, double radius,
                                    double step) {
  std::vector<PathSample> out;
  int first_dir = 1;
  double first_curvature = 0.0;
  for (const auto& seg : path.segments)
    if (std::abs(seg.length) > 1e-12) {
      first_dir = seg.length < 0 ? -1 : 1;
      first_curvature = seg.steer / radius;
      break;
    }
  out.push_back({start, first_dir, first_curvature});
  Pose at = start;
  for (const auto& seg : path.segments) {
    if (std::abs(seg.length) <= 1e-12) continue;
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(seg.length) / step)));
    const double curvature = seg.steer / radius;
    for (int i = 1; i <= n; ++i)
      out.push_back({drive(at, curvature, seg.length * i / n), seg.length < 0 ? -1 : 1, curvature});
    at = out.back().pose;
  }
  return out;
}

}  // namespace bevplan
