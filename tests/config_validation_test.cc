// Every invalid config is refused before anything runs, with the field path, the value and the
// allowed range in the message.
#include <string>

#include "granular/sim/build_system.h"
#include "granular/sim/study_config.h"
#include "gtest/gtest.h"

namespace granular {
namespace {

constexpr char kFixture[] = "tests/configs/tiny_collapse.pbtxt";

proto::Study Valid() {
  auto study = LoadStudy(kFixture);
  EXPECT_TRUE(study.ok()) << study.status();
  return *study;
}

void ExpectRejected(const proto::Study& study, const std::string& field, const std::string& value) {
  absl::Status status = ValidateStudy(study);
  if (status.ok()) status = BuildSystem(study, "tests/configs").status();
  ASSERT_FALSE(status.ok()) << "accepted a config with bad " << field;
  EXPECT_NE(status.message().find(field), std::string::npos) << status.message();
  EXPECT_NE(status.message().find(value), std::string::npos) << status.message();
}

TEST(ConfigValidationTest, FixtureIsValid) {
  EXPECT_TRUE(ValidateStudy(Valid()).ok());
}

TEST(ConfigValidationTest, UnknownFieldNamesLineAndField) {
  const auto study = ParseStudy("name: \"x\"\nseed: 1\nstiffnes: 3\n", "inline.pbtxt");
  ASSERT_FALSE(study.ok());
  EXPECT_NE(study.status().message().find("line 3"), std::string::npos) << study.status();
  EXPECT_NE(study.status().message().find("stiffnes"), std::string::npos) << study.status();
}

TEST(ConfigValidationTest, MissingSeed) {
  proto::Study study = Valid();
  study.clear_seed();
  ExpectRejected(study, "seed", "not set");
}

TEST(ConfigValidationTest, NegativeStiffness) {
  proto::Study study = Valid();
  study.mutable_contact()->mutable_hooke()->set_normal_stiffness_n_per_m(-3185.0);
  ExpectRejected(study, "contact.hooke.normal_stiffness_n_per_m", "-3185");
}

TEST(ConfigValidationTest, NegativeFriction) {
  proto::Study study = Valid();
  study.mutable_contact()->mutable_default_pair()->set_sliding_friction(-0.1);
  ExpectRejected(study, "contact.default_pair.sliding_friction", "-0.1");
}

TEST(ConfigValidationTest, ZeroDensity) {
  proto::Study study = Valid();
  study.mutable_materials(0)->set_density_kg_per_m3(0.0);
  ExpectRejected(study, "materials[0].density_kg_per_m3", "got 0");
}

TEST(ConfigValidationTest, RestitutionOutOfRange) {
  proto::Study study = Valid();
  study.mutable_contact()->mutable_default_pair()->set_restitution(1.5);
  ExpectRejected(study, "contact.default_pair.restitution", "1.5");
}

// k_n = 3185 N/m and the lightest bead (d = 1 mm) give t_c ~ 3.8e-5 s: 1e-5 s exceeds t_c/5.
TEST(ConfigValidationTest, TimeStepAboveStabilityBound) {
  proto::Study study = Valid();
  study.mutable_integrator()->set_time_step_s(1e-5);
  ExpectRejected(study, "integrator.time_step_s", "t_c/5");
}

TEST(ConfigValidationTest, TimeStepFractionAboveBound) {
  proto::Study study = Valid();
  study.mutable_integrator()->set_time_step_fraction_of_collision_time(0.5);
  ExpectRejected(study, "integrator.time_step_fraction_of_collision_time", "0.5");
}

TEST(ConfigValidationTest, UnknownMaterialReference) {
  proto::Study study = Valid();
  study.mutable_walls(0)->set_material("steel");
  ExpectRejected(study, "walls[0].material", "steel");
}

TEST(ConfigValidationTest, EmptyDomain) {
  proto::Study study = Valid();
  study.mutable_domain()->mutable_max_m()->set_x(-1.0);
  ExpectRejected(study, "domain.max_m.x", "-1");
}

}  // namespace
}  // namespace granular
