#pragma once
/// Load and save a sample in either format, chosen by the file name: `.h5` or `.hdf5` is HDF5
/// (sample_hdf5.hpp, the full particle state), anything else is text `x y z r`
/// (sample_text.hpp, positions and radii only).
#include <string>

#include "fedem/de/particles.hpp"
#include "fedem/io/sample_hdf5.hpp"

namespace fedem::io {

/// True if `path` names an HDF5 sample (by its extension, case-insensitive).
bool is_hdf5_path(const std::string& path);

/// Save `particles`; text keeps positions and radii only. Refuses to overwrite unless asked.
void save_sample(const std::string& path, const de::ParticleSet& particles, const SampleMetadata& metadata = {},
                 bool overwrite = false);

/// Load a sample and rebuild its ParticleSet with masses from `materials`. A text sample has
/// no material ids: every sphere gets `text_material`, zero velocities and ids 0..N−1.
/// `metadata` (optional) is filled from an HDF5 file and cleared for a text one.
de::ParticleSet load_sample(const std::string& path, const de::MaterialTable& materials, int text_material = 0,
                            SampleMetadata* metadata = nullptr);

}  // namespace fedem::io
