#include "fedem/fe/gmsh_reader.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <istream>
#include <map>
#include <set>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "fedem/core/error.hpp"

namespace fedem::fe {
namespace {

constexpr int kGmshHex8 = 5;

/// Number of nodes of the Gmsh element types accepted in lower-dimensional entities.
int lower_element_nodes(int type) {
  switch (type) {
    case 15: return 1;  // point
    case 1: return 2;   // 2-node line
    case 2: return 3;   // 3-node triangle
    case 3: return 4;   // 4-node quadrangle
    default: return 0;
  }
}

/// Line-by-line tokenizer that knows where it is, for error messages.
class Lines {
 public:
  Lines(std::istream& in, std::string source) : in_(in), source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(source_ + ":" + std::to_string(line_no_) + ": " + what);
  }

  /// Next non-blank line; false at end of input.
  bool next() {
    while (std::getline(in_, line_)) {
      ++line_no_;
      if (!line_.empty() && line_.back() == '\r') line_.pop_back();
      if (line_.find_first_not_of(" \t") != std::string::npos) {
        tokens_.clear();
        pos_ = 0;
        split();
        return true;
      }
    }
    return false;
  }
  void require_next(const char* inside) {
    if (!next()) fail(std::string("unexpected end of file inside ") + inside);
  }

  const std::string& line() const { return line_; }
  long line_number() const { return line_no_; }
  std::string_view token(std::size_t k) const { return tokens_[k]; }
  bool at_end_of_line() const { return pos_ >= tokens_.size(); }

  template <class T>
  T take(const char* what) {
    if (pos_ >= tokens_.size()) fail(std::string("missing ") + what);
    const std::string_view t = tokens_[pos_++];
    T value{};
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
    if (ec != std::errc() || end != t.data() + t.size())
      fail("cannot read " + std::string(what) + " from '" + std::string(t) + "'");
    return value;
  }
  /// A quoted string token (physical names may contain spaces).
  std::string take_quoted(const char* what) {
    const std::size_t open = line_.find('"');
    const std::size_t close = open == std::string::npos ? open : line_.find('"', open + 1);
    if (close == std::string::npos) fail(std::string("missing quoted ") + what);
    return line_.substr(open + 1, close - open - 1);
  }
  void expect_end_of_line(const char* what) {
    if (!at_end_of_line()) fail(std::string("unexpected extra values after ") + what);
  }

 private:
  void split() {
    std::size_t i = 0;
    while (i < line_.size()) {
      while (i < line_.size() && (line_[i] == ' ' || line_[i] == '\t')) ++i;
      const std::size_t start = i;
      while (i < line_.size() && line_[i] != ' ' && line_[i] != '\t') ++i;
      if (i > start) tokens_.emplace_back(line_.data() + start, i - start);
    }
  }

