#include "slab_state.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "fedem/core/error.hpp"

namespace fedem::bench {
namespace {

/// Reads the next non-blank line (comments stripped); false at the end of the file.
bool next_line(std::ifstream& in, std::string& line, int& line_no) {
  while (std::getline(in, line)) {
    ++line_no;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t\r") != std::string::npos) return true;
  }
  return false;
}

}  // namespace

SlabState read_slab_state(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the slab state");
  std::string line;
  int line_no = 0;
  auto fail = [&](const std::string& what) -> void {
    throw InputError(path + ":" + std::to_string(line_no) + ": " + what);
  };
  // "<key> <count>" header, then `count` lines of `width` finite numbers.
  auto read_block = [&](const char* key, int width, auto&& store) {
    if (!next_line(in, line, line_no)) fail(std::string("missing '") + key + " <count>'");
    std::istringstream h(line);
    std::string word, extra;
    long count = -1;
    if (!(h >> word >> count) || word != key || count < 0 || (h >> extra))
      fail(std::string("expected '") + key + " <count>'");
    for (long k = 0; k < count; ++k) {
      if (!next_line(in, line, line_no)) fail(std::string("the file ends inside the '") + key + "' block");
      std::istringstream s(line);
      double v[4] = {0.0, 0.0, 0.0, 0.0};
      for (int j = 0; j < width; ++j)
        if (!(s >> v[j]) || !std::isfinite(v[j])) fail("expected " + std::to_string(width) + " finite numbers");
      if (s >> extra) fail("unexpected text '" + extra + "'");
      store(v);
    }
  };
  SlabState st;
  read_block("spheres", 4, [&](const double* v) {
    if (!(v[3] > 0.0)) fail("the radius must be > 0");
    st.centre.emplace_back(v[0], v[1], v[2]);
    st.radius.push_back(v[3]);
  });
  read_block("fe_nodes", 3, [&](const double* v) { st.displacement.emplace_back(v[0], v[1], v[2]); });
  if (next_line(in, line, line_no)) fail("unexpected text after the 'fe_nodes' block");
  return st;
}

void write_slab_state(const std::string& path, const SlabState& st) {
  const std::string tmp = path + ".partial";
  {
    std::ofstream out(tmp);
    if (!out) throw InputError(path + ": cannot write the slab state");
    char buf[128];
    out << "# fedem-bench-coupled settled slab\nspheres " << st.centre.size() << "\n";
    for (std::size_t i = 0; i < st.centre.size(); ++i) {
      std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g\n", st.centre[i].x(), st.centre[i].y(),
                    st.centre[i].z(), st.radius[i]);
      out << buf;
    }
    out << "fe_nodes " << st.displacement.size() << "\n";
    for (const Vec3& u : st.displacement) {
      std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", u.x(), u.y(), u.z());
      out << buf;
    }
    if (!out) throw InputError(path + ": writing the slab state failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw InputError(path + ": cannot replace the slab state");
}

}  // namespace fedem::bench
