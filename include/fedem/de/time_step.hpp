#pragma once
/// Critical time step of the DE system (leapfrog is stable for Δt < 2/√λ_max).
#include "fedem/core/types.hpp"

namespace fedem::de {

struct ParticleSet;
struct ContactList;
class MaterialTable;
struct Wall;

/// The step a solver uses and the bound it was measured against.
struct TimeStepReport {
  double step = 0.0;       ///< Δt in use [s]
  double bound = 0.0;      ///< stability bound 2/√λ_max from the current contacts [s]
  double safety = 0.0;     ///< Δt / bound requested by the settings (automatic mode)
  bool automatic = true;   ///< Δt follows the bound (true) or was fixed by the user
  [[nodiscard]] double ratio() const { return bound > 0.0 ? step / bound : 0.0; }
};

/// Gershgorin-type bound 2/√λ_max of the linearised contact network [s].
///
/// For particle i with contacts c: λ_i = max( 2 Σ_c (K_N + K_T) / m_i,
///                                           2 Σ_c (K_T r_i (r_i + r_j) + K_r) / I_i ),
/// exact for the normal mode of two equal spheres (λ = 2 K_N/m). A particle without contacts
/// counts one contact with an equal sphere of its own material (K_N = E r, Eq. 5), so a
/// loose sample gets a finite bound. Contact stiffnesses are those of the last force
/// evaluation (ContactList::normal_stiffness).
double critical_time_step(const ParticleSet& particles, const MaterialTable& materials,
                          const ContactList& pair_contacts, const ContactList& wall_contacts);

/// P-wave time step r_min / √(E/ρ) over all particles [s] (YADE's PWaveTimeStep).
double p_wave_time_step(const ParticleSet& particles, const MaterialTable& materials);

}  // namespace fedem::de