  std::istream& in_;
  std::string source_;
  std::string line_;
  std::vector<std::string_view> tokens_;
  std::size_t pos_ = 0;
  long line_no_ = 0;
};

double take_real(Lines& lines, const char* what) { return lines.take<double>(what); }

using EntityKey = std::pair<int, int>;  // (dimension, entity tag)

struct Parsed {
  std::map<EntityKey, std::string> physical_names;        // (dim, physical tag) → name
  std::map<EntityKey, std::vector<int>> entity_physicals;  // (dim, entity tag) → physical tags
  std::vector<std::size_t> node_tags;                      // in file order
  std::vector<Vec3> node_coords;
  std::vector<std::array<std::size_t, 8>> hex_nodes;       // node tags
  std::vector<EntityKey> hex_entity;
  std::vector<long> hex_line;                              // file line of each hexahedron
  std::vector<std::size_t> lower_nodes;                    // node tags of lower elements, flat
  std::vector<long> lower_line;                            // file line of each of those tags
  std::vector<std::pair<EntityKey, std::size_t>> lower_blocks;  // entity, end offset in lower_nodes
};

void read_format(Lines& lines) {
  lines.require_next("$MeshFormat");
  const std::string version(lines.token(0));
  if (version != "4.1") lines.fail("MSH version " + version + " is not supported; re-export as MSH 4.1 ASCII");
  lines.take<double>("version");
  const int file_type = lines.take<int>("file type");
  if (file_type != 0) lines.fail("binary MSH files are not supported; re-export as MSH 4.1 ASCII");
  lines.require_next("$MeshFormat");
  if (lines.line() != "$EndMeshFormat") lines.fail("expected $EndMeshFormat");
}

void read_physical_names(Lines& lines, Parsed& p) {
  lines.require_next("$PhysicalNames");
  const long n = lines.take<long>("number of physical names");
  for (long k = 0; k < n; ++k) {
    lines.require_next("$PhysicalNames");
    const int dim = lines.take<int>("physical group dimension");
    const int tag = lines.take<int>("physical tag");
    p.physical_names[{dim, tag}] = lines.take_quoted("physical name");
  }
  lines.require_next("$PhysicalNames");
  if (lines.line() != "$EndPhysicalNames") lines.fail("expected $EndPhysicalNames");
}

void read_entities(Lines& lines, Parsed& p) {
  lines.require_next("$Entities");
  std::array<long, 4> count{};
  for (auto& c : count) c = lines.take<long>("number of entities");
  for (int dim = 0; dim < 4; ++dim) {
    for (long k = 0; k < count[static_cast<std::size_t>(dim)]; ++k) {
      lines.require_next("$Entities");
      const int tag = lines.take<int>("entity tag");
      for (int c = 0; c < (dim == 0 ? 3 : 6); ++c) take_real(lines, "entity bounding box");
      const long n_phys = lines.take<long>("number of physical tags");
      auto& phys = p.entity_physicals[{dim, tag}];
      for (long q = 0; q < n_phys; ++q) phys.push_back(lines.take<int>("physical tag"));
      // Bounding entities of curves, surfaces and volumes follow; they are not needed.
    }
  }
  lines.require_next("$Entities");
  if (lines.line() != "$EndEntities") lines.fail("expected $EndEntities");
}

void read_nodes(Lines& lines, Parsed& p, double scale) {
  lines.require_next("$Nodes");
  const long blocks = lines.take<long>("number of node blocks");
  const long total = lines.take<long>("number of nodes");
  if (blocks < 0 || total < 0) lines.fail("negative node counts");
  p.node_tags.reserve(static_cast<std::size_t>(total));
  p.node_coords.reserve(static_cast<std::size_t>(total));
  for (long b = 0; b < blocks; ++b) {
    lines.require_next("$Nodes");
    lines.take<int>("entity dimension");
    lines.take<int>("entity tag");
    lines.take<int>("parametric flag");
    const long n = lines.take<long>("number of nodes in block");
    for (long k = 0; k < n; ++k) {
      lines.require_next("$Nodes");
      const long tag = lines.take<long>("node tag");
      if (tag <= 0) lines.fail("node tag must be positive");
      p.node_tags.push_back(static_cast<std::size_t>(tag));
    }
    for (long k = 0; k < n; ++k) {
      lines.require_next("$Nodes");
      Vec3 x;
      x.x() = take_real(lines, "node x");
      x.y() = take_real(lines, "node y");
      x.z() = take_real(lines, "node z");
      if (!x.allFinite()) lines.fail("node coordinates are not finite");
      p.node_coords.push_back(scale * x);
    }
  }
  if (static_cast<long>(p.node_tags.size()) != total)
    lines.fail("$Nodes header announces " + std::to_string(total) + " nodes but the blocks hold " +
               std::to_string(p.node_tags.size()));
  lines.require_next("$Nodes");
  if (lines.line() != "$EndNodes") lines.fail("expected $EndNodes");
}

void read_elements(Lines& lines, Parsed& p) {
  lines.require_next("$Elements");
  const long blocks = lines.take<long>("number of element blocks");
  const long total = lines.take<long>("number of elements");
  long seen = 0;
  for (long b = 0; b < blocks; ++b) {
    lines.require_next("$Elements");
    const int dim = lines.take<int>("entity dimension");
    const int tag = lines.take<int>("entity tag");
    const int type = lines.take<int>("element type");
    const long n = lines.take<long>("number of elements in block");
    if (dim == 3 && type != kGmshHex8)
      lines.fail("element type " + std::to_string(type) + " in volume " + std::to_string(tag) +
                 " is not supported: only 8-node hexahedra (type 5) can be used");
    if (dim < 3 && type == kGmshHex8) lines.fail("hexahedra in an entity of dimension " + std::to_string(dim));
    const int nodes_per = dim == 3 ? 8 : lower_element_nodes(type);
    if (nodes_per == 0)
      lines.fail("element type " + std::to_string(type) + " in entity (" + std::to_string(dim) + ", " +
                 std::to_string(tag) + ") is not supported: use points, lines, triangles or quadrangles");
    for (long k = 0; k < n; ++k) {
      lines.require_next("$Elements");
      lines.take<long>("element tag");
      if (dim == 3) {
        std::array<std::size_t, 8> hex{};
        for (auto& v : hex) v = static_cast<std::size_t>(lines.take<long>("hexahedron node tag"));
        lines.expect_end_of_line("the 8 nodes of a hexahedron");
        p.hex_nodes.push_back(hex);
        p.hex_entity.emplace_back(dim, tag);
        p.hex_line.push_back(lines.line_number());
      } else {
        for (int q = 0; q < nodes_per; ++q) {
          p.lower_nodes.push_back(static_cast<std::size_t>(lines.take<long>("node tag")));
          p.lower_line.push_back(lines.line_number());
        }
        lines.expect_end_of_line("the nodes of an element");
      }
    }
    if (dim < 3) p.lower_blocks.emplace_back(EntityKey{dim, tag}, p.lower_nodes.size());
    seen += n;
  }
  if (seen != total)
    lines.fail("$Elements header announces " + std::to_string(total) + " elements but the blocks hold " +
               std::to_string(seen));
  lines.require_next("$Elements");
  if (lines.line() != "$EndElements") lines.fail("expected $EndElements");
}

void skip_section(Lines& lines, const std::string& name) {
  const std::string end = "$End" + name.substr(1);
  while (true) {
    if (!lines.next()) lines.fail("unexpected end of file inside " + name);
    if (lines.line() == end) return;
  }
}

}  // namespace

