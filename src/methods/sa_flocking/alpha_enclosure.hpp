// V_α of eq. (6) to within a proven bound, without libm: eq. (5)'s exp and log
// as short polynomials over the neighbour arrays, a loop the compiler turns into
// vector code. Algorithm 1 (sa_flocking.cpp) decides its comparisons from the
// bound and evaluates V_i exactly only where the bound cannot decide, so its
// outcome is the exact evaluation's, bit for bit, at a fraction of the cost
// (docs/performance.md, "Method A's search by enclosure").
#pragma once

#include <cstddef>

namespace flocksim {

/// Σ_j V_ij over the neighbours (dimensionless): |value − V_α| ≤ error for V_α as the
/// exact evaluation rounds it (libm's exp and log, terms summed in neighbour order),
/// provided `valid`; invalid when an exponent (r − d_r)² is past kMaxPotentialExponent or not a number.
struct AlphaEnclosure {
  double value = 0.0;
  double error = 0.0;
  /// Σ_j of every term's parts by magnitude (≥ |value|): what the caller's own roundings scale with.
  double magnitude = 0.0;
  bool valid = true;
};

/// The length enclose_alpha reads of xs and ys: n rounded up to whole vectors of 4
/// (a loop shorter than a vector would otherwise run as its scalar tail).
constexpr std::size_t enclosure_padding(std::size_t n) { return (n + 3) & ~std::size_t{3}; }

/// eq. (6) at (x, y) (m) over n neighbours at (xs[j], ys[j]) (m), spacing d_r (m, > 0).
/// xs and ys hold enclosure_padding(n) finite values (the ones past n are read, not summed).
AlphaEnclosure enclose_alpha(const double* xs, const double* ys, std::size_t n, double x, double y, double d_r);

/// e^u for 0 ≤ u ≤ 709, relative error below 1e-15 (the polynomial enclose_alpha uses).
double exp_polynomial(double u);
/// ln r for a positive normal r, error below 1e-15·(1 + |ln r|) (the polynomial enclose_alpha uses).
double log_polynomial(double r);

}  // namespace flocksim
