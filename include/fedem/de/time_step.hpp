#pragma once
/// Critical time step of the DE system (leapfrog is stable for Δt < 2/√λ_max).
#include "fedem/core/saved_fields.hpp"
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

  template <class F>
  static constexpr void saved_fields(F&& f) {
    f("step", &TimeStepReport::step);
    f("bound", &TimeStepReport::bound);
    f("safety", &TimeStepReport::safety);
    f("automatic", &TimeStepReport::automatic);
  }
};
static_assert(lists_every_member<TimeStepReport>());

/// Upper bound on λ_max(M⁻¹K) of the linearised contact network, returned as 2/√λ_max [s].
///
/// Each contact c of particle i contributes w_c [max(K_N/m_i, K_T (1/m_i + r_i²/I_i)) + K_r/I_i],
/// w_c = 2 for a particle pair and 1 for a wall, and λ_max ≤ max_i Σ_c of these (a block-
/// diagonal majorant of K; proof in time_step.cpp). Exact for the normal mode of two equal
/// spheres (λ = 2 K_N/m) and for their tangential mode (λ = 7 K_T/m). A wall contact uses the
/// largest α and α β_r the particle's material has with any material. A particle without
/// contacts counts one contact with an equal sphere of its own material (K_N = E r, Eq. 5), so
/// a loose sample gets a finite bound. Contact stiffnesses are those of the last force
/// evaluation (ContactList::normal_stiffness).
double critical_time_step(const ParticleSet& particles, const MaterialTable& materials,
                          const ContactList& pair_contacts, const ContactList& wall_contacts);

/// P-wave time step r_min / √(E/ρ) over all particles [s] (YADE's PWaveTimeStep).
double p_wave_time_step(const ParticleSet& particles, const MaterialTable& materials);

}  // namespace fedem::de
