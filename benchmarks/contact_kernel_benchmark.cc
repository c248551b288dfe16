// Micro-benchmark of the Hookean contact kernel with epsd2 rolling resistance on a working set
// of contacts that fits in L1 (so it measures arithmetic, not memory): the scalar kernel one
// contact per iteration, and the batch kernel (hooke_batch.h) 256 contacts per call at each
// instruction set the CPU runs. Run:
//   bazel run //benchmarks:contact_kernel_benchmark -- --benchmark_format=json
#include <vector>

#include "benchmark/benchmark.h"
#include "granular/common/rng.h"
#include "granular/contact/hooke_batch.h"
#include "granular/contact/hooke_contact.h"
#include "granular/contact/rolling_resistance.h"

namespace granular {
namespace {

// The settle workload's law (shared/anchors/settle/params.json).
PairParameters SettleAnchorParameters() {
  PairParameters params;
  params.normal_stiffness = 3185.435;
  params.tangential_stiffness = 910.124;
  params.absolute_normal_damping = 6.80063e-3;
  params.sliding_friction = 0.4;
  params.rolling_friction = 0.03;
  params.rolling_model = RollingModel::kEpsd2;
  return params;
}

void BM_HookeContactWithRolling(benchmark::State& state) {
  const PairParameters params = SettleAnchorParameters();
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

// The same law through the batch kernel: 256 touching pairs of 512 spheres, one coefficient row.
void BM_HookeBatch(benchmark::State& state) {
  const HookeBatchIsa isa = ResolveHookeBatchIsa(static_cast<HookeBatchIsa>(state.range(0)));
  state.SetLabel(HookeBatchIsaName(isa));
  const HookeBatchCoefficients coefficients = ToHookeBatchCoefficients(SettleAnchorParameters());
  constexpr int kContacts = 256;
  constexpr int kPadded = kContacts + kHookeBatchPadding;
  Rng rng(1);
  std::vector<double> velocity(6 * kContacts), spin(6 * kContacts), radius(2 * kContacts, 5.6e-4),
      inverse_mass(2 * kContacts, 1.0 / 1.82e-6);
  for (auto* v : {&velocity, &spin}) {
    for (double& x : *v) x = rng.Normal() * (v == &velocity ? 1e-2 : 1.0);
  }
  std::vector<int32_t> first(kPadded), second(kPadded), rows(kPadded, 0);
  std::vector<int64_t> pairs(kPadded);
  std::vector<double> separation[3], distance_sq(kPadded), out[10];
  for (auto& v : separation) v.resize(kPadded);
  for (auto& v : out) v.resize(kPadded);
  for (int c = 0; c < kPadded; ++c) {
    const int k = c < kContacts ? c : kContacts - 1;
    first[c] = 2 * k;
    second[c] = 2 * k + 1;
    pairs[c] = k;
    const Eigen::Vector3d normal =
        Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
    const Eigen::Vector3d s = normal * (1.12e-3 - rng.Uniform(0, 1e-5));
    for (int a = 0; a < 3; ++a) separation[a][c] = s[a];
    distance_sq[c] = s.squaredNorm();
  }
  std::vector<ContactHistory> histories(kContacts);
  HookeBatchParticles particles{velocity.data(), spin.data(), radius.data(), inverse_mass.data()};
  HookeBatchContacts contacts;
  contacts.count = kContacts;
  contacts.first = first.data();
  contacts.second = second.data();
  contacts.pair = pairs.data();
  contacts.coefficients = rows.data();
  contacts.distance_sq = distance_sq.data();
  for (int a = 0; a < 3; ++a) {
    contacts.separation[a] = separation[a].data();
    contacts.force[a] = out[a].data();
    contacts.torque_first[a] = out[3 + a].data();
    contacts.torque_second[a] = out[6 + a].data();
  }
  contacts.overlap_ratio = out[9].data();
  for (auto _ : state) {
    HookeBatch(isa, &coefficients, particles, histories.data()->tangential_displacement.data(),
               5.32999e-6, contacts);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kContacts);
}
BENCHMARK(BM_HookeBatch)
    ->Arg(static_cast<int>(HookeBatchIsa::kSse2))
    ->Arg(static_cast<int>(HookeBatchIsa::kAvx2))
    ->Arg(static_cast<int>(HookeBatchIsa::kAvx512));

}  // namespace
}  // namespace granular
