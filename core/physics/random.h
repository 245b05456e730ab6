#pragma once
// Seeded pseudo-random numbers that are bit-for-bit reproducible on every platform.
//
// Why not <random>: the engines are portable, but std::normal_distribution and
// std::uniform_real_distribution are not (each standard library uses its own algorithm), so a
// seeded run would give different noise with libstdc++ and libc++ or across versions. This
// generator defines every step itself:
//
//   * seeding: SplitMix64 expands one 64-bit seed into the 256-bit state (never all zero);
//   * bits:    xoshiro256** (Blackman & Vigna, 2018), period 2^256 − 1;
//   * uniform: the top 53 bits scaled by 2^-53, i.e. a double in [0, 1);
//   * normal:  Marsaglia's polar method, N(0, 1); draws come in pairs, the second one is kept
//              for the next call;
//   * log/exp: PortableLog / PortableExp below, built only from IEEE-754 operations that are
//              correctly rounded everywhere (+ − × ÷ and frexp/ldexp), so no libm differences
//              enter. random.cc is compiled with -ffp-contract=off so no fused multiply-add
//              changes the rounding on CPUs that have one.
//
// A RandomGenerator is plain state (copyable, no allocation); a copy continues the same stream.
// For independent streams per asset or per link use DeriveSeed(base_seed, stream_id).

#include <array>
#include <cstdint>

namespace hpp {

class RandomGenerator {
 public:
  explicit RandomGenerator(std::uint64_t seed = 0);

  // Next 64 raw bits (xoshiro256**).
  std::uint64_t NextU64();
  // Uniform double in [0, 1) with 53 random bits.
  double NextUniform();
  // Uniform double in [lo, hi).
  double NextUniform(double lo, double hi);
  // Standard normal N(0, 1) (Marsaglia polar method).
  double NextGaussian();
  // true with probability p (p ≤ 0 never, p ≥ 1 always); consumes one uniform draw.
  bool NextBernoulli(double p);

 private:
  std::array<std::uint64_t, 4> s_{};
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// Seed of sub-stream `stream` of a run seeded with `base_seed` (SplitMix64 mixing of both),
// so that e.g. asset i gets DeriveSeed(run_seed, i) and streams do not overlap in practice.
std::uint64_t DeriveSeed(std::uint64_t base_seed, std::uint64_t stream);

// Natural logarithm of x > 0 (finite), from frexp and an atanh series; error below 2 ulp.
// Returns -inf for 0 and NaN for negative or NaN input.
double PortableLog(double x);
// e^x for finite x, by range reduction x = k·ln2 + r and a degree-14 Taylor polynomial;
// error below 2 ulp over the normal range. Overflows to +inf, underflows to 0.
double PortableExp(double x);

}  // namespace hpp
