// mesh_dependency.h -- thesis Appendix A (Figs. A.1-A.3): two identical frictional disks of
// radius R stacked between rigid walls (2D), DEM against LS-DEM with N surface nodes per disk
// under each LS contact rule (eq. 2.5-2.6 sum, A.2 max-penetration, area-weighted).
//
//   Displacement control: the top wall moves down at a constant small speed (quasi-static,
//   centred damped integrator with global damping, eq. 2.11-2.16); |F| of the disk-disk contact
//   is recorded against the wall displacement Δ. DEM: three equal springs in series (wall-disk,
//   disk-disk, disk-wall), so F = k_n Δ / 3 with k_n = π/4 E* L (eq. 2.9-2.10).
//   Force control: a constant body force on the top disk (gravity on both disks, g = load / m,
//   so the disk-disk contact carries exactly the top disk's weight) until rest; equilibrium
//   fixes |F| = load for every rule and N, and the penetration follows.
//
// Penetrations reported per state: the centre-based d = 2R − |r₁ − r₂| (the thesis's DEM d),
// the node sum d = Σ_z d_z over all penetrating nodes (the thesis's LS-DEM d) and the deepest
// node's d_max, both from DetectLevelSetContact at the state's poses. SI units.
#ifndef STUDIES_APPA_MESH_DEPENDENCY_MESH_DEPENDENCY_H_
#define STUDIES_APPA_MESH_DEPENDENCY_MESH_DEPENDENCY_H_

#include <map>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "proto/mesh_dependency.pb.h"

namespace granular {

// Errors name the field, its value and the allowed range.
absl::Status ValidateMeshDependency(const proto::MeshDependencyStudy& study);

// k_n = π/4 E* L with E* = E / (2 (1 − ν²)) (identical bodies) [N/m].
double MeshDependencyNormalStiffness(const proto::MeshDependencyStudy& study);

struct MeshDependencyState {
  double wall_displacement = 0.0;       // Δ [m] (force control: 0)
  double force = 0.0;                   // |F| of the disk-disk contact [N]
  double centre_penetration = 0.0;      // 2R − |r₁ − r₂| [m]
  double node_sum_penetration = 0.0;    // Σ_z d_z (LS only) [m]
  double max_node_penetration = 0.0;    // max_z d_z (LS only) [m]
  int penetrating_nodes = 0;            // P (LS only, both directions)
};

struct MeshDependencyCase {
  std::string rule;  // "dem", "sum", "max", "area"
  int nodes = 0;     // 0 for DEM
  std::string label() const;  // "dem" or "<rule>_n<N>"
};

// The loading curve of one case under displacement control (`curve_samples` + 1 rows from
// Δ = 0 to the final displacement) and its state at the probe displacement.
struct DisplacementRun {
  std::vector<MeshDependencyState> curve;
  MeshDependencyState probe;
};
absl::StatusOr<DisplacementRun> RunDisplacementControl(const proto::MeshDependencyStudy& study,
                                                       const MeshDependencyCase& run_case);

// The rest state of one case under a constant load [N] on the top disk.
absl::StatusOr<MeshDependencyState> RunForceControl(const proto::MeshDependencyStudy& study,
                                                    const MeshDependencyCase& run_case,
                                                    double load);

// Every case (DEM, then rule × node count): scalar observables (see README.md) and the CSV
// tables "displacement_control.csv" and "force_control.csv".
struct MeshDependencyResults {
  std::map<std::string, double> scalars;
  std::map<std::string, std::string> text_files;
};
absl::StatusOr<MeshDependencyResults> RunMeshDependencyStudy(
    const proto::MeshDependencyStudy& study, bool quiet);

}  // namespace granular

#endif  // STUDIES_APPA_MESH_DEPENDENCY_MESH_DEPENDENCY_H_
