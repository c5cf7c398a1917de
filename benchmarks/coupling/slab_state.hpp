#pragma once
// The settled state of fedem-bench-coupled's slab, so the settling is not redone every run:
// sphere centres and radii, and the FE nodal displacements of the grid (the grid rests on the
// sand below it, so a flat grid under settled sand would start with overlaps of its sag).
//
// Text file, '#' starts a comment:
//     spheres N            then N lines  x y z r    [m]
//     fe_nodes M           then M lines  ux uy uz   [m]
// Velocities and contact histories are not kept: a loaded slab is settled again briefly.
#include <string>
#include <vector>

#include "fedem/core/types.hpp"

namespace fedem::bench {

struct SlabState {
  std::vector<Vec3> centre;         ///< [m]
  std::vector<double> radius;       ///< [m]
  std::vector<Vec3> displacement;   ///< per FE node [m]
};

/// Throws fedem::InputError naming the file and line of a malformed entry.
SlabState read_slab_state(const std::string& path);
/// Writes with full precision (round trips exactly); replaces an existing file.
void write_slab_state(const std::string& path, const SlabState& state);

}  // namespace fedem::bench
