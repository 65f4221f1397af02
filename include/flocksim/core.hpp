// Core numeric types and the per-robot random streams.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <limits>

namespace flocksim {

/// A point or vector in the world frame, metres (or m/s for velocities).
using Vec3 = Eigen::Vector3d;

/// Infinity as used for "no hop count yet" and "nothing sensed", never logged.
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// True when every component of v is finite.
inline bool is_finite(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

/// Unit vector along v, or `fallback` when ‖v‖ is below `tiny` (never NaN).
inline Vec3 safe_normalized(const Vec3& v, const Vec3& fallback, double tiny = 1e-12) {
  const double n = v.norm();
  return n > tiny ? Vec3(v / n) : fallback;
}

/// splitmix64 finaliser: a bijective 64-bit mixer used to derive stream seeds.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// Seed of stream `stream` of a run seeded `seed` (robots use their id; other
/// consumers use the tags below), so streams never depend on thread count.
constexpr std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  return mix64(mix64(seed) ^ mix64(stream + 0x632BE59BD9B4E019ULL));
}

/// Stream tags for consumers that are not robots (robot streams use 0..N-1).
inline constexpr std::uint64_t kStreamDeployment = 1ULL << 40;
inline constexpr std::uint64_t kStreamMedium = (1ULL << 40) + 1;
inline constexpr std::uint64_t kStreamInitialVelocity = (1ULL << 40) + 2;  ///< swarm.deployment.initial_velocity
inline constexpr std::uint64_t kStreamHeadings = (1ULL << 40) + 3;  ///< random initial headings (draw_headings)
inline constexpr std::uint64_t kStreamJitter = (1ULL << 40) + 4;  ///< swarm.deployment.position_jitter
inline constexpr std::uint64_t kStreamController = 1ULL << 41;  ///< + robot id
inline constexpr std::uint64_t kStreamSensor = 1ULL << 42;      ///< + robot id: sensor noise (faults)

/// xoshiro256** generator with its own uniform and normal draws, so results
/// are identical across standard libraries (std distributions are not).
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0);
  /// Next raw 64-bit value.
  std::uint64_t next();
  /// Uniform in [0, 1).
  double uniform();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal N(0, 1) (Marsaglia polar method).
  double normal();

 private:
  std::uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace flocksim
