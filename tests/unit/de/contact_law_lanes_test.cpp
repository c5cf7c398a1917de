// The lane form of the contact law must give, lane for lane, bitwise the scalar law's force,
// moment and history, in every branch: new contact, sticking, Coulomb sliding, rolling cap
// (with and without rolling stiffness), just touching, and a contact frame turned far enough
// that rotate_tangent leaves its small-rotation form.
#include "fedem/de/contact_law_lanes.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#pragma GCC diagnostic ignored "-Wpsabi"  // packs only cross always-inlined calls

using fedem::Vec3;
using namespace fedem::de;

namespace {

struct Case {
  ContactGeometry g;
  ContactParameters p;
  ContactHistory h;
};

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vec3 v(n(rng), n(rng), n(rng));
  return v / v.norm();
}

Vec3 tangent_to(const Vec3& n, const Vec3& v) { return v - v.dot(n) * n; }

/// Random contacts spread over the law's branches (case index k picks the branch mix).
std::vector<Case> make_cases(int count) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Case> cases;
  for (int k = 0; k < count; ++k) {
    Case c;
    const Vec3 n = random_unit(rng);
    c.g.normal = n;
    c.g.overlap = k % 11 == 0 ? 0.0 : 1e-5 * u(rng);
    c.g.relative_velocity = (k % 3 == 0 ? 1.0 : 1e-3) * Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    c.g.relative_spin = (k % 4 == 0 ? 100.0 : 0.1) * Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    c.g.mean_spin_normal = 10.0 * (u(rng) - 0.5);
    c.g.mean_radius = 2.5e-3;
    const double beta = k % 5 == 0 ? 0.0 : 0.05 + u(rng);
    c.p = make_contact_parameters(1e8, 2.5e-3 * (0.5 + u(rng)), 1e8, 2.5e-3 * (0.5 + u(rng)), 0.1, 0.54 * u(rng), beta,
                                  0.1 * u(rng));
    if (k % 7 != 0) {  // an existing contact: stored normal near n (far from it for k % 13 == 0)
      const double tilt = k % 13 == 0 ? 0.3 : 1e-4;
      c.h.normal = n + tilt * random_unit(rng);
      c.h.normal /= c.h.normal.norm();
      c.h.shear_force = tangent_to(c.h.normal, (k % 2 == 0 ? 1e-2 : 1.0) * random_unit(rng));
      c.h.rolling_angle = tangent_to(c.h.normal, (k % 6 == 0 ? 1e-1 : 1e-5) * random_unit(rng));
    }
    cases.push_back(c);
  }
  return cases;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}

template <class D>
struct Lanes {
  ContactGeometryLanes<D> g;
  ContactParametersLanes<D> p;
  ContactHistoryLanes<D> h;
  D dt;
  fedem::lanes::V3<D> force, moment;
};

template <class D>
void set(fedem::lanes::V3<D>& v, std::size_t l, const Vec3& x) {
  v.x[l] = x.x();
  v.y[l] = x.y();
  v.z[l] = x.z();
}
template <class D>
Vec3 get(const fedem::lanes::V3<D>& v, std::size_t l) { return {v.x[l], v.y[l], v.z[l]}; }

template <class D>
void fill(Lanes<D>& in, const std::vector<Case>& cases, std::size_t first, double dt) {
  for (std::size_t l = 0; l < sizeof(D) / sizeof(double); ++l) {
    const Case& c = cases[first + l];
    set(in.g.normal, l, c.g.normal);
    in.g.overlap[l] = c.g.overlap;
    set(in.g.relative_velocity, l, c.g.relative_velocity);
    set(in.g.relative_spin, l, c.g.relative_spin);
    in.g.mean_spin_normal[l] = c.g.mean_spin_normal;
    in.p.kn[l] = c.p.kn;
    in.p.kt[l] = c.p.kt;
    in.p.friction[l] = c.p.friction;
    in.p.kr[l] = c.p.kr;
    in.p.rolling_limit[l] = c.p.rolling_limit;
    set(in.h.shear_force, l, c.h.shear_force);
    set(in.h.rolling_angle, l, c.h.rolling_angle);
    set(in.h.normal, l, c.h.normal);
    in.dt[l] = dt;
  }
}

