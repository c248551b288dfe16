// granular_analyze -- command-line front end to analysis/: reads a run (HDF5, through
// granular::RunReader) and prints tables or writes CSV.
//
//   bazel run //analysis:granular_analyze -- <command> <run.h5> [--flags]
//
// Commands (every per-frame command honours --first_frame, --last_frame, --frame_stride):
//   stress        σ, P, τ, μ per frame over --box_center/--box_size (world; default: the
//                 particle space of coarse_grain: the domain box with its faces on the
//                 run's stationary plane walls, or --voronoi_min/--voronoi_max)
//   fabric        χ^c, χ^f principal data, θ_c, θ_f in the (--plane_u, --plane_v) plane, δθ
//   coordination  ⟨Z⟩ per frame (non-fixed particles)
//   polar         polar diagram (--bins) of the last selected frame in the plane
//   repose        --mode=pile: θ_r of a heap (--geometry conical|wedge, --up, --wedge_normal)
//                 --mode=dynamic: θ_d per frame from a rendered 288×288 px image
//                 (--image_center, --image_column_axis, --image_up_axis, --image_max_depth)
//   coarse_grain  §3.3 drum-centre fields over the selected frames in the frame
//                 (--origin, --x_axis, --y_axis, --z_axis, --frame_angular_velocity), then the
//                 drum-width averages and the layer detection of analysis/layers; δθ is the
//                 thesis's rule (3D major axes per frame, then averaged; the per-box CSV has
//                 the flow-plane angles of the time-averaged tensors beside it), α the
//                 misalignment of s and γ̇^d (App. C.5); φ's Voronoi cells, and the boxes'
//                 volumes for σ, in the run's domain box with its faces on the stationary
//                 plane walls of the config the run stored (--voronoi_walls=false: the box
//                 alone), or in --voronoi_min/--voronoi_max
//   wall_velocity v_yw(z) near the wall (--wall_point, --wall_normal)
// Angles are printed in degrees; everything else in SI units. Undefined values print as "-".
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "Eigen/Core"
#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "analysis/coarse_grain/coarse_grain.h"
#include "analysis/coarse_grain/wall_velocity.h"
#include "analysis/coordination/coordination.h"
#include "analysis/fabric/fabric.h"
#include "analysis/layers/layers.h"
#include "analysis/polar/polar.h"
#include "analysis/region/region.h"
#include "analysis/repose/dynamic_angle.h"
#include "analysis/repose/pile_angle.h"
#include "analysis/stress/stress.h"
#include "analysis/table/table.h"
#include "analysis/voronoi/voronoi.h"
#include "granular/common/constants.h"
#include "granular/common/status_macros.h"
#include "granular/io/hdf5_reader.h"
#include "granular/io/snapshot.h"
#include "granular/sim/stationary_walls.h"
#include "granular/sim/study_config.h"

ABSL_FLAG(std::string, csv, "", "Write the main table to this CSV file as well.");
ABSL_FLAG(int, first_frame, 0, "First frame to analyse.");
ABSL_FLAG(int, last_frame, -1, "Last frame to analyse (-1: the last one).");
ABSL_FLAG(int, frame_stride, 1, "Analyse every n-th frame.");
ABSL_FLAG(std::string, box_center, "",
          "Region centre x,y,z [m] (world); empty: the domain box (stress: the particle "
          "space, see --voronoi_min).");
ABSL_FLAG(std::string, box_size, "",
          "Region edge lengths x,y,z [m] (world); empty: the domain box (stress: the particle "
          "space, see --voronoi_min).");
ABSL_FLAG(std::string, plane_u, "1,0,0", "First in-plane axis for angles (world).");
ABSL_FLAG(std::string, plane_v, "0,0,1", "Second in-plane axis for angles (world).");
ABSL_FLAG(double, degeneracy_tolerance, granular::analysis::kDefaultDegeneracyTolerance,
          "Relative eigenvalue gap below which a principal direction is undefined.");
