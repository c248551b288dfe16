// coarse_grain.h -- time-averaged coarse-grained fields on the drum-centre grid of thesis §3.3.
//
// Grid: points spaced d̄ in x (across the drum width) and z (depth, into the bed) in a frame F
// at the drum centre with y along the local free surface (downstream); the caller builds F
// (analysis/region) and may give it the drum's angular velocity so that velocities are relative
// to the rotating drum. Around each grid point a box L_x × L_y × L_z (2 d̄ × 20 d̄ × 2 d̄) centred
// at y = y_center. Per box, over all snapshots added (time average; particles counted in every
// box whose closed extent holds their centroid, so neighbouring boxes overlap by 50 %):
//
//   v        = Σ m v / Σ m                                mass-weighted mean velocity (frame F)
//   δv       = sqrt(Σ m |v|² / Σ m − |v|²)                velocity fluctuation about that mean
//   γ̇_ij     = (v_i,j + v_j,i)/2, ∂_y ≡ 0                 finite differences of the box-velocity
//              field between neighbouring grid points (central inside, one-sided at edges; a
//              grid with one x value is taken uniform in x)
//   γ̇^d      = γ̇ − (tr γ̇/3) I,  |γ̇^d| = sqrt(2 γ̇^d:γ̇^d)
//   σ        = Σ_snapshots Σ_c sym(f^c ⊗ b^c) / (V N_snapshots)     eq. 2.7, contact point in box;
//              V the part of the box inside the particle space (options.particle_space)
//   P, τ, μ  from the time-averaged σ (analysis/stress)
//   I        = |γ̇^d| d̄ sqrt(ρ_s/P)
//   Z        = Σ contacts of the box's particles / Σ particles   (analysis/coordination)
//   |γ̇^d|/2Ω with Ω = ω/2π the rotation rate in turns per second (Appendix C.5: "local
//              deformation", shear accumulated over half a drum turn)
//   φ        = Σ V_particle / Σ V_cell over the box's particles (radical Voronoi, analysis/voronoi)
//   χ^c, χ^f pooled over all contacts of all snapshots in the box (eq. 3.1); θ_c, θ_f the major
//              in-plane axes in the flow plane (default: frame y-z, the shear plane), δθ folded
//              into [0, π/2]; a_c, a_f their 3D deviatoric anisotropies (analysis/fabric)
//   α        = angle between the major axes of s and γ̇^d (analysis/stress:codirectionality,
//              App. C.5), both from the time-averaged fields
//
// Any value that is undefined in a box (no particles, no contacts, P <= 0, isotropic fabric, a
// neighbour missing for the gradient) is std::nullopt, never NaN.
#ifndef ANALYSIS_COARSE_GRAIN_COARSE_GRAIN_H_
#define ANALYSIS_COARSE_GRAIN_COARSE_GRAIN_H_

#include <functional>
#include <optional>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "analysis/fabric/fabric.h"
#include "analysis/region/region.h"
#include "analysis/voronoi/voronoi.h"
#include "granular/io/snapshot.h"

namespace granular::analysis {

struct CoarseGrainGrid {
  Frame frame;
  std::vector<double> x_values;  // [m] in F, strictly increasing
  std::vector<double> z_values;  // [m] in F (depth), strictly increasing
  double y_center = 0.0;         // [m]
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  // (L_x, L_y, L_z) [m]

