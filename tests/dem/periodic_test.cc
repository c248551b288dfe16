// Periodic wrapping (periodic_box.h, verlet_list.h): positions are wrapped into the box at
// neighbour-list rebuilds, and pair histories are carried across rebuilds by particle id.
//
// (1) A free particle crossing a periodic face keeps its velocity bit for bit (the wrap is a
//     pure position shift by the box length) and its position is the unwrapped straight line
//     minus one box length.
// (2) A frictional pair in contact across the face x = L keeps its contact (count 1), its
//     tangential spring and its momentum while one member crosses the face and is wrapped:
//     the whole contact must match, step for step, the same pair run in the middle of the box
//     where nothing crosses a face. Physics is translation invariant, so the only difference
//     allowed is rounding of the (translated) positions: 1e-6 relative on forces is ~1e6
//     times the rounding level and far below any real defect (a lost spring is a 100 % error).
#include <cmath>
#include <cstdio>
#include <vector>

#include "gtest/gtest.h"
#include "granular/sim/dem_system.h"
#include "tests/dem/dem_test_util.h"

namespace granular {
namespace {

constexpr double kLength = 10.0e-3;  // periodic box side [m]
constexpr double kRadius = 1.0e-3;
constexpr double kDensity = 2500.0;
// Positions: the straight line is accumulated step by step in the engine and in one product
// here; they differ by rounding, ~n ulp of 1e-2 m, n = 300.
constexpr double kPositionTolerance = 1e-14;  // [m]
constexpr double kForceRelativeTolerance = 1e-6;
// Total momentum: pair forces are equal and opposite, so only rounding of v += dt F/m changes
// the sum, a few ulp per step over ~100 steps.
constexpr double kMomentumRelativeTolerance = 1e-13;

PeriodicBox FullyPeriodicBox() {
  PeriodicBox box;
  box.min = Eigen::Vector3d::Zero();
  box.max = Eigen::Vector3d::Constant(kLength);
  for (bool& flag : box.periodic) flag = true;
  return box;
}

TEST(PeriodicTest, FreeParticleCrossingAFaceKeepsItsVelocityExactly) {
  SystemSettings settings;
  settings.box = FullyPeriodicBox();
  settings.time_step = 1.0e-5;
  settings.neighbor_skin = 0.2e-3;
  settings.threads = 1;
  const Eigen::Vector3d x0(kLength - 0.05e-3, 0.5 * kLength, 0.5 * kLength);
  const Eigen::Vector3d v0(1.0, 0.37, -0.21);
  const Eigen::Vector3d omega0(3.0, -1.0, 2.0);
  Particles particles;
  particles.Add(1, x0, kRadius, dem_test::SphereMass(kRadius, kDensity),
                dem_test::kSphereInertiaFactor, 0, Particles::kFree);
  particles.velocity[0] = v0;
  particles.angular_velocity[0] = omega0;
  DemSystem system(settings, particles, {}, PairTable(1));
  system.Initialize();
  bool wrapped = false;
  for (int n = 1; n <= 300; ++n) {
    ASSERT_TRUE(system.Step().ok());
    const Particles& p = system.particles();
    ASSERT_TRUE(p.velocity[0] == v0) << "step " << n;
    ASSERT_TRUE(p.angular_velocity[0] == omega0) << "step " << n;
    Eigen::Vector3d expected = x0 + n * settings.time_step * v0;
    if (p.position[0].x() < 0.5 * kLength) {
      expected.x() -= kLength;  // wrapped at a rebuild
      wrapped = true;
    }
    EXPECT_LT((p.position[0] - expected).cwiseAbs().maxCoeff(), kPositionTolerance)
        << "step " << n;
  }
  EXPECT_TRUE(wrapped) << "the particle never crossed the face";
}

struct PairStep {
  int64_t contacts;
  Eigen::Vector3d normal_force_on_a, tangential_force_on_a;
  Eigen::Vector3d momentum;
  double a_x;
};

// Pair A (id 1) and B (id 2) on a line along x, centre of A at `a_x`, both drifting at +x
// with 0.8 m/s, approaching at 0.01 m/s and shearing at 0.01 m/s along z.
std::vector<PairStep> RunPair(double a_x, int64_t steps) {
  const double mass = dem_test::SphereMass(kRadius, kDensity);
  const double stiffness = 10.0;  // soft: the contact lasts 2.3 ms, 1.8 mm of drift
  PairParameters params = dem_test::RestitutionContact(stiffness, 0.82);
  params.tangential_stiffness = 2.0 / 7.0 * stiffness;
  params.sliding_friction = 0.5;
  const double t_c = dem_test::AnalyticCollisionTime(
      0.5 * mass, stiffness, dem_test::AnalyticDamping(0.82, 0.5 * mass, stiffness));
  SystemSettings settings;
  settings.box = FullyPeriodicBox();
  settings.time_step = t_c / 50.0;
  settings.neighbor_skin = 0.3e-3;  // rebuild every ~3 steps
  settings.threads = 1;
  const double drift = 0.8, approach = 0.01, shear = 0.01;
  const double gap = approach * 5.0 * settings.time_step;  // touch after 5 steps
  Particles particles;
  particles.Add(1, Eigen::Vector3d(a_x, 0.5 * kLength, 0.5 * kLength), kRadius, mass,
                dem_test::kSphereInertiaFactor, 0, Particles::kFree);
  particles.Add(2, settings.box.Wrap(Eigen::Vector3d(a_x + 2 * kRadius + gap, 0.5 * kLength,
                                                     0.5 * kLength)),
                kRadius, mass, dem_test::kSphereInertiaFactor, 0, Particles::kFree);
  particles.velocity[0] = Eigen::Vector3d(drift + 0.5 * approach, 0, 0.5 * shear);
  particles.velocity[1] = Eigen::Vector3d(drift - 0.5 * approach, 0, -0.5 * shear);
  DemSystem system(settings, particles, {}, dem_test::UniformPairTable(1, params));
  system.Initialize();
  std::vector<PairStep> trace;
  for (int64_t s = 0; s < steps; ++s) {
    const absl::Status status = system.Step();
    EXPECT_TRUE(status.ok()) << status.ToString();
    if (!status.ok()) break;
    PairStep step{system.ContactCount(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                  Eigen::Vector3d::Zero(), 0.0};
    const Snapshot snapshot = system.MakeSnapshot(true);
    for (size_t c = 0; c < snapshot.contacts.size(); ++c) {
      // Forces act on `first`; orient them onto A.
      const double sign = snapshot.contacts.first_ids[c] == 1 ? 1.0 : -1.0;
      step.normal_force_on_a = sign * snapshot.contacts.normal_forces[c];
      step.tangential_force_on_a = sign * snapshot.contacts.tangential_forces[c];
    }
    const Particles& p = system.particles();
    for (int32_t i = 0; i < p.size(); ++i) step.momentum += p.mass[i] * p.velocity[i];
    step.a_x = p.position[dem_test::IndexOfId(p, 1)].x();
    trace.push_back(step);
  }
  return trace;
}

TEST(PeriodicTest, PairTouchingAcrossAFaceKeepsContactHistoryAndMomentum) {
  const int64_t steps = 70;  // touch at step 5, release near step 55
  // A 0.5 mm before the face x = L: it crosses after ~14 steps, mid-contact.
  const std::vector<PairStep> across = RunPair(kLength - 0.5 * kRadius, steps);
  // Reference: the same pair in the middle of the box; nothing crosses a face.
  const std::vector<PairStep> inside = RunPair(0.5 * kLength - 0.5 * kRadius, steps);
  ASSERT_EQ(across.size(), static_cast<size_t>(steps));
  ASSERT_EQ(inside.size(), static_cast<size_t>(steps));
  const double mass = dem_test::SphereMass(kRadius, kDensity);
  const Eigen::Vector3d p0 = mass * Eigen::Vector3d(1.6, 0, 0);
  int wraps = 0, wraps_in_contact = 0, contact_steps = 0;
  for (int64_t s = 0; s < steps; ++s) {
    const PairStep& a = across[s];
    const PairStep& b = inside[s];
    EXPECT_EQ(a.contacts, b.contacts) << "step " << s;
    contact_steps += a.contacts;
    const bool wrapped_now = s > 0 && a.a_x < across[s - 1].a_x - 0.5 * kLength;
    if (wrapped_now) {
      ++wraps;
      if (a.contacts == 1) {
        ++wraps_in_contact;
        EXPECT_GT(a.tangential_force_on_a.norm(), 0.0) << "spring lost at the wrap";
      }
    }
    const double scale = b.normal_force_on_a.norm();
    EXPECT_LE((a.normal_force_on_a - b.normal_force_on_a).norm(),
              kForceRelativeTolerance * scale) << "step " << s;
    EXPECT_LE((a.tangential_force_on_a - b.tangential_force_on_a).norm(),
              kForceRelativeTolerance * std::max(scale, b.tangential_force_on_a.norm()))
        << "step " << s;
    EXPECT_LE((a.momentum - p0).norm(), kMomentumRelativeTolerance * p0.norm()) << "step " << s;
  }
  std::printf("periodic pair: %d contact steps, %d wraps (%d in contact)\n", contact_steps,
              wraps, wraps_in_contact);
  EXPECT_EQ(wraps, 1);
  EXPECT_EQ(wraps_in_contact, 1);
  EXPECT_GT(contact_steps, 40);
}

}  // namespace
}  // namespace granular