Mesh read_gmsh(std::istream& in, const std::string& source, const GmshReadOptions& options) {
  if (!(std::isfinite(options.length_scale) && options.length_scale > 0.0))
    throw InputError(source + ": length_scale must be positive");
  Lines lines(in, source);
  Parsed p;
  bool have_format = false, have_nodes = false, have_elements = false;
  while (lines.next()) {
    const std::string header = lines.line();
    if (header.empty() || header[0] != '$') lines.fail("expected a section header such as $Nodes, found '" + header + "'");
    if (!have_format && header != "$MeshFormat") lines.fail("the file must start with $MeshFormat");
    if (header == "$MeshFormat") {
      read_format(lines);
      have_format = true;
    } else if (header == "$PhysicalNames") {
      read_physical_names(lines, p);
    } else if (header == "$Entities") {
      read_entities(lines, p);
    } else if (header == "$PartitionedEntities") {
      lines.fail("partitioned meshes are not supported; save the mesh unpartitioned");
    } else if (header == "$Nodes") {
      read_nodes(lines, p, options.length_scale);
      have_nodes = true;
    } else if (header == "$Elements") {
      read_elements(lines, p);
      have_elements = true;
    } else {
      skip_section(lines, header);
    }
  }
  if (!have_format) throw InputError(source + ": empty file (no $MeshFormat)");
  if (!have_nodes) throw InputError(source + ": no $Nodes section");
  if (!have_elements) throw InputError(source + ": no $Elements section");
  if (p.hex_nodes.empty()) throw InputError(source + ": no hexahedra (element type 5) in the file");

  // Node tags → positions in the file; then keep only nodes used by hexahedra, in file order.
  std::unordered_map<std::size_t, std::size_t> position;
  position.reserve(p.node_tags.size());
  for (std::size_t k = 0; k < p.node_tags.size(); ++k)
    if (!position.emplace(p.node_tags[k], k).second)
      throw InputError(source + ": node tag " + std::to_string(p.node_tags[k]) + " appears twice in $Nodes");
  std::vector<char> used(p.node_tags.size(), 0);
  for (std::size_t e = 0; e < p.hex_nodes.size(); ++e)
    for (std::size_t tag : p.hex_nodes[e]) {
      const auto it = position.find(tag);
      if (it == position.end())
        throw InputError(source + ":" + std::to_string(p.hex_line[e]) + ": hexahedron references node " +
                         std::to_string(tag) + " which is not in $Nodes");
      used[it->second] = 1;
    }
  Mesh mesh;
  std::vector<Index> node_index(p.node_tags.size(), -1);
  for (std::size_t k = 0; k < p.node_tags.size(); ++k)
    if (used[k]) {
      node_index[k] = mesh.node_count();
      mesh.nodes.push_back(p.node_coords[k]);
    }
  auto index_of = [&](std::size_t tag) { return node_index[position.at(tag)]; };
  mesh.elements.reserve(p.hex_nodes.size());
  for (const auto& hex : p.hex_nodes) {
    Hex8 h;
    for (std::size_t q = 0; q < 8; ++q) h[q] = index_of(hex[q]);
    mesh.elements.push_back(h);
  }
  mesh.member.assign(mesh.elements.size(), MemberTag::kNone);
  mesh.member_index.assign(mesh.elements.size(), -1);

  // Physical groups → sets.
  auto group_name = [&](int dim, int phys) {
    const auto it = p.physical_names.find({dim, phys});
    return it != p.physical_names.end() ? it->second : std::to_string(dim) + "_" + std::to_string(phys);
  };
  auto physicals_of = [&](const EntityKey& entity) -> const std::vector<int>* {
    const auto it = p.entity_physicals.find(entity);
    return it == p.entity_physicals.end() ? nullptr : &it->second;
  };
  std::map<std::string, std::set<Index>> node_sets;
  for (Index e = 0; e < mesh.element_count(); ++e) {
    const auto* phys = physicals_of(p.hex_entity[static_cast<std::size_t>(e)]);
    if (phys == nullptr) continue;
    for (int g : *phys) {
      const std::string name = group_name(3, g);
      mesh.element_sets[name].push_back(e);
      node_sets[name].insert(mesh.elements[static_cast<std::size_t>(e)].begin(),
                             mesh.elements[static_cast<std::size_t>(e)].end());
    }
  }
  std::size_t begin = 0;
  for (const auto& [entity, end] : p.lower_blocks) {
    const auto* phys = physicals_of(entity);
    if (phys != nullptr) {
      for (int g : *phys) {
        const std::string name = group_name(entity.first, g);
        auto& set = node_sets[name];
        for (std::size_t k = begin; k < end; ++k) {
          const auto it = position.find(p.lower_nodes[k]);
          if (it == position.end())
            throw InputError(source + ":" + std::to_string(p.lower_line[k]) + ": physical group '" + name +
                             "' references node " + std::to_string(p.lower_nodes[k]) + " which is not in $Nodes");
          if (node_index[it->second] < 0)
            throw InputError(source + ":" + std::to_string(p.lower_line[k]) + ": physical group '" + name + "' holds node " +
                             std::to_string(p.lower_nodes[k]) + " which belongs to no hexahedron");
          set.insert(node_index[it->second]);
        }
      }
    }
    begin = end;
  }
  for (auto& [name, set] : node_sets) mesh.node_sets[name] = std::vector<Index>(set.begin(), set.end());

  try {
    mesh.validate();
  } catch (const InputError& err) {
    // Error path only: find the first bad hexahedron to name its line.
    for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
      Mesh one;
      Hex8 local{};
      for (std::size_t q = 0; q < 8; ++q) {
        one.nodes.push_back(mesh.nodes[static_cast<std::size_t>(mesh.elements[e][q])]);
        local[q] = static_cast<Index>(q);
      }
      one.elements.push_back(local);
      try {
        one.validate();
      } catch (const InputError&) {
        throw InputError(source + ":" + std::to_string(p.hex_line[e]) +
                         ": hexahedron is inverted or degenerate (non-positive corner Jacobian); check its node order");
      }
    }
    throw InputError(source + ": " + err.what());
  }
  return mesh;
}

Mesh read_gmsh_file(const std::string& path, const GmshReadOptions& options) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the Gmsh file");
  return read_gmsh(in, path, options);
}

}  // namespace fedem::fe
