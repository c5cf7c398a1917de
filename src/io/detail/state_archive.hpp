#pragma once
/// Saved states in HDF5, written and read by walking their field lists (fedem/core/saved_fields.hpp),
/// every double stored as a float64 (bit exact). A field becomes
///  - an attribute: a number, a bool or an enum (as a 64-bit integer);
///  - a dataset: Eigen::VectorXd, std::vector of numbers, enums or Vec3 (rows of 3);
///  - a group: a listed record (one entry per field) or a std::vector of records (one column per
///    field, columns of nested records as groups again).
/// Reading checks that the arrays of one record (all of its fields vectors) and the columns of
/// one vector of records have one length.
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "hdf5_util.hpp"
#include "fedem/core/error.hpp"
#include "fedem/core/saved_fields.hpp"
#include "fedem/core/types.hpp"

namespace fedem::io::detail {

template <class T>
concept ListedRecord = requires { T::saved_fields([](auto, auto) {}); };

template <class T>
inline constexpr bool is_std_vector = false;
template <class T, class A>
inline constexpr bool is_std_vector<std::vector<T, A>> = true;

template <class T>
concept Scalar = std::is_arithmetic_v<T> || std::is_enum_v<T>;

template <class Record, class Member>
using field_type = std::remove_cvref_t<decltype(std::declval<const Record&>().*std::declval<Member>())>;

template <class T>
void put_value(hid_t g, const std::string& name, const T& v);
template <class T>
void get_value(hid_t g, const std::string& name, T& v);

template <class T>
void put_record(hid_t g, const T& r) {
  T::saved_fields([&](auto name, auto m) {
    if constexpr (is_saved<decltype(name)>) put_value(g, name, r.*m);
  });
}

template <class T>
void get_record(hid_t g, const std::string& path, T& r) {
  T::saved_fields([&](auto name, auto m) {
    if constexpr (is_saved<decltype(name)>) get_value(g, name, r.*m);
  });
  // A structure of arrays: one length.
  bool arrays = true;
  std::size_t n = std::numeric_limits<std::size_t>::max(), first = n;
  bool same = true;
  T::saved_fields([&](auto name, auto m) {
    using F = field_type<T, decltype(m)>;
    if constexpr (!is_saved<decltype(name)>) {
      return;
    } else if constexpr (is_std_vector<F>) {
      n = (r.*m).size();
      if (first == std::numeric_limits<std::size_t>::max()) first = n;
      same = same && n == first;
    } else {
      arrays = false;
    }
  });
  if (arrays && !same) throw InputError("checkpoint: the arrays of '" + path + "' differ in length");
}

template <class U>
void put_columns(hid_t g, const std::vector<U>& v) {
  U::saved_fields([&](auto name, auto m) {
    if constexpr (is_saved<decltype(name)>) {
      std::vector<field_type<U, decltype(m)>> column;
      column.reserve(v.size());
      for (const U& x : v) column.push_back(x.*m);
      put_value(g, name, column);
    }
  });
}

template <class U>
void get_columns(hid_t g, const std::string& path, std::vector<U>& v) {
  bool sized = false;
  U::saved_fields([&](auto name, auto m) {
    if constexpr (is_saved<decltype(name)>) {
      std::vector<field_type<U, decltype(m)>> column;
      get_value(g, name, column);
      if (!sized) {
        v.resize(column.size());
        sized = true;
      } else if (column.size() != v.size()) {
        throw InputError("checkpoint: the columns of '" + path + "' differ in length");
      }
      for (std::size_t i = 0; i < v.size(); ++i) v[i].*m = column[i];
    }
  });
}

template <class T>
void put_value(hid_t g, const std::string& name, const T& v) {
  if constexpr (std::is_floating_point_v<T>) {
    write_attribute(g, name, static_cast<double>(v));
  } else if constexpr (Scalar<T>) {
    write_attribute(g, name, static_cast<long>(v));
  } else if constexpr (std::is_same_v<T, Eigen::VectorXd>) {
    write_doubles(g, name, v.data(), static_cast<std::size_t>(v.size()));
  } else if constexpr (ListedRecord<T>) {
    H5Handle sub = create_group(g, name);
    put_record(sub.get(), v);
  } else if constexpr (is_std_vector<T>) {
    using U = typename T::value_type;
    if constexpr (std::is_same_v<U, double>) {
      write_doubles(g, name, v.data(), v.size());
    } else if constexpr (std::is_same_v<U, Vec3>) {
      std::vector<double> flat(3 * v.size());
      for (std::size_t i = 0; i < v.size(); ++i)
        for (int a = 0; a < 3; ++a) flat[3 * i + static_cast<std::size_t>(a)] = v[i][a];
      write_doubles(g, name, flat.data(), v.size(), 3);
    } else if constexpr (std::is_same_v<U, std::uint8_t>) {
      write_uint8(g, name, v.data(), v.size());
    } else if constexpr (Scalar<U>) {
      std::vector<std::int64_t> w(v.size());
      for (std::size_t i = 0; i < v.size(); ++i) w[i] = static_cast<std::int64_t>(v[i]);
      write_ints(g, name, w.data(), w.size());
    } else {
      static_assert(ListedRecord<U>, "a saved vector holds numbers, enums, Vec3 or listed records");
      H5Handle sub = create_group(g, name);
      put_columns(sub.get(), v);
    }
  } else {
    static_assert(ListedRecord<T>, "a saved field is a number, an enum, a vector or a listed record");
  }
}

template <class T>
void get_value(hid_t g, const std::string& name, T& v) {
  if constexpr (std::is_floating_point_v<T>) {
    v = static_cast<T>(read_double_attribute(g, name));
  } else if constexpr (std::is_same_v<T, bool>) {
    v = read_long_attribute(g, name) != 0;
  } else if constexpr (Scalar<T>) {
    v = static_cast<T>(read_long_attribute(g, name));
  } else if constexpr (std::is_same_v<T, Eigen::VectorXd>) {
    const std::vector<double> w = read_doubles(g, name);
    v = Eigen::Map<const Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()));
  } else if constexpr (ListedRecord<T>) {
    H5Handle sub = open_group(g, name);
    get_record(sub.get(), name, v);
  } else if constexpr (is_std_vector<T>) {
    using U = typename T::value_type;
    if constexpr (std::is_same_v<U, double>) {
      v = read_doubles(g, name);
    } else if constexpr (std::is_same_v<U, Vec3>) {
      std::size_t rows = 0, cols = 0;
      const std::vector<double> flat = read_doubles(g, name, &rows, &cols);
      if (!flat.empty() && cols != 3) throw InputError("checkpoint: '" + name + "' is not a list of 3-vectors");
      v.resize(flat.size() / 3);
      for (std::size_t i = 0; i < v.size(); ++i) v[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
    } else if constexpr (std::is_same_v<U, std::uint8_t>) {
      v = read_uint8(g, name);
    } else if constexpr (Scalar<U>) {
      const std::vector<std::int64_t> w = read_ints(g, name);
      v.resize(w.size());
      for (std::size_t i = 0; i < w.size(); ++i) v[i] = static_cast<U>(w[i]);
    } else {
      H5Handle sub = open_group(g, name);
      get_columns(sub.get(), name, v);
    }
  }
}

/// A solver's state as the group `name` of `g`: one entry per field of Solver::state_fields.
template <class Solver, class State>
void put_state(hid_t g, const std::string& name, const State& s) {
  H5Handle sub = create_group(g, name);
  Solver::state_fields([&](const char* field, auto m, const auto&) { put_value(sub.get(), field, s.*m); });
}

template <class Solver, class State>
State get_state(hid_t g, const std::string& name) {
  H5Handle sub = open_group(g, name);
  State s;
  Solver::state_fields([&](const char* field, auto m, const auto&) { get_value(sub.get(), field, s.*m); });
  return s;
}

}  // namespace fedem::io::detail
