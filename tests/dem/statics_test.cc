// Statics: 250 frictional, damped spheres (e = 0.5, mu = 0.5) dropped into a box periodic in x
// and y onto a floor plane, under gravity -z, left to settle.
//
// Analytic: in static equilibrium the only vertical external forces are gravity and the floor
// (x, y are periodic, so there are no side walls), so the floor carries the total weight:
//   F_floor,z = sum m_i g.
// Tolerance 2 % (brief): residual accelerations of a settled pile are tiny (checked through
// the kinetic energy), so this is really a check that wall forces are collected, signed and
// summed correctly (the measured mismatch is far smaller).
//
// Kinetic energy bound: each particle's kinetic energy below 1e-3 m g d (d = 2 mm): a thousandth
// of what it takes to lift it by one diameter, and ~1e-4 of the energy of its fall. Measured at
// t = 0.4 s: worst particle 1.8e-4 m g d (a rattler still spinning at ~5 rad/s inside the
// pile; whole-pile kinetic energy 4e-11 J against 1e-4 J at t = 0.05 s). The run is bitwise
// deterministic, so the measured value does not fluctuate between runs.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gtest/gtest.h"
#include "granular/sim/dem_system.h"
#include "tests/dem/dem_test_util.h"
#include "tests/dem/pile_builder.h"

namespace granular {
namespace {

constexpr double kWeightTolerance = 2e-2;          // relative, brief
constexpr double kKineticEnergyBoundFactor = 1e-3;  // x m_i g d, see above

TEST(StaticsTest, SettledPileRestsAndFloorCarriesTheWeight) {
  const double g = 9.81, stiffness = 400.0, restitution = 0.5;
  dem_test::PileSpec spec;
  spec.count = 250;
  double total_mass = 0.0;
  Particles particles = dem_test::BuildPile(spec, &total_mass);

  const double m_mean = dem_test::SphereMass(1.0e-3, spec.density);
  PairParameters params = dem_test::RestitutionContact(stiffness, restitution);
  params.tangential_stiffness = 2.0 / 7.0 * stiffness;
  params.sliding_friction = 0.5;
  // Tangential dashpot from the same restitution on the tangential spring (pair mass m/2).
  params.tangential_damping =
      dem_test::AnalyticDamping(restitution, 0.5 * m_mean, params.tangential_stiffness);
  // Without rolling resistance a sphere rolling without slip on the flat floor (or on a flat
  // patch of the pile) loses nothing and rolls on for ever -- correct physics, but no rest (a
  // first version of this test found exactly that: a bottom sphere rolling at 0.6 mm/s with
  // omega = v/R after 0.5 s). EPSD2 with the thesis's drum value mu_r = 0.03 (App. C.2) stops it.
  params.rolling_model = RollingModel::kEpsd2;
  params.rolling_friction = 0.03;

  SystemSettings settings;
  settings.box = dem_test::PileBox(spec);
  settings.gravity = Eigen::Vector3d(0, 0, -g);
  const double m_min = dem_test::SphereMass(spec.r_min, spec.density);
  settings.time_step = dem_test::AnalyticCollisionTime(
                           0.5 * m_min, stiffness,
                           dem_test::AnalyticDamping(restitution, 0.5 * m_min, stiffness)) /
                       50.0;
  settings.neighbor_skin = 0.2e-3;
  settings.threads = 1;
  std::vector<WallEntry> walls = {dem_test::PlaneWall(
      "floor", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 1, /*rolling_friction=*/true)};
  DemSystem system(settings, particles, walls, dem_test::UniformPairTable(2, params));
  system.Initialize();

  // Fall from at most 4 cm takes 0.09 s; settle for 0.4 s in total.
  const int64_t steps = static_cast<int64_t>(0.4 / settings.time_step);
  dem_test::RunSteps(system, steps);

  const Particles& p = system.particles();
  double worst_ratio = 0.0;
  for (int32_t i = 0; i < p.size(); ++i) {
    const double kinetic = 0.5 * p.mass[i] * p.velocity[i].squaredNorm() +
                           0.5 * p.angular_velocity[i].squaredNorm() / p.inverse_inertia[i];
    const double bound = kKineticEnergyBoundFactor * p.mass[i] * g * 2.0e-3;
    EXPECT_LT(kinetic, bound) << "particle id " << p.id[i];
    worst_ratio = std::max(worst_ratio, kinetic / bound);
  }
  const Eigen::Vector3d floor_force = system.WallForce(0);
  const double weight = total_mass * g;
  std::printf("statics after %ld steps: worst KE / bound %.3e, floor force z %.6e N vs weight "
              "%.6e N (ratio %.6f), |F_xy| %.2e N, contacts %ld\n",
              static_cast<long>(steps), worst_ratio, floor_force.z(), weight,
              -floor_force.z() / weight, floor_force.head<2>().norm(),
              static_cast<long>(system.ContactCount()));
  // WallForce is the force the particles exert on the wall: pointing down, -z.
  EXPECT_NEAR(-floor_force.z() / weight, 1.0, kWeightTolerance);
  EXPECT_LT(floor_force.head<2>().norm(), kWeightTolerance * weight);
  // A pile, not a gas: every sphere touches something.
  EXPECT_GT(system.ContactCount(), p.size());
}

}  // namespace
}  // namespace granular
