// Runs an LS-DEM settle workload (a study config with level-set shapes) in this engine and
// prints one key=value line: body-steps/s, mean body height, contacts (pairs and walls), peak
// RSS, and the shape's grid and node counts. Used by vs_yade_lsdem.py, which runs YADE's
// level-set DEM on the same workload in the same invocation.
//
// --orientations=FILE replaces the lattice's random orientations (and the body positions) with
// the ones YADE's anchor script draws, so both engines start from the same state. Each line:
// "x y z qw qx qy qz" with the pose of the shape's *source* frame (YADE's frame: the
// superellipsoid's own axes); bodies are matched to lines by lattice position (to 1 nm), and the
// body frame (centroid, principal axes) is placed by x_W = x + q c_S, q_WB = q R_SB.
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "granular/sim/build_system.h"
#include "granular/sim/study_config.h"

ABSL_FLAG(std::string, config, "", "study config with level-set shapes (.pbtxt)");
ABSL_FLAG(int, steps, 2000, "timed steps");
ABSL_FLAG(int, warmup_steps, 0, "untimed steps before the timed ones (e.g. the free fall)");
ABSL_FLAG(int, threads, 1, "OpenMP threads");
ABSL_FLAG(std::string, orientations, "", "optional: YADE start poses, one 'x y z qw qx qy qz' a line");

namespace {

constexpr double kPositionMatchTolerance = 1e-9;  // [m] lattice sites are 1.9 mm apart

int Fail(const std::string& message) {
  std::fprintf(stderr, "lsdem_workload: %s\n", message.c_str());
  return 1;
}

struct StartPose {
  Eigen::Vector3d position;
  Eigen::Quaterniond orientation;
};

bool ReadPoses(const std::string& path, std::vector<StartPose>* poses) {
  std::ifstream in(path);
  if (!in) return false;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    StartPose pose;
    double w, x, y, z;
    if (!(fields >> pose.position.x() >> pose.position.y() >> pose.position.z() >> w >> x >> y >>
          z)) {
      continue;
    }
    pose.orientation = Eigen::Quaterniond(w, x, y, z).normalized();
    poses->push_back(pose);
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  absl::ParseCommandLine(argc, argv);
  auto study = granular::LoadStudy(absl::GetFlag(FLAGS_config));
  if (!study.ok()) return Fail(std::string(study.status().message()));
  const int threads = absl::GetFlag(FLAGS_threads);
  const auto build_start = std::chrono::steady_clock::now();
  auto built = granular::BuildSystem(*study, ".", threads);
  if (!built.ok()) return Fail(std::string(built.status().message()));
  const double build_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - build_start).count();
  granular::DemSystem& system = *built->system;
  if (!system.has_level_set_bodies() || system.shapes()->empty()) {
    return Fail("the config has no level-set bodies");
  }
  system.Initialize();

  if (!absl::GetFlag(FLAGS_orientations).empty()) {
    std::vector<StartPose> poses;
    if (!ReadPoses(absl::GetFlag(FLAGS_orientations), &poses)) {
      return Fail("cannot read " + absl::GetFlag(FLAGS_orientations));
    }
    granular::SystemState state = system.Save();
    granular::Particles& particles = state.particles;
    int matched = 0;
    for (int32_t i = 0; i < particles.size(); ++i) {
      if (!particles.is_level_set(i) || !particles.is_free(i)) continue;
      const granular::LevelSetShape& shape = (*system.shapes())[particles.shape[i]];
      for (const StartPose& pose : poses) {
        // The lattice puts the body origin (the centroid) on the site; YADE puts the source
        // frame's origin there.
        const Eigen::Vector3d site =
            particles.position[i] - particles.orientation[i] * shape.centroid_S;
        if ((pose.position - particles.position[i]).norm() > kPositionMatchTolerance &&
            (pose.position - site).norm() > kPositionMatchTolerance) {
          continue;
        }
        particles.orientation[i] =
            (pose.orientation * Eigen::Quaterniond(shape.rotation_SB)).normalized();
        particles.position[i] = pose.position + pose.orientation * shape.centroid_S;
        ++matched;
        break;
      }
    }
    if (matched != static_cast<int>(poses.size())) {
      return Fail("matched " + std::to_string(matched) + " of " + std::to_string(poses.size()) +
                  " start poses to lattice sites");
    }
    system.Restore(state);
    system.Initialize();
  }

