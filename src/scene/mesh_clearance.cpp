#include "fedem/scene/mesh_clearance.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace fedem::scene {
namespace {

struct Box {
  Vec3 lo, hi;
};

/// Squared distance from p to the box (0 inside).
double distance2(const Box& b, const Vec3& p) {
  const Vec3 d = (b.lo - p).cwiseMax(Vec3::Zero()).cwiseMax(p - b.hi);
  return d.squaredNorm();
}

}  // namespace

Index remove_spheres_overlapping(const fe::Mesh& mesh, const de::MaterialTable& materials, de::ParticleSet& particles) {
  if (mesh.elements.empty() || particles.size() == 0) return 0;
  // Element boxes, binned on a plan grid (x, y) of cells of the largest box extent: a sphere
  // only tests the boxes of the cells its own plan box covers.
  std::vector<Box> boxes;
  boxes.reserve(mesh.elements.size());
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  double cell = 0.0;
  for (const fe::Hex8& e : mesh.elements) {
    Box b{Vec3::Constant(1e300), Vec3::Constant(-1e300)};
    for (Index n : e) {
      b.lo = b.lo.cwiseMin(mesh.nodes[static_cast<std::size_t>(n)]);
      b.hi = b.hi.cwiseMax(mesh.nodes[static_cast<std::size_t>(n)]);
    }
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
    cell = std::max({cell, b.hi.x() - b.lo.x(), b.hi.y() - b.lo.y()});
    boxes.push_back(b);
  }
  const auto key = [&](long i, long j) { return i * 1000003L + j; };
  const auto index = [&](double v, double origin) { return static_cast<long>(std::floor((v - origin) / cell)); };
  std::unordered_map<long, std::vector<std::size_t>> bins;
  for (std::size_t k = 0; k < boxes.size(); ++k)
    for (long i = index(boxes[k].lo.x(), lo.x()); i <= index(boxes[k].hi.x(), lo.x()); ++i)
      for (long j = index(boxes[k].lo.y(), lo.y()); j <= index(boxes[k].hi.y(), lo.y()); ++j) bins[key(i, j)].push_back(k);

  const auto overlaps = [&](const Vec3& x, double r) {
    if (x.z() + r < lo.z() || x.z() - r > hi.z()) return false;
    for (long i = index(x.x() - r, lo.x()); i <= index(x.x() + r, lo.x()); ++i)
      for (long j = index(x.y() - r, lo.y()); j <= index(x.y() + r, lo.y()); ++j) {
        const auto it = bins.find(key(i, j));
        if (it == bins.end()) continue;
        for (std::size_t k : it->second)
          if (distance2(boxes[k], x) < r * r) return true;
      }
    return false;
  };

  std::vector<Vec3> x;
  std::vector<double> r;
  std::vector<int> m;
  std::vector<GlobalId> id;
  std::vector<std::uint8_t> flags;
  const Index n = particles.size();
  for (Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (overlaps(particles.position[k], particles.radius[k])) continue;
    x.push_back(particles.position[k]);
    r.push_back(particles.radius[k]);
    m.push_back(particles.material[k]);
    id.push_back(particles.id[k]);
    flags.push_back(particles.flags[k]);
  }
  const auto removed = n - static_cast<Index>(x.size());
  if (removed == 0) return 0;
  particles.clear();
  particles.reserve(static_cast<Index>(x.size()));
  for (std::size_t k = 0; k < x.size(); ++k) {
    particles.add(x[k], r[k], m[k], materials);
    particles.id[k] = id[k];
    particles.flags[k] = flags[k];
  }
  return removed;
}

}  // namespace fedem::scene