  int x_count() const { return static_cast<int>(x_values.size()); }
  int z_count() const { return static_cast<int>(z_values.size()); }
  int index(int ix, int iz) const { return ix + x_count() * iz; }
};

// §3.3's grid: x from x_first to x_last and z from 0 to max_depth, both in steps of d̄, boxes
// 2 d̄ × 20 d̄ × 2 d̄. E.g. W/d̄ ≈ 21: x_first = −8 d̄, x_last = 9 d̄, max_depth = 100 d̄.
absl::StatusOr<CoarseGrainGrid> DrumCentreGrid(const Frame& frame, double mean_diameter,
                                               double x_first, double x_last, double max_depth);

struct CoarseGrainOptions {
  double mean_diameter = 0.0;  // d̄ [m], > 0
  double solid_density = 0.0;  // ρ_s [kg/m^3], > 0 (I needs it)
  std::optional<double> drum_angular_speed;  // ω [rad/s]; absent: no local deformation
  bool compute_volume_fraction = true;
  // Voronoi container; absent: the snapshot's domain box and periodic flags.
  std::optional<VoronoiContainer> voronoi_container;
  // The space the particles can occupy (usually the Voronoi container: the domain box with its
  // faces on the flat walls). A box reaching past one of its non-periodic faces along a frame
  // axis that lies along that face's normal takes the part of its volume inside as V in σ: the
  // contacts beyond a wall are missing, not zero-force. Along other axes boxes count whole.
  // Absent: every box's whole volume.
  std::optional<VoronoiContainer> particle_space;
  ContactFilter contact_filter;
  // Flow plane for θ_c, θ_f: frame axes (0 = x, 1 = y, 2 = z); angle from u towards v.
  int flow_plane_u = 1;
  int flow_plane_v = 2;
  double degeneracy_tolerance = kDefaultDegeneracyTolerance;
};

struct BoxFields {
  double x = 0.0, z = 0.0;  // grid point [m] in F
  double volume = 0.0;      // V of σ [m^3]: the part of the box inside the particle space
  double mean_particle_count = 0.0;  // per snapshot
  std::optional<Eigen::Vector3d> velocity;  // [m/s] in F
  std::optional<double> speed;              // |v|
  std::optional<double> velocity_fluctuation;  // δv [m/s]
  std::optional<Eigen::Matrix3d> shear_rate;   // γ̇ [1/s] in F
  std::optional<Eigen::Matrix3d> shear_rate_deviator;
  std::optional<double> shear_rate_magnitude;  // |γ̇^d| [1/s]
  std::optional<Eigen::Matrix3d> stress;       // σ [Pa] in F
  std::optional<Eigen::Matrix3d> stress_deviator;  // s = σ + P I [Pa]
  std::optional<double> pressure;              // P [Pa]
  std::optional<double> shear_stress;          // τ [Pa]
  std::optional<double> friction_ratio;        // μ
  std::optional<double> inertial_number;       // I
  std::optional<double> coordination_number;   // Z
  std::optional<double> local_deformation;     // |γ̇^d|/2Ω
  std::optional<double> volume_fraction;       // φ
  std::optional<FabricTensors> fabric;         // χ^c, χ^f in F
  std::optional<double> theta_c, theta_f;      // [rad] in [0, π), flow plane
  std::optional<double> misalignment;          // δθ [rad] in [0, π/2]
  // δθ of each snapshot's own χ^c, χ^f in the box, averaged over the snapshots that define it
  // [rad]: §3.3 averages "instantaneous" coarse-grained values in time. With few contacts per
  // box and frame it exceeds the δθ of the time-averaged tensors (the field above), since each
  // frame's axes scatter and |θ_c − θ_f| cannot be negative, so both are kept.
  std::optional<double> misalignment_per_snapshot;
  // The same two rules with δθ between the 3D major axes of χ^c and χ^f (MajorAxisMisalignment)
  // instead of their flow-plane restrictions: §3.4 names no plane, and out-of-plane scatter of
  // a frame's axes adds to this one only.
  std::optional<double> misalignment_3d;               // [rad] in [0, π/2]
  std::optional<double> misalignment_3d_per_snapshot;  // [rad]
  // 3D deviatoric anisotropies of the time-averaged χ^c and χ^f (DeviatoricAnisotropy): how
  // sharply each tensor picks its major axis, which sets how much a frame's axes scatter.
  std::optional<double> contact_anisotropy;
  std::optional<double> force_anisotropy;
  // α [rad] in [0, π/2]: misalignment of the major axes of s and γ̇^d (App. C.5, Fig. C.5).
  std::optional<double> codirectionality_misalignment;
};

struct CoarseGrainedFields {
  CoarseGrainGrid grid;
  int snapshot_count = 0;
  std::vector<BoxFields> boxes;  // grid.index(ix, iz)
  const BoxFields& at(int ix, int iz) const { return boxes[grid.index(ix, iz)]; }
};

// Adds snapshots one at a time (so long runs need not sit in memory) and finishes the fields.
class CoarseGrainAccumulator {
 public:
  // Fails on a malformed grid or options.
  static absl::StatusOr<CoarseGrainAccumulator> Create(const CoarseGrainGrid& grid,
                                                       const CoarseGrainOptions& options);
  absl::Status Add(const Snapshot& snapshot);
  // Fails if no snapshot was added.
  absl::StatusOr<CoarseGrainedFields> Finish() const;

 private:
  struct BoxSums {
    double particle_count = 0.0;
    double mass = 0.0;
    Eigen::Vector3d momentum = Eigen::Vector3d::Zero();
    double mass_speed_squared = 0.0;
    Eigen::Matrix3d stress_moment = Eigen::Matrix3d::Zero();
    double contact_endpoints = 0.0;  // Σ Z_p
    double solid_volume = 0.0, cell_volume = 0.0;
    int volume_particles = 0;
    FabricAccumulator fabric;
    double snapshot_misalignment_sum = 0.0;  // Σ over snapshots of that snapshot's δθ [rad]
    int snapshot_misalignment_count = 0;
    double snapshot_misalignment_3d_sum = 0.0;  // the same for the 3D-axis δθ
    int snapshot_misalignment_3d_count = 0;
  };
  CoarseGrainAccumulator(const CoarseGrainGrid& grid, const CoarseGrainOptions& options)
      : grid_(grid), options_(options), sums_(grid.x_values.size() * grid.z_values.size()) {}
  // Grid indices [begin, end) whose box covers coordinate `value` along a sorted axis.
  static std::pair<int, int> CoveringRange(const std::vector<double>& centers, double half,
                                           double value);
  CoarseGrainGrid grid_;
  CoarseGrainOptions options_;
  std::vector<BoxSums> sums_;
  int snapshot_count_ = 0;
};

// All snapshots at once.
absl::StatusOr<CoarseGrainedFields> CoarseGrain(const std::vector<Snapshot>& snapshots,
                                                const CoarseGrainGrid& grid,
                                                const CoarseGrainOptions& options);

// Drum-width (x) average of one field per depth, with its across-width spread.
struct WidthAverage {
  double z = 0.0;
  std::optional<double> mean;  // over the x with a defined value
  double spread = 0.0;         // population standard deviation across x (0 for one value)
  int count = 0;               // x values with a defined value
};

std::vector<WidthAverage> WidthAveraged(
    const CoarseGrainedFields& fields,
    const std::function<std::optional<double>(const BoxFields&)>& field);

}  // namespace granular::analysis

#endif  // ANALYSIS_COARSE_GRAIN_COARSE_GRAIN_H_
