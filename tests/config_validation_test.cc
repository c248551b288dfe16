// Every invalid config is refused before anything runs, with the field path, the value and the
// allowed range in the message.
#include <string>
#include <utility>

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

// Random sequential deposition cannot reach more (it placed 5,137 of 6,036 beads at 0.6).
TEST(ConfigValidationTest, GluedCoverageBeyondWhatDepositionReaches) {
  proto::Study study = Valid();
  int glued = -1;
  for (int s = 0; s < study.particles_size(); ++s) {
    if (study.particles(s).has_glued_layer()) glued = s;
  }
  ASSERT_GE(glued, 0) << "the fixture has a glued layer";
  study.mutable_particles(glued)->mutable_glued_layer()->set_coverage(0.6);
  ExpectRejected(study, "glued_layer.coverage", "in (0, 0.5]");
  study.mutable_particles(glued)->mutable_glued_layer()->set_coverage(0.5);
  EXPECT_TRUE(ValidateStudy(study).ok()) << ValidateStudy(study);
}

TEST(ConfigValidationTest, RestitutionOutOfRange) {
  proto::Study study = Valid();
  study.mutable_contact()->mutable_default_pair()->set_restitution(1.5);
  ExpectRejected(study, "contact.default_pair.restitution", "1.5");
}

// k_n = 3185 N/m and the lightest bead (d = 1 mm) give t_c ~ 3.8e-5 s: 1e-5 s exceeds t_c/5.
// The fixture's collapse stage (0.02 s) with a steady stop about the x axis; the fixture
// samples every 0.002 s.
proto::Study WithSteadyStop() {
  proto::Study study = Valid();
  proto::SteadyStop* steady = study.mutable_stages(1)->mutable_until_steady();
  steady->set_window_s(0.01);
  steady->set_max_tilt_change_deg(1.0);
  steady->set_max_kinetic_energy_relative_change(0.2);
  steady->mutable_axis()->set_x(1.0);
  return study;
}

TEST(ConfigValidationTest, SteadyStopFixtureIsValid) {
  EXPECT_TRUE(ValidateStudy(WithSteadyStop()).ok()) << ValidateStudy(WithSteadyStop());
}

TEST(ConfigValidationTest, SteadyStopWindowNeedsTwoSamplesPerHalfAndFitsTheStage) {
  proto::Study study = WithSteadyStop();
  study.mutable_stages(1)->mutable_until_steady()->set_window_s(0.006);
  ExpectRejected(study, "stages[1].until_steady.window_s", "0.006");
  study.mutable_stages(1)->mutable_until_steady()->set_window_s(0.03);
  ExpectRejected(study, "stages[1].until_steady.window_s", "[0.008, 0.02]");
  study = WithSteadyStop();
  study.mutable_output()->set_time_series_interval_s(0.0);
  ExpectRejected(study, "output.time_series_interval_s", "stages[1].until_steady");
}

TEST(ConfigValidationTest, SteadyStopTolerancesAndAxis) {
  proto::Study study = WithSteadyStop();
  study.mutable_stages(1)->mutable_until_steady()->set_max_tilt_change_deg(0.0);
  ExpectRejected(study, "stages[1].until_steady.max_tilt_change_deg", "got 0");
  study = WithSteadyStop();
  study.mutable_stages(1)->mutable_until_steady()->set_max_kinetic_energy_relative_change(-0.1);
  ExpectRejected(study, "stages[1].until_steady.max_kinetic_energy_relative_change", "-0.1");
  study = WithSteadyStop();
  study.mutable_stages(1)->mutable_until_steady()->clear_axis();
  ExpectRejected(study, "stages[1].until_steady.axis", "non-zero");
  study = WithSteadyStop();
  study.mutable_stages(1)->mutable_until_steady()->mutable_axis()->set_x(0.0);
  study.mutable_stages(1)->mutable_until_steady()->mutable_axis()->set_z(2.0);  // along gravity
  ExpectRejected(study, "gravity_m_per_s2", "not parallel");
}

TEST(ConfigValidationTest, FramesStartStageMustNameAStage) {
  proto::Study study = Valid();
  study.mutable_output()->set_frames_start_stage("collapse");
  EXPECT_TRUE(ValidateStudy(study).ok());
  study.mutable_output()->set_frames_start_stage("sampling");
  ExpectRejected(study, "output.frames_start_stage", "'sampling'");
}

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

