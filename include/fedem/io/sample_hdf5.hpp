#pragma once
/// Granular samples in HDF5: the particle state a later stage restarts from.
///
/// Layout (SI units; N particles):
///   /particles/position          N×3 float64 [m]
///   /particles/velocity          N×3 float64 [m/s]
///   /particles/angular_velocity  N×3 float64 [rad/s]
///   /particles/radius            N   float64 [m]
///   /particles/material          N   int32   (MaterialTable id)
///   /particles/id                N   int64   (global id)
///   /particles/flags             N   uint8   (ParticleFlags)
///   root attributes: format = "fedem-sample", format_version = 1, fedem_version,
///                    description, box_min and box_max (3 × float64, only if a box is set)
///   /metadata attributes: one float64 per named value (porosity, seed, ...)
/// Masses and inertias are not stored: they follow from the radii and the densities of the
/// scene that loads the sample.
#include <map>
#include <optional>
#include <string>

#include "fedem/de/particles.hpp"
#include "fedem/de/sample_metrics.hpp"

namespace fedem::de {
class MaterialTable;
}

namespace fedem::io {

/// What a sample file says about itself beside the particles.
struct SampleMetadata {
  std::optional<de::Box> box;            ///< the box the sample was prepared in [m]
  std::string description;               ///< free text
  std::map<std::string, double> values;  ///< named numbers (porosity, coordination, seed, ...)
};

/// Write a sample. Refuses to overwrite an existing file unless `overwrite`; writes to
/// `path + ".partial"` and renames, so a crash never leaves a half-written sample under
/// `path`. Throws InputError (file exists, cannot create) or Error (HDF5 failure).
void write_sample_hdf5(const std::string& path, const de::ParticleSet& particles, const SampleMetadata& metadata = {},
                       bool overwrite = false);

/// Read a sample and rebuild its ParticleSet, masses and inertias from `materials` (which must
/// contain every material id of the file). Fills `metadata` if given. Throws InputError
/// naming the file and the dataset or attribute that is missing or malformed.
de::ParticleSet read_sample_hdf5(const std::string& path, const de::MaterialTable& materials,
                                 SampleMetadata* metadata = nullptr);

}  // namespace fedem::io
