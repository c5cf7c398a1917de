// The XDMF companion's text: the particle and mesh grids of every snapshot, and the element
// stress as six named scalar cell attributes (no Tensor6, whose column order readers disagree on).
#include "fedem/io/xdmf_writer.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <string>

namespace fedem::io {
namespace {

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

TEST(XdmfWriter, MeshStressIsSixNamedScalarCellAttributes) {
  const std::string xml = xdmf_text("run.h5", {{"/snapshots/stage_000", "consolidate", 0.5, 10, 12, 3},
                                               {"/snapshots/stage_001", "pull", 1.0, 10, 12, 3}});
  EXPECT_EQ(count(xml, "Tensor6"), 0);
  const char* names[] = {"stress_xx", "stress_yy", "stress_zz", "stress_yz", "stress_xz", "stress_xy"};
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_STREQ(kStressComponentNames[k], names[k]);
    for (const char* stage : {"stage_000", "stage_001"}) {
      // One attribute per component and snapshot, one value per element, from its own dataset.
      const std::regex attribute(std::string("<Attribute Name=\"") + names[k] +
                                 "\" AttributeType=\"Scalar\" Center=\"Cell\">\\s*<DataItem Dimensions=\"3\" "
                                 "NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">run.h5:/snapshots/" +
                                 stage + "/mesh/" + names[k] + "</DataItem>");
      EXPECT_TRUE(std::regex_search(xml, attribute)) << names[k] << " in " << stage;
    }
  }
  EXPECT_EQ(count(xml, "Center=\"Cell\""), 2 * 6);
  EXPECT_EQ(count(xml, "TopologyType=\"Hexahedron\" NumberOfElements=\"3\""), 2);
  EXPECT_EQ(count(xml, "TopologyType=\"Polyvertex\" NumberOfElements=\"10\" NodesPerElement=\"1\""), 2);
  EXPECT_EQ(count(xml, "Format=\"HDF\">run.h5:/snapshots/stage_001/particles/vertex</DataItem>"), 1);
  EXPECT_EQ(count(xml, "<Time Value="), 2);
}

}  // namespace
}  // namespace fedem::io