TEST(ConfigValidationTest, MaterialPairListedTwice) {
  proto::Study study = Valid();
  proto::MaterialPair* pair = study.mutable_contact()->add_pairs();
  pair->set_first("glass");
  pair->set_second("plate");
  *pair->mutable_coefficients() = study.contact().default_pair();
  ASSERT_TRUE(ValidateStudy(study).ok()) << ValidateStudy(study);
  // The same pair in the other order, and again in the same order: both are the first pair again.
  for (const auto& [first, second] : {std::pair{"plate", "glass"}, std::pair{"glass", "plate"}}) {
    proto::Study twice = study;
    proto::MaterialPair* again = twice.mutable_contact()->add_pairs();
    again->set_first(first);
    again->set_second(second);
    *again->mutable_coefficients() = study.contact().default_pair();
    again->mutable_coefficients()->set_sliding_friction(0.8);
    const int index = twice.contact().pairs_size() - 1;
    ExpectRejected(twice, "contact.pairs[" + std::to_string(index) + "]",
                   "already contact.pairs[" + std::to_string(index - 1) + "]");
  }
}

TEST(ConfigValidationTest, EmptyDomain) {
  proto::Study study = Valid();
  study.mutable_domain()->mutable_max_m()->set_x(-1.0);
  ExpectRejected(study, "domain.max_m.x", "-1");
}

}  // namespace
}  // namespace granular

