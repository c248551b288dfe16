// A study with a membrane (proto Study.membranes, built by BuildSystem) run through the study
// runner: killed between checkpoints and restarted from the checkpoint file, it ends
// bit-identical to the uninterrupted run (frames, contact forces, time series), and a run on
// 2 threads equals the one on 1. The config: 64 beads (d = 1 mm) inside a 6 mm box membrane of
// 0.5 mm spheres under gravity, the pressure ramping to 2 kPa over the run. Exact comparison.
#include <cstdlib>
#include <string>

#include "granular/sim/study_config.h"
#include "granular/sim/study_runner.h"
#include "gtest/gtest.h"
#include "tests/restart_testing.h"

namespace granular {
namespace {

constexpr char kConfig[] = R"pb(
  name: "membrane_restart" seed: 11 dimension: 3
  domain { min_m { x: -0.01 y: -0.01 z: -0.01 } max_m { x: 0.01 y: 0.01 z: 0.01 } }
  gravity_m_per_s2 { z: -9.81 }
  materials { name: "bead" density_kg_per_m3: 1000 }
  contact {
    hooke { normal_stiffness_n_per_m: 1000 tangential_to_normal_stiffness_ratio: 0.5
            damping_from_restitution: true }
    default_pair { sliding_friction: 0.3 restitution: 0.5 }
  }
  particles {
    material: "bead"
    sizes { mean_diameter_m: 1e-3 min_diameter_m: 1e-3 max_diameter_m: 1e-3 }
    lattice { box_min_m { x: -0.0024 y: -0.0024 z: -0.0024 }
              box_max_m { x: 0.0024 y: 0.0024 z: 0.0024 }
              spacing_in_max_diameters: 1.2 jitter_fraction: 0.5 }
  }
  membranes {
    name: "envelope" material: "bead"
    box { inner_size_m { x: 0.006 y: 0.006 z: 0.006 } sphere_diameter_m: 5e-4
          max_spacing_in_diameters: 1.2 }
    bond_normal_stiffness_n_per_m: 100 bond_shear_to_normal_stiffness_ratio: 0.5
    bond_normal_damping_kg_per_s: 1e-3
    pressure { start_pressure_pa: 200 end_pressure_pa: 2000 ramp_duration_s: 0.003 }
  }
  integrator { scheme: VELOCITY_VERLET time_step_fraction_of_collision_time: 0.05 threads: 1 }
  stages { name: "squeeze" duration_s: 0.004 }
  output { path: "membrane_restart" frame_interval_s: 0.001 write_contacts: true
           checkpoint_interval_steps: 500 }
)pb";

TEST(MembraneStudyRestartTest, RestartAndThreadsAreBitIdentical) {
  auto study = ParseStudy(kConfig, "inline.pbtxt");
  ASSERT_TRUE(study.ok()) << study.status();
  RunOptions options;
  options.base_dir = ".";
  options.quiet = true;
  auto uninterrupted = RunStudy(*study, options);
  ASSERT_TRUE(uninterrupted.ok()) << uninterrupted.status();
  ASSERT_FALSE(uninterrupted->frames.empty());
  // The membrane is there: 64 beads plus 12³ − 10³ = 728 membrane spheres (6.5 mm at <= 0.6 mm:
  // 11 cells per edge), and its spheres touch the beads by the end.
  const absl::StatusOr<Snapshot> last = uninterrupted->frames.ReadLast();
  ASSERT_TRUE(last.ok()) << last.status();
  EXPECT_EQ(last->particles.ids.size(), 64u + 728u);
  EXPECT_FALSE(last->contacts.first_ids.empty());

  options.checkpoint_path = std::string(std::getenv("TEST_TMPDIR")) + "/membrane.ckpt";
  // Killed inside the ramp; it restarts from the last checkpoint taken (on a rebuild) before.
  auto restarted = KillAndRestart(*study, options, 1200);
  ASSERT_TRUE(restarted.ok()) << restarted.status();
  ExpectSameRun(*uninterrupted, *restarted, "uninterrupted vs restarted");

  RunOptions two_threads;
  two_threads.base_dir = ".";
  two_threads.quiet = true;
  two_threads.threads = 2;
  auto parallel = RunStudy(*study, two_threads);
  ASSERT_TRUE(parallel.ok()) << parallel.status();
  ExpectSameRun(*uninterrupted, *parallel, "1 vs 2 threads");
}

}  // namespace
}  // namespace granular
