// Micro-benchmark of the Hookean contact kernel with epsd2 rolling resistance, one contact per
// iteration on a working set of contacts that fits in L1 (so it measures arithmetic, not
// memory). Run: bazel run //benchmarks:contact_kernel_benchmark -- --benchmark_format=json
#include <vector>

#include "benchmark/benchmark.h"
#include "granular/common/rng.h"
#include "granular/contact/hooke_contact.h"
#include "granular/contact/rolling_resistance.h"

namespace granular {
namespace {

void BM_HookeContactWithRolling(benchmark::State& state) {
  PairParameters params;
  params.normal_stiffness = 3185.435;  // shared/anchors/settle/params.json
  params.tangential_stiffness = 910.124;
  params.absolute_normal_damping = 6.80063e-3;
  params.sliding_friction = 0.4;
  params.rolling_friction = 0.03;
  params.rolling_model = RollingModel::kEpsd2;
  constexpr int kContacts = 256;
  Rng rng(1);
  std::vector<ContactGeometry> geometries;
  std::vector<Eigen::Vector3d> spins;
  for (int c = 0; c < kContacts; ++c) {
    const Eigen::Vector3d normal =
        Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
    geometries.push_back({normal, rng.Uniform(0, 1e-5),
                          Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()) * 1e-2,
                          9.1e-7});
    spins.push_back(Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()));
  }
  std::vector<ContactHistory> histories(kContacts);
  const double dt = 5.32999e-6;
  int c = 0;
  for (auto _ : state) {
    const ContactForce force = HookeContactForce(params, geometries[c], dt, histories[c]);
    const Eigen::Vector3d torque = RollingResistanceTorque(
        params, geometries[c].normal, spins[c], 2.8e-4, force.normal_force.norm(), dt,
        histories[c]);
    benchmark::DoNotOptimize(force);
    benchmark::DoNotOptimize(torque);
    c = (c + 1) % kContacts;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_HookeContactWithRolling);

}  // namespace
}  // namespace granular
