// The batch kernels against the scalar contact law, bit for bit: random touching pairs with
// every branch of HookeContactForce and RollingResistanceTorque taken (fresh and rotated
// springs, Coulomb slip, the rolling cap, rolling off, absolute and restitution damping, two
// coefficient rows mixed inside one batch), on every instruction set this CPU runs; and the
// vectorised touching test against the scalar pair loop's test.
#include "granular/contact/hooke_batch.h"

#include <cstdio>
#include <algorithm>
#include <cstring>
#include <random>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "gtest/gtest.h"
#include "granular/contact/hooke_contact.h"
#include "granular/contact/pair_parameters.h"
#include "granular/contact/rolling_resistance.h"

namespace granular {
namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

struct Case {
  std::vector<Eigen::Vector3d> position, velocity, spin;
  std::vector<double> radius, inverse_mass;
  std::vector<PairParameters> rows;
  std::vector<HookeBatchCoefficients> coefficients;
  std::vector<int32_t> first, second, row;
  std::vector<int64_t> pair;
  std::vector<ContactHistory> histories;  // per pair slot
};

Case MakeCase(int contacts, uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), positive(0.0, 1.0);
  Case c;
  PairParameters a;  // restitution damping, rolling on
  a.normal_stiffness = 3000.0;
  a.tangential_stiffness = 2.0 / 7.0 * a.normal_stiffness;
  a.restitution = 0.82;
  a.sliding_friction = 0.4;
  a.rolling_model = RollingModel::kEpsd2;
  a.rolling_friction = 0.07;
  PairParameters b = a;  // absolute damping, tangential dashpot, no rolling
  b.absolute_normal_damping = 0.02;
  b.tangential_damping = 0.01;
  b.rolling_model = RollingModel::kNone;
  PairParameters d = a;  // rolling model on but mu_r = 0: no torque, history kept
  d.rolling_friction = 0.0;
  c.rows = {a.WithCachedDamping(), b.WithCachedDamping(), d.WithCachedDamping()};
  for (const PairParameters& p : c.rows) c.coefficients.push_back(ToHookeBatchCoefficients(p));

  const int particles = 2 * contacts;
  for (int k = 0; k < particles; ++k) {
    c.radius.push_back(0.5e-3 + 0.125e-3 * positive(rng));
    c.inverse_mass.push_back(1.0 / (1e-6 * (0.5 + positive(rng))));
    c.velocity.emplace_back(unit(rng), unit(rng), unit(rng));
    c.spin.emplace_back(300 * unit(rng), 300 * unit(rng), 300 * unit(rng));
    c.position.emplace_back(Eigen::Vector3d::Zero());
  }
  for (int k = 0; k < contacts; ++k) {
    const int32_t i = 2 * k, j = 2 * k + 1;
    const Eigen::Vector3d direction = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
    const double overlap = (k % 7 == 0 ? 1e-12 : 1e-5) * positive(rng);
    c.position[i] = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) * 1e-2;
    c.position[j] = c.position[i] - direction * (c.radius[i] + c.radius[j] - overlap);
    c.first.push_back(i);
    c.second.push_back(j);
    // Runs of one row (the broadcast path) and mixed batches (the per-lane path).
    c.row.push_back(k < contacts / 2 ? 0 : static_cast<int32_t>(rng() % 3));
    c.pair.push_back(3 * k + 1);  // slots need not be contiguous
  }
  c.histories.assign(3 * contacts + 2, ContactHistory{});
  for (int k = 0; k < contacts; ++k) {
    ContactHistory& h = c.histories[c.pair[k]];
    switch (k % 5) {
      case 0:  // fresh contact
        break;
      case 1:  // a spring along the normal (projects to zero: no rescale)
        h.tangential_displacement = (c.position[c.first[k]] - c.position[c.second[k]]) * 1e-3;
        break;
      case 2:  // a long spring: Coulomb slip
        h.tangential_displacement = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) * 1e-2;
        h.rolling_torque = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) * 1e-3;
        break;
      default:  // small springs, below both caps
        h.tangential_displacement = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) * 1e-9;
        h.rolling_torque = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) * 1e-12;
        break;
    }
  }
  return c;
}

// The scalar pair loop of DemSystem::ComputeForcesImpl for one contact.
struct Expected {
  Eigen::Vector3d force, torque_first, torque_second;
  double ratio;
};

