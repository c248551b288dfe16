// `--set` overrides: each kind of path sets what it names and nothing else, and every bad
// override is refused with the path, the failing part and what is allowed there.
#include "granular/sim/study_override.h"

#include <string>
#include <utility>
#include <vector>

#include "google/protobuf/util/message_differencer.h"
#include "granular/sim/study_config.h"
#include "gtest/gtest.h"

namespace granular {
namespace {

constexpr char kStudy[] = R"pb(
  name: "override_fixture"
  seed: 1
  dimension: 3
  contact {
    hooke { normal_stiffness_in_mean_weight_per_diameter: 20000 }
    default_pair { sliding_friction: 0.4 rolling_friction: 0.03 restitution: 0.82 }
  }
  walls { name: "mantle" material: "wall_glass" }
  walls { name: "front" material: "front_glass" }
  stages { name: "fill" duration_s: 0.5 }
  stages { name: "spin_up" duration_s: 10 remove_walls: "a" remove_walls: "b" }
  output { path: "run.h5" }
  analysis_parameters { key: "drum_radius_m" value: 0.05 }
)pb";

proto::Study Fixture() {
  auto study = ParseStudy(kStudy, "fixture");
  EXPECT_TRUE(study.ok()) << study.status();
  return *study;
}

proto::Study Overridden(const std::vector<std::string>& assignments) {
  proto::Study study = Fixture();
  const absl::Status status = ApplyOverrides(assignments, study);
  EXPECT_TRUE(status.ok()) << status;
  return study;
}

// The one field named changes; comparing the rest to the fixture shows nothing else moved.
TEST(StudyOverrideTest, ScalarsInNestedMessages) {
  proto::Study study = Overridden({"contact.default_pair.sliding_friction=0.25", "seed=7",
                                   "output.path=seed7.h5", "name=\"quoted name\""});
  EXPECT_DOUBLE_EQ(study.contact().default_pair().sliding_friction(), 0.25);
  EXPECT_EQ(study.seed(), 7u);
  EXPECT_EQ(study.output().path(), "seed7.h5");
  EXPECT_EQ(study.name(), "quoted name");
  proto::Study expected = Fixture();
  expected.mutable_contact()->mutable_default_pair()->set_sliding_friction(0.25);
  expected.set_seed(7);
  expected.mutable_output()->set_path("seed7.h5");
  expected.set_name("quoted name");
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(study, expected));
}

TEST(StudyOverrideTest, UnsetMessagesAndEnumsAreCreatedAndSetByName) {
  proto::Study study = Overridden(
      {"integrator.scheme=CENTERED_DAMPED", "guards.max_overlap_fraction_of_radius=0.2"});
  EXPECT_EQ(study.integrator().scheme(), proto::Integrator::CENTERED_DAMPED);
  EXPECT_DOUBLE_EQ(study.guards().max_overlap_fraction_of_radius(), 0.2);
}

TEST(StudyOverrideTest, RepeatedMessagesByIndexAndByName) {
  proto::Study study = Overridden({"walls[1].material=steel", "stages[spin_up].duration_s=40"});
  EXPECT_EQ(study.walls(0).material(), "wall_glass");
  EXPECT_EQ(study.walls(1).material(), "steel");
  EXPECT_DOUBLE_EQ(study.stages(0).duration_s(), 0.5);
  EXPECT_DOUBLE_EQ(study.stages(1).duration_s(), 40.0);
}

TEST(StudyOverrideTest, MapKeysAreSetOrAdded) {
  proto::Study study =
      Overridden({"analysis_parameters[drum_radius_m]=0.1", "analysis_parameters[new_key]=3"});
  ASSERT_EQ(study.analysis_parameters().size(), 2u);
  EXPECT_DOUBLE_EQ(study.analysis_parameters().at("drum_radius_m"), 0.1);
  EXPECT_DOUBLE_EQ(study.analysis_parameters().at("new_key"), 3.0);
}

TEST(StudyOverrideTest, RepeatedScalarIsReplacedByTheOneValue) {
  proto::Study study = Overridden({"stages[spin_up].remove_walls=front"});
  ASSERT_EQ(study.stages(1).remove_walls_size(), 1);
  EXPECT_EQ(study.stages(1).remove_walls(0), "front");
}

TEST(StudyOverrideTest, LaterOverrideWins) {
  proto::Study study = Overridden({"seed=2", "seed=3"});
  EXPECT_EQ(study.seed(), 3u);
}

void ExpectRefused(const std::string& assignment, const std::vector<std::string>& named) {
  proto::Study study = Fixture();
  const absl::Status status = ApplyOverride(assignment, study);
  ASSERT_FALSE(status.ok()) << "accepted " << assignment;
  for (const std::string& text : named) {
    EXPECT_NE(status.message().find(text), std::string::npos)
        << "'" << text << "' missing from: " << status.message();
  }
  // A refused override leaves no trace, not even the sub-messages its path walked through.
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(study, Fixture()))
      << assignment << " changed the study";
}

