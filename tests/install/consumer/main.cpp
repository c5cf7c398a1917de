// An outside code that links the installed library: two spheres collide head-on.
#include <cmath>
#include <cstdio>

#include <fedem/de/solver.hpp>

int main() {
  fedem::de::Solver solver({.gravity = fedem::Vec3::Zero(), .local_damping = 0.0});
  const int sand = solver.materials().add({.name = "sand", .density = 2650.0, .young_modulus = 1e8});
  auto& p = solver.particles();
  p.add({0.0, 0.0, 0.0}, 0.005, sand, solver.materials());
  p.add({0.0105, 0.0, 0.0}, 0.005, sand, solver.materials());
  p.velocity[0] = {0.1, 0.0, 0.0};
  p.velocity[1] = {-0.1, 0.0, 0.0};
  solver.initialize();
  solver.run(20000);
  const double v = p.velocity[0].x();
  std::printf("velocity after impact: %g m/s\n", v);
  // Elastic: the velocity is reversed, up to the leapfrog error of a contact resolved in about
  // five steps at the automatic step (ω Δt = 0.6): that error depends on where within a step
  // the contact begins and reaches ~4 % over entry phases, so allow 5 %.
  return std::abs(v + 0.1) < 5e-3 ? 0 : 1;
}
