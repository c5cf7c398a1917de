#include "fedem/de/sample_metrics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "fedem/de/particles.hpp"
#include "fedem/de/solver.hpp"

namespace fedem::de {
namespace {

/// ∫_a^b √(ρ² − x²) dx for −ρ ≤ a ≤ b ≤ ρ.
double arc_integral(double rho, double a, double b) {
  auto prim = [rho](double x) {
    const double t = std::clamp(x / rho, -1.0, 1.0);
    return 0.5 * (x * std::sqrt(std::max(0.0, rho * rho - x * x)) + rho * rho * std::asin(t));
  };
  return b > a ? prim(b) - prim(a) : 0.0;
}

/// Area of the disc of radius ρ centred at the origin intersected with {x < X, y < Y}.
/// Integrates the chord length in y over x in [−ρ, X].
double quadrant_area(double rho, double X, double Y) {
  const double xc = std::clamp(X, -rho, rho);
  if (Y >= rho) return 2.0 * arc_integral(rho, -rho, xc);
  if (Y <= -rho) return 0.0;
  const double h = std::sqrt(rho * rho - Y * Y);  // chord half-width at height Y
  if (Y >= 0.0) {
    // chord = s(x) + min(Y, s(x)); min is Y for |x| < h and s(x) outside.
    double area = arc_integral(rho, -rho, xc);
    area += arc_integral(rho, -rho, std::min(xc, -h));
    area += Y * std::max(0.0, std::min(xc, h) + h);
    area += arc_integral(rho, h, std::max(xc, h));
    return area;
  }
  // −ρ < Y < 0: chord = Y + s(x) where s(x) > −Y, i.e. |x| < h.
  const double c = std::clamp(xc, -h, h);
  return Y * (c + h) + arc_integral(rho, -h, c);
}

/// Area of the disc (origin, ρ) inside the rectangle [x0, x1] × [y0, y1].
double disc_rectangle_area(double rho, double x0, double x1, double y0, double y1) {
  if (rho <= 0.0) return 0.0;
  return quadrant_area(rho, x1, y1) - quadrant_area(rho, x0, y1) - quadrant_area(rho, x1, y0) +
         quadrant_area(rho, x0, y0);
}

/// Volume of the cap of a sphere of radius r cut off at height h from its pole.
double cap_volume(double r, double h) { return std::numbers::pi * h * h * (3.0 * r - h) / 3.0; }

/// Gauss-Legendre nodes and weights on [−1, 1] (Newton on P_n), computed once.
constexpr int kGaussPoints = 16;
struct GaussRule {
  std::array<double, kGaussPoints> x{}, w{};
  GaussRule() {
    constexpr int n = kGaussPoints;
    for (int i = 0; i < n; ++i) {
      double z = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
      double dp = 1.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = z;
        for (int k = 2; k <= n; ++k) {
          const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (z * p1 - p0) / (z * z - 1.0);
        const double dz = p1 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      x[static_cast<std::size_t>(i)] = z;
      w[static_cast<std::size_t>(i)] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
  }
};
const GaussRule& gauss_rule() {
  static const GaussRule rule;
  return rule;
}

}  // namespace

double sphere_box_volume(const Vec3& c, double r, const Box& box) {
  // Box relative to the centre.
  const Vec3 lo = box.min() - c, hi = box.max() - c;
  for (int k = 0; k < 3; ++k)
    if (lo[k] >= r || hi[k] <= -r || lo[k] >= hi[k]) return 0.0;
  const double full = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  int cuts = 0;
  double removed = 0.0;  // caps beyond each cutting face (exact when only one face cuts)
  for (int k = 0; k < 3; ++k) {
    if (lo[k] > -r) { ++cuts; removed += cap_volume(r, r + lo[k]); }
    if (hi[k] < r) { ++cuts; removed += cap_volume(r, r - hi[k]); }
  }
  if (cuts <= 1) return std::max(0.0, full - removed);  // a cap of ~zero height can round below 0

  // Two or more faces: integrate disc ∩ rectangle areas over z.
  const double za = std::max(lo.z(), -r), zb = std::min(hi.z(), r);
  std::vector<double> breaks{za, zb};
  auto add_break = [&](double d) {  // heights where the slice radius equals d
    if (d < r) {
      const double z = std::sqrt(r * r - d * d);
      for (double zz : {-z, z})
        if (zz > za && zz < zb) breaks.push_back(zz);
    }
  };
  const std::array<double, 2> xs{lo.x(), hi.x()}, ys{lo.y(), hi.y()};
  for (double x : xs) add_break(std::abs(x));
  for (double y : ys) add_break(std::abs(y));
  for (double x : xs)
    for (double y : ys) add_break(std::hypot(x, y));
  std::sort(breaks.begin(), breaks.end());

  const GaussRule& g = gauss_rule();
  double volume = 0.0;
  for (std::size_t p = 0; p + 1 < breaks.size(); ++p) {
    const double a = breaks[p], b = breaks[p + 1];
    if (!(b > a)) continue;
    // z = a + (b − a)(1 − cos θ)/2, θ ∈ [0, π]: clusters nodes at both ends, where the area
    // behaves like (distance)^{3/2}, making the integrand smooth in θ.
    double piece = 0.0;
    for (int q = 0; q < kGaussPoints; ++q) {
      const double theta = 0.5 * std::numbers::pi * (g.x[static_cast<std::size_t>(q)] + 1.0);
      const double z = a + 0.5 * (b - a) * (1.0 - std::cos(theta));
      const double dz_dtheta = 0.5 * (b - a) * std::sin(theta);
      const double rho = std::sqrt(std::max(0.0, r * r - z * z));
      piece += g.w[static_cast<std::size_t>(q)] * dz_dtheta * disc_rectangle_area(rho, lo.x(), hi.x(), lo.y(), hi.y());
    }
    volume += 0.5 * std::numbers::pi * piece;  // dθ = (π/2) dξ
  }
  return volume;
}

double porosity(const ParticleSet& particles, const Box& box) {
  double solid = 0.0;
  for (Index i = 0; i < particles.size(); ++i)
    solid += sphere_box_volume(particles.position[static_cast<std::size_t>(i)], particles.radius[static_cast<std::size_t>(i)], box);
  return 1.0 - solid / box.volume();
}

CoordinationStatistics coordination_statistics(const Solver& solver, int min_contacts) {
  const ParticleSet& p = solver.particles();
  const ContactList& pairs = solver.pair_contacts();
  const ContactList& walls = solver.wall_contacts();
  const auto n = static_cast<std::size_t>(p.size());
  CoordinationStatistics out;
  out.particles = p.size();
  if (n == 0) return out;

  // Touching pairs as a CSR neighbour list; wall contacts per particle.
  std::vector<Index> degree(n, 0), wall_degree(n, 0);
  for (Index c = 0; c < pairs.size(); ++c) {
    if (pairs.normal_stiffness[static_cast<std::size_t>(c)] <= 0.0) continue;
    ++degree[static_cast<std::size_t>(pairs.a[static_cast<std::size_t>(c)])];
    ++degree[static_cast<std::size_t>(pairs.b[static_cast<std::size_t>(c)])];
    ++out.pair_contacts;
  }
  for (Index c = 0; c < walls.size(); ++c) {
    if (walls.normal_stiffness[static_cast<std::size_t>(c)] <= 0.0) continue;
    ++wall_degree[static_cast<std::size_t>(walls.a[static_cast<std::size_t>(c)])];
    ++out.wall_contacts;
  }
  std::vector<Index> offset(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) offset[i + 1] = offset[i] + degree[i];
  std::vector<Index> neighbour(static_cast<std::size_t>(offset[n]));
  std::vector<Index> fill(offset.begin(), offset.end() - 1);
  for (Index c = 0; c < pairs.size(); ++c) {
    if (pairs.normal_stiffness[static_cast<std::size_t>(c)] <= 0.0) continue;
    const Index a = pairs.a[static_cast<std::size_t>(c)], b = pairs.b[static_cast<std::size_t>(c)];
    neighbour[static_cast<std::size_t>(fill[static_cast<std::size_t>(a)]++)] = b;
    neighbour[static_cast<std::size_t>(fill[static_cast<std::size_t>(b)]++)] = a;
  }

  // Peel rattlers: a particle with fewer than min_contacts contacts (pairs with non-rattlers
  // plus walls) is removed, which may turn its neighbours into rattlers.
  std::vector<Index> count(n);
  std::vector<char> rattler(n, 0);
  std::vector<Index> stack;
  for (std::size_t i = 0; i < n; ++i) {
    count[i] = degree[i] + wall_degree[i];
    if (count[i] < min_contacts) {
      rattler[i] = 1;
      stack.push_back(static_cast<Index>(i));
    }
  }
  while (!stack.empty()) {
    const auto i = static_cast<std::size_t>(stack.back());
    stack.pop_back();
    for (Index e = offset[i]; e < offset[i + 1]; ++e) {
      const auto j = static_cast<std::size_t>(neighbour[static_cast<std::size_t>(e)]);
      if (rattler[j]) continue;
      if (--count[j] < min_contacts) {
        rattler[j] = 1;
        stack.push_back(static_cast<Index>(j));
      }
    }
  }
  Index kept = 0;
  long kept_ends = 0;  // 2 C': contact ends between non-rattlers
  for (std::size_t i = 0; i < n; ++i) {
    if (rattler[i]) continue;
    ++kept;
    for (Index e = offset[i]; e < offset[i + 1]; ++e)
      if (!rattler[static_cast<std::size_t>(neighbour[static_cast<std::size_t>(e)])]) ++kept_ends;
  }
  out.rattlers = p.size() - kept;
  out.coordination = 2.0 * out.pair_contacts / static_cast<double>(n);
  out.mechanical_coordination = kept > 0 ? static_cast<double>(kept_ends) / kept : 0.0;
  return out;
}

}  // namespace fedem::de
