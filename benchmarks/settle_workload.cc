// Runs the shared settle workload in this engine for a given number of steps and prints one
// key=value line: particle-steps/s, centre-of-mass height, pair contacts, peak RSS. Used by
// vs_liggghts.py, which runs LIGGGHTS on the same data file in the same invocation.
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/strings/str_replace.h"
#include "granular/sim/build_system.h"
#include "granular/sim/study_config.h"

ABSL_FLAG(std::string, config, "", "settle_anchor.pbtxt");
ABSL_FLAG(std::string, data_file, "", "LIGGGHTS data file (settle.data or settled_40k.data)");
ABSL_FLAG(int, steps, 2000, "steps to run");
ABSL_FLAG(int, threads, 1, "OpenMP threads");
ABSL_FLAG(std::string, pair_kernel, "auto",
          "sphere-pair kernel: auto, scalar, sse2, avx2 or avx512 (same results, other speed)");

namespace {

// FNV-1a over the bytes of the final positions, velocities and spins: equal hashes mean the
// same bits, whatever kernel or thread count produced them.
uint64_t StateHash(const granular::Particles& p) {
  uint64_t hash = 1469598103934665603ULL;
  auto mix = [&hash](const void* data, size_t bytes) {
    const unsigned char* c = static_cast<const unsigned char*>(data);
    for (size_t k = 0; k < bytes; ++k) hash = (hash ^ c[k]) * 1099511628211ULL;
  };
  mix(p.position.data(), p.position.size() * sizeof(p.position[0]));
  mix(p.velocity.data(), p.velocity.size() * sizeof(p.velocity[0]));
  mix(p.angular_velocity.data(), p.angular_velocity.size() * sizeof(p.angular_velocity[0]));
  return hash;
}

}  // namespace

int main(int argc, char** argv) {
  absl::ParseCommandLine(argc, argv);
  auto study = granular::LoadStudy(absl::GetFlag(FLAGS_config));
  if (!study.ok()) {
    std::fprintf(stderr, "error: %s\n", std::string(study.status().message()).c_str());
    return 1;
  }
  study->mutable_particles(0)->mutable_data_file()->set_path(absl::GetFlag(FLAGS_data_file));
  auto built = granular::BuildSystem(*study, ".", absl::GetFlag(FLAGS_threads));
  if (!built.ok()) {
    std::fprintf(stderr, "error: %s\n", std::string(built.status().message()).c_str());
    return 1;
  }
  granular::DemSystem& system = *built->system;
  const std::string kernel = absl::GetFlag(FLAGS_pair_kernel);
  if (kernel == "scalar") {
    system.SetPairKernel(granular::PairKernel::kScalar);
  } else if (kernel == "sse2") {
    system.SetPairKernel(granular::PairKernel::kSse2);
  } else if (kernel == "avx2") {
    system.SetPairKernel(granular::PairKernel::kAvx2);
  } else if (kernel == "avx512") {
    system.SetPairKernel(granular::PairKernel::kAvx512);
  } else if (kernel != "auto") {
    std::fprintf(stderr, "error: --pair_kernel=%s; allowed: auto, scalar, sse2, avx2, avx512\n",
                 kernel.c_str());
    return 1;
  }
  system.Initialize();
  const int steps = absl::GetFlag(FLAGS_steps);
  const auto start = std::chrono::steady_clock::now();
  for (int step = 0; step < steps; ++step) {
    const absl::Status status = system.Step();
    if (!status.ok()) {
      std::fprintf(stderr, "error: %s\n", std::string(status.message()).c_str());
      return 1;
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  std::printf("engine=granular particles=%d steps=%d threads=%d seconds=%.4f "
              "particle_steps_per_s=%.6g com_z_m=%.8g contacts=%lld peak_rss_bytes=%lld "
              "rebuilds=%lld pair_kernel=%s state_hash=%016llx\n",
              system.particles().size(), steps, absl::GetFlag(FLAGS_threads), seconds,
              static_cast<double>(steps) * system.particles().size() / seconds,
              system.CenterOfMass().z(), static_cast<long long>(system.ContactCount()),
              static_cast<long long>(usage.ru_maxrss) * 1024,
              static_cast<long long>(system.rebuild_count()), system.pair_kernel_name(),
              static_cast<unsigned long long>(StateHash(system.particles())));
  return 0;
}
