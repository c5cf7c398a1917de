#pragma once
/// Average stress in a region from contact forces and branch vectors (the measurement cells of
/// the paper's Fig. 14): σ_ij = (1/V) Σ_c f_i l_j over the contacts whose contact point lies in
/// the region, f the force on particle A, l the branch vector from B's centre to A's (pairs) or
/// from the centre's projection on the wall to the centre (walls; the point the wall traction
/// acts at). Compression is positive.
#include "fedem/core/types.hpp"
#include "fedem/de/sample_metrics.hpp"

namespace fedem::de {

class Solver;

struct CellStress {
  Mat3 stress = Mat3::Zero();  ///< σ [Pa], compression positive, symmetric up to sampling noise
  Index contacts = 0;          ///< touching contacts whose contact point is in the cell
};

/// The average stress in `cell` (volume V = the box's volume) from the solver's current
/// contact forces.
CellStress contact_stress(const Solver& solver, const Box& cell);

}  // namespace fedem::de
