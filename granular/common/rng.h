// rng.h -- the project's random-number generator and distributions.
//
// Why our own: std::normal_distribution and friends are implementation-defined, so the same
// seed gives different numbers under libstdc++ and libc++. A run must give the same bytes
// everywhere, so both the engine (xoshiro256**, seeded through SplitMix64) and the
// distributions are defined here. Streams for independent purposes are derived by `Fork`, so
// adding a draw in one place does not shift the numbers drawn elsewhere.
#ifndef GRANULAR_COMMON_RNG_H_
#define GRANULAR_COMMON_RNG_H_

#include <cstdint>

namespace granular {

class Rng {
 public:
  explicit Rng(uint64_t seed);

  // Next 64 random bits (xoshiro256**, Blackman & Vigna 2018).
  uint64_t NextBits();
  // Uniform in [0, 1) with 53 random bits.
  double Uniform();
  // Uniform in [low, high).
  double Uniform(double low, double high);
  // Standard normal by the Box-Muller transform (both outputs used in turn).
  double Normal();
  double Normal(double mean, double standard_deviation);
  // Normal(mean, sd) redrawn until it falls in [low, high] (the thesis's size sampling, §3.3).
  double TruncatedNormal(double mean, double standard_deviation, double low, double high);
  // Uniform integer in [0, n), n > 0, without modulo bias.
  uint64_t UniformInt(uint64_t n);
  // An independent stream keyed by `stream_id`; does not advance this generator.
  Rng Fork(uint64_t stream_id) const;

 private:
  uint64_t state_[4];
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

}  // namespace granular

#endif  // GRANULAR_COMMON_RNG_H_
