#include "fedem/fe/gmsh_reader.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fedem/core/error.hpp"

namespace fedem::fe {
namespace {

// A 2 × 1 × 1 block of two unit hexahedra. Node tag t = 1 + i + 3 j + 6 k at (i, j, k); node 99 is
// a stray point no hexahedron uses. Physical groups: volume "grid", surfaces "clamp" (x = 0) and
// "far end" (x = 2). Line numbers are given on the right for the error tests.
const char* const kBlock =
    "$MeshFormat\n"                     // 1
    "4.1 0 8\n"                         // 2
    "$EndMeshFormat\n"                  // 3
    "$PhysicalNames\n"                  // 4
    "3\n"                               // 5
    "2 2 \"clamp\"\n"                   // 6
    "2 3 \"far end\"\n"                 // 7
    "3 1 \"grid\"\n"                    // 8
    "$EndPhysicalNames\n"               // 9
    "$Entities\n"                       // 10
    "0 0 2 1\n"                         // 11
    "1 0 0 0 0 1 1 1 2 0\n"             // 12
    "2 2 0 0 2 1 1 1 3 0\n"             // 13
    "1 0 0 0 2 1 1 1 1 2 1 2\n"         // 14
    "$EndEntities\n"                    // 15
    "$Nodes\n"                          // 16
    "2 13 1 99\n"                       // 17
    "3 1 0 12\n"                        // 18
    "1\n2\n3\n4\n5\n6\n7\n8\n9\n10\n11\n12\n"  // 19-30
    "0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 0\n"  // 31-36
    "0 0 1\n1 0 1\n2 0 1\n0 1 1\n1 1 1\n2 1 1\n"  // 37-42
    "0 1 0 1\n"                         // 43
    "99\n"                              // 44
    "5 5 5\n"                           // 45
    "$EndNodes\n"                       // 46
    "$Elements\n"                       // 47
    "3 4 1 4\n"                         // 48
    "2 1 3 1\n"                         // 49
    "1 1 4 10 7\n"                      // 50
    "2 2 3 1\n"                         // 51
    "2 3 6 12 9\n"                      // 52
    "3 1 5 2\n"                         // 53
    "3 1 2 5 4 7 8 11 10\n"             // 54
    "4 2 3 6 5 8 9 12 11\n"             // 55
    "$EndElements\n";                   // 56

Mesh read_text(const std::string& text, const GmshReadOptions& options = {}) {
  std::istringstream in(text);
  return read_gmsh(in, "block.msh", options);
}

/// Replaces the first occurrence of `from` (which must exist) by `to`.
std::string edit(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// Expects an InputError whose message contains every fragment.
void expect_input_error(const std::string& text, std::initializer_list<const char*> fragments) {
  try {
    (void)read_text(text);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& err) {
    const std::string msg = err.what();
    for (const char* f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
  }
}

TEST(GmshReader, ReadsTwoHexBlockWithPhysicalGroups) {
  const Mesh m = read_text(kBlock);
  ASSERT_EQ(m.node_count(), 12);  // the stray node 99 is dropped
  ASSERT_EQ(m.element_count(), 2);
  // Nodes keep file order, so mesh node n is Gmsh tag n + 1.
  EXPECT_EQ(m.nodes[4], Vec3(1, 1, 0));
  EXPECT_EQ(m.nodes[11], Vec3(2, 1, 1));
  EXPECT_EQ(m.elements[0], (Hex8{0, 1, 4, 3, 6, 7, 10, 9}));
  EXPECT_EQ(m.elements[1], (Hex8{1, 2, 5, 4, 7, 8, 11, 10}));
  EXPECT_EQ(m.element_sets.at("grid"), (std::vector<Index>{0, 1}));
  EXPECT_EQ(m.node_sets.at("grid").size(), 12u);
  EXPECT_EQ(m.node_sets.at("clamp"), (std::vector<Index>{0, 3, 6, 9}));
  EXPECT_EQ(m.node_sets.at("far end"), (std::vector<Index>{2, 5, 8, 11}));
  EXPECT_EQ(m.element_sets.count("clamp"), 0u);  // a surface group gives no element set
  for (MemberTag t : m.member) EXPECT_EQ(t, MemberTag::kNone);
  EXPECT_NO_THROW(m.validate());
  // Two unit cubes sharing a face: ten exterior faces, the shared one is interior.
  EXPECT_EQ(exterior_faces(m).size(), 10u);
}

TEST(GmshReader, ScalesLengthsAndSkipsUnknownSections) {
  const std::string text = std::string(kBlock) + "$NodeData\n1\n\"u\"\n$EndNodeData\n";
  const Mesh m = read_text(text, GmshReadOptions{1e-3});
  EXPECT_EQ(m.nodes[11], Vec3(2e-3, 1e-3, 1e-3));
}

TEST(GmshReader, SkipsParametricCoordinates) {
  // The stray node in a parametric surface block: "x y z u v".
  const Mesh m = read_text(edit(kBlock, "0 1 0 1\n99\n5 5 5\n", "2 1 1 1\n99\n5 5 5 0.25 0.5\n"));
  EXPECT_EQ(m.node_count(), 12);
}

TEST(GmshReader, UnnamedGroupIsNamedByDimensionAndTag) {
  const Mesh m = read_text(edit(kBlock, "3 1 \"grid\"\n", "3 7 \"other\"\n"));
  EXPECT_EQ(m.element_sets.at("3_1"), (std::vector<Index>{0, 1}));
}

TEST(GmshReader, ReadsAFileFromDisk) {
  const auto path = std::filesystem::temp_directory_path() / "fedem_gmsh_reader_test_block.msh";
  {
    std::ofstream out(path);
    out << kBlock;
  }
  EXPECT_EQ(read_gmsh_file(path.string()).element_count(), 2);
  std::filesystem::remove(path);
  EXPECT_THROW((void)read_gmsh_file(path.string()), InputError);
}

TEST(GmshReader, RefusesBinaryAndOtherVersions) {
  expect_input_error(edit(kBlock, "4.1 0 8", "4.1 1 8"), {"block.msh:2:", "binary"});
  expect_input_error(edit(kBlock, "4.1 0 8", "2.2 0 8"), {"block.msh:2:", "version 2.2"});
  expect_input_error(edit(kBlock, "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n", ""), {"block.msh:1:", "$MeshFormat"});
}

TEST(GmshReader, RefusesNonHexElementsInAVolume) {
  // A 4-node tetrahedron (type 4) block in volume 1.
  expect_input_error(edit(kBlock, "3 1 5 2\n3 1 2 5 4 7 8 11 10\n4 2 3 6 5 8 9 12 11\n", "3 1 4 1\n3 1 2 4 7\n"),
                     {"block.msh:53:", "element type 4", "hexahedra"});
  // A 6-node triangle (type 9) in a surface.
  expect_input_error(edit(kBlock, "2 1 3 1\n1 1 4 10 7\n", "2 1 9 1\n1 1 4 10 7 2 5\n"),
                     {"block.msh:49:", "element type 9"});
}

TEST(GmshReader, NamesMissingAndStrayNodes) {
  expect_input_error(edit(kBlock, "4 2 3 6 5 8 9 12 11", "4 2 3 6 5 8 9 12 13"),
                     {"block.msh:55:", "node 13", "not in $Nodes"});
  expect_input_error(edit(kBlock, "\n2 3 6 12 9\n", "\n2 3 6 12 99\n"), {"block.msh:52:", "far end", "no hexahedron"});
  expect_input_error(edit(kBlock, "\n12\n0 0 0", "\n1\n0 0 0"), {"node tag 1 appears twice"});
}

TEST(GmshReader, NamesMalformedAndTruncatedInput) {
  expect_input_error(edit(kBlock, "1 1 0\n2 1 0", "1 1 0\n2 1x 0"), {"block.msh:36:", "node y", "1x"});
  expect_input_error(edit(kBlock, "2 13 1 99", "2 14 1 99"), {"block.msh:45:", "announces 14 nodes"});
  expect_input_error(edit(kBlock, "3 1 2 5 4 7 8 11 10", "3 1 2 5 4 7 8 11"), {"block.msh:54:", "missing"});
  const std::string text(kBlock);
  expect_input_error(text.substr(0, text.find("$EndNodes")), {"block.msh:45:", "end of file inside $Nodes"});
  expect_input_error(edit(kBlock, "$Elements\n3 4 1 4\n", "$Elementz\n3 4 1 4\n"), {"end of file inside $Elementz"});
}

TEST(GmshReader, NamesAnInvertedHexahedron) {
  // Bottom and top faces swapped: the element is turned inside out.
  expect_input_error(edit(kBlock, "4 2 3 6 5 8 9 12 11", "4 8 9 12 11 2 3 6 5"), {"block.msh:55:", "inverted"});
}

}  // namespace
}  // namespace fedem::fe
