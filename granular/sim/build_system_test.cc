// BuildSystem's particle sources clipped to a drum interior (LatticeFill.inside_cylinder,
// GluedLayer.inside_cylinder), as the rotating-drum study uses them.
#include "granular/sim/build_system.h"

#include <cmath>
#include <vector>

#include "granular/sim/study_config.h"
#include "gtest/gtest.h"

namespace granular {
namespace {

constexpr double kRadius = 0.02;    // drum radius [m]
constexpr double kClip = 0.0185;    // lattice clip: drum radius less a glued layer [m]

proto::Study DrumStudy(int max_count) {
  const std::string text = R"pb(
    name: "clip" seed: 3 dimension: 3
    domain { min_m { x: -0.003 y: -0.022 z: -0.022 } max_m { x: 0.006 y: 0.022 z: 0.022 } }
    gravity_m_per_s2 { z: -9.81 }
    materials { name: "glass" density_kg_per_m3: 2450 }
    contact {
      hooke { normal_stiffness_in_mean_weight_per_diameter: 2e3
              tangential_to_normal_stiffness_ratio: 0.2857 damping_from_restitution: true }
      default_pair { sliding_friction: 0.4 restitution: 0.82 }
    }
    particles {
      material: "glass"
      sizes { mean_diameter_m: 1.125e-3 standard_deviation_m: 4e-5 min_diameter_m: 1e-3 max_diameter_m: 1.25e-3 }
      lattice {
        box_min_m { x: 0.00125 y: -0.02 z: -0.02 } box_max_m { x: 0.006 y: 0.02 z: 0.02 }
        spacing_in_max_diameters: 1.02 jitter_fraction: 0.5 max_count: MAX_COUNT
        inside_cylinder { axis_point_m { } axis { x: 1 } radius_m: 0.0185 }
      }
    }
    particles {
      material: "glass"
      sizes { mean_diameter_m: 1.125e-3 standard_deviation_m: 4e-5 min_diameter_m: 1e-3 max_diameter_m: 1.25e-3 }
      glued_layer { wall: "rear" coverage: 0.5
                    inside_cylinder { axis_point_m { } axis { x: 1 } radius_m: 0.0185 } }
    }
    walls { name: "mantle" material: "glass" cylinder { axis_point_m { } axis { x: 1 } radius_m: 0.02 } }
    walls { name: "rear" material: "glass" plane { point_m { } normal { x: 1 } } }
    integrator { time_step_fraction_of_collision_time: 0.1 }
    stages { name: "s" duration_s: 0.001 }
    output { path: "clip.h5" }
  )pb";
  std::string with_count = text;
  with_count.replace(with_count.find("MAX_COUNT"), 9, std::to_string(max_count));
  return ParseStudy(with_count, "test").value();
}

TEST(BuildSystemTest, ClippedLatticeAndGluedRearStayInsideTheDrum) {
  absl::StatusOr<BuiltSystem> built = BuildSystem(DrumStudy(0), ".");
  ASSERT_TRUE(built.ok()) << built.status();
  const Particles& p = built->system->particles();
  int free_count = 0, glued_count = 0;
  for (int32_t i = 0; i < p.size(); ++i) {
    const double r_axis = std::hypot(p.position[i].y(), p.position[i].z());
    if (p.is_free(i)) {
      ++free_count;
      // The whole jittered sphere lies inside the clip.
      EXPECT_LE(r_axis + p.radius[i], kClip + 1e-12) << "free particle " << i;
    } else {
      ++glued_count;
      EXPECT_LE(r_axis, kClip + 1e-12) << "glued particle " << i;
      EXPECT_NEAR(p.position[i].x(), p.radius[i], 1e-12);  // touching the rear plane
    }
  }
  // Sites: 3 in x (4.75 mm / 1.275 mm) times the lattice points of a disk of radius
  // 18.5 − 0.64 mm, ≈ π (17.9/1.275)² ≈ 620 per layer.
  EXPECT_GT(free_count, 3 * 560);
  EXPECT_LT(free_count, 3 * 680);
  // Coverage 0.5 of the clipped disk π (18.5 mm)² with mean bead disks π (0.5625 mm)²: ≈ 540;
  // the inside fraction is estimated from 20 000 samples (±1 %) and deposition may stop early.
  EXPECT_GT(glued_count, 480);
  EXPECT_LT(glued_count, 560);
  EXPECT_LT(kClip, kRadius);
}

TEST(BuildSystemTest, MaxCountFillsTheClippedLatticeBottomUp) {
  absl::StatusOr<BuiltSystem> built = BuildSystem(DrumStudy(500), ".");
  ASSERT_TRUE(built.ok()) << built.status();
  const Particles& p = built->system->particles();
  int free_count = 0;
  for (int32_t i = 0; i < p.size(); ++i) {
    if (!p.is_free(i)) continue;
    ++free_count;
    // 500 of ~1900 sites: the lowest layers only, well below the axis.
    EXPECT_LT(p.position[i].z(), -0.005) << "particle " << i;
  }
  EXPECT_EQ(free_count, 500);
}

TEST(BuildSystemTest, ClipNeedsAPositiveRadiusAndAnAxis) {
  proto::Study study = DrumStudy(0);
  study.mutable_particles(0)->mutable_lattice()->mutable_inside_cylinder()->mutable_axis()->Clear();
  const absl::Status status = ValidateStudy(study);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(status.message()).find("particles[0].lattice.inside_cylinder.axis"),
            std::string::npos)
      << status;
}

