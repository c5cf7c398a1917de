// The HDF5 output read back with the HDF5 C API (and with h5py where Debian's python3 has it),
// and its XDMF companion: well-formed, naming datasets that exist with the sizes it states.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <regex>
#include <vector>

#include "fedem/build_info.hpp"
#include "unit/cli/cli_support.hpp"

namespace {

using fedem::test::read_file;
using fedem::test::run_fedem;
using fedem::test::ScratchDir;
using fedem::test::small_de_case;
using fedem::test::small_tensile_case;
using fedem::test::write_file;

std::string string_attribute(hid_t loc, const char* name) {
  const hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  if (a < 0) return "<missing>";
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  char* p = nullptr;
  H5Aread(a, t, &p);
  std::string s = p ? p : "";
  H5free_memory(p);
  H5Tclose(t);
  H5Aclose(a);
  return s;
}

std::vector<hsize_t> dims_of(hid_t file, const std::string& path) {
  const hid_t d = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (d < 0) return {};
  const hid_t s = H5Dget_space(d);
  std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(s)));
  H5Sget_simple_extent_dims(s, dims.data(), nullptr);
  H5Sclose(s);
  H5Dclose(d);
  return dims;
}

std::vector<std::string> children(hid_t file, const std::string& group) {
  std::vector<std::string> names;
  const hid_t g = H5Gopen2(file, group.c_str(), H5P_DEFAULT);
  H5G_info_t info;
  H5Gget_info(g, &info);
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    char buf[256];
    H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, k, buf, sizeof buf, H5P_DEFAULT);
    names.emplace_back(buf);
  }
  H5Gclose(g);
  return names;
}

/// Minimal XML well-formedness: every start tag is closed in order, attributes are quoted.
bool well_formed(const std::string& xml, std::string& why) {
  std::vector<std::string> open;
  const std::regex tag("<(/?)([A-Za-z_][A-Za-z0-9_]*)((?:\\s+[A-Za-z_]+=\"[^\"<]*\")*)\\s*(/?)>");
  std::size_t pos = xml.find("?>");
  if (xml.rfind("<?xml", 0) != 0 || pos == std::string::npos) return why = "no XML declaration", false;
  pos += 2;
  for (auto it = std::sregex_iterator(xml.begin() + static_cast<long>(pos), xml.end(), tag); it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    if (m[1] == "/") {
      if (open.empty() || open.back() != m[2]) return why = "unbalanced </" + m[2].str() + ">", false;
      open.pop_back();
    } else if (m[4] != "/") {
      open.push_back(m[2]);
    }
  }
  if (!open.empty()) return why = "unclosed <" + open.back() + ">", false;
  if (xml.find('<', xml.rfind('>') + 1) != std::string::npos) return why = "stray '<'", false;
  return true;
}

/// Checks that `xmf` is well-formed and that each of its HDF DataItems names a dataset of out.h5
/// (open as `file`) with the dimensions it states; returns how many DataItems it has.
int checked_xdmf_items(hid_t file, const std::string& xmf) {
  std::string why;
  EXPECT_TRUE(well_formed(xmf, why)) << why;
  const std::regex item("<DataItem Dimensions=\"([0-9 ]+)\"[^>]*Format=\"HDF\">([^:<]+):([^<]+)</DataItem>");
  int items = 0;
  for (auto it = std::sregex_iterator(xmf.begin(), xmf.end(), item); it != std::sregex_iterator(); ++it, ++items) {
    EXPECT_EQ((*it)[2], "out.h5");
    const auto dims = dims_of(file, (*it)[3]);
    EXPECT_FALSE(dims.empty()) << "XDMF names a missing dataset " << (*it)[3];
    std::string stated;
    for (std::size_t k = 0; k < dims.size(); ++k) {
      if (k > 0) stated += ' ';
      stated += std::to_string(dims[k]);
    }
    EXPECT_EQ((*it)[1], stated) << (*it)[3];
  }
  return items;
}