/// Runs every case through the lane law W at a time and through the scalar law; counts the
/// lanes whose outputs or history differ in any bit, and the branches the cases reached.
template <Rolling R, class D, class Run>
void expect_bitwise_scalar(Run run) {
  constexpr std::size_t W = sizeof(D) / sizeof(double);
  const double dt = 4e-6;
  const std::vector<Case> cases = make_cases(4000);
  int mismatches = 0, sliding = 0, rolling_capped = 0, fresh = 0;
  for (std::size_t first = 0; first + W <= cases.size(); first += W) {
    Lanes<D> in;
    fill(in, cases, first, dt);
    run(in);
    for (std::size_t l = 0; l < W; ++l) {
      const Case& c = cases[first + l];
      ContactHistory h = c.h;
      const ContactResponse out = contact_law<R>(c.g, c.p, h, dt);
      const bool same = same_bits(out.force, get(in.force, l)) && same_bits(out.moment, get(in.moment, l)) &&
                        same_bits(h.shear_force, get(in.h.shear_force, l)) && same_bits(h.normal, get(in.h.normal, l)) &&
                        (R == Rolling::kOff || same_bits(h.rolling_angle, get(in.h.rolling_angle, l)));
      mismatches += !same;
      const double fn = c.p.kn * c.g.overlap;
      sliding += h.shear_force.norm() >= c.p.friction * fn * (1.0 - 1e-12) && fn > 0.0;
      rolling_capped += R == Rolling::kOn && out.moment.norm() >= c.p.rolling_limit * fn * (1.0 - 1e-12) && fn > 0.0;
      fresh += c.h.normal.squaredNorm() == 0.0;
    }
  }
  EXPECT_EQ(mismatches, 0);
  // The cases reach the branches the selects replace.
  EXPECT_GT(sliding, 100);
  EXPECT_GT(fresh, 100);
  if (R == Rolling::kOn) {
    EXPECT_GT(rolling_capped, 100);
  }
}

using D2 = fedem::lanes::Pack<2>::D;
using D4 = fedem::lanes::Pack<4>::D;
using D8 = fedem::lanes::Pack<8>::D;

template <Rolling R>
void run2(Lanes<D2>& in) {
  contact_law_lanes<R>(in.g, in.p, in.h, in.dt, in.force, in.moment);
}

#if defined(__x86_64__) && defined(__GNUC__)
template <Rolling R>
__attribute__((target("avx2"))) void run4(Lanes<D4>& in) {
  contact_law_lanes<R>(in.g, in.p, in.h, in.dt, in.force, in.moment);
}
// As the solver's AVX-512 kernels: this file is compiled with -ffp-contract=off as they are
// (tests/unit/de/CMakeLists.txt), so that no FMA is formed.
template <Rolling R>
__attribute__((target("avx2,avx512f,avx512vl"))) void run8(Lanes<D8>& in) {
  contact_law_lanes<R>(in.g, in.p, in.h, in.dt, in.force, in.moment);
}
#endif

}  // namespace

TEST(ContactLawLanes, TwoLanesAreBitwiseTheScalarLaw) {
  expect_bitwise_scalar<Rolling::kOn, D2>(run2<Rolling::kOn>);
  expect_bitwise_scalar<Rolling::kOff, D2>(run2<Rolling::kOff>);
}

#if defined(__x86_64__) && defined(__GNUC__)
TEST(ContactLawLanes, FourAvx2LanesAreBitwiseTheScalarLaw) {
  if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "this CPU has no AVX2";
  expect_bitwise_scalar<Rolling::kOn, D4>(run4<Rolling::kOn>);
  expect_bitwise_scalar<Rolling::kOff, D4>(run4<Rolling::kOff>);
}

TEST(ContactLawLanes, EightAvx512LanesAreBitwiseTheScalarLaw) {
  if (!__builtin_cpu_supports("avx512f") || !__builtin_cpu_supports("avx512vl"))
    GTEST_SKIP() << "this CPU has no AVX-512 (F and VL)";
  expect_bitwise_scalar<Rolling::kOn, D8>(run8<Rolling::kOn>);
  expect_bitwise_scalar<Rolling::kOff, D8>(run8<Rolling::kOff>);
}
#endif
