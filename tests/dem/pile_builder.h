// pile_builder.h -- a few hundred polydisperse spheres on a lattice above a floor plane, in a box
// periodic in x and y (used by the statics and determinism tests).
#ifndef TESTS_DEM_PILE_BUILDER_H_
#define TESTS_DEM_PILE_BUILDER_H_

#include <cmath>

#include "granular/common/rng.h"
#include "tests/dem/dem_test_util.h"

namespace granular {
namespace dem_test {

struct PileSpec {
  int count = 300;
  double r_min = 0.9e-3, r_max = 1.1e-3;  // [m]
  double density = 2500.0;                // [kg/m^3]
  double side = 10.0e-3;                  // periodic x, y extent [m]
  double height = 0.08;                   // box z extent [m]
  double speed = 0.1;                     // initial velocity components in [-speed, speed]
  uint64_t seed = 1;
};

// 4 x 4 lattice sites per layer, spacing side/4 = 2.5 mm > 2 r_max, layers 2.5 mm apart from
// z = 1.5 mm: no initial overlaps.
inline Particles BuildPile(const PileSpec& spec, double* total_mass) {
  Rng rng(spec.seed);
  Particles particles;
  const int per_side = 4;
  const double spacing = spec.side / per_side;
  *total_mass = 0.0;
  for (int n = 0; n < spec.count; ++n) {
    const int layer = n / (per_side * per_side);
    const int in_layer = n % (per_side * per_side);
    const double r = rng.Uniform(spec.r_min, spec.r_max);
    const double m = SphereMass(r, spec.density);
    const Eigen::Vector3d x((in_layer % per_side + 0.5) * spacing,
                            (in_layer / per_side + 0.5) * spacing, 1.5e-3 + layer * spacing);
    particles.Add(n, x, r, m, kSphereInertiaFactor, 0, Particles::kFree);
    particles.velocity.back() = Eigen::Vector3d(
        rng.Uniform(-spec.speed, spec.speed), rng.Uniform(-spec.speed, spec.speed),
        rng.Uniform(-spec.speed, spec.speed));
    *total_mass += m;
  }
  return particles;
}

inline PeriodicBox PileBox(const PileSpec& spec) {
  PeriodicBox box;
  box.min = Eigen::Vector3d(0, 0, 0);
  box.max = Eigen::Vector3d(spec.side, spec.side, spec.height);
  box.periodic[0] = box.periodic[1] = true;
  return box;
}

}  // namespace dem_test
}  // namespace granular

#endif  // TESTS_DEM_PILE_BUILDER_H_