ABSL_FLAG(int, bins, 36, "Angular bins of the polar diagram.");
ABSL_FLAG(std::string, mode, "pile", "repose: pile or dynamic.");
ABSL_FLAG(std::string, geometry, "conical", "repose --mode=pile: conical or wedge.");
ABSL_FLAG(std::string, up, "0,0,1", "Upward direction (against gravity).");
ABSL_FLAG(std::string, wedge_normal, "1,0,0", "Horizontal direction across a wedge pile.");
ABSL_FLAG(std::string, image_center, "0,0,0", "Image centre [m] (world).");
ABSL_FLAG(std::string, image_column_axis, "1,0,0", "Image x axis (world).");
ABSL_FLAG(std::string, image_up_axis, "0,0,1", "Image up axis (world).");
ABSL_FLAG(double, image_max_depth, 0.0, "Draw only particles this close to the image plane [m]; 0: all.");
ABSL_FLAG(std::string, origin, "0,0,0", "Analysis frame origin [m] (world): the drum centre.");
ABSL_FLAG(std::string, x_axis, "1,0,0", "Analysis frame x axis (world): across the drum width.");
ABSL_FLAG(std::string, y_axis, "0,-1,0",
          "Analysis frame y axis (world): downstream, along the free surface (the default "
          "completes the default x and z to a right-handed frame, downstream for a drum "
          "turning about +x).");
ABSL_FLAG(std::string, z_axis, "0,0,-1", "Analysis frame z axis (world): into the bed.");
ABSL_FLAG(std::string, frame_angular_velocity, "0,0,0", "Frame (drum) angular velocity [rad/s] (world).");
ABSL_FLAG(double, mean_diameter, 1.125e-3, "Mean particle diameter d̄ [m].");
ABSL_FLAG(double, solid_density, 2450.0, "Particle material density ρ_s [kg/m^3].");
ABSL_FLAG(double, x_first_d, -8.0, "coarse_grain: first grid x [d̄].");
ABSL_FLAG(double, x_last_d, 9.0, "coarse_grain: last grid x [d̄].");
ABSL_FLAG(double, max_depth_d, 100.0, "coarse_grain / wall_velocity: deepest grid z [d̄].");
ABSL_FLAG(bool, voronoi, true, "coarse_grain: compute φ from the radical Voronoi tessellation.");
ABSL_FLAG(std::string, voronoi_min, "",
          "coarse_grain: low corner x,y,z [m] (world) of the particle space (the Voronoi "
          "container, which also bounds the boxes' volumes for sigma; stress without a box: "
          "its region and volume); empty: the run's domain "
          "box (with --voronoi_walls, its faces on the run's flat walls). A non-periodic face "
          "clips the cells there: put it on a flat wall (the drum's rear plane, its front glass) "
          "so that the beads against the wall get cells bounded by it, not reaching to the "
          "domain box beyond.");
ABSL_FLAG(std::string, voronoi_max, "",
          "coarse_grain: high corner x,y,z [m] (world) of the particle space; empty: the "
          "run's domain box (see --voronoi_min). On a periodic axis the two corners also set "
          "the period the cells wrap with: give the run's domain box values on that axis.");
ABSL_FLAG(bool, voronoi_walls, true,
          "coarse_grain and stress, without --voronoi_min/--voronoi_max: move the domain box's "
          "non-periodic faces in to the plane walls along them that stay put in the config the "
          "run stored (a drum's rear plane and front glass), as the ch3 study does; false: the "
          "domain box as it is.");
ABSL_FLAG(std::string, wall_point, "0,0,0", "wall_velocity: a point on the wall plane [m].");
ABSL_FLAG(std::string, wall_normal, "1,0,0", "wall_velocity: the wall plane normal.");

