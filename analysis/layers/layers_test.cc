#include "analysis/layers/layers.h"

#include <algorithm>
#include <cmath>

#include "granular/common/rng.h"
#include "gtest/gtest.h"

namespace granular::analysis {
namespace {

constexpr double kMeanDiameter = 1.125e-3;  // d̄ [m], thesis §3.2

// Synthetic drum-centre profiles on the §3.3 grid (spacing d̄, depth 0..100 d̄) with known
// breakpoints, shaped like Fig. 3.3: δθ falls from 35° to a 10° plateau at z_1 = 8 d̄, rises
// from z_2 = 30 d̄ to 50° at z_3 = 55 d̄, then relaxes by −0.2°/d̄. |v| decays linearly to z_1,
// exponentially (λ = 4 d̄) to z_th = z_2, then with λ = 15 d̄ below. I = 0.1 at z_1 and decays
// exponentially (λ_I = 2.5 d̄).
constexpr double kZ1 = 8.0, kZ2 = 30.0, kZ3 = 55.0;  // [d̄]
constexpr double kPlateauDeg = 10.0;

double MisalignmentDeg(double z) {  // z in d̄
  if (z <= kZ1) return 35.0 + (kPlateauDeg - 35.0) * z / kZ1;
  if (z <= kZ2) return kPlateauDeg;
  if (z <= kZ3) return kPlateauDeg + (50.0 - kPlateauDeg) * (z - kZ2) / (kZ3 - kZ2);
  return 50.0 - 0.2 * (z - kZ3);
}

double Speed(double z) {  // [m/s]
  const double v1 = 0.05;
  if (z <= kZ1) return v1 * (1.0 + 0.1 * (kZ1 - z));
  if (z <= kZ2) return v1 * std::exp(-(z - kZ1) / 4.0);
  return v1 * std::exp(-(kZ2 - kZ1) / 4.0) * std::exp(-(z - kZ2) / 15.0);
}

LayerProfiles MakeProfiles(double misalignment_noise_deg, double relative_speed_noise,
                           uint64_t seed) {
  Rng rng(seed);
  LayerProfiles profiles;
  for (int k = 0; k <= 100; ++k) {
    const double z = k;
    profiles.misalignment.depth.push_back(z * kMeanDiameter);
    profiles.misalignment.value.push_back(MisalignmentDeg(z) +
                                          rng.Normal(0.0, misalignment_noise_deg));
    profiles.speed.depth.push_back(z * kMeanDiameter);
    profiles.speed.value.push_back(Speed(z) * (1.0 + rng.Normal(0.0, relative_speed_noise)));
    profiles.inertial_number.depth.push_back(z * kMeanDiameter);
    profiles.inertial_number.value.push_back(0.1 * std::exp(-(z - kZ1) / 2.5));
  }
  // φ rises from 0 above the surface (z_surf = −2.5 d̄) to 0.6 in the bed: a linear ramp from
  // −4 d̄ to −1 d̄, so φ = 0.3 (half the max) exactly at −2.5 d̄.
  for (int k = -10; k <= 10; ++k) {
    const double z = k;
    const double phi = 0.6 * std::clamp((z + 4.0) / 3.0, 0.0, 1.0);
    profiles.volume_fraction.depth.push_back(z * kMeanDiameter);
    profiles.volume_fraction.value.push_back(phi);
  }
  return profiles;
}

// Without noise the profile is continuous piecewise linear with knots on samples, so the
// breakpoints come back to round-off.
TEST(LayersTest, NoiselessProfilesGiveExactBreakpoints) {
  const LayerSummary summary = AnalyseLayers(MakeProfiles(0.0, 0.0, 1)).value();
  const double tolerance = 1e-6 * kMeanDiameter;
  EXPECT_NEAR(summary.misalignment.z_1, kZ1 * kMeanDiameter, tolerance);
  EXPECT_NEAR(summary.misalignment.z_2, kZ2 * kMeanDiameter, tolerance);
  EXPECT_NEAR(summary.misalignment.z_3, kZ3 * kMeanDiameter, tolerance);
  EXPECT_NEAR(summary.misalignment.plateau_misalignment, kPlateauDeg, 1e-9);
  EXPECT_NEAR(summary.velocity.z_th, kZ2 * kMeanDiameter, tolerance);
  EXPECT_NEAR(summary.velocity.decay_length, 4.0 * kMeanDiameter, 1e-9 * kMeanDiameter);
  ASSERT_TRUE(summary.z_surf.has_value());
  EXPECT_NEAR(*summary.z_surf, -2.5 * kMeanDiameter, tolerance);
  EXPECT_NEAR(*summary.flow_thickness, (kZ2 + 2.5) * kMeanDiameter, tolerance);
  EXPECT_NEAR(*summary.inertial_number_at_z1, 0.1, 1e-9);
  EXPECT_NEAR(*summary.inertial_number_at_zth, 0.1 * std::exp(-(kZ2 - kZ1) / 2.5), 1e-12);
  EXPECT_NEAR(*summary.inertial_number_at_z2, 0.1 * std::exp(-(kZ2 - kZ1) / 2.5), 1e-12);
}

// In the walled drums the |v| exponential ends some d̄ from z_2 (README, "Where I_th is read");
// I at z_th and at z_2 are then two readings, each exact on the exponential I profile.
TEST(LayersTest, InertialNumberIsReadAtZthAndAtZ2WhenTheyPart) {
  constexpr double kVelocityEnd = 22.0;  // [d̄], above z_2 = 30 d̄
  LayerProfiles profiles = MakeProfiles(0.0, 0.0, 1);
  for (size_t k = 0; k < profiles.speed.depth.size(); ++k) {
    const double z = profiles.speed.depth[k] / kMeanDiameter;
    const double v1 = 0.05;
    double speed = v1 * (1.0 + 0.1 * (kZ1 - z));
    if (z > kZ1) speed = v1 * std::exp(-(std::min(z, kVelocityEnd) - kZ1) / 4.0);
    if (z > kVelocityEnd) speed *= std::exp(-(z - kVelocityEnd) / 15.0);
    profiles.speed.value[k] = speed;
  }
  const LayerSummary summary = AnalyseLayers(profiles).value();
  ASSERT_NEAR(summary.velocity.z_th, kVelocityEnd * kMeanDiameter, 1e-6 * kMeanDiameter);
  ASSERT_NEAR(summary.misalignment.z_2, kZ2 * kMeanDiameter, 1e-6 * kMeanDiameter);
  // Breakpoints exact to 1e-6 d̄ move I = 0.1 exp(−(z − z_1)/2.5 d̄) by a relative 4e-7.
  const double at_zth = 0.1 * std::exp(-(kVelocityEnd - kZ1) / 2.5);
  const double at_z2 = 0.1 * std::exp(-(kZ2 - kZ1) / 2.5);
  EXPECT_NEAR(*summary.inertial_number_at_zth, at_zth, 1e-6 * at_zth);
  EXPECT_NEAR(*summary.inertial_number_at_z2, at_z2, 1e-6 * at_z2);
}

// With 1° noise on δθ (typical across-width variation in Fig. 3.3) and 3 % on |v|, the
// breakpoints are found within 1.5 d̄: the slopes either side of each knot differ by
// >= 1.6°/d̄, so a misplacement by 2 d̄ costs more than the noise can buy back.
TEST(LayersTest, NoisyProfilesGiveBreakpointsWithinOneAndAHalfDiameters) {
  const double tolerance = 1.5 * kMeanDiameter;
  for (const uint64_t seed : {11u, 12u, 13u}) {
    const LayerSummary summary = AnalyseLayers(MakeProfiles(1.0, 0.03, seed)).value();
    EXPECT_NEAR(summary.misalignment.z_1, kZ1 * kMeanDiameter, tolerance);
    EXPECT_NEAR(summary.misalignment.z_2, kZ2 * kMeanDiameter, tolerance);
    EXPECT_NEAR(summary.misalignment.z_3, kZ3 * kMeanDiameter, tolerance);
    // Plateau mean of ~22 samples with σ = 1°: SE ≈ 0.2°, allow 1°.
    EXPECT_NEAR(summary.misalignment.plateau_misalignment, kPlateauDeg, 1.0);
    EXPECT_NEAR(summary.velocity.z_th, kZ2 * kMeanDiameter, tolerance);
    EXPECT_NEAR(summary.velocity.decay_length, 4.0 * kMeanDiameter,
                3.0 * summary.velocity.decay_length_error);
    EXPECT_NEAR(*summary.inertial_number_at_z1, 0.1, 0.1 * (std::exp(1.5 / 2.5) - 1.0));
  }
}

// A drum too small to resolve the collisional layer: δθ rises slightly from the surface into
// a plateau, then climbs. Layer 1 has no admissible decrease, so it fits as a constant and z_1
// sits at the shallowest sample; z_2, z_3 are still found.
TEST(LayersTest, UnresolvedCollisionalLayerPutsZ1AtTheSurface) {
  DepthProfile profile;
  for (int k = 2; k <= 21; ++k) {
    const double z = k;
    double value = 3.0 + 0.1 * (z - 2.0);                   // slight rise near the surface
    if (z > 5.0) value = 3.3;                               // plateau
    if (z > 10.0) value = 3.3 + 2.0 * (std::min(z, 14.0) - 10.0);  // creep rise to z_3 = 14
    if (z > 14.0) value = 11.3 - 0.1 * (z - 14.0);          // relaxation
    profile.depth.push_back(z);
    profile.value.push_back(value);
  }
  absl::StatusOr<MisalignmentLayers> layers = DetectMisalignmentLayers(profile);
  ASSERT_TRUE(layers.ok()) << layers.status();
  EXPECT_EQ(layers->z_1, 2.0);
  EXPECT_EQ(layers->decrease_slope, 0.0);
  // Knots of a continuous piecewise-linear profile are exact up to the refinement grid; the
  // surface rise (0.3° over 3 samples) is absorbed by the plateau, which moves z_2 by < 1 sample.
  EXPECT_NEAR(layers->z_2, 10.0, 1.0);
  EXPECT_NEAR(layers->z_3, 14.0, 0.5);
}

TEST(LayersTest, MalformedOrFeatureLessProfilesAreErrors) {
  DepthProfile flat;
  for (int k = 0; k < 5; ++k) {
    flat.depth.push_back(k);
    flat.value.push_back(1.0);
  }
  EXPECT_FALSE(DetectMisalignmentLayers(flat).ok());  // too short
  DepthProfile unordered{{0.0, 2.0, 1.0}, {1.0, 1.0, 1.0}};
  EXPECT_EQ(InterpolateProfile(unordered, 0.5).status().code(),
            absl::StatusCode::kInvalidArgument);
  DepthProfile dense{{0.0, 1.0, 2.0}, {0.6, 0.6, 0.6}};
  EXPECT_FALSE(FreeSurfaceDepth(dense).ok());  // surface above the profile
  EXPECT_EQ(InterpolateProfile(dense, 3.0).status().code(), absl::StatusCode::kOutOfRange);
}

// |γ̇^d|/2Ω decaying exponentially below the surface, A exp(−z/λ), sampled every d̄: the depth
// where it falls below 1 is λ ln A, exactly under ln-linear interpolation, wherever it lies
// between samples; from a depth already below 1 it is that depth; a profile that never falls
// below gives none.
TEST(LayersTest, DepthFallingBelowALevelIsExactForAnExponential) {
  const double amplitude = 40.0, decay_d = 3.7;
  DepthProfile deformation;
  for (int k = 0; k <= 40; ++k) {
    deformation.depth.push_back(k * kMeanDiameter);
    deformation.value.push_back(amplitude * std::exp(-k / decay_d));
  }
  const double expected = decay_d * std::log(amplitude) * kMeanDiameter;  // 13.65 d̄
  for (const double from_d : {0.0, 2.5, 13.0}) {
    const auto depth = DepthFallingBelow(deformation, from_d * kMeanDiameter, 1.0);
    ASSERT_TRUE(depth.ok()) << depth.status();
    ASSERT_TRUE(depth->has_value()) << from_d;
    EXPECT_NEAR(**depth, expected, 1e-9 * kMeanDiameter) << from_d;
  }
  const auto below_already = DepthFallingBelow(deformation, 20.0 * kMeanDiameter, 1.0);
  ASSERT_TRUE(below_already.ok());
  EXPECT_DOUBLE_EQ(**below_already, 20.0 * kMeanDiameter);
  const auto never = DepthFallingBelow(deformation, 0.0, 1e-30);
  ASSERT_TRUE(never.ok());
  EXPECT_FALSE(never->has_value());
  EXPECT_FALSE(DepthFallingBelow(deformation, 41.0 * kMeanDiameter, 1.0).ok());
  EXPECT_FALSE(DepthFallingBelow(deformation, 0.0, 0.0).ok());
  deformation.value[20] = 0.0;
  EXPECT_FALSE(DepthFallingBelow(deformation, 0.0, 1e-30).ok());
}

}  // namespace
}  // namespace granular::analysis
