#include "fedem/io/xdmf_writer.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "fedem/core/error.hpp"

namespace fedem::io {
namespace {

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

void item(std::ostringstream& o, const std::string& dims, const char* number, int precision, const std::string& ref) {
  o << "          <DataItem Dimensions=\"" << dims << "\" NumberType=\"" << number << "\" Precision=\"" << precision
    << "\" Format=\"HDF\">" << escape(ref) << "</DataItem>\n";
}

}  // namespace

std::string xdmf_text(const std::string& h5, const std::vector<XdmfSnapshot>& snapshots) {
  std::ostringstream o;
  o.precision(17);
  o << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
       "    <Grid Name=\"stages\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const XdmfSnapshot& s : snapshots) {
    o << "      <Grid Name=\"" << escape(s.name) << "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
      << "        <Time Value=\"" << s.time << "\"/>\n";
    if (s.particles > 0) {
      const std::string n = std::to_string(s.particles), g = h5 + ":" + s.group + "/particles/";
      o << "        <Grid Name=\"particles\" GridType=\"Uniform\">\n"
        << "          <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\">\n";
      item(o, n, "Int", 8, g + "vertex");
      o << "          </Topology>\n          <Geometry GeometryType=\"XYZ\">\n";
      item(o, n + " 3", "Float", 8, g + "position");
      o << "          </Geometry>\n";
      for (const char* a : {"radius"}) {
        o << "          <Attribute Name=\"" << a << "\" AttributeType=\"Scalar\" Center=\"Node\">\n";
        item(o, n, "Float", 8, g + a);
        o << "          </Attribute>\n";
      }
      for (const char* a : {"displacement", "velocity"}) {
        o << "          <Attribute Name=\"" << a << "\" AttributeType=\"Vector\" Center=\"Node\">\n";
        item(o, n + " 3", "Float", 8, g + a);
        o << "          </Attribute>\n";
      }
      o << "        </Grid>\n";
    }
    if (s.nodes > 0) {
      const std::string n = std::to_string(s.nodes), e = std::to_string(s.elements), g = h5 + ":" + s.group + "/mesh/";
      o << "        <Grid Name=\"mesh\" GridType=\"Uniform\">\n"
        << "          <Topology TopologyType=\"Hexahedron\" NumberOfElements=\"" << e << "\">\n";
      item(o, e + " 8", "Int", 8, g + "connectivity");
      o << "          </Topology>\n          <Geometry GeometryType=\"XYZ\">\n";
      item(o, n + " 3", "Float", 8, g + "position");
      o << "          </Geometry>\n"
        << "          <Attribute Name=\"displacement\" AttributeType=\"Vector\" Center=\"Node\">\n";
      item(o, n + " 3", "Float", 8, g + "displacement");
      o << "          </Attribute>\n";
      for (const char* a : kStressComponentNames) {
        o << "          <Attribute Name=\"" << a << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n";
        item(o, e, "Float", 8, g + a);
        o << "          </Attribute>\n";
      }
      o << "        </Grid>\n";
    }
    o << "      </Grid>\n";
  }
  o << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  return o.str();
}

void write_xdmf(const std::string& path, const std::string& h5_name, const std::vector<XdmfSnapshot>& snapshots) {
  const std::string tmp = path + ".partial";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error("cannot write " + tmp);
    out << xdmf_text(h5_name, snapshots);
    if (!out) throw Error("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace fedem::io
