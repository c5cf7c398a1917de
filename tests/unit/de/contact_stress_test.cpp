// Average stress from contact forces and branch vectors (fedem/de/contact_stress.hpp) against
// statics: in a simple cubic lattice squeezed uniformly between six walls every particle is in
// equilibrium, so the average stress over the box equals the walls' tractions (the boundary form
// of the same average), and a cell holding one layer of contacts sees them alone.
#include "fedem/de/contact_stress.hpp"

#include <gtest/gtest.h>

#include "fedem/de/solver.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::de;

namespace {

constexpr double kR = 1e-3;       // radius [m]
constexpr double kDelta = 1e-6;   // every overlap [m]
constexpr int kN = 3;             // spheres per edge

SolverSettings weightless() {
  SolverSettings st;
  st.gravity = Vec3::Zero();
  return st;
}

struct Lattice {
  Solver s{weightless()};
  double side = 0.0;  // box edge [m]
  Lattice() {
    Material m;
    m.name = "grain";
    m.density = 2650.0;
    m.young_modulus = 1e8;
    m.stiffness_ratio = 0.1;
    m.friction = 0.5;
    s.materials().add(m);
    const double h = 2.0 * kR - kDelta;  // centre spacing: pair overlap kDelta
    side = (kN - 1) * h + 2.0 * (kR - kDelta);  // wall overlap kDelta as well
    for (int k = 0; k < kN; ++k)
      for (int j = 0; j < kN; ++j)
        for (int i = 0; i < kN; ++i)
          s.particles().add(Vec3::Constant(kR - kDelta) + h * Vec3(i, j, k), kR, 0, s.materials());
    for (int a = 0; a < 3; ++a)
      for (int side_ = 0; side_ < 2; ++side_) {
        Wall w;
        w.name = "w";
        w.normal = Vec3::Zero();
        w.normal[a] = side_ == 0 ? 1.0 : -1.0;
        w.point = side_ == 0 ? Vec3::Zero() : Vec3::Constant(side);
        w.area = side * side;
        s.add_wall(w);
      }
    s.initialize();  // computes the contact forces
  }
};

}  // namespace

TEST(ContactStress, WholeBoxAverageEqualsTheWallTractions) {
  Lattice l;
  // The wall contacts' points lie on the box faces: grow the cell by 1e-12 m so rounding
  // cannot leave them out (volume change 2e-9 relative, below the tolerance).
  const Box box(Vec3::Constant(-1e-12), Vec3::Constant(l.side + 1e-12));
  const CellStress c = contact_stress(l.s, box);
  // 3 × 9 × 2 pair contacts along the axes + 6 × 9 wall contacts.
  EXPECT_EQ(c.contacts, 3 * 9 * 2 + 6 * 9);
  for (int a = 0; a < 3; ++a) {
    const double traction = l.s.walls()[static_cast<std::size_t>(2 * a)].normal_stress();
    ASSERT_GT(traction, 0.0);
    EXPECT_NEAR(c.stress(a, a), traction, 1e-8 * traction) << "axis " << a;
    for (int b = 0; b < 3; ++b)
      if (b != a) {
        EXPECT_NEAR(c.stress(a, b), 0.0, 1e-9 * traction);
      }
  }
}

TEST(ContactStress, OneLayerOfContactsInACell) {
  Lattice l;
  // A slab around the contact plane between the first and second z layers holds its 9 z
  // contacts, each f = K_N δ along the branch l = 2r − δ: σ_zz = 9 f l / V.
  const double h = 2.0 * kR - kDelta;
  const double z_c = (kR - kDelta) + 0.5 * h;
  const Box cell(Vec3(0.0, 0.0, z_c - 0.1 * kR), Vec3(l.side, l.side, z_c + 0.1 * kR));
  const CellStress c = contact_stress(l.s, cell);
  EXPECT_EQ(c.contacts, 9);
  const double f = l.s.pair_contacts().normal_stiffness[0] * kDelta;  // all pairs alike
  EXPECT_NEAR(c.stress(2, 2), 9.0 * f * h / cell.volume(), 1e-9 * c.stress(2, 2));
  EXPECT_NEAR(c.stress(0, 0), 0.0, 1e-12);
}
