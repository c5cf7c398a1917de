#include "fedem/scene/case_description.hpp"

#include <algorithm>
#include <set>

namespace fedem::scene {

std::vector<SeriesInfo> available_series(const CaseDescription& c) {
  std::vector<SeriesInfo> s;
  const bool fe_only = !c.sample && c.mesh;
  s.push_back({"time", "s", fe_only ? "FE (pseudo-)time" : "DE time"});
  s.push_back({"stage", "-", "stage index from 0"});
  s.push_back({"steps", "-", fe_only ? "FE steps" : "DE steps"});
  if (c.sample) {
    s.push_back({"unbalanced_force", "-", "unbalanced-force ratio"});
    s.push_back({"kinetic_energy", "J", "kinetic energy of the particles"});
    for (const WallSpec& w : c.walls) {
      s.push_back({"wall_" + w.wall.name + "_stress", "Pa", "compressive normal stress on wall " + w.wall.name});
      s.push_back({"wall_" + w.wall.name + "_position", "m", "displacement of wall " + w.wall.name + " along its normal"});
    }
    if (c.footing) {
      s.push_back({"footing_pressure", "Pa", "mean contact pressure on the footing base (Fig. 11)"});
      s.push_back({"footing_settlement", "m", "footing displacement into the soil (Fig. 11)"});
    }
  }
  if (c.sample && c.triaxial) {
    s.push_back({"axial_strain", "-", "triaxial: (H0 − H) / H0, compression > 0, from triaxial.from_stage"});
    s.push_back({"volumetric_strain", "-", "triaxial: (V0 − V) / V0 of the cell, compression > 0"});
    s.push_back({"sigma1", "Pa", "triaxial: mean stress on the axial walls"});
    s.push_back({"sigma3", "Pa", "triaxial: mean stress on the lateral walls"});
    s.push_back({"deviator_stress", "Pa", "triaxial: σ1 − σ3"});
    s.push_back({"friction_angle", "deg", "triaxial: mobilised φ, sin φ = (σ1 − σ3) / (σ1 + σ3)"});
  }
  if (c.sample && c.direct_shear) {
    s.push_back({"shear_displacement", "m", "direct shear: upper walls' displacement along the shear direction"});
    s.push_back({"shear_stress", "Pa", "direct shear: −Σ (upper-wall force · direction) / area"});
    s.push_back({"normal_stress", "Pa", "direct shear: stress on the normal wall"});
    s.push_back({"shear_friction_angle", "deg", "direct shear: atan(τ / σ_n)"});
  }
  if (c.mesh) {
    s.push_back({"fe_residual", "-", "FE residual ratio"});
    s.push_back({"fe_damping", "1/s", "FE dynamic-relaxation damping c of the last step (adaptive: 2 ω₀)"});
    bool clamp = false;
    for (const StageSpec& st : c.stages) clamp = clamp || st.clamp.has_value();
    if (clamp) {
      s.push_back({"clamp_displacement", "m", "clamp displacement along the pull direction"});
      s.push_back({"clamp_force", "N", "clamp reaction along the pull direction"});
      if (c.mesh->source == MeshSource::kGeogrid) {
        // The tensile index test's measures (a generated grid knows its length and width).
        s.push_back({"clamp_strain", "-", "clamp displacement / geogrid length (nominal strain)"});
        s.push_back({"clamp_force_per_width", "N/m", "clamp reaction / geogrid width (force per unit width)"});
      }
    }
    if (c.coupling) {
      s.push_back({"facet_contacts", "-", "sphere-facet contacts"});
      if (clamp) {
        s.push_back({"friction_resistance", "N", "F_f of Eq. 13: soil friction on the grid, against the pull"});
        s.push_back({"bearing_resistance", "N", "F_bt of Eq. 13: bearing on transverse members, against the pull"});
      }
    }
    if (c.footing && c.mesh) {
      const std::size_t layers = std::max<std::size_t>(1, c.mesh->layer_offsets.size());
      for (std::size_t k = 0; k < layers; ++k) {
        const std::string n = "layer" + std::to_string(k);
        s.push_back({n + "_max_deflection", "m", "largest vertical displacement magnitude of geogrid " + n + " (Fig. 13a)"});
        s.push_back({n + "_max_tension", "Pa", "largest element-mean σ_xx of geogrid " + n + " (Fig. 13b)"});
      }
    }
    std::set<std::string> sets;
    std::vector<std::string> ordered;
    for (const FixedSet& f : c.mesh->fixed)
      if (sets.insert(f.set).second) ordered.push_back(f.set);
    for (const StageSpec& st : c.stages)
      for (const PrescribeAction& p : st.prescribe)
        if (sets.insert(p.set).second) ordered.push_back(p.set);
    for (const std::string& n : ordered)
      for (const char* axis : {"x", "y", "z"})
        s.push_back({"set_" + n + "_force_" + axis, "N", std::string("reaction of node set ") + n + " along " + axis});
  }
  return s;
}

double estimate_memory_bytes(const CaseDescription& c) {
  // Per particle: the ParticleSet arrays (~190 B), positions at the last build (24 B) and about
  // six contact-list entries within the skin of ~160 B each (pair, history, outputs).
  constexpr double kPerParticle = 190.0 + 24.0 + 6.0 * 160.0;
  // Per element: the 24×24 stiffness (4.6 kB) plus connectivity and stresses; per node: state.
  constexpr double kPerElement = 24.0 * 24.0 * 8.0 + 600.0;
  constexpr double kPerNode = 20.0 * 3.0 * 8.0;
  double bytes = 64e6;  // program, libraries and buffers
  if (c.sample) bytes += kPerParticle * static_cast<double>(c.sample->particle_count_hint);
  if (c.mesh) bytes += kPerElement * c.mesh->mesh.element_count() + kPerNode * c.mesh->mesh.node_count();
  return bytes;
}

}  // namespace fedem::scene