  for (int step = 0; step < absl::GetFlag(FLAGS_warmup_steps); ++step) {
    const absl::Status status = system.Step();
    if (!status.ok()) return Fail(std::string(status.message()));
  }
  const int steps = absl::GetFlag(FLAGS_steps);
  const auto start = std::chrono::steady_clock::now();
  for (int step = 0; step < steps; ++step) {
    const absl::Status status = system.Step();
    if (!status.ok()) return Fail(std::string(status.message()));
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const granular::Snapshot snapshot = system.MakeSnapshot(/*with_contacts=*/true);
  int64_t pair_contacts = 0, wall_contacts = 0;
  for (size_t c = 0; c < snapshot.contacts.size(); ++c) {
    (snapshot.contacts.wall_indices[c] < 0 ? pair_contacts : wall_contacts) += 1;
  }
  int32_t bodies = 0;
  double sum_z = 0.0;
  const granular::Particles& particles = system.particles();
  for (int32_t i = 0; i < particles.size(); ++i) {
    if (!particles.is_free(i)) continue;
    ++bodies;
    sum_z += system.settings().dimension == 2 ? particles.position[i].y()
                                              : particles.position[i].z();
  }
  // Grid and nodes of the first shape (the benchmarks use one shape, or shapes of one kind).
  const granular::LevelSetShape& shape = system.shapes()->front();
  int64_t grid_nodes = 0, surface_nodes = 0;
  for (const granular::LevelSetShape& s : *system.shapes()) {
    grid_nodes += s.level_set.num_nodes();
    surface_nodes += static_cast<int64_t>(s.surface_nodes.size());
  }
  double node_radius_sum = 0.0;
  for (size_t z = 0; z < shape.surface_nodes.size(); ++z) {
    node_radius_sum += shape.surface_nodes.positions[z].norm();
  }
  rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  std::printf(
      "engine=granular bodies=%d shapes=%zu steps=%d warmup_steps=%d threads=%d seconds=%.4f "
      "body_steps_per_s=%.6g build_s=%.3f mean_height_m=%.8g pair_contacts=%lld "
      "wall_contacts=%lld contacts=%lld peak_rss_bytes=%lld grid=%dx%dx%d grid_nodes=%lld "
      "grid_spacing_m=%.6g surface_nodes=%zu surface_nodes_all_shapes=%lld "
      "bounding_radius_m=%.6g mean_node_radius_m=%.6g normal_stiffness_n_per_m=%.6g "
      "dt_s=%.8g rebuilds=%lld max_speed_m_per_s=%.4g\n",
      bodies, system.shapes()->size(), steps, absl::GetFlag(FLAGS_warmup_steps), threads, seconds,
      static_cast<double>(steps) * bodies / seconds, build_seconds, sum_z / bodies,
      static_cast<long long>(pair_contacts), static_cast<long long>(wall_contacts),
      static_cast<long long>(pair_contacts + wall_contacts),
      static_cast<long long>(usage.ru_maxrss) * 1024, shape.level_set.counts().x(),
      shape.level_set.counts().y(), shape.level_set.counts().z(),
      static_cast<long long>(grid_nodes), shape.level_set.spacing(), shape.surface_nodes.size(),
      static_cast<long long>(surface_nodes), shape.bounding_radius,
      node_radius_sum / shape.surface_nodes.size(), built->info.normal_stiffness,
      built->info.time_step, static_cast<long long>(system.rebuild_count()), system.MaxSpeed());
  return 0;
}
