#include "methods/sa_flocking/alpha_enclosure.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "methods/sa_flocking/sa_flocking.hpp"

namespace flocksim {

namespace {

constexpr double kLog2e = 1.4426950408889634;
// ln 2 in two parts (fdlibm's split): k·kLn2Hi is exact for |k| < 2^20.
constexpr double kLn2Hi = 6.93147180369123816490e-01;
constexpr double kLn2Lo = 1.90821492927058770002e-10;
// Adding 1.5·2^52 rounds to an integer and leaves it in the low bits of the sum.
constexpr double kShift = 0x1.8p52;
constexpr std::uint64_t kMantissa = 0x000FFFFFFFFFFFFFull;
// √½'s bits less 1022's exponent field, and that field.
constexpr std::uint64_t kExponent1022 = 1022ull << 52;
constexpr std::uint64_t kSqrtHalfBelowOne = 0x3FE6A09E667F3BCDull - kExponent1022;

[[gnu::always_inline]] inline std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }
[[gnu::always_inline]] inline double from_bits(std::uint64_t b) { return std::bit_cast<double>(b); }
// A positive normal v's bits b as m·2^e, m ∈ [1, 2): e (exact, as a double) and m.
[[gnu::always_inline]] inline double exponent_of(std::uint64_t b) {
  return (from_bits((b >> 52) | bits(0x1p52)) - 0x1p52) - 1023.0;
}
[[gnu::always_inline]] inline double mantissa_of(std::uint64_t b) { return from_bits((b & kMantissa) | bits(1.0)); }

// Taylor coefficients 1/k!, k = 2..13.
constexpr double kF2 = 1.0 / 2.0, kF3 = 1.0 / 6.0, kF4 = 1.0 / 24.0, kF5 = 1.0 / 120.0, kF6 = 1.0 / 720.0,
                 kF7 = 1.0 / 5040.0, kF8 = 1.0 / 40320.0, kF9 = 1.0 / 362880.0, kF10 = 1.0 / 3628800.0,
                 kF11 = 1.0 / 39916800.0, kF12 = 1.0 / 479001600.0, kF13 = 1.0 / 6227020800.0;

// e^u = 2^k·e^t, t = u − k ln 2, |t| ≤ ln 2 / 2 (plus 2^-40); e^t to t^13: the
// remainder is below 5·10⁻¹⁸ relative, the roundings a few ulp.
[[gnu::always_inline]] inline double exp_poly(double u) {
  const double s = u * kLog2e + kShift;
  const double k = s - kShift;
  const double t = (u - k * kLn2Hi) - k * kLn2Lo;
  // Estrin's scheme: the products pair up, so a term waits on 5 steps, not Horner's 13.
  const double t2 = t * t;
  const double t4 = t2 * t2;
  const double t8 = t4 * t4;
  const double q0 = (1.0 + t) + (kF2 + kF3 * t) * t2;
  const double q1 = (kF4 + kF5 * t) + (kF6 + kF7 * t) * t2;
  const double q2 = (kF8 + kF9 * t) + (kF10 + kF11 * t) * t2;
  const double q3 = kF12 + kF13 * t;
  const double p = (q0 + q1 * t4) + (q2 + q3 * t4) * t8;
  // 2^k from k's bits in s (k ≥ 0 for u ≥ 0).
  return p * from_bits((bits(s) - bits(kShift) + 1023u) << 52);
}

// The atanh series' coefficients 1/k, k = 3, 5, …, 19.
constexpr double kI3 = 1.0 / 3.0, kI5 = 1.0 / 5.0, kI7 = 1.0 / 7.0, kI9 = 1.0 / 9.0, kI11 = 1.0 / 11.0,
                 kI13 = 1.0 / 13.0, kI15 = 1.0 / 15.0, kI17 = 1.0 / 17.0, kI19 = 1.0 / 19.0;

// ln r = e ln 2 + ln m, m ∈ [√½, √2); ln m = 2 atanh f, f = (m − 1)/(m + 1),
// |f| ≤ 0.1716, by its series to f^19: the remainder is below 3·10⁻¹⁷ relative.
// e and m by integer steps alone (no select, so the loop vectorises): past
// √½·2^(e − 1022)'s bits the exponent field counts e + 1022 (r ≥ 2^-1021).
[[gnu::always_inline]] inline double log_poly(double r) {
  const std::uint64_t b = bits(r);
  const std::uint64_t q = (b - kSqrtHalfBelowOne) >> 52;
  const double m = from_bits(b - (q << 52) + kExponent1022);
  const double e = (from_bits(q | bits(0x1p52)) - 0x1p52) - 1022.0;
  const double f = (m - 1.0) / (m + 1.0);
  const double z = f * f;
  const double z2 = z * z;
  const double z4 = z2 * z2;
  const double z8 = z4 * z4;
  const double q0 = (1.0 + kI3 * z) + (kI5 + kI7 * z) * z2;
  const double q1 = (kI9 + kI11 * z) + (kI13 + kI15 * z) * z2;
  const double q2 = kI17 + kI19 * z;
  const double p = (q0 + q1 * z4) + q2 * z8;
  return e * kLn2Hi + (e * kLn2Lo + 2.0 * f * p);
}

// Error budget. Each polynomial is within 1e-15 of the true function and libm's
// exp and log within 0.52 ulp, so for the same argument a term is within ~3e-15
// of the exact evaluation's; kTermError leaves a factor 30. The arguments need
// not be the same: r from this loop and from the exact one may differ by a couple
// of ulp (an FMA in one of them), which moves u = (r − d_r)² by up to
// ~1e-15·(u + |r − d_r|·r) and e^u by that much relative: kCondition, a factor 10 over it.
// Each of the two sums (this one, the exact one) adds at most n·2^-53 of the magnitude.
constexpr double kTermError = 1e-13;
constexpr double kCondition = 1e-14;
constexpr double kUnitRoundoff = 0x1p-53;

}  // namespace

