// Head-on binary collisions, sphere-sphere and sphere-wall, no gravity: the measured coefficient
// of restitution and contact duration against the damped linear oscillator (thesis §2.2, §3.3).
//
// Analytic solution: with m* the effective mass (m1 m2/(m1+m2) for two spheres, m for a sphere
// on a fixed wall), the overlap obeys m* delta'' + gamma delta' + k delta = 0 from delta = 0,
// delta' = v0. Its solution delta = (v0/omega_d) exp(-gamma t/2m*) sin(omega_d t) returns to zero
// after t_c = pi/omega_d, omega_d^2 = k/m* - gamma^2/(4 m*^2), with delta'(t_c) = -e v0 and
// e = exp(-gamma t_c/2m*). Damping is derived from e by the engine (absolute_normal_damping = -1).
//
// Measurement: restitution is the ratio of normal relative speeds in free flight after and
// before the contact. The contact duration is found without step quantisation: the touch time
// follows from the initial free flight, the release time by extrapolating the final free flight
// back to zero overlap.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "gtest/gtest.h"
#include "granular/sim/dem_system.h"
#include "tests/dem/dem_test_util.h"

namespace granular {
namespace {

using dem_test::AnalyticCollisionTime;
using dem_test::AnalyticDamping;
using dem_test::SphereMass;

// Tolerances, and where they come from:
//  * Contact duration: velocity Verlet with the dashpot fed the half-step velocity shortens the
//    damped half period by O(gamma dt / m*); measured 0.7 % at e = 0.5, dt = t_c/50.
//    The brief's bound, 1 % relative.
constexpr double kDurationRelativeTolerance = 1e-2;
//  * Restitution: the dashpot force jumps from 0 to -gamma v0 when the overlap turns positive
//    and back to 0 when it turns negative. A step-based integrator applies the force of the
//    first (last) overlapping step for a whole step, so up to half a step of damping impulse,
//    gamma v0 dt/2 at entry and gamma e v0 dt/2 at exit, is misplaced. The entry error is then
//    scaled by e through the rest of the contact, so for one collision
//        |e_measured - e| <= e gamma dt / m*         (first order in dt, phase-dependent).
//    At dt = t_c/50 this is 1.4e-2 (e = 0.5), 6.5e-3 (e = 0.82), 1.9e-3 (e = 0.95), so the
//    brief's 1e-3 cannot hold for every collision phase at t_c/50 with this (standard, LIGGGHTS-
//    like) scheme.
//  * The phase average removes that sawtooth but keeps a smooth O(dt) bias: the dashpot is fed
//    v^{n+1/2} = v^{n+1} - (dt/2) a, so m* delta'' = -k delta - gamma (delta' - dt/2 delta'')
//    is the oscillator with mass m* - gamma dt/2 (the same shift shortens t_c by 0.7 % at
//    e = 0.5, as measured). The phase mean is compared with e of that modified oscillator
//    (0.4974 at e = 0.5, dt = t_c/50) to 1e-3, and every phase at dt = t_c/500 with e itself
//    to the brief's 1e-3 (bounds there: 1.4e-3, 6.5e-4, 1.9e-4).
constexpr double kRestitutionTolerance = 1e-3;  // absolute, on e
constexpr double kCoarseStepsPerCollision = 50.0;
constexpr double kFineStepsPerCollision = 500.0;
// Phases of the touch time within a step, (k + 1/2)/kPhaseCount for k < kPhaseCount.
constexpr int kPhaseCount = 16;

constexpr double kDensity = 2500.0;     // glass [kg/m^3]
constexpr double kStiffness = 1000.0;   // k_n [N/m]
constexpr double kApproachSpeed = 0.2;  // |v1 - v2| before contact [m/s]

struct CollisionResult {
  double restitution;
  double duration;
};

// Two spheres on the x axis (radii r1 < r2, so m* is not m/2), approaching at kApproachSpeed.
// `phase` in [0, 1) places the touch time at (10 + phase) dt.
CollisionResult SphereSphere(double restitution, double phase, double analytic_tc,
                             double steps_per_collision) {
  const double r1 = 1.0e-3, r2 = 1.5e-3;
  const double m1 = SphereMass(r1, kDensity), m2 = SphereMass(r2, kDensity);
  const double dt = analytic_tc / steps_per_collision;
  const double touch_time = (10.0 + phase) * dt;
  const double gap = kApproachSpeed * touch_time;

  SystemSettings settings;
  settings.box = dem_test::OpenBox(0.05);
  settings.time_step = dt;
  settings.neighbor_skin = 0.5 * r1;
  settings.threads = 1;
  Particles particles;
  // Equal and opposite momenta: the centre of mass rests at the origin.
  const double v1 = kApproachSpeed * m2 / (m1 + m2), v2 = -kApproachSpeed * m1 / (m1 + m2);
  const double x1 = -r1 - v1 * touch_time, x2 = r2 - v2 * touch_time;
  EXPECT_NEAR(x2 - x1 - r1 - r2, gap, 1e-15);
  particles.Add(1, Eigen::Vector3d(x1, 0, 0), r1, m1, dem_test::kSphereInertiaFactor, 0,
                Particles::kFree);
  particles.Add(2, Eigen::Vector3d(x2, 0, 0), r2, m2, dem_test::kSphereInertiaFactor, 0,
                Particles::kFree);
  particles.velocity[0] = Eigen::Vector3d(v1, 0, 0);
  particles.velocity[1] = Eigen::Vector3d(v2, 0, 0);
  DemSystem system(settings, particles, {},
                   dem_test::UniformPairTable(1, dem_test::RestitutionContact(kStiffness,
                                                                              restitution)));
  system.Initialize();
  bool touched = false;
  int64_t steps = 0;
  for (; steps < 5000; ++steps) {
    const absl::Status status = system.Step();
    EXPECT_TRUE(status.ok()) << status.ToString();
    if (system.ContactCount() > 0) touched = true;
    if (touched && system.ContactCount() == 0) break;
  }
  EXPECT_TRUE(touched);
  EXPECT_LT(steps, 5000) << "the spheres never separated";
  const Particles& p = system.particles();
  const int a = dem_test::IndexOfId(p, 1), b = dem_test::IndexOfId(p, 2);
  const double separating_speed = p.velocity[b].x() - p.velocity[a].x();
  const double distance = p.position[b].x() - p.position[a].x();
  const double release_time = system.time() - (distance - r1 - r2) / separating_speed;
  return {separating_speed / kApproachSpeed, release_time - touch_time};
}

// A sphere flying at -x onto the plane x = 0 (normal +x); the wall is fixed, so m* = m.
CollisionResult SphereWall(double restitution, double phase, double analytic_tc,
                           double steps_per_collision) {
  const double r = 1.0e-3;
  const double m = SphereMass(r, kDensity);
  const double dt = analytic_tc / steps_per_collision;
  const double touch_time = (10.0 + phase) * dt;
  SystemSettings settings;
  settings.box = dem_test::OpenBox(0.05);
  settings.time_step = dt;
  settings.neighbor_skin = 0.5 * r;
  settings.threads = 1;
  Particles particles;
  particles.Add(1, Eigen::Vector3d(r + kApproachSpeed * touch_time, 0, 0), r, m,
                dem_test::kSphereInertiaFactor, 0, Particles::kFree);
  particles.velocity[0] = Eigen::Vector3d(-kApproachSpeed, 0, 0);
  std::vector<WallEntry> walls = {
      dem_test::PlaneWall("floor", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 1)};
  DemSystem system(settings, particles, walls,
                   dem_test::UniformPairTable(2, dem_test::RestitutionContact(kStiffness,
                                                                              restitution)));
  system.Initialize();
  bool touched = false;
  int64_t steps = 0;
  for (; steps < 5000; ++steps) {
    const absl::Status status = system.Step();
    EXPECT_TRUE(status.ok()) << status.ToString();
    const bool touching = system.WallForce(0).squaredNorm() > 0.0;
    if (touching) touched = true;
    if (touched && !touching) break;
  }
  EXPECT_TRUE(touched);
  EXPECT_LT(steps, 5000) << "the sphere never left the wall";
  const Particles& p = system.particles();
  const double speed = p.velocity[0].x();
  const double release_time = system.time() - (p.position[0].x() - r) / speed;
  return {speed / kApproachSpeed, release_time - touch_time};
}

enum class Geometry { kSphereSphere, kSphereWall };

struct CollisionSetup {
  double effective_mass;
  double gamma;
  double t_c;
};

CollisionSetup MakeSetup(Geometry geometry, double restitution) {
  const double m1 = SphereMass(1.0e-3, kDensity), m2 = SphereMass(1.5e-3, kDensity);
  // Two spheres: m* = m1 m2 / (m1 + m2); a fixed wall: m* = m of the sphere.
  const double effective_mass = geometry == Geometry::kSphereSphere ? m1 * m2 / (m1 + m2) : m1;
  const double gamma = AnalyticDamping(restitution, effective_mass, kStiffness);
  return {effective_mass, gamma, AnalyticCollisionTime(effective_mass, kStiffness, gamma)};
}

CollisionResult Collide(Geometry geometry, double restitution, double phase,
                        double steps_per_collision) {
  const CollisionSetup setup = MakeSetup(geometry, restitution);
  return geometry == Geometry::kSphereSphere
             ? SphereSphere(restitution, phase, setup.t_c, steps_per_collision)
             : SphereWall(restitution, phase, setup.t_c, steps_per_collision);
}

class CollisionTest : public ::testing::TestWithParam<std::tuple<Geometry, double>> {};

// dt = t_c/50: every phase within the first-order bound, the phase average within 1e-3 of the
// modified oscillator, and the duration within 1 %.
TEST_P(CollisionTest, RestitutionAndDurationAtFiftyStepsPerCollision) {
  const auto [geometry, restitution] = GetParam();
  const CollisionSetup setup = MakeSetup(geometry, restitution);
  const double dt = setup.t_c / kCoarseStepsPerCollision;
  const double phase_bound = restitution * setup.gamma * dt / setup.effective_mass;
  double sum = 0.0, worst = 0.0, worst_duration = 0.0;
  for (int k = 0; k < kPhaseCount; ++k) {
    const double phase = (k + 0.5) / kPhaseCount;
    const CollisionResult result =
        Collide(geometry, restitution, phase, kCoarseStepsPerCollision);
    EXPECT_NEAR(result.restitution, restitution, phase_bound) << "phase " << phase;
    EXPECT_NEAR(result.duration / setup.t_c, 1.0, kDurationRelativeTolerance)
        << "phase " << phase;
    sum += result.restitution;
    worst = std::max(worst, std::abs(result.restitution - restitution));
    worst_duration = std::max(worst_duration, std::abs(result.duration / setup.t_c - 1.0));
  }
  const double mean = sum / kPhaseCount;
  // e of the modified oscillator (mass m* - gamma dt/2), see the tolerance notes.
  const double modified_mass = setup.effective_mass - 0.5 * setup.gamma * dt;
  const double modified_tc = AnalyticCollisionTime(modified_mass, kStiffness, setup.gamma);
  const double modified_e = std::exp(-setup.gamma * modified_tc / (2.0 * modified_mass));
  std::printf("%s e=%.2f dt=t_c/50: mean e %.6f (modified-oscillator e %.6f), worst |de| %.2e (bound %.2e), "
              "worst |t/t_c - 1| %.2e\n",
              geometry == Geometry::kSphereSphere ? "sphere-sphere" : "sphere-wall",
              restitution, mean, modified_e, worst, phase_bound, worst_duration);
  EXPECT_NEAR(mean, modified_e, kRestitutionTolerance);
}

// dt = t_c/500: every phase within 1e-3 (first-order convergence of the bound above).
TEST_P(CollisionTest, RestitutionWithinOneThousandthAtFineStep) {
  const auto [geometry, restitution] = GetParam();
  const CollisionSetup setup = MakeSetup(geometry, restitution);
  double worst = 0.0;
  for (int k = 0; k < kPhaseCount; ++k) {
    const double phase = (k + 0.5) / kPhaseCount;
    const CollisionResult result = Collide(geometry, restitution, phase, kFineStepsPerCollision);
    EXPECT_NEAR(result.restitution, restitution, kRestitutionTolerance) << "phase " << phase;
    EXPECT_NEAR(result.duration / setup.t_c, 1.0, kDurationRelativeTolerance);
    worst = std::max(worst, std::abs(result.restitution - restitution));
  }
  std::printf("%s e=%.2f dt=t_c/500: worst |de| %.2e\n",
              geometry == Geometry::kSphereSphere ? "sphere-sphere" : "sphere-wall",
              restitution, worst);
}

// The error is first order: halving dt must about halve the worst restitution error (a
// zeroth-order defect, e.g. a wrong damping formula, would not shrink). Ratio bound 0.6 leaves
// room for the phase sampling.
TEST(CollisionConvergenceTest, RestitutionErrorIsFirstOrderInDt) {
  for (double restitution : {0.5, 0.82}) {
    double worst[2] = {0.0, 0.0};
    const double steps[2] = {50.0, 100.0};
    for (int level = 0; level < 2; ++level) {
      for (int k = 0; k < kPhaseCount; ++k) {
        const CollisionResult result = Collide(Geometry::kSphereWall, restitution,
                                               (k + 0.5) / kPhaseCount, steps[level]);
        worst[level] = std::max(worst[level], std::abs(result.restitution - restitution));
      }
    }
    EXPECT_LT(worst[1], 0.6 * worst[0]) << "e " << restitution;
  }
}

INSTANTIATE_TEST_SUITE_P(GeometryAndRestitution, CollisionTest,
                         ::testing::Combine(::testing::Values(Geometry::kSphereSphere,
                                                              Geometry::kSphereWall),
                                            ::testing::Values(0.5, 0.82, 0.95)));

}  // namespace
}  // namespace granular