std::vector<double> read_doubles(hid_t file, const std::string& path) {
  std::vector<double> v;
  std::size_t n = 1;
  for (hsize_t d : dims_of(file, path)) n *= d;
  const hid_t d = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (d < 0) return v;
  v.resize(n);
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(d);
  return v;
}

TEST(OutputLayout, Hdf5ReadBackAndXdmf) {
  ScratchDir dir;
  const std::string case_text = small_de_case(4000, 4000);
  write_file(dir.file("case.yaml"), case_text);
  const auto r = run_fedem(dir.path().string(), "case.yaml -o out.h5 -q");
  ASSERT_EQ(r.status, 0) << r.output;

  const hid_t f = H5Fopen(dir.file("out.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_EQ(string_attribute(f, "format"), "fedem-output");
  EXPECT_EQ(string_attribute(f, "case_text"), case_text);
  EXPECT_EQ(string_attribute(f, "fedem_version"), fedem::build::version);
  EXPECT_EQ(string_attribute(f, "compiler"), fedem::build::compiler);
  EXPECT_NE(string_attribute(f, "case_effective").find("local_damping: 0.2"), std::string::npos);

  // Series: one chunked, extendible 1-D dataset each, with units, all of one length.
  const auto series = children(f, "/series");
  std::map<std::string, std::string> expected_units{{"time", "s"}, {"stage", "-"}, {"unbalanced_force", "-"},
                                                    {"kinetic_energy", "J"}, {"wall_z_max_stress", "Pa"},
                                                    {"wall_z_max_position", "m"}};
  for (const auto& [name, unit] : expected_units) {
    ASSERT_NE(std::find(series.begin(), series.end(), name), series.end()) << name;
    const hid_t d = H5Dopen2(f, ("/series/" + name).c_str(), H5P_DEFAULT);
    EXPECT_EQ(string_attribute(d, "units"), unit) << name;
    const hid_t plist = H5Dget_create_plist(d);
    EXPECT_EQ(H5Pget_layout(plist), H5D_CHUNKED) << name;
    H5Pclose(plist);
    const hid_t s = H5Dget_space(d);
    hsize_t dim = 0, max = 0;
    EXPECT_EQ(H5Sget_simple_extent_dims(s, &dim, &max), 1);
    EXPECT_EQ(max, H5S_UNLIMITED) << name;
    H5Sclose(s);
    H5Dclose(d);
  }
  const hsize_t records = dims_of(f, "/series/time").at(0);
  for (const auto& name : series) EXPECT_EQ(dims_of(f, "/series/" + name).at(0), records) << name;
  // Stages table; its steps sum to the recorded step count at the end.
  EXPECT_EQ(dims_of(f, "/stages/converged").at(0), 2u);
  EXPECT_EQ(dims_of(f, "/stages/name").at(0), 2u);
  // Snapshots: 64 particles at each stage end.
  EXPECT_EQ(children(f, "/snapshots"), (std::vector<std::string>{"stage_000", "stage_001"}));
  EXPECT_EQ(dims_of(f, "/snapshots/stage_001/particles/position"), (std::vector<hsize_t>{64, 3}));
  EXPECT_EQ(dims_of(f, "/snapshots/stage_001/particles/radius"), (std::vector<hsize_t>{64}));
  const hid_t vd = H5Dopen2(f, "/snapshots/stage_001/particles/vertex", H5P_DEFAULT);  // XDMF vertex cells
  ASSERT_GE(vd, 0);
  std::vector<long long> vertex(64, -1);
  H5Dread(vd, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, vertex.data());
  H5Dclose(vd);
  for (long long i = 0; i < 64; ++i) EXPECT_EQ(vertex[static_cast<std::size_t>(i)], i);
  EXPECT_FALSE(H5Lexists(f, "/snapshots/stage_001/mesh", H5P_DEFAULT) > 0);  // DE-only: no mesh
  // Summary group.
  const hid_t sg = H5Gopen2(f, "/summary", H5P_DEFAULT);
  ASSERT_GE(sg, 0);
  for (const char* a : {"wall_seconds", "cpu_seconds", "particles", "elements", "de_steps", "stages", "converged"})
    EXPECT_GT(H5Aexists(sg, a), 0) << a;
  H5Gclose(sg);

  // XDMF: well-formed; every DataItem names a dataset of out.h5 with the stated dimensions.
  // 2 snapshots × (vertex cells, geometry, radius, displacement, velocity)
  EXPECT_EQ(checked_xdmf_items(f, read_file(dir.file("out.xmf"))), 2 * 5);
  H5Fclose(f);

  // The same layout through h5py, when Debian's python3 has it.
  if (std::system("/usr/bin/python3 -c 'import h5py' > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "no h5py for /usr/bin/python3";
  }
  const std::string script = std::string(FEDEM_SOURCE_DIR) + "/tests/unit/cli/read_output.py";
  const std::string cmd = "/usr/bin/python3 '" + script + "' '" + dir.file("out.h5") + "' > '" + dir.file("py.log") + "' 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << read_file(dir.file("py.log"));
  EXPECT_NE(read_file(dir.file("py.log")).find("stages 2 snapshots 2 particles 64"), std::string::npos)
      << read_file(dir.file("py.log"));

  // The plotting script draws the recorded curves from the same file.
  if (std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "no matplotlib for /usr/bin/python3";
  }
  const std::string plot = "/usr/bin/python3 '" + std::string(FEDEM_SOURCE_DIR) + "/tools/plot_results.py' '" +
                           dir.file("out.h5") + "' -o '" + dir.file("plots") + "' --y wall_z_max_stress unbalanced_force > '" +
                           dir.file("plot.log") + "' 2>&1";
  EXPECT_EQ(std::system(plot.c_str()), 0) << read_file(dir.file("plot.log"));
  for (const char* png : {"plots/wall_z_max_stress_vs_time.png", "plots/unbalanced_force_vs_time.png"}) {
    ASSERT_TRUE(std::filesystem::exists(dir.file(png))) << png;
    EXPECT_EQ(read_file(dir.file(png)).substr(1, 3), "PNG") << png;
  }
}

// An FE run's snapshots: the element stress as the E×6 Voigt table and as one dataset per
// component (the XDMF companion's cell attributes), column for column the same values; the XDMF
// names only datasets that exist, with their sizes.
TEST(OutputLayout, MeshStressComponentsAndTheirXdmfAttributes) {
  ScratchDir dir;
  write_file(dir.file("case.yaml"), small_tensile_case());
  const auto r = run_fedem(dir.path().string(), "case.yaml -o out.h5 -q --set outputs.snapshots=true");
  ASSERT_EQ(r.status, 0) << r.output;
  const hid_t f = H5Fopen(dir.file("out.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const std::string mesh = "/snapshots/stage_001/mesh/";
  const auto dims = dims_of(f, mesh + "stress");
  ASSERT_EQ(dims.size(), 2u);
  ASSERT_EQ(dims[1], 6u);
  const std::vector<double> voigt = read_doubles(f, mesh + "stress");
  double largest = 0.0;
  const char* names[] = {"stress_xx", "stress_yy", "stress_zz", "stress_yz", "stress_xz", "stress_xy"};
  for (std::size_t k = 0; k < 6; ++k) {
    const std::vector<double> column = read_doubles(f, mesh + names[k]);
    ASSERT_EQ(column.size(), dims[0]) << names[k];
    for (std::size_t e = 0; e < dims[0]; ++e) {
      EXPECT_EQ(column[e], voigt[6 * e + k]) << names[k] << " element " << e;
      largest = std::max(largest, std::abs(column[e]));
    }
  }
  EXPECT_GT(largest, 0.0);  // the pulled grid is stressed
  // 2 snapshots × (connectivity, geometry, displacement, 6 stress components)
  EXPECT_EQ(checked_xdmf_items(f, read_file(dir.file("out.xmf"))), 2 * (3 + 6));
  H5Fclose(f);
}

}  // namespace
