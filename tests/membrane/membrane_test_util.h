// membrane_test_util.h -- builders for membrane integration tests: a box membrane's members
// added to a particle set as free spheres. SI units.
#ifndef TESTS_MEMBRANE_MEMBRANE_TEST_UTIL_H_
#define TESTS_MEMBRANE_MEMBRANE_TEST_UTIL_H_

#include <algorithm>
#include <cstdint>
#include <limits>

#include "Eigen/Core"
#include "granular/boundary/membrane.h"
#include "granular/sim/dem_system.h"
#include "gtest/gtest.h"
#include "tests/dem/dem_test_util.h"

namespace granular {
namespace membrane_test {

// Builds `spec` (the test inputs are fixed, so a failure is a test bug) and appends its members
// with ids from `first_id` as free solid spheres of `density` [kg/m³] and `material`.
inline Membrane AddBoxMembrane(const BoxMembraneSpec& spec, int64_t first_id, double density,
                               int32_t material, Particles* particles) {
  const absl::StatusOr<BoxMembrane> built = BuildBoxMembrane(spec, first_id);
  EXPECT_TRUE(built.ok()) << built.status();
  const double mass = dem_test::SphereMass(built->sphere_radius, density);
  for (size_t k = 0; k < built->positions.size(); ++k) {
    particles->Add(built->membrane.member_ids[k], built->positions[k], built->sphere_radius, mass,
                   dem_test::kSphereInertiaFactor, material, Particles::kFree);
  }
  return built->membrane;
}

// Current extent of the membrane's member centres along `axis` [m].
inline double MemberExtent(const DemSystem& system, int membrane, int axis) {
  double low = std::numeric_limits<double>::max();
  double high = std::numeric_limits<double>::lowest();
  const Particles& p = system.particles();
  for (int64_t id : system.membranes()[membrane].member_ids) {
    const double x = p.position[dem_test::IndexOfId(p, id)][axis];
    low = std::min(low, x);
    high = std::max(high, x);
  }
  return high - low;
}

}  // namespace membrane_test
}  // namespace granular

#endif  // TESTS_MEMBRANE_MEMBRANE_TEST_UTIL_H_