double exp_polynomial(double u) { return exp_poly(u); }
double log_polynomial(double r) { return log_poly(r); }

// One copy for AVX2 and FMA, one for any x86-64, chosen at load (glibc's ifunc):
// the enclosure's bound holds for both, so results do not depend on the copy.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
AlphaEnclosure enclose_alpha(const double* xs, const double* ys, std::size_t n, double x, double y, double d_r) {
  AlphaEnclosure out;
  double magnitude = 0.0, terms_error = 0.0, product = 1.0, powers = 0.0;
  // Chunks of kChunk neighbours: the first loop, which the compiler vectorises (no
  // call, no branch but selects, only local arrays written), runs over whole
  // vectors, the padding's terms computed and never summed. Σ ln r_j² is taken as
  // ln Π r_j², one logarithm per call: each r_j² gives its mantissa to a product
  // and its exponent to a sum.
  constexpr std::size_t kChunk = 64;
  double term[kChunk], size[kChunk], exponent[kChunk], error[kChunk], mantissa[kChunk], power[kChunk];
  for (std::size_t first = 0; first < n; first += kChunk) {
    const std::size_t count = std::min(kChunk, n - first);
    const std::size_t width = enclosure_padding(count);
    const double* cx = xs + first;
    const double* cy = ys + first;
    for (std::size_t j = 0; j < width; ++j) {
      const double dx = x - cx[j];
      const double dy = y - cy[j];
      const double r = std::sqrt(dx * dx + dy * dy);
      const double low = r < kMinPotentialDistance ? kMinPotentialDistance : r;
      const double rr = low > kMaxPotentialDistance ? kMaxPotentialDistance : low;
      const double ratio = d_r / rr;
      const double s = rr - d_r;
      const double u = s * s;
      const double ex = exp_poly(u > kMaxPotentialExponent ? kMaxPotentialExponent : u);
      // r² = m·2^e, m ∈ [1, 2): |ln r²| < (|e| + 1) ln 2.
      const std::uint64_t b = bits(rr * rr);
      const double e = exponent_of(b);
      mantissa[j] = mantissa_of(b);
      power[j] = e;
      term[j] = ratio * ratio + ex;
      size[j] = ratio * ratio + ex + (std::abs(e) + 1.0) * kLn2Hi * (1.0 + 0x1p-20);
      error[j] = kTermError * size[j] + kCondition * ex * (u + std::abs(s) * rr);
      exponent[j] = u;
    }
    for (std::size_t j = 0; j < count; ++j) {
      out.value += term[j];
      magnitude += size[j];
      terms_error += error[j];
      product *= mantissa[j];
      powers += power[j];
      // NaN fails this test too.
      if (!(exponent[j] <= kMaxPotentialExponent)) out.valid = false;
    }
    // A product of 64 factors m ∈ [1, 2) stays below 2^64: renormalised once a chunk.
    powers += exponent_of(bits(product));
    product = mantissa_of(bits(product));
  }
  // Σ_j ln r_j²: powers·ln 2 (exact in kLn2Hi below 2^20 powers) plus ln of the product.
  const double logs = powers * kLn2Hi + (powers * kLn2Lo + log_poly(product));
  out.value += logs;
  out.magnitude = magnitude;
  // The product rounds n times (n·2^-53 of it, so as much of its log), the log
  // polynomial and the three roundings above by 1e-15·(1 + |logs|); the sums as before.
  out.error = terms_error + 1e-14 * (1.0 + std::abs(logs)) + 2.0 * static_cast<double>(n) * kUnitRoundoff +
              2.0 * static_cast<double>(n + 2) * kUnitRoundoff * magnitude;
  return out;
}

}  // namespace flocksim
