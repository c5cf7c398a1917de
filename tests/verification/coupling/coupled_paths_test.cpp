/// A sphere driven along prescribed paths over a fixed FE block, through the full coupled solver
/// (broad phase, persistent contacts, law, transfer): across the top face over the quads'
/// internal diagonals, along a diagonal through an interior vertex, around the block's outer
/// edge and around its corner vertex, always at the same depth δ below the surface distance.
/// Independent answer: the distance from the centre to the block is r − δ everywhere on these
/// paths, so there must be exactly one contact at every step with Δ_N = δ, F_N = K_N δ, and the
/// force may only turn smoothly with the normal (no jump at any facet change).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "fedem/core/parallel.hpp"
#include "fedem/coupling/coupled_solver.hpp"
#include "verification/coupling/coupled_scene.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::coupling;
using namespace fedem::coupling::test;
namespace de = fedem::de;
namespace fe = fedem::fe;

namespace {

constexpr double kR = 0.02, kDelta = 1e-4, kDt = 1e-5;

struct PathStats {
  int steps = 0;
  int facet_changes = 0;
  double max_force_jump = 0.0;   ///< max |F_k − F_{k−1}| / F_N
  double max_normal_jump = 0.0;  ///< max |n_k − n_{k−1}|
};

/// Drive the sphere (kinematic) along path(s), s ∈ [0, 1], in `steps` steps.
PathStats drive(const std::function<Vec3(double)>& path, int steps) {
  fedem::set_thread_count(1);  // one sphere: a parallel team costs more than the work
  fe::Mesh mesh = box_mesh(2, 2, 1, Vec3::Zero(), Vec3(0.2, 0.2, 0.1));
  fe::RelaxationSolver block(mesh, fe::ElasticMaterial(1e8, 0.3));
  std::vector<Index> all(static_cast<std::size_t>(mesh.node_count()));
  for (Index n = 0; n < mesh.node_count(); ++n) all[static_cast<std::size_t>(n)] = n;
  block.constrain(all);
  de::SolverSettings ds;
  ds.time_step = kDt;
  de::Solver dem(ds);
  const int sand = add_sand(dem);
  dem.particles().add(path(0.0), kR, sand, dem.materials());
  dem.particles().flags[0] = de::kFixed;
  InterfaceMaterial iface;
  iface.friction = 0.5;
  CoupledSolver coupled(dem, block, iface);
  coupled.initialize();
  const double kn = iface.young_modulus * 1e8 * 2.0 * kR / (iface.young_modulus + 1e8);  // Eq. 5, r_f = r

  PathStats st;
  Vec3 last_force = Vec3::Zero(), last_normal = Vec3::Zero();
  Index last_quad = -1;
  for (int k = 0; k <= steps; ++k) {
    const double s = static_cast<double>(k) / steps;
    dem.particles().position[0] = path(s);
    dem.particles().velocity[0] = (path(std::min(1.0, s + 1.0 / steps)) - path(s)) / kDt;
    coupled.step();
    const auto c = coupled.facet_contacts().records();
    EXPECT_EQ(c.size(), 1u) << "s = " << s;
    if (c.size() != 1) return st;
    EXPECT_NEAR(c[0].overlap, kDelta, 1e-10) << "s = " << s;
    EXPECT_NEAR(c[0].normal_force, kn * kDelta, 1e-6 * kn * kDelta) << "s = " << s;
    if (k > 0) {
      st.max_force_jump = std::max(st.max_force_jump, (c[0].force - last_force).norm() / c[0].normal_force);
      st.max_normal_jump = std::max(st.max_normal_jump, (c[0].normal - last_normal).norm());
      if (c[0].quad != last_quad) ++st.facet_changes;
    }
    last_force = c[0].force;
    last_normal = c[0].normal;
    last_quad = c[0].quad;
    ++st.steps;
  }
  return st;
}

const double kH = kR - kDelta;  // distance of the centre to the surface

}  // namespace

TEST(CoupledPaths, AcrossTheTopOverDiagonalsAndAQuadEdge) {
  // y = 0.06 from x = 0.03 to 0.17: crosses two internal diagonals of each of two quads and the
  // edge x = 0.1 between them.
  const auto st = drive([](double s) { return Vec3(0.03 + 0.14 * s, 0.06, 0.1 + kH); }, 700);
  EXPECT_EQ(st.facet_changes, 1);  // one quad change (facets within a quad are not counted)
  // Sliding at μ F_N after the first steps; the increment per step is K_T |v| dt ≪ F_N.
  EXPECT_LT(st.max_force_jump, 0.6) << "the first step loads F_T from zero: at most μ + round-off";
  EXPECT_LT(st.max_normal_jump, 1e-12);
}

TEST(CoupledPaths, AlongADiagonalThroughTheInteriorVertex) {
  const auto st = drive([](double s) { return Vec3(0.03 + 0.14 * s, 0.03 + 0.14 * s, 0.1 + kH); }, 700);
  EXPECT_GE(st.facet_changes, 1);
  EXPECT_LT(st.max_normal_jump, 1e-12);
}

TEST(CoupledPaths, AroundTheOuterEdgeAndTheCornerVertex) {
  // Around the edge x = 0.2, z = 0.1 (along y) at y = 0.07: from above to beside the block.
  const auto edge = drive(
      [](double s) {
        const double th = 0.5 * std::numbers::pi * (1.0 - s);
        return Vec3(0.2 + kH * std::cos(th), 0.07, 0.1 + kH * std::sin(th));
      },
      900);
  // The normal turns by 90° over 900 steps: |Δn| ≈ π/2/900 per step, never a jump.
  EXPECT_LT(edge.max_normal_jump, 2.0 * 0.5 * std::numbers::pi / 900);
  // Around the corner vertex (0.2, 0.2, 0.1): from above to the horizontal diagonal direction.
  const auto corner = drive(
      [](double s) {
        const double th = 0.5 * std::numbers::pi * (1.0 - s);
        const Vec3 u(std::cos(th) / std::sqrt(2.0), std::cos(th) / std::sqrt(2.0), std::sin(th));
        return Vec3(Vec3(0.2, 0.2, 0.1) + kH * u);
      },
      900);
  EXPECT_LT(corner.max_normal_jump, 2.0 * 0.5 * std::numbers::pi / 900);
}
