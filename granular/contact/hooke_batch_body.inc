// hooke_batch_body.inc -- the lane kernel of hooke_batch.h, included once per instruction set by
// hooke_batch_{sse2,avx2,avx512}.cc with GRANULAR_BATCH_LANES and GRANULAR_BATCH_FUNCTION set.
// Only compiler builtins and the plain structs of hooke_batch.h: the including file is
// compiled with its own -m flags, and any inline function it shared with other files could be
// picked by the linker for the whole program (and fault on an older CPU).
//
// Each line mirrors one line of HookeContactForce / RollingResistanceTorque / the pair loop, in
// the same operation order; a scalar branch becomes a select of both sides.

#include <immintrin.h>

#include "granular/contact/hooke_batch.h"

namespace granular {
namespace {

constexpr int kLanes = GRANULAR_BATCH_LANES;
typedef double V __attribute__((vector_size(8 * kLanes)));
typedef decltype(V{} < V{}) M;  // the mask type of a comparison

[[gnu::always_inline]] inline V Sqrt(V x) {
#if GRANULAR_BATCH_LANES == 8
  return (V)_mm512_sqrt_pd((__m512d)x);
#elif GRANULAR_BATCH_LANES == 4
  return (V)_mm256_sqrt_pd((__m256d)x);
#else
  return (V)_mm_sqrt_pd((__m128d)x);
#endif
}

// std::abs: clears the sign bit (also of -0.0, which a compare-and-negate would keep).
[[gnu::always_inline]] inline V Abs(V x) {
  const M magnitude_bits = (M)x & 0x7fffffffffffffffLL;
  return (V)magnitude_bits;
}

[[gnu::always_inline]] inline V Load(const double* p) {
  V v = {};
  __builtin_memcpy(&v, p, sizeof(V));
  return v;
}

[[gnu::always_inline]] inline void Store(double* p, V v) { __builtin_memcpy(p, &v, sizeof(V)); }

[[gnu::always_inline]] inline V Broadcast(double x) {
  V v = {};
  for (int l = 0; l < kLanes; ++l) v[l] = x;
  return v;
}

struct V3 {
  V x, y, z;
};

// Lanes are filled element by element: on the cores measured (benchmarks/README.md) that beat
// AVX-512 gather instructions here.
[[gnu::always_inline]] inline V GatherScalar(const double* base, const int32_t* index) {
  V v = {};
  for (int l = 0; l < kLanes; ++l) v[l] = base[index[l]];
  return v;
}

[[gnu::always_inline]] inline V3 Gather3(const double* base, int stride, const int64_t* index) {
  V3 v = {};
  for (int l = 0; l < kLanes; ++l) {
    const double* q = base + stride * index[l];
    v.x[l] = q[0];
    v.y[l] = q[1];
    v.z[l] = q[2];
  }
  return v;
}

[[gnu::always_inline]] inline V3 Gather3(const double* base, const int32_t* index) {
  V3 v = {};
  for (int l = 0; l < kLanes; ++l) {
    const double* q = base + 3 * static_cast<int64_t>(index[l]);
    v.x[l] = q[0];
    v.y[l] = q[1];
    v.z[l] = q[2];
  }
  return v;
}

// Eigen's fixed-size dot product: (a0 b0 + a1 b1) + a2 b2.
[[gnu::always_inline]] inline V Dot(const V3& a, const V3& b) {
  return (a.x * b.x + a.y * b.y) + a.z * b.z;
}

[[gnu::always_inline]] inline V3 Cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

[[gnu::always_inline]] inline V3 Select(M mask, const V3& a, const V3& b) {
  return {mask ? a.x : b.x, mask ? a.y : b.y, mask ? a.z : b.z};
}

struct LaneCoefficients {
  V normal_stiffness, tangential_stiffness, tangential_damping, sliding_friction;
  V absolute_normal_damping, restitution_damping_factor, rolling_friction,
      rolling_stiffness_factor;
};

[[gnu::always_inline]] inline LaneCoefficients GatherCoefficients(
    const HookeBatchCoefficients* table, const int32_t* index) {
  bool uniform = true;
  for (int l = 1; l < kLanes; ++l) uniform = uniform && index[l] == index[0];
  LaneCoefficients c;
  if (uniform) {  // the usual case: one material in the block
    const HookeBatchCoefficients& row = table[index[0]];
    c.normal_stiffness = Broadcast(row.normal_stiffness);
    c.tangential_stiffness = Broadcast(row.tangential_stiffness);
    c.tangential_damping = Broadcast(row.tangential_damping);
    c.sliding_friction = Broadcast(row.sliding_friction);
    c.absolute_normal_damping = Broadcast(row.absolute_normal_damping);
    c.restitution_damping_factor = Broadcast(row.restitution_damping_factor);
    c.rolling_friction = Broadcast(row.rolling_friction);
    c.rolling_stiffness_factor = Broadcast(row.rolling_stiffness_factor);
    return c;
  }
  for (int l = 0; l < kLanes; ++l) {
    const HookeBatchCoefficients& row = table[index[l]];
    c.normal_stiffness[l] = row.normal_stiffness;
    c.tangential_stiffness[l] = row.tangential_stiffness;
    c.tangential_damping[l] = row.tangential_damping;
    c.sliding_friction[l] = row.sliding_friction;
    c.absolute_normal_damping[l] = row.absolute_normal_damping;
    c.restitution_damping_factor[l] = row.restitution_damping_factor;
    c.rolling_friction[l] = row.rolling_friction;
    c.rolling_stiffness_factor[l] = row.rolling_stiffness_factor;
  }
  return c;
}

}  // namespace

void GRANULAR_BATCH_FUNCTION(const HookeBatchCoefficients* table,
                             const HookeBatchParticles& particles, double* histories, double dt,
                             const HookeBatchContacts& contacts) {
  const V zero = Broadcast(0.0);
  const V half = Broadcast(0.5);
  const V one = Broadcast(1.0);
  const V time_step = Broadcast(dt);
  for (int32_t k = 0; k < contacts.count; k += kLanes) {
    const int32_t* first = contacts.first + k;
    const int32_t* second = contacts.second + k;
    const int64_t* pair = contacts.pair + k;
    const LaneCoefficients c = GatherCoefficients(table, contacts.coefficients + k);

    // Geometry (the pair loop).
    const V3 separation = {Load(contacts.separation[0] + k), Load(contacts.separation[1] + k),
                           Load(contacts.separation[2] + k)};
    const V radius_i = GatherScalar(particles.radius, first);
    const V radius_j = GatherScalar(particles.radius, second);
    const V contact_distance = radius_i + radius_j;
    const V distance = Sqrt(Load(contacts.distance_sq + k));
    const V inverse_distance = one / distance;
    const V3 n = {separation.x * inverse_distance, separation.y * inverse_distance,
                  separation.z * inverse_distance};
    const V overlap = contact_distance - distance;
    const V lever_i = radius_i - half * overlap;
    const V lever_j = radius_j - half * overlap;
    const V3 velocity_i = Gather3(particles.velocity, first);
    const V3 velocity_j = Gather3(particles.velocity, second);
    const V3 spin_i = Gather3(particles.angular_velocity, first);
    const V3 spin_j = Gather3(particles.angular_velocity, second);
    const V3 lever_spin = {lever_i * spin_i.x + lever_j * spin_j.x,
                           lever_i * spin_i.y + lever_j * spin_j.y,
                           lever_i * spin_i.z + lever_j * spin_j.z};
    const V3 surface_spin = Cross(lever_spin, n);
    const V3 relative_velocity = {(velocity_i.x - velocity_j.x) - surface_spin.x,
                                  (velocity_i.y - velocity_j.y) - surface_spin.y,
                                  (velocity_i.z - velocity_j.z) - surface_spin.z};
    const V effective_mass = one / (GatherScalar(particles.inverse_mass, first) +
                                    GatherScalar(particles.inverse_mass, second));
    const V effective_radius = radius_i * radius_j / contact_distance;
    const V3 relative_spin = {spin_i.x - spin_j.x, spin_i.y - spin_j.y, spin_i.z - spin_j.z};

    // HookeContactForce.
    const V normal_speed = Dot(relative_velocity, n);
    const V3 tangential_velocity = {relative_velocity.x - normal_speed * n.x,
                                    relative_velocity.y - normal_speed * n.y,
                                    relative_velocity.z - normal_speed * n.z};
    const V gamma_n = c.absolute_normal_damping < zero
                          ? c.restitution_damping_factor * Sqrt(effective_mass * c.normal_stiffness)
                          : c.absolute_normal_damping;
    const V normal_magnitude = c.normal_stiffness * overlap - gamma_n * normal_speed;

    V3 spring = Gather3(histories, 6, pair);
    const V old_length_sq = Dot(spring, spring);
    const M rotate = old_length_sq > zero;
    const V along_normal = Dot(spring, n);
    const V3 projected = {spring.x - along_normal * n.x, spring.y - along_normal * n.y,
                          spring.z - along_normal * n.z};
    const V new_length_sq = Dot(projected, projected);
    const M rescale = rotate & (new_length_sq > zero);
    const V length_ratio = Sqrt(old_length_sq / new_length_sq);
    const V3 rescaled = {projected.x * length_ratio, projected.y * length_ratio,
                         projected.z * length_ratio};
    spring = Select(rotate, Select(rescale, rescaled, projected), spring);
    spring = {spring.x + tangential_velocity.x * time_step,
              spring.y + tangential_velocity.y * time_step,
              spring.z + tangential_velocity.z * time_step};

    const V minus_k_t = -c.tangential_stiffness;
    V3 tangential_force = {minus_k_t * spring.x - c.tangential_damping * tangential_velocity.x,
                           minus_k_t * spring.y - c.tangential_damping * tangential_velocity.y,
                           minus_k_t * spring.z - c.tangential_damping * tangential_velocity.z};
    const V cap = c.sliding_friction * Abs(normal_magnitude);
    const V tangential_sq = Dot(tangential_force, tangential_force);
    const M slip = tangential_sq > cap * cap;
    const V cap_ratio = cap / Sqrt(tangential_sq);
    const V3 capped = {tangential_force.x * cap_ratio, tangential_force.y * cap_ratio,
                       tangential_force.z * cap_ratio};
    tangential_force = Select(slip & (tangential_sq > zero), capped, tangential_force);
    const V3 slip_spring = {
        -(tangential_force.x + c.tangential_damping * tangential_velocity.x) /
            c.tangential_stiffness,
        -(tangential_force.y + c.tangential_damping * tangential_velocity.y) /
            c.tangential_stiffness,
        -(tangential_force.z + c.tangential_damping * tangential_velocity.z) /
            c.tangential_stiffness};
    const V3 zero3 = {zero, zero, zero};
    spring = Select(slip, Select(c.tangential_stiffness > zero, slip_spring, zero3), spring);

    // RollingResistanceTorque (epsd2).
    const M rolling = c.rolling_friction > zero;
    const V spin_along_normal = Dot(relative_spin, n);
    const V3 rolling_rate = {relative_spin.x - spin_along_normal * n.x,
                             relative_spin.y - spin_along_normal * n.y,
                             relative_spin.z - spin_along_normal * n.z};
    const V torque_cap = c.rolling_friction * effective_radius * Abs(normal_magnitude);
    const V3 old_rolling = Gather3(histories + 3, 6, pair);
    const V rolling_along_normal = Dot(old_rolling, n);
    V3 rolling_torque = {old_rolling.x - rolling_along_normal * n.x,
                         old_rolling.y - rolling_along_normal * n.y,
                         old_rolling.z - rolling_along_normal * n.z};
    const V rolling_stiffness = c.rolling_stiffness_factor * effective_radius * effective_radius;
    const V rolling_step = rolling_stiffness * time_step;
    rolling_torque = {rolling_torque.x - rolling_step * rolling_rate.x,
                      rolling_torque.y - rolling_step * rolling_rate.y,
                      rolling_torque.z - rolling_step * rolling_rate.z};
    const V rolling_sq = Dot(rolling_torque, rolling_torque);
    const V rolling_ratio = torque_cap / Sqrt(rolling_sq);
    const V3 rolling_capped = {rolling_torque.x * rolling_ratio, rolling_torque.y * rolling_ratio,
                               rolling_torque.z * rolling_ratio};
    rolling_torque = Select(rolling_sq > torque_cap * torque_cap, rolling_capped, rolling_torque);
    const V3 rolling_history = Select(rolling, rolling_torque, old_rolling);
    rolling_torque = Select(rolling, rolling_torque, zero3);

    // The pair loop: total force, torques about both centres, overlap ratio.
    const V3 force = {normal_magnitude * n.x + tangential_force.x,
                      normal_magnitude * n.y + tangential_force.y,
                      normal_magnitude * n.z + tangential_force.z};
    const V3 normal_cross_force = Cross(n, force);
    const V minus_lever_i = -lever_i;
    const V minus_lever_j = -lever_j;
    Store(contacts.force[0] + k, force.x);
    Store(contacts.force[1] + k, force.y);
    Store(contacts.force[2] + k, force.z);
    Store(contacts.torque_first[0] + k, minus_lever_i * normal_cross_force.x + rolling_torque.x);
    Store(contacts.torque_first[1] + k, minus_lever_i * normal_cross_force.y + rolling_torque.y);
    Store(contacts.torque_first[2] + k, minus_lever_i * normal_cross_force.z + rolling_torque.z);
    Store(contacts.torque_second[0] + k, minus_lever_j * normal_cross_force.x - rolling_torque.x);
    Store(contacts.torque_second[1] + k, minus_lever_j * normal_cross_force.y - rolling_torque.y);
    Store(contacts.torque_second[2] + k, minus_lever_j * normal_cross_force.z - rolling_torque.z);
    const V smaller_radius = radius_j < radius_i ? radius_j : radius_i;  // std::min
    Store(contacts.overlap_ratio + k, overlap / smaller_radius);

    const int32_t lanes = contacts.count - k < kLanes ? contacts.count - k : kLanes;
    for (int l = 0; l < lanes; ++l) {
      double* history = histories + 6 * pair[l];
      history[0] = spring.x[l];
      history[1] = spring.y[l];
      history[2] = spring.z[l];
      history[3] = rolling_history.x[l];
      history[4] = rolling_history.y[l];
      history[5] = rolling_history.z[l];
    }
  }
}

}  // namespace granular
