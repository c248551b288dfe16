// liggghts_data_file.h -- reads LIGGGHTS/LAMMPS `atom_style granular|sphere` data files
// (id type diameter density x y z), so users moving over can start from their packings.
#ifndef GRANULAR_SIM_LIGGGHTS_DATA_FILE_H_
#define GRANULAR_SIM_LIGGGHTS_DATA_FILE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"

namespace granular {

struct DataFileAtom {
  int64_t id;
  int type;
  double diameter;  // [m]
  double density;   // [kg/m^3]
  Eigen::Vector3d position;  // [m]
  // From the optional Velocities section (id vx vy vz wx wy wz); zero when absent.
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          // [m/s]
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // [rad/s]
};

struct DataFile {
  Eigen::Vector3d box_min, box_max;
  std::vector<DataFileAtom> atoms;
};

absl::StatusOr<DataFile> ReadLiggghtsDataFile(const std::string& path);

}  // namespace granular

#endif  // GRANULAR_SIM_LIGGGHTS_DATA_FILE_H_