TEST(StudyOverrideTest, BadOverridesAreRefusedWithWhatIsAllowed) {
  ExpectRefused("seed", {"path=value"});
  ExpectRefused("=3", {"path=value"});
  ExpectRefused("contact.default_pair.slidng_friction=0.3",
                {"slidng_friction", "contact.default_pair", "sliding_friction, rolling_friction"});
  ExpectRefused("seeed=3", {"Study has no field 'seeed'", "seed"});
  ExpectRefused("walls[2].material=x", {"index 2 is outside [0, 2)"});
  ExpectRefused("walls[123456789012345678901234].material=x",
                {"index 123456789012345678901234 is outside [0, 2)"});
  ExpectRefused("walls[rear].material=x", {"no element of walls is named 'rear'", "'mantle'",
                                            "'front'"});
  ExpectRefused("walls.material=x", {"walls is repeated", "walls[<index>]", "walls[<name>]"});
  ExpectRefused("output[0].path=x", {"output is not a repeated message"});
  ExpectRefused("contact.default_pair=0.3", {"is a message", "sliding_friction"});
  ExpectRefused("seed.value=3", {"seed is a uint64, not a message"});
  ExpectRefused("analysis_parameters=3", {"is a map", "analysis_parameters[<key>]"});
  ExpectRefused("contact..hooke=1", {"empty field name"});
  ExpectRefused("walls[0.material=x", {"closing ']'"});
}

TEST(StudyOverrideTest, BadValuesAreRefusedWithTheFieldType) {
  ExpectRefused("guards.max_overlap_fraction_of_radius=abc",
                {"guards.max_overlap_fraction_of_radius", "'abc' is not a valid double"});
  ExpectRefused("integrator.scheme=LEAPFROG", {"'LEAPFROG'", "enum of Scheme"});
  ExpectRefused("seed=-1", {"'-1' is not a valid uint64"});
  ExpectRefused("analysis_parameters[drum_radius_m]=wide", {"'wide' is not a valid double"});
}

// A --set list splits at its commas; an escaped comma stays in its value, so a string field may
// be given one, and the list written back from the parts reads the same parts again.
TEST(StudyOverrideTest, ListSplitsAtUnescapedCommas) {
  using List = std::vector<std::string>;
  auto split = [](absl::string_view list) {
    const auto parts = SplitOverrideList(list);
    EXPECT_TRUE(parts.ok()) << parts.status();
    return parts.ok() ? *parts : List{};
  };
  EXPECT_EQ(split(""), List{});
  EXPECT_EQ(split("seed=2"), List{"seed=2"});
  EXPECT_EQ(split("seed=2,walls[mantle].material=a"), (List{"seed=2", "walls[mantle].material=a"}));
  EXPECT_EQ(split(R"(output.path=a\,b.h5,seed=2)"), (List{"output.path=a,b.h5", "seed=2"}));
  EXPECT_EQ(split(R"(output.path=a\\,seed=2)"), (List{R"(output.path=a\)", "seed=2"}));
  EXPECT_EQ(split(R"(output.path=a\nb)"), List{R"(output.path=a\nb)"});
  for (const List& parts : {List{"seed=2"}, List{"output.path=a,b", R"(x=\)", R"(y=\,\\z)"},
                            List{R"(name=a\nb)", "seed=3"}}) {
    EXPECT_EQ(split(JoinOverrideList(parts)), parts) << JoinOverrideList(parts);
  }
  EXPECT_EQ(JoinOverrideList({"seed=2", "stages[2].duration_s=16"}),
            "seed=2,stages[2].duration_s=16");
  // The value reaches the field with its comma.
  proto::Study study = Fixture();
  ASSERT_TRUE(ApplyOverrides(split(R"(output.path=runs/a\,b.h5)"), study).ok());
  EXPECT_EQ(study.output().path(), "runs/a,b.h5");
}

TEST(StudyOverrideTest, ListSlipsAreRefusedWithTheirPosition) {
  for (const auto& [list, named] : std::vector<std::pair<std::string, std::string>>{
           {"seed=2,,stages[0].duration_s=1", "empty assignment before position 7"},
           {"seed=2,", "empty assignment before position 7"},
           {",seed=2", "empty assignment before position 0"},
           {R"(seed=2\)", "lone backslash"}}) {
    const auto parts = SplitOverrideList(list);
    ASSERT_FALSE(parts.ok()) << "accepted " << list;
    EXPECT_NE(parts.status().message().find(named), std::string::npos) << parts.status();
    EXPECT_NE(parts.status().message().find(list), std::string::npos) << parts.status();
  }
}

}  // namespace
}  // namespace granular
