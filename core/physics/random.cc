#include "core/physics/random.h"

#include <cmath>
#include <limits>

namespace hpp {
namespace {

std::uint64_t SplitMix64(std::uint64_t& x) {
  x += 0x9E3779B97F4A7C15ULL;
  std::uint64_t z = x;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

constexpr std::uint64_t RotateLeft(std::uint64_t x, int k) {
  return (x << k) | (x >> (64 - k));
}

// ln 2 split so that k * kLn2Hi is exact for |k| < 2^11 (kLn2Hi has its low bits zero).
constexpr double kLn2Hi = 6.93147180369123816490e-01;
constexpr double kLn2Lo = 1.90821492927058770002e-10;
constexpr double kSqrtHalf = 0.70710678118654752440;

}  // namespace

RandomGenerator::RandomGenerator(std::uint64_t seed) {
  std::uint64_t x = seed;
  for (auto& word : s_) word = SplitMix64(x);
  // SplitMix64 never returns four zeros in a row from consecutive states, but be explicit.
  if ((s_[0] | s_[1] | s_[2] | s_[3]) == 0) s_[0] = 1;
}

std::uint64_t RandomGenerator::NextU64() {
  const std::uint64_t result = RotateLeft(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = RotateLeft(s_[3], 45);
  return result;
}

double RandomGenerator::NextUniform() {
  // 2^-53 times a 53-bit integer: exact conversion, exact product.
  return static_cast<double>(NextU64() >> 11) * 0x1.0p-53;
}

double RandomGenerator::NextUniform(double lo, double hi) {
  return lo + (hi - lo) * NextUniform();
}

double RandomGenerator::NextGaussian() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u = 0.0;
  double v = 0.0;
  double s = 0.0;
  do {
    u = 2.0 * NextUniform() - 1.0;
    v = 2.0 * NextUniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double factor = std::sqrt(-2.0 * PortableLog(s) / s);  // sqrt is correctly rounded
  spare_ = v * factor;
  has_spare_ = true;
  return u * factor;
}

bool RandomGenerator::NextBernoulli(double p) {
  const double u = NextUniform();
  return u < p;
}

std::uint64_t DeriveSeed(std::uint64_t base_seed, std::uint64_t stream) {
  std::uint64_t x = base_seed;
  const std::uint64_t a = SplitMix64(x);
  std::uint64_t y = a ^ (stream * 0xD1B54A32D192ED03ULL);
  return SplitMix64(y);
}

double PortableLog(double x) {
  if (x != x || x < 0.0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return -std::numeric_limits<double>::infinity();
  if (x == std::numeric_limits<double>::infinity()) return x;
  int e = 0;
  double m = std::frexp(x, &e);  // x = m·2^e, m in [0.5, 1), exact
  if (m < kSqrtHalf) {
    m *= 2.0;  // exact
    --e;
  }
  // ln m = 2·atanh(t), t = (m − 1)/(m + 1), |t| ≤ 0.1716, so t² ≤ 0.0295 and eleven terms of
  // the odd series reach far below one ulp.
  const double t = (m - 1.0) / (m + 1.0);
  const double t2 = t * t;
  double series = 1.0 / 23.0;
  for (int k = 10; k >= 0; --k) {
    series = series * t2 + 1.0 / static_cast<double>(2 * k + 1);
  }
  const double ln_m = 2.0 * t * series;
  const double ed = static_cast<double>(e);
  return ed * kLn2Hi + (ln_m + ed * kLn2Lo);
}

double PortableExp(double x) {
  if (x != x) return x;
  if (x > 709.78) return std::numeric_limits<double>::infinity();
  if (x < -745.2) return 0.0;
  // k = round(x / ln2) (via floor of an exactly representable shift), r in [−ln2/2, ln2/2].
  const double kd = std::floor(x / (kLn2Hi + kLn2Lo) + 0.5);
  const double r = (x - kd * kLn2Hi) - kd * kLn2Lo;
  // Taylor series of e^r up to r^14/14!: truncation error < 5e-18 for |r| ≤ 0.347.
  double poly = 1.0;
  for (int n = 14; n >= 1; --n) {
    poly = 1.0 + poly * r / static_cast<double>(n);
  }
  return std::ldexp(poly, static_cast<int>(kd));
}

}  // namespace hpp
