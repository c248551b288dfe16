#include "granular/io/xdmf_sidecar.h"

#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace granular {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

TEST(XdmfPathForRunFileTest, ReplacesH5Suffix) {
  EXPECT_EQ(XdmfPathForRunFile("out/run.h5"), "out/run.xdmf");
  EXPECT_EQ(XdmfPathForRunFile("run"), "run.xdmf");
  EXPECT_EQ(XdmfPathForRunFile("run.hdf5"), "run.hdf5.xdmf");
}

TEST(RunFileStemTest, StripsH5SuffixOnly) {
  EXPECT_EQ(RunFileStem("out/run.h5"), "out/run");
  EXPECT_EQ(RunFileStem("x.h5"), "x");
  EXPECT_FALSE(RunFileStem("run").has_value());
  EXPECT_FALSE(RunFileStem("run.hdf5").has_value());
  EXPECT_FALSE(RunFileStem("run.h5.csv").has_value());
  EXPECT_FALSE(RunFileStem(".h5").has_value());
}

TEST(XdmfForParticleFramesTest, TemporalCollectionOfPointClouds) {
  const std::string xml = XdmfForParticleFrames("run.h5", {{0, 0.1, 4}, {1, 0.2, 0}, {2, 0.25, 5}});
  EXPECT_THAT(xml, HasSubstr("CollectionType=\"Temporal\""));
  // The shortest text that reads back as the same double.
  EXPECT_THAT(xml, HasSubstr("<Time Value=\"0.1\"/>"));
  EXPECT_THAT(xml, HasSubstr("<Time Value=\"0.25\"/>"));
  EXPECT_THAT(xml, HasSubstr("TopologyType=\"Polyvertex\" NumberOfElements=\"5\""));
  EXPECT_THAT(xml, HasSubstr("Dimensions=\"4 3\" NumberType=\"Float\" Precision=\"8\" "
                             "Format=\"HDF\">run.h5:/frames/0000000/particles/positions<"));
  EXPECT_THAT(xml, HasSubstr("<Attribute Name=\"radius\" AttributeType=\"Scalar\""));
  EXPECT_THAT(xml, HasSubstr(">run.h5:/frames/0000002/particles/radii<"));
  EXPECT_THAT(xml, HasSubstr("<Attribute Name=\"velocity\" AttributeType=\"Vector\""));
  EXPECT_THAT(xml, HasSubstr(">run.h5:/frames/0000002/particles/velocities<"));
  // The frame without particles is left out.
  EXPECT_THAT(xml, Not(HasSubstr("/frames/0000001/")));
}

TEST(XdmfForParticleFramesTest, TimesReadBackExactly) {
  const std::string xml = XdmfForParticleFrames("run.h5", {{0, 1.0 / 3.0, 1}, {1, 7e-6, 1}});
  EXPECT_THAT(xml, HasSubstr("<Time Value=\"0.3333333333333333\"/>"));
  EXPECT_THAT(xml, HasSubstr("<Time Value=\"7e-06\"/>"));
  EXPECT_EQ(std::stod("0.3333333333333333"), 1.0 / 3.0);
}

TEST(XdmfForParticleFramesTest, EscapesFileName) {
  const std::string xml = XdmfForParticleFrames("a&b<c>.h5", {{0, 0.0, 1}});
  EXPECT_THAT(xml, HasSubstr(">a&amp;b&lt;c&gt;.h5:/frames/0000000/particles/positions<"));
}

TEST(XdmfForParticleFramesTest, NoFramesIsAnEmptyCollection) {
  const std::string xml = XdmfForParticleFrames("run.h5", {});
  EXPECT_THAT(xml, HasSubstr("CollectionType=\"Temporal\">\n    </Grid>"));
}

}  // namespace
}  // namespace granular
