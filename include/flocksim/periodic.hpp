// Periodic world boundaries (Vicsek et al. 1995, docs/baseline-models.md §C.3): a box whose
// opposite faces are glued, so positions wrap and distances use the minimum image.
#pragma once

#include <cmath>

#include "flocksim/core.hpp"

namespace flocksim {

/// The box [0, L_x) × [0, L_y) × [0, L_z) with periodic axes; an axis of size 0
/// is open (a 2D L×L box is {L, L, 0}).
struct PeriodicBox {
  Vec3 size{0, 0, 0};  ///< period along x, y, z, m, >= 0 (0: that axis does not wrap)

  /// True if `axis` (0, 1, 2) wraps.
  bool periodic(int axis) const { return size[axis] > 0.0; }

  /// p with every periodic coordinate brought into [0, L).
  Vec3 wrap(const Vec3& p) const {
    Vec3 q = p;
    for (int k = 0; k < 3; ++k) {
      if (!periodic(k)) continue;
      q[k] -= size[k] * std::floor(q[k] / size[k]);
      if (q[k] >= size[k]) q[k] = 0.0;  // a tiny negative coordinate rounds up to L
    }
    return q;
  }

  /// std::round(r), bit for bit, without libm's out-of-line call in the common case
  /// |r| < 0.5 (a pair inside half a period): there the result is a signed zero.
  /// The offset is on every neighbour test of a periodic world.
  static double nearest_period(double r) { return std::abs(r) < 0.5 ? std::copysign(0.0, r) : std::round(r); }

  /// Minimum-image displacement to − from, m: every periodic component in
  /// [−L/2, L/2], so a point across the seam is at its short offset.
  Vec3 offset(const Vec3& from, const Vec3& to) const {
    Vec3 d = to - from;
    for (int k = 0; k < 3; ++k)
      if (periodic(k)) d[k] -= size[k] * nearest_period(d[k] / size[k]);
    return d;
  }
};

/// True if any axis of `box` wraps.
inline bool is_periodic(const PeriodicBox& box) { return box.periodic(0) || box.periodic(1) || box.periodic(2); }

}  // namespace flocksim
