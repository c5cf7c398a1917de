#include "fedem/io/sample_file.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "fedem/core/error.hpp"
#include "fedem/de/material.hpp"
#include "fedem/io/sample_text.hpp"

namespace fedem::io {

bool is_hdf5_path(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".h5" || ext == ".hdf5";
}

void save_sample(const std::string& path, const de::ParticleSet& particles, const SampleMetadata& metadata,
                 bool overwrite) {
  if (is_hdf5_path(path)) {
    write_sample_hdf5(path, particles, metadata, overwrite);
    return;
  }
  std::vector<SphereRecord> spheres(static_cast<std::size_t>(particles.size()));
  for (std::size_t i = 0; i < spheres.size(); ++i) spheres[i] = {particles.position[i], particles.radius[i]};
  write_sample_text(path, spheres, overwrite);
}

de::ParticleSet load_sample(const std::string& path, const de::MaterialTable& materials, int text_material,
                            SampleMetadata* metadata) {
  if (is_hdf5_path(path)) return read_sample_hdf5(path, materials, metadata);
  if (text_material < 0 || text_material >= materials.size())
    throw InputError(path + ": material id " + std::to_string(text_material) + " for the text sample is not in the material table");
  const std::vector<SphereRecord> spheres = read_sample_text(path);
  de::ParticleSet p;
  p.reserve(static_cast<Index>(spheres.size()));
  for (const SphereRecord& s : spheres) p.add(s.position, s.radius, text_material, materials);
  if (metadata) *metadata = SampleMetadata{};
  return p;
}

}  // namespace fedem::io
