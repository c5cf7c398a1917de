#pragma once
/// Small RAII and read/write helpers over the HDF5 C API, private to fedem_io.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace fedem::io::detail {

/// Owns one HDF5 identifier and closes it with the matching H5*close.
class H5Handle {
 public:
  H5Handle() = default;
  explicit H5Handle(hid_t id) : id_(id) {}
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
  H5Handle(H5Handle&& o) noexcept : id_(o.id_) { o.id_ = H5I_INVALID_HID; }
  H5Handle& operator=(H5Handle&& o) noexcept {
    if (this != &o) {
      close();
      id_ = o.id_;
      o.id_ = H5I_INVALID_HID;
    }
    return *this;
  }
  ~H5Handle() { close(); }
  [[nodiscard]] hid_t get() const { return id_; }
  [[nodiscard]] bool valid() const { return id_ >= 0; }
  void close();

 private:
  hid_t id_ = H5I_INVALID_HID;
};

/// Throw fedem::Error "HDF5: <what>" if id < 0 (or status < 0).
hid_t check(hid_t id, const std::string& what);
void check_status(herr_t status, const std::string& what);

H5Handle create_group(hid_t loc, const std::string& name);
H5Handle open_group(hid_t loc, const std::string& name);
bool exists(hid_t loc, const std::string& path);

void write_attribute(hid_t loc, const std::string& name, const std::string& value);
void write_attribute(hid_t loc, const std::string& name, double value);
void write_attribute(hid_t loc, const std::string& name, long value);
std::string read_string_attribute(hid_t loc, const std::string& name);
double read_double_attribute(hid_t loc, const std::string& name);
long read_long_attribute(hid_t loc, const std::string& name);

/// Fixed-size dataset of rows × cols (cols = 0: one dimension of `rows`).
void write_doubles(hid_t loc, const std::string& name, const double* data, std::size_t rows, std::size_t cols = 0);
void write_ints(hid_t loc, const std::string& name, const std::int64_t* data, std::size_t rows, std::size_t cols = 0);
void write_uint8(hid_t loc, const std::string& name, const std::uint8_t* data, std::size_t rows);
/// Whole dataset, flattened row-major; `rows`/`cols` receive its shape if given.
std::vector<double> read_doubles(hid_t loc, const std::string& name, std::size_t* rows = nullptr, std::size_t* cols = nullptr);
std::vector<std::int64_t> read_ints(hid_t loc, const std::string& name);
std::vector<std::uint8_t> read_uint8(hid_t loc, const std::string& name);

/// 1-D extendible, chunked dataset of `type` (H5T_NATIVE_DOUBLE, H5T_NATIVE_INT64 or a string type).
H5Handle create_extendible(hid_t loc, const std::string& name, hid_t type);
/// Append one value to a 1-D extendible dataset.
void append(hid_t dataset, hid_t type, const void* value);
/// Shrink (or grow) a 1-D extendible dataset to `size` entries.
void set_size(hid_t dataset, std::size_t size);
std::size_t size_of(hid_t dataset);

/// Variable-length UTF-8 string type (caller closes).
H5Handle string_type();

/// Name of a stage's group under /snapshots and /profiles/<name>: stage_NNN (0-based).
std::string stage_group(long stage);

}  // namespace fedem::io::detail
