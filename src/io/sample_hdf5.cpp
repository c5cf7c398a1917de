#include "fedem/io/sample_hdf5.hpp"

#include <hdf5.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <utility>
#include <vector>

#include "fedem/build_info.hpp"
#include "fedem/core/error.hpp"
#include "fedem/de/material.hpp"

namespace fedem::io {
namespace {

constexpr const char* kFormat = "fedem-sample";
constexpr int kFormatVersion = 1;

/// Owns one HDF5 identifier and closes it with the matching H5?close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer close) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  [[nodiscard]] hid_t get() const { return id_; }
  [[nodiscard]] bool valid() const { return id_ >= 0; }

 private:
  hid_t id_;
  Closer close_;
};

/// Silences HDF5's automatic error printing while fedem reports errors itself.
class QuietHdf5 {
 public:
  QuietHdf5() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietHdf5(const QuietHdf5&) = delete;
  QuietHdf5& operator=(const QuietHdf5&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// ---- writing ----------------------------------------------------------------------------------

void write_dataset(hid_t group, const char* name, hid_t mem_type, hid_t file_type, const void* data, hsize_t rows,
                   hsize_t cols, const std::string& path) {
  const hsize_t dims[2] = {rows, cols};
  const Handle space(H5Screate_simple(cols > 0 ? 2 : 1, dims, nullptr), H5Sclose);
  const Handle set(H5Dcreate2(group, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!set.valid() || (rows > 0 && H5Dwrite(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0))
    throw Error(path + ": HDF5 failed to write dataset '" + name + "'");
}

void write_vectors(hid_t group, const char* name, const std::vector<Vec3>& v, const std::string& path) {
  std::vector<double> flat(3 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) flat[3 * i + static_cast<std::size_t>(k)] = v[i][k];
  write_dataset(group, name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, flat.data(), v.size(), 3, path);
}

void write_string_attribute(hid_t object, const char* name, const std::string& value, const std::string& path) {
  const Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), std::max<std::size_t>(1, value.size()));
  H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
  const Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  const Handle attr(H5Acreate2(object, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  const std::string padded = value.empty() ? std::string(1, '\0') : value;
  if (!attr.valid() || H5Awrite(attr.get(), type.get(), padded.data()) < 0)
    throw Error(path + ": HDF5 failed to write attribute '" + name + "'");
}

void write_numeric_attribute(hid_t object, const char* name, hid_t mem_type, hid_t file_type, const void* data,
                             hsize_t count, const std::string& path) {
  const Handle space(count == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &count, nullptr), H5Sclose);
  const Handle attr(H5Acreate2(object, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.valid() || H5Awrite(attr.get(), mem_type, data) < 0)
    throw Error(path + ": HDF5 failed to write attribute '" + name + "'");
}

// ---- reading ----------------------------------------------------------------------------------

/// Read a dataset of `rows` × `cols` (cols 0: one-dimensional) into `out`, checking the shape.
template <class T>
std::vector<T> read_dataset(hid_t file, const std::string& name, hid_t mem_type, hsize_t cols, const std::string& path,
                            hsize_t expected_rows, bool rows_known) {
  if (H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0) throw InputError(path + ": missing dataset '" + name + "'");
  const Handle set(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!set.valid()) throw InputError(path + ": '" + name + "' is not a dataset");
  const Handle space(H5Dget_space(set.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  hsize_t dims[2] = {0, 0};
  const int want_rank = cols > 0 ? 2 : 1;
  if (rank != want_rank) throw InputError(path + ": dataset '" + name + "' must have rank " + std::to_string(want_rank));
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  if (cols > 0 && dims[1] != cols)
    throw InputError(path + ": dataset '" + name + "' must have " + std::to_string(cols) + " columns");
  if (rows_known && dims[0] != expected_rows)
    throw InputError(path + ": dataset '" + name + "' has " + std::to_string(dims[0]) + " rows, expected " +
                     std::to_string(expected_rows));
  const Handle type(H5Dget_type(set.get()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  const H5T_class_t want = (mem_type == H5T_NATIVE_DOUBLE) ? H5T_FLOAT : H5T_INTEGER;
  if (cls != want) throw InputError(path + ": dataset '" + name + "' has the wrong element type");
  std::vector<T> out(static_cast<std::size_t>(dims[0] * (cols > 0 ? cols : 1)));
  if (!out.empty() && H5Dread(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw InputError(path + ": cannot read dataset '" + name + "'");
  return out;
}

std::vector<Vec3> to_vectors(const std::vector<double>& flat) {
  std::vector<Vec3> v(flat.size() / 3);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  return v;
}

std::string read_string_attribute(hid_t object, const char* name, const std::string& path) {
  if (H5Aexists(object, name) <= 0) throw InputError(path + ": missing attribute '" + name + "'");
  const Handle attr(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
  const Handle type(H5Aget_type(attr.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) > 0)
    throw InputError(path + ": attribute '" + name + "' must be a fixed-length string");
  std::string s(H5Tget_size(type.get()), '\0');
  const Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mem.get(), s.size());
  H5Tset_strpad(mem.get(), H5T_STR_NULLPAD);
  if (H5Aread(attr.get(), mem.get(), s.data()) < 0) throw InputError(path + ": cannot read attribute '" + name + "'");
  s.erase(s.find_last_not_of('\0') + 1);
  return s;
}

std::vector<double> read_double_attribute(hid_t object, const char* name, hsize_t count, const std::string& path) {
  const Handle attr(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
  if (!attr.valid()) throw InputError(path + ": missing attribute '" + name + "'");
  const Handle space(H5Aget_space(attr.get()), H5Sclose);
  const Handle type(H5Aget_type(attr.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_FLOAT && H5Tget_class(type.get()) != H5T_INTEGER)
    throw InputError(path + ": attribute '" + name + "' must be numeric");
  if (static_cast<hsize_t>(H5Sget_simple_extent_npoints(space.get())) != count)
    throw InputError(path + ": attribute '" + name + "' must hold " + std::to_string(count) + " value(s)");
  std::vector<double> v(count);
  if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, v.data()) < 0) throw InputError(path + ": cannot read attribute '" + name + "'");
  return v;
}

struct AttributeNames {
  std::vector<std::string> names;
};

herr_t collect_name(hid_t, const char* name, const H5A_info_t*, void* data) {
  static_cast<AttributeNames*>(data)->names.emplace_back(name);
  return 0;
}

}  // namespace

void write_sample_hdf5(const std::string& path, const de::ParticleSet& p, const SampleMetadata& metadata, bool overwrite) {
  if (!overwrite && std::filesystem::exists(path)) throw InputError(path + ": exists; refusing to overwrite it");
  const std::string tmp = path + ".partial";
  const QuietHdf5 quiet;
  const auto n = static_cast<hsize_t>(p.size());
  try {
    const Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (!file.valid()) throw InputError(path + ": cannot create the file (" + tmp + ")");
    write_string_attribute(file.get(), "format", kFormat, path);
    write_numeric_attribute(file.get(), "format_version", H5T_NATIVE_INT, H5T_STD_I32LE, &kFormatVersion, 1, path);
    write_string_attribute(file.get(), "fedem_version", build::version, path);
    write_string_attribute(file.get(), "description", metadata.description, path);
    if (metadata.box) {
      const Vec3 lo = metadata.box->min(), hi = metadata.box->max();
      write_numeric_attribute(file.get(), "box_min", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, lo.data(), 3, path);
      write_numeric_attribute(file.get(), "box_max", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, hi.data(), 3, path);
    }
    const Handle group(H5Gcreate2(file.get(), "particles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!group.valid()) throw Error(path + ": HDF5 failed to create group 'particles'");
    write_vectors(group.get(), "position", p.position, path);
    write_vectors(group.get(), "velocity", p.velocity, path);
    write_vectors(group.get(), "angular_velocity", p.angular_velocity, path);
    write_dataset(group.get(), "radius", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, p.radius.data(), n, 0, path);
    std::vector<std::int32_t> material(p.material.begin(), p.material.end());
    write_dataset(group.get(), "material", H5T_NATIVE_INT32, H5T_STD_I32LE, material.data(), n, 0, path);
    std::vector<std::int64_t> id(p.id.begin(), p.id.end());
    write_dataset(group.get(), "id", H5T_NATIVE_INT64, H5T_STD_I64LE, id.data(), n, 0, path);
    write_dataset(group.get(), "flags", H5T_NATIVE_UINT8, H5T_STD_U8LE, p.flags.data(), n, 0, path);
    const Handle meta(H5Gcreate2(file.get(), "metadata", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!meta.valid()) throw Error(path + ": HDF5 failed to create group 'metadata'");
    for (const auto& [name, value] : metadata.values)
      write_numeric_attribute(meta.get(), name.c_str(), H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, &value, 1, path);
    if (H5Fflush(file.get(), H5F_SCOPE_GLOBAL) < 0) throw Error(path + ": HDF5 flush failed");
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);  // leave nothing half-written behind
    throw;
  }
  std::filesystem::rename(tmp, path);  // complete files only
}

de::ParticleSet read_sample_hdf5(const std::string& path, const de::MaterialTable& materials, SampleMetadata* metadata) {
  const QuietHdf5 quiet;
  if (!std::filesystem::exists(path)) throw InputError(path + ": sample file not found");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(path + ": not an HDF5 file");
  const Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.valid()) throw InputError(path + ": cannot open the HDF5 file");
  const hid_t f = file.get();
  if (read_string_attribute(f, "format", path) != kFormat)
    throw InputError(path + ": attribute 'format' is not '" + std::string(kFormat) + "'");
  const int version = static_cast<int>(read_double_attribute(f, "format_version", 1, path)[0]);
  if (version != kFormatVersion)
    throw InputError(path + ": format_version " + std::to_string(version) + " is not supported (expected " +
                     std::to_string(kFormatVersion) + ")");

  const auto radius = read_dataset<double>(f, "/particles/radius", H5T_NATIVE_DOUBLE, 0, path, 0, false);
  const auto n = static_cast<hsize_t>(radius.size());
  const auto position = to_vectors(read_dataset<double>(f, "/particles/position", H5T_NATIVE_DOUBLE, 3, path, n, true));
  const auto velocity = to_vectors(read_dataset<double>(f, "/particles/velocity", H5T_NATIVE_DOUBLE, 3, path, n, true));
  const auto spin = to_vectors(read_dataset<double>(f, "/particles/angular_velocity", H5T_NATIVE_DOUBLE, 3, path, n, true));
  const auto material = read_dataset<std::int32_t>(f, "/particles/material", H5T_NATIVE_INT32, 0, path, n, true);
  const auto id = read_dataset<std::int64_t>(f, "/particles/id", H5T_NATIVE_INT64, 0, path, n, true);
  const auto flags = read_dataset<std::uint8_t>(f, "/particles/flags", H5T_NATIVE_UINT8, 0, path, n, true);

  de::ParticleSet p;
  p.reserve(static_cast<Index>(n));
  for (std::size_t i = 0; i < radius.size(); ++i) {
    const std::string at = path + ": particle " + std::to_string(i) + ": ";
    if (!(radius[i] > 0.0 && std::isfinite(radius[i]))) throw InputError(at + "radius must be finite and > 0");
    if (material[i] < 0 || material[i] >= materials.size())
      throw InputError(at + "material id " + std::to_string(material[i]) + " is not in the scene's material table (" +
                       std::to_string(materials.size()) + " materials)");
    if (!(position[i].allFinite() && velocity[i].allFinite() && spin[i].allFinite()))
      throw InputError(at + "position and velocities must be finite");
    p.add(position[i], radius[i], material[i], materials);
    p.velocity[i] = velocity[i];
    p.angular_velocity[i] = spin[i];
    p.id[i] = id[i];
    p.flags[i] = flags[i];
  }

  if (metadata) {
    *metadata = SampleMetadata{};
    metadata->description = read_string_attribute(f, "description", path);
    if (H5Aexists(f, "box_min") > 0 || H5Aexists(f, "box_max") > 0) {
      const auto lo = read_double_attribute(f, "box_min", 3, path);
      const auto hi = read_double_attribute(f, "box_max", 3, path);
      metadata->box = de::Box(Vec3(lo[0], lo[1], lo[2]), Vec3(hi[0], hi[1], hi[2]));
    }
    if (H5Lexists(f, "metadata", H5P_DEFAULT) > 0) {
      const Handle meta(H5Gopen2(f, "metadata", H5P_DEFAULT), H5Gclose);
      if (!meta.valid()) throw InputError(path + ": 'metadata' is not a group");
      AttributeNames names;
      hsize_t idx = 0;
      H5Aiterate2(meta.get(), H5_INDEX_NAME, H5_ITER_INC, &idx, collect_name, &names);
      for (const std::string& name : names.names)
        metadata->values[name] = read_double_attribute(meta.get(), name.c_str(), 1, path)[0];
    }
  }
  return p;
}

}  // namespace fedem::io
