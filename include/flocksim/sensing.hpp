// Sensors and the radio: what robots can know about each other and obstacles.
#pragma once

#include <cstdint>
#include <numbers>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "flocksim/controller.hpp"
#include "flocksim/model.hpp"
#include "flocksim/spatial_grid.hpp"
#include "flocksim/world.hpp"

namespace flocksim {

/// Robots j ≠ i with ‖p_j − p_i‖ < range and a clear line of sight (docs/method-b.md §B.2),
/// as relative readings in ascending id order. `grid` must index `positions`;
/// `velocities` (m/s, same indexing), if given, fills NeighbourReading::velocity.
/// With `occluder_radii` (m, indexed like positions) it is sense_neighbours_occluded.
/// With `line_of_sight` false obstacles hide no one (swarm.line_of_sight: SwarmLab's sensing).
void sense_neighbours(int i, double range, const std::vector<Vec3>& positions, const World& world,
                      const SpatialGrid& grid, std::vector<int>& scratch, std::vector<NeighbourReading>& out,
                      const std::vector<Vec3>* velocities = nullptr,
                      const std::vector<double>* occluder_radii = nullptr, double max_occluder_radius = 0.0,
                      bool line_of_sight = true);

/// sense_neighbours' readings from `candidates` (ascending ids, already within range:
/// a grid query's result): every j ≠ i with a clear line of sight, in that order.
/// `blocked`, if given, is parallel to candidates: 1 or 0 where
/// world.sight_blocked(p_i, p_j) is already known on these positions, −1 where not.
/// `offsets`, if given, is parallel to candidates: world.offset(p_i, p_j) already
/// computed, m (SpatialGrid::query's offsets).
void read_neighbours(int i, std::span<const int> candidates, const std::vector<Vec3>& positions, const World& world,
                     std::vector<NeighbourReading>& out, const std::vector<Vec3>* velocities = nullptr,
                     bool line_of_sight = true, const signed char* blocked = nullptr, const Vec3* offsets = nullptr);

/// sense_neighbours where robot j is also hidden when the segment from robot i to
/// robot j passes through the body of a third robot m (a ball of radii[m], m, about
/// its centre: a disc for planar robots), as ARGoS's omnidirectional camera rays are
/// stopped by bodies (docs/baseline-models.md §C.5). Every robot within range + max_radius (the
/// largest of radii) can occlude, whether or not it is itself seen. Occluders are tested nearest first and
/// binned by azimuth, so a target checks only those that can reach its bearing:
/// about O(k log k) for the k robots in reach (the brute-force rule is O(k²)).
void sense_neighbours_occluded(int i, double range, const std::vector<Vec3>& positions, const World& world,
                               const SpatialGrid& grid, std::vector<int>& scratch, std::vector<NeighbourReading>& out,
                               const std::vector<Vec3>* velocities, const std::vector<double>& radii,
                               double max_radius, bool line_of_sight = true);

/// True if the segment from `from` to `light` (m) enters the vertical cylinder of `radius`
/// about `centre` (m) that stands from centre.z up to centre.z + `height` (m): the point
/// where its xy-projection enters the disc lies within the segment and at a z inside
/// the body. A segment that starts inside the disc does not enter it (ARGoS's 2D ray query).
bool light_ray_blocked(const Vec3& from, const Vec3& light, const Vec3& centre, double radius, double height);

/// The light sensor of robot i: light − positions[i] (m, world axes) when that is no
/// farther than `range` (3D, m) and, with `radii` (m, indexed like positions), no
/// other robot's body (a cylinder of radii[j] and `body_height`, m, on its position)
/// is entered by the ray from positions[i] to `light` (light_ray_blocked); else
/// nullopt. `grid` must index `positions`; robots are taken to stand in one
/// horizontal plane; max_radius is the largest of radii. O(k) for the k robots near
/// the low part of the ray.
std::optional<Vec3> sense_light(int i, const Vec3& light, double range, const std::vector<Vec3>& positions,
                                const SpatialGrid& grid, std::vector<int>& scratch, const std::vector<double>* radii,
                                double max_radius, double body_height);

/// True if the segment from the origin to `target` passes strictly within `radius` of `centre` (m).
bool segment_hits_ball(const Vec3& target, const Vec3& centre, double radius);

/// Active sonar: the closest boundary point of every obstacle within `range`,
/// relative to `position`, nearest first (so out[0] is C_No − u_N). This is also
/// the "ideal" obstacle sensor of docs/method-a.md §A.2 (see sense_ideal_obstacles). If
/// `normals` is given it is refilled in the same order with the outward unit
/// surface normal at each point (BoundaryPoint::normal).
void sense_sonar(const Vec3& position, double range, const World& world, std::vector<Vec3>& out,
                 std::vector<Vec3>* normals = nullptr);

/// docs/method-a.md §A.2 ideal obstacle sensor: exactly sense_sonar (closest boundary point of
/// every obstacle with distance < `range`, m, relative to `position`, nearest first).
void sense_ideal_obstacles(const Vec3& position, double range, const World& world, std::vector<Vec3>& out,
                           std::vector<Vec3>* normals = nullptr);

/// A ring of sonars in the xy-plane (docs/method-a.md §A.2): the model's RobotSpec::sonar_ring type.
using SonarRing = SonarRingSpec;

/// The AmigoBot's 8 sonars: bearings 90°, 41°, 15°, −15°, −41°, −90° (front) and
/// −145°, 145° (rear), in that order, as radians; 30° cones, 7 rays, 0.1–5.0 m.
SonarRing amigobot_sonar_ring();

/// Throws std::invalid_argument, naming the field, if `ring` breaks a bound
/// documented on SonarRing or has a non-finite bearing.
void validate_sonar_ring(const SonarRing& ring);

/// Sonar ring reading of a robot at `position` (m) facing `heading_rad` (rad from
/// +x, CCW): sonar s casts ring.rays_per_sonar horizontal rays at heading +
/// bearing_s + offsets evenly spaced over [−cone/2, +cone/2] (just the axis for
/// one ray) and keeps the nearest hit (the first ray on ties); if that distance
/// is within [min_range, max_range] it appends one point, hit − position (m,
/// z = 0). Readings are in sonar order; a silent sonar appends nothing. Throws
/// std::invalid_argument for an invalid ring or a non-finite position or heading.
/// If `normals` is given it is refilled in the same order with the outward unit
/// normal of the surface each reading's ray struck (the obstacle's, at the hit point).
void sense_sonar_ring(const Vec3& position, double heading_rad, const SonarRing& ring, const World& world,
                      std::vector<Vec3>& out, std::vector<Vec3>* normals = nullptr);

/// Other robots as sonar targets: robot j is a disc of radii[j] (m) at positions[j]
/// (its xy), found through `grid` (which must index `positions`); `self` is skipped.
struct SonarRobotTargets {
  const std::vector<Vec3>* positions = nullptr;
  const std::vector<double>* radii = nullptr;
  const SpatialGrid* grid = nullptr;
  int self = -1;
  double max_radius = 0.0;  ///< largest of radii, m
};

/// sense_sonar_ring where every ray also stops at the nearest robot disc of `robots`
/// (a real sonar cannot tell a robot from an obstacle). Only robots within max_range +
/// max_radius are tested, so a step costs O(N·k) for N robots with k near each.
/// A reading from a robot body has that body's horizontal radial normal.
void sense_sonar_ring(const Vec3& position, double heading_rad, const SonarRing& ring, const World& world,
                      const SonarRobotTargets& robots, std::vector<Vec3>& out, std::vector<Vec3>* normals = nullptr);

/// Distance along the unit xy-direction `dir` from `origin` to where the ray enters the
/// disc (centre, radius), m; 0 when origin is inside; kInfinity on a miss (z ignored).
double ray_enter_disc(const Vec3& origin, const Vec3& dir, const Vec3& centre, double radius);

/// Measurement noise (faults.sensor_noise): adds N(0, σ_n²I) to every relative
/// position in `neighbours` (z untouched when `planar`; distances recomputed)
/// and N(0, σ_s²) to the range of every echo along its direction, a range
/// pushed below 0 reading as 0. σ in m; draws come from `rng` in reading order.
void perturb_readings(double neighbour_sigma, double sonar_sigma, bool planar, Rng& rng,
                      std::vector<NeighbourReading>& neighbours, std::vector<Vec3>& echoes);

/// True if the graph with an edge wherever ‖p_i − p_j‖ < link_range and the
/// segment p_i–p_j is unobstructed is connected (the initialNetworkAssumption).
bool neighbour_graph_connected(const std::vector<Vec3>& positions, double link_range, const World& world);

/// The message medium: a message sent at step k reaches every receiver within the
/// sender's comm range, with line of sight when CommsConfig::line_of_sight (evaluated
/// at send time), and is read at
/// step k + 1 + delay_steps unless lost (independent Bernoulli per delivery);
/// delay and loss are those of the link's class (CommsConfig::link).
class Medium {
 public:
  Medium(const CommsConfig& config, int robot_count, std::uint64_t seed);