Expected ScalarContact(const Case& c, int k, double dt, ContactHistory& history) {
  const int32_t i = c.first[k], j = c.second[k];
  const PairParameters& params = c.rows[c.row[k]];
  const Eigen::Vector3d separation = c.position[i] - c.position[j];
  const double contact_distance = c.radius[i] + c.radius[j];
  const double distance = std::sqrt(separation.squaredNorm());
  const Eigen::Vector3d normal = separation * (1.0 / distance);
  const double overlap = contact_distance - distance;
  const double lever_i = c.radius[i] - 0.5 * overlap;
  const double lever_j = c.radius[j] - 0.5 * overlap;
  const Eigen::Vector3d relative_velocity =
      c.velocity[i] - c.velocity[j] - (lever_i * c.spin[i] + lever_j * c.spin[j]).cross(normal);
  const double effective_mass = 1.0 / (c.inverse_mass[i] + c.inverse_mass[j]);
  const double effective_radius = c.radius[i] * c.radius[j] / contact_distance;
  const ContactForce f = HookeContactForce(
      params, ContactGeometry{normal, overlap, relative_velocity, effective_mass}, dt, history);
  const Eigen::Vector3d rolling =
      RollingResistanceTorque(params, normal, c.spin[i] - c.spin[j], effective_radius,
                              f.normal_magnitude, dt, history);
  Expected e;
  e.force = f.normal_force + f.tangential_force;
  const Eigen::Vector3d normal_cross_force = normal.cross(e.force);
  e.torque_first = -lever_i * normal_cross_force + rolling;
  e.torque_second = -lever_j * normal_cross_force - rolling;
  e.ratio = overlap / std::min(c.radius[i], c.radius[j]);
  return e;
}

std::vector<double> Flat(const std::vector<Eigen::Vector3d>& v) {
  std::vector<double> out;
  for (const auto& x : v) out.insert(out.end(), {x.x(), x.y(), x.z()});
  return out;
}

// Runs the batch kernel at `isa` on a copy of the histories; counts mismatching values.
int BatchMismatches(const Case& c, HookeBatchIsa isa, double dt) {
  const int n = static_cast<int>(c.first.size());
  const int padded = n + kHookeBatchPadding;
  std::vector<int32_t> first(c.first), second(c.second), row(c.row);
  std::vector<int64_t> pair(c.pair);
  std::vector<double> sep[3], dsq(padded);
  for (int a = 0; a < 3; ++a) sep[a].resize(padded);
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d s = c.position[c.first[k]] - c.position[c.second[k]];
    for (int a = 0; a < 3; ++a) sep[a][k] = s[a];
    dsq[k] = s.squaredNorm();
  }
  for (int k = n; k < padded; ++k) {
    first.push_back(first[n - 1]);
    second.push_back(second[n - 1]);
    row.push_back(row[n - 1]);
    pair.push_back(pair[n - 1]);
    for (int a = 0; a < 3; ++a) sep[a][k] = sep[a][n - 1];
    dsq[k] = dsq[n - 1];
  }
  std::vector<double> out[10];
  for (auto& o : out) o.assign(padded, 0.0);
  const std::vector<double> velocity = Flat(c.velocity), spin = Flat(c.spin);
  HookeBatchParticles particles{velocity.data(), spin.data(), c.radius.data(),
                                c.inverse_mass.data()};
  HookeBatchContacts contacts;
  contacts.count = n;
  contacts.first = first.data();
  contacts.second = second.data();
  contacts.pair = pair.data();
  contacts.coefficients = row.data();
  contacts.distance_sq = dsq.data();
  for (int a = 0; a < 3; ++a) {
    contacts.separation[a] = sep[a].data();
    contacts.force[a] = out[a].data();
    contacts.torque_first[a] = out[3 + a].data();
    contacts.torque_second[a] = out[6 + a].data();
  }
  contacts.overlap_ratio = out[9].data();
  std::vector<ContactHistory> batch_histories = c.histories;
  HookeBatch(isa, c.coefficients.data(), particles,
             batch_histories.data()->tangential_displacement.data(), dt, contacts);

  std::vector<ContactHistory> scalar_histories = c.histories;
  int mismatches = 0;
  for (int k = 0; k < n; ++k) {
    const Expected e = ScalarContact(c, k, dt, scalar_histories[c.pair[k]]);
    for (int a = 0; a < 3; ++a) {
      mismatches += !SameBits(out[a][k], e.force[a]);
      mismatches += !SameBits(out[3 + a][k], e.torque_first[a]);
      mismatches += !SameBits(out[6 + a][k], e.torque_second[a]);
    }
    mismatches += !SameBits(out[9][k], e.ratio);
  }
  // Every slot, touched or not (the padding lanes must write nothing).
  for (size_t s = 0; s < scalar_histories.size(); ++s) {
    for (int a = 0; a < 3; ++a) {
      mismatches += !SameBits(batch_histories[s].tangential_displacement[a],
                              scalar_histories[s].tangential_displacement[a]);
      mismatches += !SameBits(batch_histories[s].rolling_torque[a],
                              scalar_histories[s].rolling_torque[a]);
    }
  }
  return mismatches;
}

