// Dubins and Reeds-Shepp shortest paths. The Reeds-Shepp formulas follow Reeds & Shepp (1990),
// "Optimal paths for a car that goes both forwards and backwards", sections 8.1-8.11, in the
// normalised form (unit radius, start at the origin) also used by OMPL. Every candidate is
// integrated and kept only if it really ends at the goal, so a formula slip cannot return a
// wrong path.
#include "bevplan/curves.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bevplan {

namespace {

constexpr double kPi = M_PI;
constexpr double kTwoPi = 2 * M_PI;
constexpr double kZero = 10 * std::numeric_limits<double>::epsilon();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Angle in (-pi, pi].
double wrap(double a) {
  a = std::fmod(a, kTwoPi);
  if (a <= -kPi) a += kTwoPi;
  if (a > kPi) a -= kTwoPi;
  return a;
}
/// Angle in [0, 2 pi); a hair below 2 pi is 0, so rounding never adds a full loop.
double wrap_positive(double a) {
  a = std::fmod(a, kTwoPi);
  if (a < 0) a += kTwoPi;
  return a > kTwoPi - 1e-10 ? 0.0 : a;
}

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

/// Keeps the shortest candidate: steering letters and unit-radius signed lengths.
class Best {
 public:
  void offer(std::initializer_list<int> steer, std::initializer_list<double> lengths) {
    double total = 0.0;
    for (double l : lengths) total += std::abs(l);
    candidates_.push_back({{}, total});
    auto s = steer.begin();
    for (double l : lengths) candidates_.back().segments.push_back({*s++, l});
  }
  /// The shortest candidate that, integrated, really reaches the goal.
  CurvePath result(const Pose& start, const Pose& goal, double radius) {
    std::sort(candidates_.begin(), candidates_.end(),
              [](const CurvePath& a, const CurvePath& b) { return a.length < b.length; });
    for (CurvePath& c : candidates_) {
      for (auto& seg : c.segments) seg.length *= radius;
      c.length *= radius;
      Pose p = start;
      for (const auto& seg : c.segments) p = drive(p, seg.steer / radius, seg.length);
      if (std::hypot(p.x - goal.x, p.y - goal.y) < 1e-6 * std::max(1.0, radius) &&
          std::abs(wrap(p.yaw - goal.yaw)) < 1e-6)
        return c;
    }
    return CurvePath{{}, kInf};
  }

 private:
  std::vector<CurvePath> candidates_;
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
  if (std::abs(p2) < 1e-12) best.offer({L}, {wrap_positive(beta - alpha)});  // one circle: atan2(0, 0)
  p2 = 2 + d * d - 2 * cab + 2 * d * (sb - sa);  // RSR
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

CurvePath dubins_shortest(const Pose& start, const Pose& goal, double radius) {
  const double dx = goal.x - start.x, dy = goal.y - start.y;
  const double d = std::hypot(dx, dy) / radius;
  const double theta = d > 0 ? std::atan2(dy, dx) : 0.0;
  Best best;
  dubins_candidates(d, wrap_positive(start.yaw - theta), wrap_positive(goal.yaw - theta), best);
  return best.result(start, goal, radius);
}

CurvePath reeds_shepp_shortest(const Pose& start, const Pose& goal, double radius) {
  double x, y, phi;
  relative(start, goal, radius, x, y, phi);
  Best best;
  reeds_shepp_candidates(x, y, phi, best);
  return best.result(start, goal, radius);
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
