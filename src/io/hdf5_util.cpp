#include "detail/hdf5_util.hpp"

#include <cstdio>

#include "fedem/core/error.hpp"

namespace fedem::io::detail {

void H5Handle::close() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE: H5Fclose(id_); break;
    case H5I_GROUP: H5Gclose(id_); break;
    case H5I_DATASET: H5Dclose(id_); break;
    case H5I_DATASPACE: H5Sclose(id_); break;
    case H5I_DATATYPE: H5Tclose(id_); break;
    case H5I_ATTR: H5Aclose(id_); break;
    case H5I_GENPROP_LST: H5Pclose(id_); break;
    default: break;
  }
  id_ = H5I_INVALID_HID;
}

hid_t check(hid_t id, const std::string& what) {
  if (id < 0) throw Error("HDF5: cannot " + what);
  return id;
}
void check_status(herr_t status, const std::string& what) {
  if (status < 0) throw Error("HDF5: cannot " + what);
}

H5Handle create_group(hid_t loc, const std::string& name) {
  return H5Handle(check(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create group " + name));
}
H5Handle open_group(hid_t loc, const std::string& name) {
  return H5Handle(check(H5Gopen2(loc, name.c_str(), H5P_DEFAULT), "open group " + name));
}

bool exists(hid_t loc, const std::string& path) {
  // Check each level: H5Lexists fails on a missing intermediate group.
  std::size_t pos = 0;
  while (pos != std::string::npos) {
    const std::size_t next = path.find('/', pos + 1);
    const std::string prefix = path.substr(0, next);
    if (!prefix.empty() && prefix != "/" && H5Lexists(loc, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    pos = next;
  }
  return true;
}

H5Handle string_type() {
  H5Handle t(check(H5Tcopy(H5T_C_S1), "copy string type"));
  check_status(H5Tset_size(t.get(), H5T_VARIABLE), "set string size");
  check_status(H5Tset_cset(t.get(), H5T_CSET_UTF8), "set string charset");
  return t;
}

namespace {
void write_scalar_attribute(hid_t loc, const std::string& name, hid_t type, const void* value) {
  if (H5Aexists(loc, name.c_str()) > 0) H5Adelete(loc, name.c_str());
  H5Handle space(check(H5Screate(H5S_SCALAR), "create dataspace"));
  H5Handle a(check(H5Acreate2(loc, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT), "create attribute " + name));
  check_status(H5Awrite(a.get(), type, value), "write attribute " + name);
}
}  // namespace

void write_attribute(hid_t loc, const std::string& name, const std::string& value) {
  H5Handle t = string_type();
  const char* p = value.c_str();
  write_scalar_attribute(loc, name, t.get(), &p);
}
void write_attribute(hid_t loc, const std::string& name, double value) {
  write_scalar_attribute(loc, name, H5T_NATIVE_DOUBLE, &value);
}
void write_attribute(hid_t loc, const std::string& name, long value) {
  const std::int64_t v = value;
  write_scalar_attribute(loc, name, H5T_NATIVE_INT64, &v);
}

std::string read_string_attribute(hid_t loc, const std::string& name) {
  H5Handle a(check(H5Aopen(loc, name.c_str(), H5P_DEFAULT), "open attribute " + name));
  H5Handle t = string_type();
  char* p = nullptr;
  check_status(H5Aread(a.get(), t.get(), &p), "read attribute " + name);
  std::string s = p ? p : "";
  H5free_memory(p);
  return s;
}
double read_double_attribute(hid_t loc, const std::string& name) {
  H5Handle a(check(H5Aopen(loc, name.c_str(), H5P_DEFAULT), "open attribute " + name));
  double v = 0.0;
  check_status(H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v), "read attribute " + name);
  return v;
}
long read_long_attribute(hid_t loc, const std::string& name) {
  H5Handle a(check(H5Aopen(loc, name.c_str(), H5P_DEFAULT), "open attribute " + name));
  std::int64_t v = 0;
  check_status(H5Aread(a.get(), H5T_NATIVE_INT64, &v), "read attribute " + name);
  return static_cast<long>(v);
}

namespace {
void write_array(hid_t loc, const std::string& name, hid_t type, const void* data, std::size_t rows, std::size_t cols) {
  const hsize_t dims[2] = {rows, cols};
  H5Handle space(check(H5Screate_simple(cols ? 2 : 1, dims, nullptr), "create dataspace"));
  H5Handle d(check(H5Dcreate2(loc, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                   "create dataset " + name));
  if (rows > 0) check_status(H5Dwrite(d.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write dataset " + name);
}
template <class T>
std::vector<T> read_array(hid_t loc, const std::string& name, hid_t type, std::size_t* rows, std::size_t* cols) {
  H5Handle d(check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), "open dataset " + name));
  H5Handle space(check(H5Dget_space(d.get()), "get dataspace"));
  hsize_t dims[2] = {0, 0};
  const int rank = H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  if (rank < 0 || rank > 2) throw Error("HDF5: dataset " + name + " has an unexpected rank");
  const std::size_t n = static_cast<std::size_t>(dims[0]) * (rank == 2 ? static_cast<std::size_t>(dims[1]) : 1);
  std::vector<T> v(n);
  if (n > 0) check_status(H5Dread(d.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "read dataset " + name);
  if (rows) *rows = static_cast<std::size_t>(dims[0]);
  if (cols) *cols = rank == 2 ? static_cast<std::size_t>(dims[1]) : 0;
  return v;
}
}  // namespace

void write_doubles(hid_t loc, const std::string& name, const double* data, std::size_t rows, std::size_t cols) {
  write_array(loc, name, H5T_NATIVE_DOUBLE, data, rows, cols);
}
void write_ints(hid_t loc, const std::string& name, const std::int64_t* data, std::size_t rows, std::size_t cols) {
  write_array(loc, name, H5T_NATIVE_INT64, data, rows, cols);
}
void write_uint8(hid_t loc, const std::string& name, const std::uint8_t* data, std::size_t rows) {
  write_array(loc, name, H5T_NATIVE_UINT8, data, rows, 0);
}
std::vector<double> read_doubles(hid_t loc, const std::string& name, std::size_t* rows, std::size_t* cols) {
  return read_array<double>(loc, name, H5T_NATIVE_DOUBLE, rows, cols);
}
std::vector<std::int64_t> read_ints(hid_t loc, const std::string& name) {
  return read_array<std::int64_t>(loc, name, H5T_NATIVE_INT64, nullptr, nullptr);
}
std::vector<std::uint8_t> read_uint8(hid_t loc, const std::string& name) {
  return read_array<std::uint8_t>(loc, name, H5T_NATIVE_UINT8, nullptr, nullptr);
}

H5Handle create_extendible(hid_t loc, const std::string& name, hid_t type) {
  const hsize_t dims[1] = {0}, max[1] = {H5S_UNLIMITED}, chunk[1] = {256};
  H5Handle space(check(H5Screate_simple(1, dims, max), "create dataspace"));
  H5Handle props(check(H5Pcreate(H5P_DATASET_CREATE), "create property list"));
  check_status(H5Pset_chunk(props.get(), 1, chunk), "set chunk size");
  return H5Handle(check(H5Dcreate2(loc, name.c_str(), type, space.get(), H5P_DEFAULT, props.get(), H5P_DEFAULT),
                        "create dataset " + name));
}

std::size_t size_of(hid_t dataset) {
  H5Handle space(check(H5Dget_space(dataset), "get dataspace"));
  hsize_t dims[1] = {0};
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  return static_cast<std::size_t>(dims[0]);
}

void set_size(hid_t dataset, std::size_t size) {
  const hsize_t dims[1] = {size};
  check_status(H5Dset_extent(dataset, dims), "resize dataset");
}

void append(hid_t dataset, hid_t type, const void* value) {
  const std::size_t n = size_of(dataset);
  set_size(dataset, n + 1);
  H5Handle space(check(H5Dget_space(dataset), "get dataspace"));
  const hsize_t start[1] = {n}, count[1] = {1};
  check_status(H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr), "select");
  H5Handle mem(check(H5Screate_simple(1, count, nullptr), "create dataspace"));
  check_status(H5Dwrite(dataset, type, mem.get(), space.get(), H5P_DEFAULT, value), "append to dataset");
}

std::string stage_group(long stage) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "stage_%03ld", stage);
  return buf;
}

}  // namespace fedem::io::detail
