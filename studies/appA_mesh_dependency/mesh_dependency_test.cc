// Analytic checks of the Appendix A setup (mesh_dependency.h) on a short version of the ci config.
#include "studies/appA_mesh_dependency/mesh_dependency.h"

#include <cmath>

#include "gtest/gtest.h"

namespace granular {
namespace {

proto::MeshDependencyStudy ShortStudy() {
  proto::MeshDependencyStudy study;
  study.set_name("short");
  study.set_disk_radius_m(0.015);
  study.set_thickness_m(0.02);
  study.set_density_kg_per_m3(1200);
  study.set_youngs_modulus_pa(63e6);
  study.set_poisson_ratio(0.5);
  study.set_tangential_stiffness_ratio(0.9);
  study.set_sliding_friction(0.5);
  study.set_restitution(0.5);
  study.add_surface_nodes(50);
  study.set_grid_spacing_in_radii(0.0625);
  study.set_node_angle_offset_rad(0.37);
  study.set_area_reference_nodes(50);
  study.set_wall_speed_m_per_s(0.0045);
  study.set_final_wall_displacement_m(0.3e-3);
  study.set_probe_wall_displacement_m(0.3e-3);
  study.set_curve_samples(3);
  study.add_loads_n(100);
  study.set_settle_time_s(0.05);
  study.set_global_damping_per_s(2000);
  study.set_steps_per_contact_time(30);
  return study;
}

TEST(MeshDependencyTest, StiffnessIsEq210) {
  // k_n = π/4 E* L, E* = E / (2 (1 − ν²)) = 42 MPa: 0.25 π × 42e6 × 0.02 = 659734.46 N/m.
  EXPECT_NEAR(MeshDependencyNormalStiffness(ShortStudy()), 659734.457, 1e-3);
}

TEST(MeshDependencyTest, ValidationNamesTheField) {
  proto::MeshDependencyStudy study = ShortStudy();
  study.set_probe_wall_displacement_m(1.0);
  const absl::Status status = ValidateMeshDependency(study);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("probe_wall_displacement_m"), std::string::npos);
  EXPECT_TRUE(ValidateMeshDependency(ShortStudy()).ok());
}

TEST(MeshDependencyTest, DemDisplacementControlIsThreeSpringsInSeries) {
  const proto::MeshDependencyStudy study = ShortStudy();
  const absl::StatusOr<DisplacementRun> run = RunDisplacementControl(study, {"dem", 0});
  ASSERT_TRUE(run.ok()) << run.status();
  const double k_n = MeshDependencyNormalStiffness(study);
  // F = k_n Δ / 3 and δ = Δ / 3 per contact; the global damping force m ξ v (0.2 % of F) and
  // the quasi-static lag bound the error by 0.5 %.
  EXPECT_NEAR(run->probe.force / (k_n * run->probe.wall_displacement / 3.0), 1.0, 5e-3);
  EXPECT_NEAR(run->probe.centre_penetration / (run->probe.wall_displacement / 3.0), 1.0, 5e-3);
}

TEST(MeshDependencyTest, ForceControlCollapsesOntoTheLoad) {
  // Equilibrium: with the sum rule Σ k_n d_z = F whatever N (Fig. A.2c-d); with the
  // max-penetration rule k_n d_max = F. Tangential springs and residual rocking: 2 %.
  const proto::MeshDependencyStudy study = ShortStudy();
  const double k_n = MeshDependencyNormalStiffness(study);
  const absl::StatusOr<MeshDependencyState> sum = RunForceControl(study, {"sum", 50}, 100.0);
  ASSERT_TRUE(sum.ok()) << sum.status();
  EXPECT_NEAR(sum->force / 100.0, 1.0, 0.02);
  EXPECT_NEAR(sum->node_sum_penetration * k_n / 100.0, 1.0, 0.02);
  const absl::StatusOr<MeshDependencyState> max = RunForceControl(study, {"max", 50}, 100.0);
  ASSERT_TRUE(max.ok()) << max.status();
  EXPECT_NEAR(max->force / 100.0, 1.0, 0.02);
  EXPECT_NEAR(max->max_node_penetration * k_n / 100.0, 1.0, 0.02);
}

}  // namespace
}  // namespace granular
