// The number forms of trajectory.csv, written straight into a reused buffer:
// the bytes are exactly fmt's ("{:.6f}", "{:.3f}", "{:g}", "{}"), without a
// format string parsed per value. A row of a cheap step (Vicsek) cost more to
// format than to simulate.
#pragma once

#include <fmt/compile.h>
#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>

namespace flocksim::csv {

/// Room a number of this file may need in a write_* buffer (fmt's "{:.6f}" of
/// the largest double is 316 characters).
constexpr std::size_t kMaxNumberChars = 352;

/// Writes the decimal form of the integer `v` (as fmt's "{}") at w; returns the end.
template <class Int>
inline char* write_int(char* w, Int v) {
  return std::to_chars(w, w + 24, v).ptr;
}

/// Appends the decimal form of the integer `v` (as fmt's "{}").
template <class Int>
inline void append_int(std::string& out, Int v) {
  char buf[24];
  out.append(buf, write_int(buf, v));
}

/// Writes `x` with `Digits` (1..9) decimals at w (kMaxNumberChars of room),
/// byte for byte as fmt's "{:.Nf}" (correctly rounded, ties to even on the
/// exact binary value); returns the end. The fast path rounds the exact
/// product x·10^N (an fma gives its rounding error) when it is not within
/// 10⁻⁹ of a tie; a tie, a huge or non-finite value and a negative value that
/// rounds to zero go to fmt itself.
template <int Digits>
inline char* write_fixed(char* w, double x) {
  static_assert(Digits >= 1 && Digits <= 9);
  constexpr double kScale = [] {
    double s = 1.0;
    for (int k = 0; k < Digits; ++k) s *= 10.0;
    return s;
  }();
  constexpr auto kScaleInt = static_cast<std::uint64_t>(kScale);
  const double ax = std::abs(x);
  if (ax < 1e9) {
    const double p = ax * kScale;             // < 1e18: n below is exact
    const double e = std::fma(ax, kScale, -p);  // ax·10^N = p + e exactly
    const double n = std::floor(p);
    const double frac = (p - n) + e;  // p − n is exact (Sterbenz for n ≥ 1)
    if (std::abs(frac - 0.5) > 1e-9) {
      const std::uint64_t q = static_cast<std::uint64_t>(n) + (frac > 0.5 ? 1 : 0);
      const bool negative = std::signbit(x);
      if (!(negative && q == 0)) {
        if (negative) *w++ = '-';
        w = std::to_chars(w, w + 24, q / kScaleInt).ptr;
        *w++ = '.';
        std::uint64_t f = q % kScaleInt;
        for (int k = Digits - 1; k >= 0; --k) {
          w[k] = static_cast<char>('0' + f % 10);
          f /= 10;
        }
        return w + Digits;
      }
    }
  }
  if constexpr (Digits == 6)
    return fmt::format_to(w, FMT_COMPILE("{:.6f}"), x);
  else
    return fmt::format_to(w, "{:.{}f}", x, Digits);
}

/// Appends `x` as write_fixed writes it.
template <int Digits>
inline void append_fixed(std::string& out, double x) {
  char buf[kMaxNumberChars];
  out.append(buf, write_fixed<Digits>(buf, x));
}

/// Writes `x` as fmt's "{:g}" (six significant digits) at w; returns the end. An
/// integer of at most six digits (a count, a flag, an id: most status columns)
/// is printed directly.
///
/// Any other value whose six-digit form is fixed-point (decimal exponent X of
/// the rounded value in [−4, 5]) is x correctly rounded to 5 − X decimals, the
/// trailing zeros dropped: the exact product |x|·10^(5−X) rounded as in
/// write_fixed, X the one exponent whose rounded product has six digits. Ties
/// and the exponent forms go to fmt itself.
inline char* write_general(char* w, double x) {
  if (std::abs(x) < 999999.5 && x == std::floor(x) && !(x == 0.0 && std::signbit(x)))
    return write_int(w, static_cast<long long>(x));
  constexpr double kPow[11] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10};  // exact
  constexpr std::uint64_t kPowInt[11] = {1,         10,         100,         1000,         10000,      100000,
                                         1000000,   10000000,   100000000,   1000000000,   10000000000};
  const double ax = std::abs(x);
  if (ax >= 1e-5 && ax < 1e6) {
    int exp10 = 5;  // a guess of ⌊log10 |x|⌋, corrected below on the exact product
    while (exp10 > -5 && ax < kPow[exp10 + 5] * 1e-5) --exp10;
    for (int tries = 0; tries < 4; ++tries) {
      int decimals = 5 - exp10;
      const double scale = kPow[decimals];
      const double p = ax * scale;              // < 1e7: n below is exact
      const double e = std::fma(ax, scale, -p);  // ax·10^D = p + e exactly
      const double n = std::floor(p);
      const double frac = (p - n) + e;           // in (−1, 1)
      const double whole = frac < 0.0 ? n - 1.0 : n;  // ⌊ax·10^D⌋
      if (whole >= 1e6 && exp10 < 5) {
        ++exp10;
        continue;
      }
      if (whole < 1e5 && exp10 > -5) {
        --exp10;
        continue;
      }
      if (whole < 1e5 || whole >= 1e6 || !(std::abs(frac - 0.5) > 1e-9)) break;  // a tie (or near one): fmt
      std::uint64_t q = static_cast<std::uint64_t>(n) + (frac > 0.5 ? 1 : 0);
      if (q == 1000000) {  // rounds up into the next decade: six digits one place up
        if (decimals == 0) break;
        q = 100000;
        --decimals;
      } else if (exp10 == -5) {
        break;  // an exponent form
      }
      if (std::signbit(x)) *w++ = '-';
      const std::uint64_t unit = kPowInt[decimals];
      w = std::to_chars(w, w + 24, q / unit).ptr;
      std::uint64_t f = q % unit;
      int kept = decimals;
      while (kept > 0 && f % 10 == 0) {
        f /= 10;
        --kept;
      }
      if (kept > 0) {
        *w++ = '.';
        for (int k = kept - 1; k >= 0; --k) {
          w[k] = static_cast<char>('0' + f % 10);
          f /= 10;
        }
        w += kept;
      }
      return w;
    }
  }
  return fmt::format_to(w, FMT_COMPILE("{:g}"), x);
}

/// Appends `x` as write_general writes it.
inline void append_general(std::string& out, double x) {
  char buf[kMaxNumberChars];
  out.append(buf, write_general(buf, x));
}

}  // namespace flocksim::csv