namespace granular {
namespace {

// Level-set shapes (proto/shapes.proto): the fixture's free beads replaced by LS superellipsoids.
proto::Study WithShapes() {
  proto::Study study = Valid();
  proto::Shape* shape = study.add_shapes();
  shape->set_name("grain");
  shape->mutable_superellipsoid()->mutable_half_extents_m()->set_x(0.55e-3);
  shape->mutable_superellipsoid()->mutable_half_extents_m()->set_y(0.45e-3);
  shape->mutable_superellipsoid()->mutable_half_extents_m()->set_z(0.4e-3);
  shape->mutable_superellipsoid()->set_epsilon_e(0.7);
  shape->mutable_superellipsoid()->set_epsilon_n(0.7);
  shape->set_grid_spacing_m(0.1e-3);
  shape->set_surface_nodes(60);
  study.mutable_particles(0)->set_shape("grain");
  study.mutable_particles(0)->mutable_lattice()->set_spacing_in_max_diameters(1.2);
  return study;
}

TEST(ConfigValidationTest, LevelSetShapesBuildAndStep) {
  const proto::Study study = WithShapes();
  ASSERT_TRUE(ValidateStudy(study).ok()) << ValidateStudy(study);
  auto built = BuildSystem(study, "tests/configs", 1);
  ASSERT_TRUE(built.ok()) << built.status();
  DemSystem& system = *built->system;
  EXPECT_TRUE(system.has_level_set_bodies());
  ASSERT_EQ(system.shapes()->size(), 1u);
  system.Initialize();
  for (int step = 0; step < 20; ++step) ASSERT_TRUE(system.Step().ok());
  const Snapshot snapshot = system.MakeSnapshot(false);
  int level_set_bodies = 0;
  for (int32_t shape_id : snapshot.particles.shape_ids) level_set_bodies += shape_id == 0;
  EXPECT_EQ(level_set_bodies, 80);  // the lattice's max_count
}

TEST(ConfigValidationTest, UnknownShape) {
  proto::Study study = WithShapes();
  study.mutable_particles(0)->set_shape("pebble");
  ExpectRejected(study, "particles[0].shape", "pebble");
}

TEST(ConfigValidationTest, TwoSidedPlateNeedsSpheres) {
  proto::Study study = WithShapes();
  proto::Wall* gate = study.add_walls();
  gate->set_name("gate");
  gate->set_material(study.walls(0).material());
  proto::PlateWall* plate = gate->mutable_plate();
  plate->mutable_normal()->set_x(1.0);
  plate->mutable_edge_direction()->set_y(1.0);
  plate->set_half_length_m(1e-3);
  plate->set_half_width_m(1e-3);
  plate->set_two_sided(true);
  ExpectRejected(study, "plate.two_sided", "particles[0].shape = 'grain'");
  plate->set_two_sided(false);
  EXPECT_TRUE(ValidateStudy(study).ok()) << ValidateStudy(study);
}

TEST(ConfigValidationTest, ShapeGridSpacing) {
  proto::Study study = WithShapes();
  study.mutable_shapes(0)->set_grid_spacing_m(-1e-4);
  ExpectRejected(study, "shapes[0].grid_spacing_m", "-0.0001");
}

TEST(ConfigValidationTest, ShapeDimension) {
  proto::Study study = WithShapes();
  study.mutable_shapes(0)->mutable_disk()->set_radius_m(1e-3);
  ExpectRejected(study, "shapes[0]", "2D shape in a 3D study");
}

TEST(ConfigValidationTest, LevelSetLatticeTooTight) {
  proto::Study study = WithShapes();
  study.mutable_particles(0)->mutable_lattice()->set_spacing_in_max_diameters(1.0);
  study.mutable_particles(0)->mutable_sizes()->set_max_diameter_m(1.0e-3);
  study.mutable_particles(0)->mutable_sizes()->set_min_diameter_m(0.9e-3);
  study.mutable_particles(0)->mutable_sizes()->set_mean_diameter_m(0.95e-3);
  ExpectRejected(study, "particles[0].lattice", "bounding radius");
}

TEST(ConfigValidationTest, AreaWeightedNeedsReferenceArea) {
  proto::Study study = WithShapes();
  study.mutable_level_set_contact()->set_rule(proto::LevelSetContact::AREA_WEIGHTED);
  ExpectRejected(study, "level_set_contact.reference_area_m2", "got 0");
}

// A box membrane (proto/boundary.proto) inside the fixture's domain, clear of its beads' box.
proto::Study WithMembrane() {
  proto::Study study = Valid();
  proto::Membrane* membrane = study.add_membranes();
  membrane->set_name("envelope");
  membrane->set_material("glass");
  proto::BoxMembrane* box = membrane->mutable_box();
  box->mutable_center_m()->set_z(0.02);
  box->mutable_inner_size_m()->set_x(6e-3);
  box->mutable_inner_size_m()->set_y(4e-3);
  box->mutable_inner_size_m()->set_z(5e-3);
  box->set_sphere_diameter_m(1e-3);
  box->set_max_spacing_in_diameters(1.2);
  membrane->set_bond_normal_stiffness_n_per_m(100.0);
  membrane->set_bond_shear_to_normal_stiffness_ratio(0.5);
  membrane->mutable_pressure()->set_end_pressure_pa(2e3);
  membrane->mutable_pressure()->set_ramp_duration_s(0.01);
  return study;
}

TEST(ConfigValidationTest, MembraneIsBuilt) {
  const proto::Study study = WithMembrane();
  ASSERT_TRUE(ValidateStudy(study).ok()) << ValidateStudy(study);
  auto plain = BuildSystem(Valid(), "tests/configs");
  auto built = BuildSystem(study, "tests/configs");
  ASSERT_TRUE(plain.ok()) << plain.status();
  ASSERT_TRUE(built.ok()) << built.status();
  // 7 mm x 5 mm x 6 mm centre box at <= 1.2 mm: 6 x 5 x 5 cells, 7 * 6 * 6 - 5 * 4 * 4 = 172
  // surface sites.
  EXPECT_EQ(built->system->particles().size() - plain->system->particles().size(), 172);
  ASSERT_EQ(built->system->membranes().size(), 1u);
  EXPECT_EQ(built->system->membranes()[0].name, "envelope");
  EXPECT_EQ(built->system->membranes()[0].member_ids.size(), 172u);
}

TEST(ConfigValidationTest, MembraneSphereDiameter) {
  proto::Study study = WithMembrane();
  study.mutable_membranes(0)->mutable_box()->set_sphere_diameter_m(-1e-3);
  ExpectRejected(study, "membranes[0].box.sphere_diameter_m", "-0.001");
}

TEST(ConfigValidationTest, MembraneSpacingBelowDiameter) {
  proto::Study study = WithMembrane();
  study.mutable_membranes(0)->mutable_box()->set_max_spacing_in_diameters(0.9);
  ExpectRejected(study, "membranes[0].box.max_spacing_in_diameters", "0.9");
}

TEST(ConfigValidationTest, MembraneNegativePressure) {
  proto::Study study = WithMembrane();
  study.mutable_membranes(0)->mutable_pressure()->set_end_pressure_pa(-5e3);
  ExpectRejected(study, "membranes[0].pressure.end_pressure_pa", "-5000");
}

TEST(ConfigValidationTest, MembraneOutsideDomain) {
  proto::Study study = WithMembrane();
  study.mutable_membranes(0)->mutable_box()->mutable_center_m()->set_x(0.006);
  ExpectRejected(study, "membranes[0].box.center_m.x", "0.006");
}

TEST(ConfigValidationTest, MembraneBondStiffness) {
  proto::Study study = WithMembrane();
  study.mutable_membranes(0)->set_bond_normal_stiffness_n_per_m(0.0);
  ExpectRejected(study, "membranes[0].bond_normal_stiffness_n_per_m", "got 0");
}

// A bond far stiffer than the contacts: the time step from the contacts' collision time is above
// the bond oscillator's t_c/5.
TEST(ConfigValidationTest, MembraneBondTooStiffForTimeStep) {
  proto::Study study = WithMembrane();
  study.mutable_membranes(0)->set_bond_normal_stiffness_n_per_m(1e7);
  ExpectRejected(study, "membranes[0].bond_normal_stiffness_n_per_m", "t_c/5");
}

TEST(ConfigValidationTest, MembraneUnknownMaterial) {
  proto::Study study = WithMembrane();
  study.mutable_membranes(0)->set_material("latex");
  ExpectRejected(study, "membranes[0].material", "latex");
}

}  // namespace
}  // namespace granular
