// stationary_walls.h -- the plane walls of a study that stay where the config puts them for the
// whole run, as planes whose normal points to the particles' side. Post-processing bounds
// Voronoi cells by them (a drum's rear plane and front glass), so a run's analysis can recover
// them from the config it stored instead of asking the user for the wall positions.
#ifndef GRANULAR_SIM_STATIONARY_WALLS_H_
#define GRANULAR_SIM_STATIONARY_WALLS_H_

#include <vector>

#include "Eigen/Geometry"
#include "proto/study.pb.h"

namespace granular {

// The study's plane walls that do not move: no translation, no removal, and a rotation, if
// any, about an axis along the plane's normal (a plane turning about its own normal sweeps no
// space). Each with a unit normal; walls with a zero normal are skipped. Plates and cylinders
// are not planes and are left out.
std::vector<Eigen::Hyperplane<double, 3>> StationaryPlaneWalls(const proto::Study& study);

}  // namespace granular

#endif  // GRANULAR_SIM_STATIONARY_WALLS_H_
