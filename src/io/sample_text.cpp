#include "fedem/io/sample_text.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fedem/core/error.hpp"

namespace fedem::io {

std::vector<SphereRecord> read_sample_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open sample file");
  std::vector<SphereRecord> out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream s(line);
    double x, y, z, r;
    if (!(s >> x)) continue;  // blank or comment line
    if (!(s >> y >> z >> r))
      throw InputError(path + ":" + std::to_string(line_no) + ": expected four numbers 'x y z r'");
    std::string extra;
    if (s >> extra) throw InputError(path + ":" + std::to_string(line_no) + ": unexpected text '" + extra + "' after 'x y z r'");
    if (!(std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && std::isfinite(r) && r > 0.0))
      throw InputError(path + ":" + std::to_string(line_no) + ": coordinates must be finite and the radius > 0");
    out.push_back({Vec3(x, y, z), r});
  }
  return out;
}

void write_sample_text(const std::string& path, const std::vector<SphereRecord>& spheres, bool overwrite) {
  if (!overwrite && std::filesystem::exists(path)) throw InputError(path + ": exists; refusing to overwrite it");
  const std::string tmp = path + ".partial";
  {
    std::ofstream out(tmp);
    if (!out) throw InputError(path + ": cannot write");
    out.precision(17);
    out << "# x y z r [m]\n";
    for (const SphereRecord& s : spheres)
      out << s.position.x() << ' ' << s.position.y() << ' ' << s.position.z() << ' ' << s.radius << '\n';
    if (!out) throw Error(path + ": write failed");
  }
  std::filesystem::rename(tmp, path);  // complete files only: a crash leaves no half sample
}

}  // namespace fedem::io
