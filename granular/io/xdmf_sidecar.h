// xdmf_sidecar.h -- the XDMF 2 text that lets ParaView (and VisIt) open a run file's particle
// frames as a temporal collection of point clouds.
//
// The XDMF file holds no data: each frame is a Polyvertex grid whose geometry and attributes
// point at datasets of the HDF5 run file by relative name ("run.h5:/frames/0000003/..."), so
// the pair can be moved together. Open the .xdmf in ParaView with the "Xdmf Reader" (XDMF 2).
#ifndef GRANULAR_IO_XDMF_SIDECAR_H_
#define GRANULAR_IO_XDMF_SIDECAR_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace granular {

// What the sidecar needs to know about one written frame.
struct XdmfFrame {
  int index = 0;      // frame index: the group /frames/<7-digit index>
  double time = 0.0;  // [s]
  int64_t particle_count = 0;
};

// Returns the XDMF document for `frames` of the HDF5 file `h5_file_name` (a name relative to
// the directory of the .xdmf, normally the run file's base name). Each frame with particles
// becomes one grid, in order, with the point attributes radius [m], velocity [m/s],
// angular_velocity [rad/s], mass [kg], id, material_id, shape_id and is_fixed. Frames without
// particles are left out (an empty grid is not valid XDMF). Times are printed as the shortest
// decimal that reads back as the same double, so the output is a deterministic function of the
// input.
std::string XdmfForParticleFrames(const std::string& h5_file_name,
                                  const std::vector<XdmfFrame>& frames);

// The run file's stem, to which its sidecar and tables append their suffixes: "dir/run.h5" ->
// "dir/run". Absent when the path does not end in ".h5" or is nothing but ".h5".
std::optional<std::string> RunFileStem(const std::string& h5_path);

// The sidecar's path for the run file `h5_path`: "dir/run.h5" -> "dir/run.xdmf"; a path
// without a RunFileStem gets ".xdmf" appended.
std::string XdmfPathForRunFile(const std::string& h5_path);

}  // namespace granular

#endif  // GRANULAR_IO_XDMF_SIDECAR_H_