TEST(HookeBatchTest, EveryInstructionSetReproducesTheScalarKernelBitForBit) {
  const Case c = MakeCase(203, 7);  // 203: a partial last batch at every width
  const double dt = 5e-6;
  for (HookeBatchIsa isa : {HookeBatchIsa::kSse2, HookeBatchIsa::kAvx2, HookeBatchIsa::kAvx512}) {
    const HookeBatchIsa ran = ResolveHookeBatchIsa(isa);
    std::printf("requested %s, ran %s\n", HookeBatchIsaName(isa), HookeBatchIsaName(ran));
    EXPECT_EQ(BatchMismatches(c, ran, dt), 0) << HookeBatchIsaName(ran);
  }
}

TEST(HookeBatchTest, TheCasesTakeEveryBranch) {
  // Guards the test above against cases too tame to tell a wrong branch from a right one.
  const Case c = MakeCase(203, 7);
  int slipping = 0, rolling_capped = 0, rescaled = 0;
  std::vector<ContactHistory> h = c.histories;
  for (int k = 0; k < static_cast<int>(c.first.size()); ++k) {
    const ContactHistory before = h[c.pair[k]];
    const Expected e = ScalarContact(c, k, 5e-6, h[c.pair[k]]);
    (void)e;
    const PairParameters& p = c.rows[c.row[k]];
    slipping += (h[c.pair[k]].tangential_displacement.norm() * p.tangential_stiffness) <
                0.99 * (before.tangential_displacement.norm() * p.tangential_stiffness);
    rolling_capped += c.row[k] == 0 && before.rolling_torque.norm() > 1e-6;
    rescaled += before.tangential_displacement.squaredNorm() > 0.0;
  }
  EXPECT_GT(slipping, 10);
  EXPECT_GT(rolling_capped, 10);
  EXPECT_GT(rescaled, 50);
}

using TouchingTest = int32_t (*)(const PairListView&, int64_t, int64_t, const TouchingPairs&,
                                 int32_t);