  /// Faults the medium honours from now on: robots flagged in `disabled` neither
  /// send nor receive, and the (sorted, a < b) `cut` pairs cannot reach each
  /// other. Both are owned by the caller and must outlive their use; null = none.
  void set_faults(const std::vector<char>* disabled, const std::vector<std::pair<int, int>>* cut);
  /// Queues `outbox` of `sender`, sent at `step` from the `positions` snapshot.
  /// `audience`, if given, is the broadcast audience the medium would find itself
  /// (every other robot within the sender's comm range, neither disabled nor cut
  /// off, with line of sight when CommsConfig::line_of_sight; ascending): a caller
  /// that already has it saves the search.
  void send(int sender, std::vector<Message>& outbox, int step, const std::vector<Vec3>& positions,
            const std::vector<RobotSpec>& robots, const World& world, const SpatialGrid& grid,
            const std::vector<int>* audience = nullptr);
  /// The comms configuration the medium was made with.
  const CommsConfig& config() const { return config_; }
  /// Moves the messages due at `step` into the inboxes (clearing the previous ones).
  void deliver(int step);
  /// Messages robot i reads at the current step.
  std::span<const Message> inbox(int i) const;
  /// Total deliveries so far (after loss).
  long long delivered() const { return delivered_; }

 private:
  struct Pending {
    int due_step;
    int receiver;
    Message message;
  };
  CommsConfig config_;
  Rng rng_;
  const std::vector<char>* disabled_ = nullptr;
  const std::vector<std::pair<int, int>>* cut_ = nullptr;
  std::vector<Pending> pending_;          // in send order; stable partition keeps it deterministic
  std::vector<std::vector<Message>> inboxes_;
  std::vector<int> scratch_;
  long long delivered_ = 0;
};

}  // namespace flocksim
