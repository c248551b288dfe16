// hooke_batch.h -- the sphere-sphere contact law of hooke_contact.h + rolling_resistance.h
// (epsd2) evaluated for many contacts at once, several contacts per SIMD register. SI units.
//
// Every lane performs exactly the scalar kernel's floating-point operations in the scalar
// kernel's order (no fused multiply-add, the build has -ffp-contract=off; branches become
// selects), so the results are bit-identical to EvaluateContact + the pair loop's torque
// formulas, on every instruction set: hooke_batch_test checks that against the scalar kernel,
// for every width this CPU runs. That keeps a run's bytes independent of the machine and of the
// thread count.
//
// The interface is plain arrays: the per-ISA kernels are compiled with their own -m flags and
// must share no inline C++ (Eigen, std templates) with the rest of the program (hooke_batch.cc).
#ifndef GRANULAR_CONTACT_HOOKE_BATCH_H_
#define GRANULAR_CONTACT_HOOKE_BATCH_H_

#include <cstdint>

namespace granular {

struct PairParameters;

// One material pair's coefficients, as the batch kernel reads them (from PairParameters).
struct HookeBatchCoefficients {
  double normal_stiffness = 0.0;            // k_n [N/m]
  double tangential_stiffness = 0.0;        // k_t [N/m]
  double tangential_damping = 0.0;          // gamma_t [kg/s]
  double sliding_friction = 0.0;            // mu
  double absolute_normal_damping = -1.0;    // gamma_n [kg/s] if >= 0
  double restitution_damping_factor = 0.0;  // else gamma_n = factor sqrt(m* k_n)
  double rolling_friction = 0.0;            // mu_r; 0 = no rolling torque (model none)
  double rolling_stiffness_factor = 0.0;    // 2.25 k_n mu_r^2, so k_r = factor R*^2
};

// The batch row of a pair's law, and whether the batch kernel can evaluate it at all (epsd2 or
// no rolling resistance; damping absolute or from a cached restitution factor).
HookeBatchCoefficients ToHookeBatchCoefficients(const PairParameters& params);
bool HookeBatchSupports(const PairParameters& params);

// Per-particle arrays (Eigen::Vector3d arrays are 3 contiguous doubles per particle).
struct HookeBatchParticles {
  const double* velocity = nullptr;          // 3 per particle
  const double* angular_velocity = nullptr;  // 3 per particle
  const double* radius = nullptr;
  const double* inverse_mass = nullptr;
};

// `count` touching contacts, structure of arrays. Inputs: the pair's members and list index,
// its coefficient row and its separation p_i - p_j - shift with |.|^2 < (r_i + r_j)^2. The
// input arrays must be readable up to count rounded up to kHookeBatchPadding (padding entries
// must hold valid particle and coefficient indices); histories are only written for k < count.
// Outputs (same padding): the force on i, the torques on i and j (contact force lever and
// rolling torque) and overlap / min(r_i, r_j).
struct HookeBatchContacts {
  int32_t count = 0;
  const int32_t* first = nullptr;
  const int32_t* second = nullptr;
  const int64_t* pair = nullptr;
  const int32_t* coefficients = nullptr;
  const double* separation[3] = {nullptr, nullptr, nullptr};
  const double* distance_sq = nullptr;
  double* force[3] = {nullptr, nullptr, nullptr};
  double* torque_first[3] = {nullptr, nullptr, nullptr};
  double* torque_second[3] = {nullptr, nullptr, nullptr};
  double* overlap_ratio = nullptr;
};

inline constexpr int32_t kHookeBatchPadding = 8;  // the widest lane count

// The neighbour list and particle arrays the touching test reads (the pair loop's first half):
// list pair p joins first[p] and second[p] at the image shift shifts[3 shift_index[p]].
struct PairListView {
  const int32_t* first = nullptr;
  const int32_t* second = nullptr;
  const uint8_t* shift_index = nullptr;
  const double* shifts = nullptr;    // 3 per image
  const double* position = nullptr;  // 3 per particle
  const double* radius = nullptr;
  const int32_t* material = nullptr;
  int32_t material_count = 0;
  uint8_t* touching = nullptr;  // per pair: 1 while the pair touches
  double* histories = nullptr;  // 6 per pair, zeroed when a contact ends
};

// Where the touching test appends the contacts it finds (the inputs of HookeBatchContacts).
struct TouchingPairs {
  int32_t* first = nullptr;
  int32_t* second = nullptr;
  int64_t* pair = nullptr;
  int32_t* coefficients = nullptr;
  double* separation[3] = {nullptr, nullptr, nullptr};
  double* distance_sq = nullptr;
};

// True if FindTouchingPairs runs vectorised on this CPU (AVX-512 F/VL with BMI2).
bool VectorTouchingTestAvailable();
// Tests list pairs [pair_begin, pair_end): |p_i - p_j - shift|^2 < (r_i + r_j)^2 with the
// scalar pair loop's operations in its order. Sets `touching`, clears the history of a pair
// that stopped touching, appends each touching pair to `out` at index count, count + 1, ...
// (out must hold pair_end - pair_begin + kHookeBatchPadding more entries) and returns the new
// count. Vectorised where VectorTouchingTestAvailable(), else FindTouchingPairsScalar.
int32_t FindTouchingPairs(const PairListView& list, int64_t pair_begin, int64_t pair_end,
                          const TouchingPairs& out, int32_t count);
int32_t FindTouchingPairsScalar(const PairListView& list, int64_t pair_begin, int64_t pair_end,
                                const TouchingPairs& out, int32_t count);

enum class HookeBatchIsa { kAuto, kSse2, kAvx2, kAvx512 };

// The widest instruction set this CPU runs (kAuto resolved), or `requested` if it runs it.
HookeBatchIsa ResolveHookeBatchIsa(HookeBatchIsa requested);
const char* HookeBatchIsaName(HookeBatchIsa isa);

// Advances the histories (6 doubles per list pair: tangential spring, rolling spring, as
// ContactHistory) of the `count` contacts by one step dt and fills the outputs.
void HookeBatch(HookeBatchIsa isa, const HookeBatchCoefficients* coefficients,
                const HookeBatchParticles& particles, double* histories, double dt,
                const HookeBatchContacts& contacts);

}  // namespace granular

#endif  // GRANULAR_CONTACT_HOOKE_BATCH_H_
