#include "granular/sim/study_materials.h"

#include "google/protobuf/text_format.h"
#include "gtest/gtest.h"

namespace granular {
namespace {

proto::Study Parse(const char* text) {
  proto::Study study;
  EXPECT_TRUE(google::protobuf::TextFormat::ParseFromString(text, &study));
  return study;
}

constexpr char kDrum[] = R"pb(
  materials { name: "glass" }
  materials { name: "wall_glass" }
  materials { name: "front_glass" }
  contact {
    default_pair { sliding_friction: 0.4 restitution: 0.82 }
    pairs { first: "wall_glass" second: "glass" coefficients { sliding_friction: 0.8 } }
  }
  particles { material: "glass" lattice {} }
  particles { material: "wall_glass" glued_layer { wall: "mantle" } }
  particles { material: "wall_glass" glued_layer { wall: "rear" } }
)pb";

TEST(StudyMaterialsTest, SourcesSplitIntoFreeAndGluedMaterials) {
  const proto::Study study = Parse(kDrum);
  EXPECT_EQ(FreeParticleMaterials(study), std::vector<std::string>{"glass"});
  EXPECT_EQ(GluedParticleMaterials(study), std::vector<std::string>{"wall_glass"});
}

TEST(StudyMaterialsTest, APairIsFoundInEitherOrderElseTheDefault) {
  const proto::Study study = Parse(kDrum);
  EXPECT_EQ(MaterialPairCoefficients(study, "glass", "wall_glass").sliding_friction(), 0.8);
  EXPECT_EQ(MaterialPairCoefficients(study, "wall_glass", "glass").sliding_friction(), 0.8);
  EXPECT_EQ(MaterialPairCoefficients(study, "glass", "front_glass").sliding_friction(), 0.4);
  EXPECT_EQ(MaterialPairCoefficients(study, "glass", "glass").restitution(), 0.82);
}

TEST(StudyMaterialsTest, EditingAnUnlistedPairChangesThatPairAlone) {
  proto::Study study = Parse(kDrum);
  MutableMaterialPairCoefficients(&study, "front_glass", "glass")->set_sliding_friction(0.1);
  EXPECT_EQ(MaterialPairCoefficients(study, "glass", "front_glass").sliding_friction(), 0.1);
  EXPECT_EQ(MaterialPairCoefficients(study, "glass", "front_glass").restitution(), 0.82);
  EXPECT_EQ(MaterialPairCoefficients(study, "glass", "glass").sliding_friction(), 0.4);
  // A listed pair is edited in place, not listed twice.
  MutableMaterialPairCoefficients(&study, "glass", "wall_glass")->set_sliding_friction(0.6);
  EXPECT_EQ(study.contact().pairs_size(), 2);
  EXPECT_EQ(MaterialPairCoefficients(study, "wall_glass", "glass").sliding_friction(), 0.6);
}

}  // namespace
}  // namespace granular