// The touching test (scalar, and dispatched: vectorised where the CPU runs AVX-512) against the
// pair loop's Eigen expressions.
void ExpectTouchingTestMatchesThePairLoop(TouchingTest test) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int particles = 400;
  std::vector<double> position(3 * particles), radius(particles);
  std::vector<int32_t> material(particles);
  for (int k = 0; k < particles; ++k) {
    for (int a = 0; a < 3; ++a) position[3 * k + a] = 8e-3 * unit(rng);
    radius[k] = 0.5e-3 + 0.125e-3 * unit(rng);
    material[k] = static_cast<int32_t>(rng() % 2);
  }
  std::vector<double> shifts(27 * 3, 0.0);
  for (int s = 0; s < 27; ++s) {
    shifts[3 * s] = 8e-3 * (s % 3 - 1);
    shifts[3 * s + 1] = 8e-3 * ((s / 3) % 3 - 1);
    shifts[3 * s + 2] = 8e-3 * (s / 9 - 1);
  }
  std::vector<int32_t> first, second;
  std::vector<uint8_t> shift_index;
  for (int i = 0; i < particles; ++i) {
    for (int j = i + 1; j < particles; ++j) {
      const uint8_t s = rng() % 2 == 0 ? static_cast<uint8_t>(rng() % 27) : 13;
      const double* pi = &position[3 * i];
      const double* pj = &position[3 * j];
      const double* sh = &shifts[3 * s];
      const double x = pi[0] - pj[0] - sh[0], y = pi[1] - pj[1] - sh[1], z = pi[2] - pj[2] - sh[2];
      if (x * x + y * y + z * z < 4 * 1.3e-3 * 1.3e-3) {  // a neighbour list with a skin
        first.push_back(i);
        second.push_back(j);
        shift_index.push_back(s);
      }
    }
  }
  const int64_t pairs = static_cast<int64_t>(first.size());
  ASSERT_GT(pairs, 500);
  std::vector<uint8_t> touching(pairs);
  for (auto& t : touching) t = rng() % 2;  // some contacts end, some begin
  std::vector<double> histories(6 * pairs, 1.0);

  PairListView view;
  view.first = first.data();
  view.second = second.data();
  view.shift_index = shift_index.data();
  view.shifts = shifts.data();
  view.position = position.data();
  view.radius = radius.data();
  view.material = material.data();
  view.material_count = 2;
  std::vector<uint8_t> vector_touching = touching, scalar_touching = touching;
  std::vector<double> vector_histories = histories, scalar_histories = histories;
  view.touching = vector_touching.data();
  view.histories = vector_histories.data();
  const size_t capacity = pairs + kHookeBatchPadding;
  std::vector<int32_t> out_first(capacity), out_second(capacity), out_row(capacity);
  std::vector<int64_t> out_pair(capacity);
  std::vector<double> out_sep[3], out_dsq(capacity);
  for (auto& o : out_sep) o.resize(capacity);
  TouchingPairs out{out_first.data(), out_second.data(), out_pair.data(), out_row.data(),
                    {out_sep[0].data(), out_sep[1].data(), out_sep[2].data()}, out_dsq.data()};
  // Calls over ranges of 1-20 pairs (as chunks of rows are): the vector loop, the scalar
  // tail and non-zero starting counts all run.
  int32_t count = 0;
  for (int64_t begin = 0; begin < pairs;) {
    const int64_t end = std::min<int64_t>(pairs, begin + 1 + static_cast<int64_t>(rng() % 20));
    count = test(view, begin, end, out, count);
    begin = end;
  }

  int32_t expected = 0;
  int ended = 0;
  for (int64_t p = 0; p < pairs; ++p) {
    const int32_t i = first[p], j = second[p];
    const Eigen::Vector3d separation =
        Eigen::Vector3d(&position[3 * i]) - Eigen::Vector3d(&position[3 * j]) -
        Eigen::Vector3d(&shifts[3 * shift_index[p]]);
    const double contact_distance = radius[i] + radius[j];
    const double distance_sq = separation.squaredNorm();
    if (distance_sq >= contact_distance * contact_distance) {
      if (scalar_touching[p]) {
        for (int c = 0; c < 6; ++c) scalar_histories[6 * p + c] = 0.0;
        scalar_touching[p] = 0;
        ++ended;
      }
      continue;
    }
    scalar_touching[p] = 1;
    ASSERT_LT(expected, count);
    EXPECT_EQ(out_first[expected], i);
    EXPECT_EQ(out_second[expected], j);
    EXPECT_EQ(out_pair[expected], p);
    EXPECT_EQ(out_row[expected], material[i] * 2 + material[j]);
    for (int a = 0; a < 3; ++a) EXPECT_TRUE(SameBits(out_sep[a][expected], separation[a]));
    EXPECT_TRUE(SameBits(out_dsq[expected], distance_sq));
    ++expected;
  }
  EXPECT_EQ(count, expected);
  EXPECT_GT(expected, 50);
  EXPECT_GT(ended, 50);
  EXPECT_EQ(vector_touching, scalar_touching);
  EXPECT_EQ(vector_histories, scalar_histories);
}

TEST(HookeBatchTest, ScalarTouchingTestMatchesThePairLoop) {
  ExpectTouchingTestMatchesThePairLoop(&FindTouchingPairsScalar);
}

TEST(HookeBatchTest, DispatchedTouchingTestMatchesThePairLoop) {
  std::printf("vectorised touching test: %s\n", VectorTouchingTestAvailable() ? "yes" : "no");
  ExpectTouchingTestMatchesThePairLoop(&FindTouchingPairs);
}

}  // namespace
}  // namespace granular