// A source with its own seed is drawn the same whatever the study's seed: the glued layer of
// one physical drum under several fills. Without one, the study's seed redraws every source.
TEST(BuildSystemTest, SourceSeedKeepsItsSourceAcrossStudySeeds) {
  auto positions = [](const proto::Study& study, bool free) {
    absl::StatusOr<BuiltSystem> built = BuildSystem(study, ".");
    EXPECT_TRUE(built.ok()) << built.status();
    std::vector<double> coordinates;
    const Particles& p = built->system->particles();
    for (int32_t i = 0; i < p.size(); ++i) {
      if (p.is_free(i) != free) continue;
      for (int k = 0; k < 3; ++k) coordinates.push_back(p.position[i][k]);
      coordinates.push_back(p.radius[i]);
    }
    return coordinates;
  };
  proto::Study first = DrumStudy(300);
  proto::Study second = first;
  second.set_seed(first.seed() + 1);
  const std::vector<double> first_glued = positions(first, false);
  EXPECT_NE(first_glued, positions(second, false));
  EXPECT_NE(positions(first, true), positions(second, true));
  // The source's seed set to the first study's: its layer is the first study's own.
  second.mutable_particles(1)->set_seed(first.seed());
  EXPECT_EQ(positions(second, false), first_glued);
  for (proto::Study* study : {&first, &second}) study->mutable_particles(1)->set_seed(77);
  const std::vector<double> glued = positions(first, false);
  EXPECT_GT(glued.size(), 4u * 400);
  EXPECT_EQ(glued, positions(second, false));
  EXPECT_NE(positions(first, true), positions(second, true));
}

// Wall.translation reaches the engine's wall: the rear plane, moved at 1 mm/s along its normal
// from t = 0, stands 1 mm further on at t = 1 s and its material moves at that velocity.
TEST(BuildSystemTest, WallTranslationIsWired) {
  proto::Study study = DrumStudy(10);
  proto::Wall* rear = study.mutable_walls(1);
  rear->mutable_translation()->mutable_velocity_m_per_s()->set_x(1e-3);
  ASSERT_TRUE(ValidateStudy(study).ok());
  absl::StatusOr<BuiltSystem> built = BuildSystem(study, ".");
  ASSERT_TRUE(built.ok()) << built.status();
  Wall wall = built->system->walls()[1].geometry;
  ASSERT_TRUE(wall.has_translation());
  wall.UpdatePose(1.0);
  const Eigen::Vector3d x(3e-3, 0.0, 0.0);
  EXPECT_NEAR(wall.Proximity(x).distance, 2e-3, 1e-15);
  EXPECT_NEAR(wall.VelocityAt(x, 1.0).x(), 1e-3, 1e-18);
  rear->mutable_translation()->set_start_time_s(-1.0);
  const absl::Status status = ValidateStudy(study);
  EXPECT_NE(std::string(status.message()).find("walls[1].translation.start_time_s"),
            std::string::npos)
      << status;
}

}  // namespace
}  // namespace granular
