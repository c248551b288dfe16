// dem_test_util.h -- small helpers shared by the DEM physics tests: analytic formulas written
// out independently of the engine (so a wrong engine formula cannot cancel against itself),
// and builders for the common setups. SI units throughout.
#ifndef TESTS_DEM_DEM_TEST_UTIL_H_
#define TESTS_DEM_DEM_TEST_UTIL_H_

#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

#include "Eigen/Core"
#include "granular/sim/dem_system.h"
#include "gtest/gtest.h"

namespace granular {
namespace dem_test {

inline constexpr double kPiValue = 3.14159265358979323846264338327950288;

// Mass of a solid sphere [kg].
inline double SphereMass(double radius, double density) {
  return density * 4.0 / 3.0 * kPiValue * radius * radius * radius;
}

// Inertia factor c in I = c m r^2: solid sphere 2/5, solid disk (cylinder about its axis) 1/2.
inline constexpr double kSphereInertiaFactor = 0.4;
inline constexpr double kDiskInertiaFactor = 0.5;

// Normal damping giving restitution e for the linear spring-dashpot (thesis §3.3):
//   gamma = -2 ln(e) sqrt(m* k / (pi^2 + ln^2 e)).
inline double AnalyticDamping(double restitution, double effective_mass, double stiffness) {
  const double log_e = std::log(restitution);
  return -2.0 * log_e *
         std::sqrt(effective_mass * stiffness / (kPiValue * kPiValue + log_e * log_e));
}

// Duration of a binary collision of the damped oscillator: half a damped period,
//   t_c = pi / sqrt(k/m* - gamma^2 / (4 m*^2)).
inline double AnalyticCollisionTime(double effective_mass, double stiffness, double gamma) {
  return kPiValue / std::sqrt(stiffness / effective_mass -
                              gamma * gamma / (4.0 * effective_mass * effective_mass));
}

// Contact law with damping from restitution (absolute_normal_damping < 0 selects it).
inline PairParameters RestitutionContact(double normal_stiffness, double restitution) {
  PairParameters params;
  params.normal_stiffness = normal_stiffness;
  params.absolute_normal_damping = -1.0;
  params.restitution = restitution;
  return params;
}

// The determinism tests' frictional law: restitution damping, k_t = 2/7 k_n, sliding friction
// 0.5 and EPSD2 rolling resistance 0.05, so that every force and torque term is exercised.
inline PairParameters FrictionalRollingContact(double normal_stiffness, double restitution) {
  PairParameters params = RestitutionContact(normal_stiffness, restitution);
  params.tangential_stiffness = 2.0 / 7.0 * normal_stiffness;
  params.sliding_friction = 0.5;
  params.rolling_model = RollingModel::kEpsd2;
  params.rolling_friction = 0.05;
  return params;
}

// Time step = the damped contact time of two spheres of mass `mass` / 50.
inline double FiftiethOfCollisionTime(double mass, double normal_stiffness, double restitution) {
  const double effective_mass = 0.5 * mass;
  return AnalyticCollisionTime(effective_mass, normal_stiffness,
                               AnalyticDamping(restitution, effective_mass, normal_stiffness)) /
         50.0;
}

// A pair table where every material pair uses `params`.
inline PairTable UniformPairTable(int material_count, const PairParameters& params) {
  PairTable table(material_count);
  for (int a = 0; a < material_count; ++a) {
    for (int b = a; b < material_count; ++b) table.Set(a, b, params);
  }
  return table;
}

// An infinite plane wall of material `material`.
inline WallEntry PlaneWall(const std::string& name, const Eigen::Vector3d& point,
                           const Eigen::Vector3d& normal, int32_t material,
                           bool rolling_friction = false) {
  WallEntry wall;
  wall.name = name;
  wall.geometry = Wall::Plane(point, normal);
  wall.material = material;
  wall.rolling_friction = rolling_friction;
  return wall;
}

// Bitwise equality of two arrays (determinism tests: "the same bits", not "close").
template <typename T>
bool SameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// The state a determinism test compares: every particle's motion at the end, sorted by id,
// and the pair contacts summed over the steps.
struct Trajectory {
  std::vector<Eigen::Vector3d> positions, velocities, angular_velocities;
  int64_t contacts = 0;
};

// Copies `system`'s final positions and velocities into `trajectory` (contacts untouched).
inline void RecordFinalState(const DemSystem& system, Trajectory* trajectory) {
  const Snapshot snapshot = system.MakeSnapshot(false);  // sorted by id
  trajectory->positions = snapshot.particles.positions;
  trajectory->velocities = snapshot.particles.velocities;
  trajectory->angular_velocities = snapshot.particles.angular_velocities;
}

inline void ExpectSameTrajectory(const Trajectory& a, const Trajectory& b, const char* what) {
  EXPECT_TRUE(SameBits(a.positions, b.positions)) << what << ": positions differ";
  EXPECT_TRUE(SameBits(a.velocities, b.velocities)) << what << ": velocities differ";
  EXPECT_TRUE(SameBits(a.angular_velocities, b.angular_velocities))
      << what << ": angular velocities differ";
  EXPECT_EQ(a.contacts, b.contacts) << what;
}

// A closed (non-periodic) box of half-width `half` around the origin.
inline PeriodicBox OpenBox(double half) {
  PeriodicBox box;
  box.min = Eigen::Vector3d::Constant(-half);
  box.max = Eigen::Vector3d::Constant(half);
  return box;
}

// Index of the particle with id `id` in the engine's current memory order (the engine
// permutes particles at every neighbour-list rebuild).
inline int32_t IndexOfId(const Particles& particles, int64_t id) {
  for (int32_t i = 0; i < particles.size(); ++i) {
    if (particles.id[i] == id) return i;
  }
  return -1;
}

// Runs `steps` steps, failing the test on the first guard error.
inline void RunSteps(DemSystem& system, int64_t steps) {
  for (int64_t s = 0; s < steps; ++s) {
    const absl::Status status = system.Step();
    ASSERT_TRUE(status.ok()) << status.ToString();
  }
}

}  // namespace dem_test
}  // namespace granular

#endif  // TESTS_DEM_DEM_TEST_UTIL_H_