namespace granular::analysis {
namespace {

constexpr double kDegrees = 1.0 / kDegreesToRadians;

std::optional<double> Degrees(const std::optional<double>& radians) {
  if (!radians.has_value()) return std::nullopt;
  return *radians * kDegrees;
}

absl::StatusOr<Eigen::Vector3d> ParseVector(const std::string& flag, const std::string& text) {
  const std::vector<std::string> parts = absl::StrSplit(text, ',');
  Eigen::Vector3d value;
  if (parts.size() != 3) {
    return absl::InvalidArgumentError(absl::StrCat("--", flag, " must be x,y,z; got '", text, "'"));
  }
  for (int i = 0; i < 3; ++i) {
    if (!absl::SimpleAtod(parts[i], &value[i])) {
      return absl::InvalidArgumentError(absl::StrCat("--", flag, ": '", parts[i], "' is not a number"));
    }
  }
  return value;
}

absl::Status Emit(const Table& table) {
  std::cout << table.ToAligned();
  const std::string csv = absl::GetFlag(FLAGS_csv);
  if (!csv.empty()) {
    RETURN_IF_ERROR(table.WriteCsv(csv));
    std::cout << "wrote " << csv << "\n";
  }
  return absl::OkStatus();
}

absl::StatusOr<std::vector<int>> SelectedFrames(const RunReader& reader) {
  const int count = reader.frame_count();
  const int first = absl::GetFlag(FLAGS_first_frame);
  const int last = absl::GetFlag(FLAGS_last_frame) < 0 ? count - 1 : absl::GetFlag(FLAGS_last_frame);
  const int stride = absl::GetFlag(FLAGS_frame_stride);
  if (stride < 1 || first < 0 || last >= count || first > last) {
    return absl::OutOfRangeError(absl::StrCat("frames ", first, "..", last, " step ", stride,
                                              " do not fit a run of ", count, " frames"));
  }
  std::vector<int> frames;
  for (int i = first; i <= last; i += stride) frames.push_back(i);
  return frames;
}

absl::StatusOr<Region> RegionFromFlags(const Snapshot& snapshot) {
  if (absl::GetFlag(FLAGS_box_center).empty() && absl::GetFlag(FLAGS_box_size).empty()) {
    return DomainRegion(snapshot);
  }
  Region region;
  ASSIGN_OR_RETURN(region.center_F, ParseVector("box_center", absl::GetFlag(FLAGS_box_center)));
  ASSIGN_OR_RETURN(region.size_F, ParseVector("box_size", absl::GetFlag(FLAGS_box_size)));
  return region;
}

absl::StatusOr<Frame> FrameFromFlags() {
  ASSIGN_OR_RETURN(const Eigen::Vector3d origin, ParseVector("origin", absl::GetFlag(FLAGS_origin)));
  ASSIGN_OR_RETURN(const Eigen::Vector3d x, ParseVector("x_axis", absl::GetFlag(FLAGS_x_axis)));
  ASSIGN_OR_RETURN(const Eigen::Vector3d y, ParseVector("y_axis", absl::GetFlag(FLAGS_y_axis)));
  ASSIGN_OR_RETURN(const Eigen::Vector3d z, ParseVector("z_axis", absl::GetFlag(FLAGS_z_axis)));
  ASSIGN_OR_RETURN(Frame frame, FrameFromAxes(origin, x, y, z));
  ASSIGN_OR_RETURN(frame.angular_velocity_W,
                   ParseVector("frame_angular_velocity", absl::GetFlag(FLAGS_frame_angular_velocity)));
  return frame;
}

absl::Status RunFabric(const RunReader& reader) {
  ASSIGN_OR_RETURN(const std::vector<int> frames, SelectedFrames(reader));
  ASSIGN_OR_RETURN(const Eigen::Vector3d u, ParseVector("plane_u", absl::GetFlag(FLAGS_plane_u)));
  ASSIGN_OR_RETURN(const Eigen::Vector3d v, ParseVector("plane_v", absl::GetFlag(FLAGS_plane_v)));
  const double tolerance = absl::GetFlag(FLAGS_degeneracy_tolerance);
  Table table({"frame", "time_s", "contacts", "theta_c_deg", "theta_f_deg", "delta_theta_deg",
               "a_c", "a_f", "chi_c_major", "chi_f_major"});
  for (const int i : frames) {
    ASSIGN_OR_RETURN(const Snapshot snapshot, reader.ReadFrame(i));
    ASSIGN_OR_RETURN(const Region region, RegionFromFlags(snapshot));
    const absl::StatusOr<FabricTensors> fabric = ComputeFabric(snapshot, region);
    if (!fabric.ok()) {
      std::cerr << "frame " << i << ": " << fabric.status().message() << "\n";
      table.AddRow({double(i), snapshot.time, 0.0, {}, {}, {}, {}, {}, {}, {}});
      continue;
    }
    const std::optional<double> theta_c = MajorAngleInPlane(fabric->chi_c, u, v, tolerance);
    const std::optional<double> theta_f = MajorAngleInPlane(fabric->chi_f, u, v, tolerance);
    std::optional<double> delta;
    if (theta_c && theta_f) delta = FoldedMisalignment(*theta_c, *theta_f);
    const absl::StatusOr<double> a_c = DeviatoricAnisotropy(fabric->chi_c, snapshot.dimension);
    const absl::StatusOr<double> a_f = DeviatoricAnisotropy(fabric->chi_f, snapshot.dimension);
    table.AddRow({double(i), snapshot.time, double(fabric->contact_count), Degrees(theta_c),
                  Degrees(theta_f), Degrees(delta),
                  a_c.ok() ? std::optional<double>(*a_c) : std::nullopt,
                  a_f.ok() ? std::optional<double>(*a_f) : std::nullopt,
                  ComputePrincipalAxes(fabric->chi_c).eigenvalues[2],
                  ComputePrincipalAxes(fabric->chi_f).eigenvalues[2]});
  }
  return Emit(table);
}

absl::Status RunCoordination(const RunReader& reader) {
  ASSIGN_OR_RETURN(const std::vector<int> frames, SelectedFrames(reader));
  Table table({"frame", "time_s", "mean_Z"});
  for (const int i : frames) {
    ASSIGN_OR_RETURN(const Snapshot snapshot, reader.ReadFrame(i));
    const absl::StatusOr<double> z = MeanCoordinationNumber(snapshot);
    table.AddRow({double(i), snapshot.time, z.ok() ? std::optional<double>(*z) : std::nullopt});
  }
  return Emit(table);
}

absl::Status RunPolar(const RunReader& reader) {
  ASSIGN_OR_RETURN(const std::vector<int> frames, SelectedFrames(reader));
  ASSIGN_OR_RETURN(const Snapshot snapshot, reader.ReadFrame(frames.back()));
  ASSIGN_OR_RETURN(const Region region, RegionFromFlags(snapshot));
  ASSIGN_OR_RETURN(const Eigen::Vector3d u, ParseVector("plane_u", absl::GetFlag(FLAGS_plane_u)));
  ASSIGN_OR_RETURN(const Eigen::Vector3d v, ParseVector("plane_v", absl::GetFlag(FLAGS_plane_v)));
  ASSIGN_OR_RETURN(const std::vector<PolarBin> bins,
                   ComputePolarDiagram(snapshot, region, u, v, absl::GetFlag(FLAGS_bins)));
  Table table({"angle_begin_deg", "angle_end_deg", "count", "density_per_rad", "mean_force_N",
               "mean_eta"});
  for (const PolarBin& bin : bins) {
    table.AddRow({bin.angle_begin * kDegrees, bin.angle_end * kDegrees, double(bin.contact_count),
                  bin.probability_density, bin.mean_force_magnitude,
                  bin.mean_friction_mobilisation});
  }
  std::cout << "frame " << frames.back() << ", t = " << snapshot.time << " s\n";
  return Emit(table);
}

absl::Status RunRepose(const RunReader& reader) {
  ASSIGN_OR_RETURN(const std::vector<int> frames, SelectedFrames(reader));
  const std::string mode = absl::GetFlag(FLAGS_mode);
  if (mode == "pile") {
    PileAngleOptions options;
    ASSIGN_OR_RETURN(options.up, ParseVector("up", absl::GetFlag(FLAGS_up)));
    ASSIGN_OR_RETURN(options.wedge_normal, ParseVector("wedge_normal", absl::GetFlag(FLAGS_wedge_normal)));
    const std::string geometry = absl::GetFlag(FLAGS_geometry);
    if (geometry != "conical" && geometry != "wedge") {
      return absl::InvalidArgumentError("--geometry must be conical or wedge, got " + geometry);
    }
    options.geometry = geometry == "wedge" ? PileGeometry::kWedge : PileGeometry::kConical;
    Table table({"frame", "time_s", "theta_r_deg", "theta_r_error_deg", "flank_bins", "peak_m"});
    for (const int i : frames) {
      ASSIGN_OR_RETURN(const Snapshot snapshot, reader.ReadFrame(i));
      const absl::StatusOr<PileAngle> angle = PileReposeAngle(snapshot, options);
      if (!angle.ok()) {
        std::cerr << "frame " << i << ": " << angle.status().message() << "\n";
        table.AddRow({double(i), snapshot.time, {}, {}, {}, {}});
        continue;
      }
      table.AddRow({double(i), snapshot.time, angle->angle * kDegrees, angle->angle_error * kDegrees,
                    double(angle->flank_bins), angle->peak_height});
    }
    return Emit(table);
  }
  if (mode != "dynamic") return absl::InvalidArgumentError("--mode must be pile or dynamic, got " + mode);
  ImageSpec spec;
  ASSIGN_OR_RETURN(spec.center_W, ParseVector("image_center", absl::GetFlag(FLAGS_image_center)));
  ASSIGN_OR_RETURN(spec.column_axis_W, ParseVector("image_column_axis", absl::GetFlag(FLAGS_image_column_axis)));
  ASSIGN_OR_RETURN(spec.up_axis_W, ParseVector("image_up_axis", absl::GetFlag(FLAGS_image_up_axis)));
  if (absl::GetFlag(FLAGS_image_max_depth) > 0.0) spec.max_depth = absl::GetFlag(FLAGS_image_max_depth);
  Table table({"frame", "time_s", "theta_d_deg", "fit_error_deg", "columns"});
  double sum = 0.0, sum_squares = 0.0;
  int count = 0;
  for (const int i : frames) {
    ASSIGN_OR_RETURN(const Snapshot snapshot, reader.ReadFrame(i));
    const absl::StatusOr<SurfaceAngle> surface = DynamicReposeAngle(snapshot, spec);
    if (!surface.ok()) {
      std::cerr << "frame " << i << ": " << surface.status().message() << "\n";
      table.AddRow({double(i), snapshot.time, {}, {}, {}});
      continue;
    }
    const double theta = std::abs(surface->angle) * kDegrees;
    sum += theta;
    sum_squares += theta * theta;
    ++count;
    table.AddRow({double(i), snapshot.time, theta, surface->angle_error * kDegrees,
                  double(surface->columns_used)});
  }
  RETURN_IF_ERROR(Emit(table));
  if (count > 0) {
    const double mean = sum / count;
    std::cout << "time-averaged theta_d = " << mean << " deg, sd over frames = "
              << std::sqrt(std::max(0.0, sum_squares / count - mean * mean)) << " deg (" << count
              << " frames)\n";
  }
  return absl::OkStatus();
}

std::string DescribeContainer(const VoronoiContainer& container) {
  std::string text;
  for (int axis = 0; axis < 3; ++axis) {
    absl::StrAppend(&text, axis == 0 ? "" : ", ", std::string(1, char('x' + axis)), " [",
                    container.min[axis], ", ", container.max[axis], "] m",
                    container.periodic[axis] ? " periodic" : "");
  }
  return text;
}

// The particle space (the Voronoi container, and the bound of the boxes' volumes for σ):
// --voronoi_min / --voronoi_max, each corner defaulting to the first
// frame's domain box (its periodic flags kept); without them, that box with its faces on the
// stationary plane walls of the config the run stored (--voronoi_walls). nullopt: the domain
// box of each frame, as the accumulator takes it by default. Prints which one is used.
absl::StatusOr<std::optional<VoronoiContainer>> VoronoiContainerFor(const RunReader& reader,
                                                                    const Snapshot& first) {
  const std::string low = absl::GetFlag(FLAGS_voronoi_min);
  const std::string high = absl::GetFlag(FLAGS_voronoi_max);
  const VoronoiContainer box = DomainContainer(first);
  std::optional<VoronoiContainer> chosen;
  std::string source = "the run's domain box";
  if (!low.empty() || !high.empty()) {
    VoronoiContainer container = box;
    if (!low.empty()) {
      ASSIGN_OR_RETURN(container.min, ParseVector("voronoi_min", low));
    }
    if (!high.empty()) {
      ASSIGN_OR_RETURN(container.max, ParseVector("voronoi_max", high));
    }
    for (int axis = 0; axis < 3; ++axis) {
      if (!(container.min[axis] < container.max[axis])) {
        return absl::InvalidArgumentError(absl::StrCat(
            "--voronoi_min / --voronoi_max: component ", axis, " is ", container.min[axis],
            " / ", container.max[axis],
            " m; the low corner must lie below the high one on every axis"));
      }
    }
    chosen = container;
    source = "from --voronoi_min / --voronoi_max";
  } else if (absl::GetFlag(FLAGS_voronoi_walls) && !reader.metadata().config_text.empty()) {
    const absl::StatusOr<proto::Study> study =
        ParseStudy(reader.metadata().config_text, "the run's config");
    if (study.ok()) {
      const VoronoiContainer walled = ContainerOnWallPlanes(box, StationaryPlaneWalls(*study));
      if (walled.min != box.min || walled.max != box.max) {
        chosen = walled;
        source = "the run's domain box with faces on its stationary plane walls";
      } else {
        source = "the run's domain box (no stationary plane wall along a face)";
      }
    } else {
      std::cerr << "granular_analyze: the run's stored config does not read as a Study ("
                << study.status().message()
                << "); the Voronoi container is the domain box: give its faces on the flat walls "
                   "with --voronoi_min / --voronoi_max\n";
    }
  }
  std::cout << "particle space (Voronoi cells, volumes of sigma): " << source << ", "
            << DescribeContainer(chosen.value_or(box)) << "\n";
  return chosen;
}

// Without --box_center/--box_size σ's region is the particle space coarse_grain uses, so that
// a run's σ is not diluted by the empty margin between a flat wall and the domain box beyond it
// (the contacts there are missing, not zero-force). A domain box with no wall on a face is
// taken frame by frame, as it may move. The first frame, read to find the space, is analysed as
// read rather than read a second time.
absl::Status RunStress(const RunReader& reader) {
  ASSIGN_OR_RETURN(const std::vector<int> frames, SelectedFrames(reader));
  std::optional<Snapshot> first;
  std::optional<Region> particle_space;
  if (absl::GetFlag(FLAGS_box_center).empty() && absl::GetFlag(FLAGS_box_size).empty()) {
    ASSIGN_OR_RETURN(first, reader.ReadFrame(frames.front()));
    ASSIGN_OR_RETURN(const std::optional<VoronoiContainer> container,
                     VoronoiContainerFor(reader, *first));
    if (container) particle_space = WorldBoxRegion(container->min, container->max);
  }
  Table table({"frame", "time_s", "contacts", "P_Pa", "tau_Pa", "mu", "sxx_Pa", "syy_Pa", "szz_Pa",
               "sxy_Pa", "sxz_Pa", "syz_Pa", "volume_m3"});
  for (const int i : frames) {
    Snapshot snapshot;
    if (first) {
      snapshot = std::move(*first);
      first.reset();
    } else {
      ASSIGN_OR_RETURN(snapshot, reader.ReadFrame(i));
    }
    Region region;
    if (particle_space) {
      region = *particle_space;
    } else {
      ASSIGN_OR_RETURN(region, RegionFromFlags(snapshot));
    }
    const double volume = region.Measure(snapshot.dimension);
    ASSIGN_OR_RETURN(const std::vector<int> contacts, ContactsInRegion(snapshot, region));
    const absl::StatusOr<Eigen::Matrix3d> sigma = HomogenisedStress(snapshot, region);
    if (!sigma.ok()) {
      std::cerr << "frame " << i << ": " << sigma.status().message() << "\n";
      table.AddRow({double(i), snapshot.time, double(contacts.size()), {}, {}, {}, {}, {}, {}, {},
                    {}, {}, volume});
      continue;
    }
    ASSIGN_OR_RETURN(const StressInvariants inv, ComputeStressInvariants(*sigma, snapshot.dimension));
    const Eigen::Matrix3d& s = *sigma;
    table.AddRow({double(i), snapshot.time, double(contacts.size()), inv.pressure,
                  inv.shear_stress, inv.friction_ratio, s(0, 0), s(1, 1), s(2, 2), s(0, 1),
                  s(0, 2), s(1, 2), volume});
  }
  return Emit(table);
}

absl::Status RunCoarseGrain(const RunReader& reader) {
  ASSIGN_OR_RETURN(const std::vector<int> frames, SelectedFrames(reader));
  ASSIGN_OR_RETURN(const Frame frame, FrameFromFlags());
  const double d = absl::GetFlag(FLAGS_mean_diameter);
  ASSIGN_OR_RETURN(const CoarseGrainGrid grid,
                   DrumCentreGrid(frame, d, absl::GetFlag(FLAGS_x_first_d) * d,
                                  absl::GetFlag(FLAGS_x_last_d) * d,
                                  absl::GetFlag(FLAGS_max_depth_d) * d));
  CoarseGrainOptions options;
  options.mean_diameter = d;
  options.solid_density = absl::GetFlag(FLAGS_solid_density);
  options.compute_volume_fraction = absl::GetFlag(FLAGS_voronoi);
  const double omega = frame.angular_velocity_W.norm();
  if (omega > 0.0) options.drum_angular_speed = omega;
  // The container's default corners and periodic flags come from the first selected frame,
  // which is then accumulated as read rather than read a second time.
  std::optional<Snapshot> first;
  if (!frames.empty()) {
    ASSIGN_OR_RETURN(first, reader.ReadFrame(frames.front()));
    ASSIGN_OR_RETURN(const std::optional<VoronoiContainer> container,
                     VoronoiContainerFor(reader, *first));
    if (options.compute_volume_fraction) options.voronoi_container = container;
    // The boxes' volumes for σ end where the cells do.
    options.particle_space = container.value_or(DomainContainer(*first));
  }
  ASSIGN_OR_RETURN(CoarseGrainAccumulator accumulator, CoarseGrainAccumulator::Create(grid, options));
  if (first) RETURN_IF_ERROR(accumulator.Add(*first));
  first.reset();
  for (size_t k = 1; k < frames.size(); ++k) {
    ASSIGN_OR_RETURN(const Snapshot snapshot, reader.ReadFrame(frames[k]));
    RETURN_IF_ERROR(accumulator.Add(snapshot));
  }
  ASSIGN_OR_RETURN(const CoarseGrainedFields fields, accumulator.Finish());
  Table boxes({"x_m", "z_m", "particles", "vx", "vy", "vz", "speed", "dv", "gamma_d", "P_Pa",
               "tau_Pa", "mu", "I", "Z", "phi", "deformation", "theta_c_deg", "theta_f_deg",
               "delta_theta_deg", "delta_theta_flow_plane_deg", "a_c", "a_f", "alpha_deg",
               "volume_m3"});
  for (const BoxFields& box : fields.boxes) {
    const auto component = [&box](int k) -> std::optional<double> {
      if (!box.velocity) return std::nullopt;
      return (*box.velocity)[k];
    };
    boxes.AddRow({box.x, box.z, box.mean_particle_count, component(0), component(1), component(2),
                  box.speed, box.velocity_fluctuation, box.shear_rate_magnitude, box.pressure,
                  box.shear_stress, box.friction_ratio, box.inertial_number, box.coordination_number,
                  box.volume_fraction, box.local_deformation, Degrees(box.theta_c),
                  Degrees(box.theta_f), Degrees(box.misalignment_3d_per_snapshot),
                  Degrees(box.misalignment), box.contact_anisotropy, box.force_anisotropy,
                  Degrees(box.codirectionality_misalignment), box.volume});
  }
  const std::string csv = absl::GetFlag(FLAGS_csv);
  if (!csv.empty()) {
    RETURN_IF_ERROR(boxes.WriteCsv(csv));
    std::cout << "wrote per-box fields to " << csv << "\n";
  }
  // Drum-width averages with their across-width spread.
  using Field = std::function<std::optional<double>(const BoxFields&)>;
  const std::vector<std::pair<std::string, Field>> columns = {
      {"speed", [](const BoxFields& b) { return b.speed; }},
      {"mu", [](const BoxFields& b) { return b.friction_ratio; }},
      {"I", [](const BoxFields& b) { return b.inertial_number; }},
      {"phi", [](const BoxFields& b) { return b.volume_fraction; }},
      {"Z", [](const BoxFields& b) { return b.coordination_number; }},
      // δθ by the thesis's rule, as the ch3 study reads it (coarse_grain.h, drum_observables.h).
      {"delta_theta_deg",
       [](const BoxFields& b) { return Degrees(b.misalignment_3d_per_snapshot); }},
      {"deformation", [](const BoxFields& b) { return b.local_deformation; }},
      {"alpha_deg", [](const BoxFields& b) { return Degrees(b.codirectionality_misalignment); }}};
  std::vector<std::string> names = {"z_m"};
  std::vector<std::vector<WidthAverage>> averages;
  for (const auto& [name, field] : columns) {
    names.push_back(name);
    names.push_back(name + "_spread");
    averages.push_back(WidthAveraged(fields, field));
  }
  Table profile(names);
  for (int iz = 0; iz < grid.z_count(); ++iz) {
    std::vector<std::optional<double>> row = {grid.z_values[iz]};
    for (const std::vector<WidthAverage>& average : averages) {
      row.push_back(average[iz].mean);
      row.push_back(average[iz].mean ? std::optional<double>(average[iz].spread) : std::nullopt);
    }
    profile.AddRow(row);
  }
  std::cout << "drum-width averages over " << fields.snapshot_count << " frames:\n"
            << profile.ToAligned();
  LayerProfiles layer_profiles;
  auto fill = [&grid](const std::vector<WidthAverage>& average, DepthProfile& out) {
    for (int iz = 0; iz < grid.z_count(); ++iz) {
      if (!average[iz].mean) continue;
      out.depth.push_back(average[iz].z);
      out.value.push_back(*average[iz].mean);
    }
  };
  fill(averages[0], layer_profiles.speed);
  fill(averages[5], layer_profiles.misalignment);
  fill(averages[2], layer_profiles.inertial_number);
  fill(averages[3], layer_profiles.volume_fraction);
  const absl::StatusOr<LayerSummary> layers = AnalyseLayers(layer_profiles);
  if (!layers.ok()) {
    std::cout << "layer detection: " << layers.status().message() << "\n";
    return absl::OkStatus();
  }
  const auto show = [](const std::optional<double>& v) {
    return v ? absl::StrCat(*v) : std::string("-");
  };
  std::cout << "layers: z_1 = " << layers->misalignment.z_1 / d << " d, z_2 = "
            << layers->misalignment.z_2 / d << " d, z_3 = " << layers->misalignment.z_3 / d
            << " d, plateau delta_theta = " << layers->misalignment.plateau_misalignment
            << " deg, z_th = " << layers->velocity.z_th / d << " d, lambda = "
            << layers->velocity.decay_length / d << " d, z_surf = "
            << (layers->z_surf ? show(*layers->z_surf / d) : "-") << " d, h_f = "
            << (layers->flow_thickness ? show(*layers->flow_thickness / d) : "-")
            << " d, I(z_1) = " << show(layers->inertial_number_at_z1)
            << ", I_th = " << show(layers->inertial_number_at_zth) << "\n";
  return absl::OkStatus();
}

absl::Status RunWallVelocity(const RunReader& reader) {
  ASSIGN_OR_RETURN(const std::vector<int> frames, SelectedFrames(reader));
  ASSIGN_OR_RETURN(const Frame frame, FrameFromFlags());
  ASSIGN_OR_RETURN(const Eigen::Vector3d point, ParseVector("wall_point", absl::GetFlag(FLAGS_wall_point)));
  ASSIGN_OR_RETURN(const Eigen::Vector3d normal, ParseVector("wall_normal", absl::GetFlag(FLAGS_wall_normal)));
  const double d = absl::GetFlag(FLAGS_mean_diameter);
  const WallBandOptions options =
      DefaultWallBands(frame, point, normal, d, absl::GetFlag(FLAGS_max_depth_d) * d);
  std::vector<Snapshot> snapshots;
  for (const int i : frames) {
    ASSIGN_OR_RETURN(Snapshot snapshot, reader.ReadFrame(i));
    snapshots.push_back(std::move(snapshot));
  }
  ASSIGN_OR_RETURN(const std::vector<WallBandVelocity> profile, NearWallVelocityProfile(snapshots, options));
  Table table({"z_m", "v_yw_m_per_s", "temporal_sd", "samples"});
  for (const WallBandVelocity& band : profile) {
    table.AddRow({band.z, band.mean_downstream_velocity, band.temporal_spread, double(band.sample_count)});
  }
  return Emit(table);
}

absl::Status Main(const std::vector<char*>& arguments) {
  if (arguments.size() != 3) {
    return absl::InvalidArgumentError(
        "usage: granular_analyze <stress|fabric|coordination|polar|repose|coarse_grain|"
        "wall_velocity> <run.h5> [--flags]");
  }
  const std::string command = arguments[1];
  ASSIGN_OR_RETURN(const RunReader reader, RunReader::Open(arguments[2]));
  if (reader.frame_count() == 0) return absl::FailedPreconditionError("the run has no frames");
  if (command == "stress") return RunStress(reader);
  if (command == "fabric") return RunFabric(reader);
  if (command == "coordination") return RunCoordination(reader);
  if (command == "polar") return RunPolar(reader);
  if (command == "repose") return RunRepose(reader);
  if (command == "coarse_grain") return RunCoarseGrain(reader);
  if (command == "wall_velocity") return RunWallVelocity(reader);
  return absl::InvalidArgumentError("unknown command '" + command + "'");
}

}  // namespace
}  // namespace granular::analysis

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "granular_analyze <command> <run.h5> [--flags]; commands: stress, fabric, coordination, "
      "polar, repose, coarse_grain, wall_velocity");
  const std::vector<char*> arguments = absl::ParseCommandLine(argc, argv);
  const absl::Status status = granular::analysis::Main(arguments);
  if (!status.ok()) {
    std::cerr << "granular_analyze: " << status << "\n";
    return 1;
  }
  return 0;
}
