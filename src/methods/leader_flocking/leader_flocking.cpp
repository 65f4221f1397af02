// Method B — leader-based 3D flocking (Kim 2023). docs/method-b.md §B.1–B.6; the protocol
// as implemented (message flow, timeouts, degenerate cases) is described in
// docs/method-b.md. Equation numbers "eq. (n)" are the paper's.
#include "methods/leader_flocking/leader_flocking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <variant>

#include <Eigen/Geometry>  // Vec3::cross (core.hpp brings only Eigen/Core)

namespace flocksim {

namespace {

const Vec3 kUp(0.0, 0.0, 1.0);

// Relative tolerance under which a cross product or a horizontal part counts as
// zero: well above rounding noise, far below any geometry that matters (1 nm at 1 km).
constexpr double kParallelTol = 1e-9;

const NeighbourReading* find_neighbour(const std::vector<NeighbourReading>& neighbours, int id) {
  // Observation::neighbours is sorted by ascending id.
  auto it = std::lower_bound(neighbours.begin(), neighbours.end(), id,
                             [](const NeighbourReading& n, int value) { return n.id < value; });
  return (it != neighbours.end() && it->id == id) ? &*it : nullptr;
}

Message broadcast(Payload payload) {
  Message m;
  m.receiver = kBroadcast;
  m.payload = std::move(payload);
  return m;
}

const std::vector<int>& descendant_ids(const TreeAnnounceMsg& a) {
  static const std::vector<int> kNone;
  return a.descendants ? *a.descendants : kNone;
}

bool fresh(int now, int heard_step, int expiry_steps) { return now - heard_step <= expiry_steps; }

LeaderGuidance::Params guidance_params(const LeaderFlockingParams& p, const RobotSpec& self, double dt) {
  LeaderGuidance::Params g;
  g.max_speed = self.max_speed;
  g.circling_speed = p.circling_speed > 0.0 ? p.circling_speed : self.max_speed;
  g.dt = dt;
  g.safety_margin = p.leader_range + p.epsilon;  // SM = L_R + ε (docs/method-b.md §B.6)
  g.escape_radius = p.eta * p.follower_range;    // η·F_R
  // The clear-line test can only look as far as the sonar the robot really has.
  g.sonar_range = self.sonar_range > 0.0 ? self.sonar_range : p.sonar_range;
  g.circling_plane = p.circling_plane;
  g.clear_line = p.clear_line;
  g.exit_behind_and_far = p.circle_exit_behind;
  return g;
}

// Steps after which a convergecast that has stopped growing counts as stalled,
// and a parentless robot with no tree in sight as detached (scaled_timeouts):
// a live wave adds robots every step or two, and a heartbeat lives
// announce_expiry_steps, so twice that plus a margin is silence, whatever N.
// Saturated at a quarter of int's range (about 5·10^8 steps, longer than any
// run) so that it and the timeouts built on it stay in int: the loader accepts
// any announce_expiry_steps an int holds (fuzz_scenario found 2 · 2147483447
// overflowing, tests/data/fuzz/huge_announce_expiry.yaml).
int stall_steps(const LeaderFlockingParams& p) {
  constexpr long long kMaxStallSteps = std::numeric_limits<int>::max() / 4;
  return static_cast<int>(std::min(kMaxStallSteps, 2LL * std::max(1, p.announce_expiry_steps) + 4));
}

// Where a sensed robot will be after the step, relative to us: at
// `relative` now, moving with its own velocity `own` as last tracked (its
// velocity minus the shared command) plus this step's `shared` command, while
// we move with `ours`. Braking is free for every robot (separation.max_change
// limits only the rest), so with `may_brake` its own motion is taken at the
// point of its braking segment, t·own for t in [0, 1], that brings it nearest
// to us: a neighbour escaping from us may stop escaping at the very step we
// stop, and two robots that each relied on the other's escape closed 1–2 m
// unforeseen (docs/method-b.md §11).
// Inline: the floor's passes call it per neighbour up to four times a step.
inline Vec3 predicted_offset(const Vec3& relative, const Vec3& own, const Vec3& shared, const Vec3& ours, double dt,
                             bool may_brake) {
  if (!may_brake) return relative + (own + shared - ours) * dt;
  const Vec3 base = relative + (shared - ours) * dt, step = own * dt;
  const double length_sq = step.squaredNorm();
  if (!(length_sq > 1e-18)) return base + step;
  // t = clamp(−base·step / ‖step‖², 0, 1), dividing only inside the segment.
  const double toward = -base.dot(step);
  if (!(toward > 0.0)) return base;
  if (toward >= length_sq) return base + step;
  return base + (toward / length_sq) * step;
}

// A squared length from which the length is surely ≥ `limit` (m, ≥ 0): limit²
// is rounded, so it is raised by 10⁻¹² (far above the rounding), and a length
// compared only past it gives the same answer as comparing every length,
// without most square roots.
inline double surely_beyond_sq(double limit) { return limit * limit * (1.0 + 1e-12); }

}  // namespace

// ---------------------------------------------------------------------------
// Rule sets (docs/method-b.md §5 and the "paper vs flocksim" table).

void apply_leader_flocking_mode(LeaderFlockingParams& p, LeaderFlockingMode mode) {
  const bool on = mode == LeaderFlockingMode::Flocksim;
  p.mode = mode;
  p.parent_repair = on;
  p.dead_reckoning = on;
  p.leader_from_heartbeats = on;
  p.adopt_leader = on;
  p.command_relay = on;
  p.circle_exit_behind = on;
  p.rebuild_grace_steps = on ? 0 : 1;  // 0: max(1, announce_expiry_steps)
  p.scaled_timeouts = on;
  p.cohere_when_leader_silent = on;    // paper: stop (the plain reading of eq. 26)
  p.circling_plane = on ? CirclingPlane::Fixed : CirclingPlane::Paper;  // paper livelocks in a goal's vertical shadow
  p.clear_line = on ? ClearLineTest::TangentPlanes : ClearLineTest::EchoPoints;
  p.separation = on;       // Kim's agents are points: they pass through each other
  p.leader_lockstep = on;  // paper: the leader moves at once, the followers a step later (eq. (26))
}

// ---------------------------------------------------------------------------
// Circling direction (docs/method-b.md §B.6 item 2, eqs. (11)–(21)).

Vec3 circling_direction_in_plane(const Vec3& r_n, const Vec3& n, const Vec3& d) {
  const double rn = r_n.norm();
  // (c) No obstacle vector: nothing to be perpendicular to; go toward the goal.
  if (!(rn > 1e-12)) return safe_normalized(d, kUp);

  // r_C = N × r_N / ‖N × r_N‖ is in the plane (⟂ N), ⟂ r_N, and satisfies
  // N·(r_C × r_N) = ((N·r_N)² − ‖N‖²‖r_N‖²)/‖N × r_N‖ < 0, i.e. the paper's
  // counter-clockwise choice of eqs. (17)–(21) without the division of eq. (15).
  const Vec3 c = n.cross(r_n);
  if (c.norm() > kParallelTol * n.norm() * rn) return c / c.norm();

  // (b) r_N ∥ N: the closest obstacle point lies straight off the side of the
  // plane, so every in-plane direction is ⟂ r_N. Continue toward the goal
  // (the in-plane direction that makes progress), else straight up.
  const Vec3 d_perp = d - (d.dot(r_n) / (rn * rn)) * r_n;
  if (d_perp.norm() > kParallelTol * std::max(1.0, d.norm())) return d_perp.normalized();
  const Vec3 up_perp = kUp - (kUp.dot(r_n) / (rn * rn)) * r_n;
  if (up_perp.norm() > kParallelTol) return up_perp.normalized();
  return safe_normalized(Vec3(d.x(), d.y(), 0.0), Vec3(1.0, 0.0, 0.0));
}

Vec3 circling_direction(const Vec3& r_n, const Vec3& d) {
  const double rn = r_n.norm();
  if (!(rn > 1e-12)) return safe_normalized(d, kUp);  // (c)

  // Normal of the vertical plane through the leader and the goal, eq. (11).
  Vec3 n(d.y(), -d.x(), 0.0);
  if (!(n.norm() > kParallelTol * d.norm()) || !(n.norm() > 1e-12)) {
    // (a) Goal straight above/below (or reached): every vertical plane contains
    // it. Use the one that also contains r_N, so circling stays a 2D problem.
    n = Vec3(r_n.y(), -r_n.x(), 0.0);
    if (!(n.norm() > kParallelTol * rn)) n = Vec3(0.0, -1.0, 0.0);  // r_N vertical too: the x–z plane
  }
  return circling_direction_in_plane(r_n, n, d);
}

Vec3 fixed_circling_normal(const Vec3& r_n, const Vec3& d, const Vec3& heading) {
  // Below this ratio of horizontal part to length a vector is "near vertical"
  // (≈ 2.9°): its horizontal direction is then mostly noise, and the plane
  // through it would be an accident of the last noise sample.
  constexpr double kNearVertical = 0.05;
  auto normal_of = [](const Vec3& v) { return Vec3(v.y(), -v.x(), 0.0); };  // plane containing v's horizontal part
  const Vec3 from_d = normal_of(d);
  if (from_d.norm() > kNearVertical * d.norm() && from_d.norm() > 1e-12) return from_d.normalized();  // eq. (11)
  const Vec3 from_rn = normal_of(r_n);
  if (from_rn.norm() > kNearVertical * r_n.norm() && from_rn.norm() > 1e-12) return from_rn.normalized();
  const Vec3 from_heading = normal_of(heading);
  if (from_heading.norm() > kNearVertical * heading.norm() && from_heading.norm() > 1e-12)
    return from_heading.normalized();
  return Vec3(0.0, -1.0, 0.0);  // the x–z plane
}

// ---------------------------------------------------------------------------
// Leader guidance (docs/method-b.md §B.6).

bool LeaderGuidance::line_to_goal_clear(const Vec3& position, const Vec3& goal,
                                        const std::vector<Vec3>& echoes) const {
  // Segment u_N → D, clipped to what the sonar can vouch for; echoes are
  // relative to the leader, so work in the leader's frame (segment from 0).
  const Vec3 d = goal - position;
  const double len = std::min(d.norm(), p_.sonar_range);
  const Vec3 dir = safe_normalized(d, Vec3::Zero());
  const double rc = circling_threshold();
  for (const Vec3& e : echoes) {
    if (p_.clear_line == ClearLineTest::TangentPlanes) {
      // The echo is the obstacle's closest point, so the (convex) obstacle lies
      // beyond the plane through e normal to e: every sensed obstacle is at
      // least that half-space's distance from the segment, ‖e‖ − t·(dir·ê),
      // smallest at one end. The echo point alone misses the rest of a face.
      const double rho = e.norm();
      if (!(rho > rc)) return false;
      if (rho - len * std::max(0.0, dir.dot(e) / rho) <= rc) return false;
      continue;
    }
    const double t = std::clamp(e.dot(dir), 0.0, len);
    if ((e - t * dir).norm() <= rc) return false;
  }
  return true;
}

Vec3 LeaderGuidance::update(const Vec3& position, const Vec3& goal, const std::vector<Vec3>& echoes) {
  const Vec3 d = goal - position;
  const double goal_distance = d.norm();

  // r_N = u_N − C_No (eq. (6)); echoes are C − u_N, so r_N = −(nearest echo).
  Vec3 r_n = Vec3::Zero();
  double dist = kInfinity;
  for (const Vec3& e : echoes) {
    const double n = e.norm();
    if (n < dist) {
      dist = n;
      r_n = -e;
    }
  }
  const double rc = circling_threshold();
  const double previous = previous_obstacle_distance_;
  previous_obstacle_distance_ = dist;

  // Emergency escape (docs/method-b.md §B.6 item 4, eq. (24)) overrides everything.
  if (dist < p_.escape_radius) {
    mode_ = LeaderMotion::Escape;
    // A held circling plane (CirclingPlane::Fixed) survives the escape, so
    // circling resumes in it; last_command_ only seeds a later plane choice.
    last_command_ = p_.max_speed * safe_normalized(r_n, -safe_normalized(d, kUp));
    return last_command_;
  }

  bool left_circle = false;
  if (mode_ == LeaderMotion::Circle) {
    // Exit (docs/method-b.md §B.6 item 3): the followed boundary now faces away from the
    // goal and we are closer than at k_o (eqs. (22)–(23)); or the way ahead is
    // clear; or the obstacle is behind us and outside R_c (nothing left to circle).
    const bool facing_away = r_n.dot(position - goal) < 0.0;               // eq. (22)
    const bool closer = goal_distance < circle_start_goal_distance_;       // eq. (23)
    const bool behind_and_far = p_.exit_behind_and_far && dist >= rc && r_n.dot(d) > 0.0;
    if ((facing_away && closer) || behind_and_far || line_to_goal_clear(position, goal, echoes)) {
      mode_ = LeaderMotion::Seek;
      left_circle = true;  // no re-entry in the same step: prevents Seek/Circle chatter
    }
  } else {
    mode_ = LeaderMotion::Seek;  // Escape lasts one step; then decide afresh
  }

  if (mode_ == LeaderMotion::Seek && !left_circle && dist < rc) {
    // k_o: ‖r_N(k_o − 1)‖ ≥ R_c and ‖r_N(k_o)‖ < R_c (eqs. (8)–(9)); or, after an
    // escape or a circle exit, the goal direction points into the obstacle.
    const bool first_drop = previous >= rc;
    const bool blocked = r_n.dot(d) <= 0.0 && !line_to_goal_clear(position, goal, echoes);
    if (first_drop || blocked) {
      mode_ = LeaderMotion::Circle;
      circle_start_goal_distance_ = goal_distance;  // ‖u_N(k_o) − D‖
    }
  }

  // The held plane is dropped only once the obstacle is passed (outside R_c and
  // behind, or out of sonar range). An exit alone is not enough: an early exit
  // (e.g. by the echo-point clear-line test) followed by a re-entry beyond the
  // vertical through D would take eq. (11)'s flipped normal and reverse again.
  if (mode_ == LeaderMotion::Seek && (echoes.empty() || (dist >= rc && r_n.dot(d) > 0.0))) plane_fixed_ = false;

  if (mode_ == LeaderMotion::Circle) {
    if (p_.circling_plane == CirclingPlane::Paper) {
      last_command_ = p_.circling_speed * circling_direction(r_n, d);
    } else {
      // Eq. (11)'s plane flips its normal whenever the leader crosses the
      // vertical line through D, reversing r_C: below an obstacle that shadows
      // D the leader then swings back and forth for ever. Holding the onset
      // plane keeps the sense of circling (docs/method-b.md).
      if (!plane_fixed_) {
        plane_normal_ = fixed_circling_normal(r_n, d, last_command_);
        plane_fixed_ = true;
      }
      last_command_ = p_.circling_speed * circling_direction_in_plane(r_n, plane_normal_, d);
    }
    return last_command_;
  }

  // Goal seeking, eq. (7); the speed is capped so the leader stops on D
  // instead of overshooting it (s = min(S_N, ‖d‖/dt)).
  last_command_ = Vec3::Zero();
  if (!(goal_distance > 1e-12)) return last_command_;
  last_command_ = std::min(p_.max_speed, goal_distance / p_.dt) * (d / goal_distance);
  return last_command_;
}

// ---------------------------------------------------------------------------
// Leader u_N.

KimLeader::KimLeader(const LeaderFlockingParams& params, const RobotSpec& self, int robot_count, const Vec3& goal,
                     double dt)
    : p_(params),
      self_(self),
      robot_count_(robot_count),
      goal_(goal),
      dt_(dt),
      guidance_(guidance_params(p_, self_, dt_)),  // members above are initialised first
      unheard_steps_(static_cast<std::size_t>(std::max(robot_count, 0)), 0) {}

bool KimLeader::in_roster(int i) const {
  return p_.roster_timeout_steps <= 0 || unheard_steps_[static_cast<std::size_t>(i)] < p_.roster_timeout_steps;
}

void KimLeader::start_gathering(Decision& out, int step) {
  ++epoch_;
  gathering_ = true;
  tree_ready_ = false;
  announces_.clear();
  descendants_.clear();
  gather_start_step_ = step;
  tree_ready_step_ = step;
  tree_height_ = 0;
  best_count_ = 0;
  last_growth_step_ = step;
  // Algorithm 1 line 4: the root sends hops(u_N) = 0 to its neighbours.
  out.outbox.push_back(broadcast(HopsMsg{epoch_, 0}));
}

Decision KimLeader::decide(const Observation& obs) {
  Decision out;
  const int step = obs.step;

  bool rebuild = false;
  // News of a follower: any message it sent us, or its name in a heartbeat's
  // subtree. Only silence while gathering counts (in flocking followers send
  // nothing unprompted), so the roster shrinks only when a tree could not find it.
  std::vector<char> heard(unheard_steps_.size(), 0);
  auto note = [&](int id) {
    if (id >= 0 && id < static_cast<int>(heard.size())) heard[static_cast<std::size_t>(id)] = 1;
  };
  for (const Message& m : obs.inbox) {
    note(m.sender);
    if (const auto* a = m.payload.get_if<TreeAnnounceMsg>()) {
      for (int id : descendant_ids(*a)) note(id);
      if (a->epoch == epoch_) announces_[m.sender] = Heard{step, *a};
    } else if (const auto* r = m.payload.get_if<RebuildRequestMsg>()) {
      if (gathering_ && r->epoch == epoch_) rebuild = true;  // Algorithm 2 line 10
    }
  }
  if (rebuild) start_gathering(out, step);

  // Distance to every follower of the roster, ∞ if not sensed.
  std::vector<double> distance(static_cast<std::size_t>(std::max(robot_count_, 0)), kInfinity);
  for (const NeighbourReading& n : obs.neighbours)
    if (n.id >= 0 && n.id < robot_count_) distance[static_cast<std::size_t>(n.id)] = n.distance;
  for (std::size_t i = 0; i < heard.size(); ++i) {
    if (heard[i]) unheard_steps_[i] = 0;
    else if (gathering_) ++unheard_steps_[i];
  }
  auto all_followers = [&](auto&& pred) {
    for (int i = 0; i < robot_count_; ++i)
      if (i != self_.id && in_roster(i) && !pred(distance[static_cast<std::size_t>(i)])) return false;
    return true;
  };

  if (!gathering_) {
    // eq. (3): someone beyond η·F_R + ε, or no longer a one-hop neighbour
    // (neighbour links are bounded by F_R, docs/method-b.md §B.2, so sensed within L_R is not enough).
    const double far = p_.eta * p_.follower_range + p_.epsilon;
    const bool all_close = all_followers([&](double r) { return r < p_.follower_range && r <= far; });
    if (!all_close) start_gathering(out, step);
  }

  Vec3 velocity = Vec3::Zero();  // the leader stops while gathering (docs/method-b.md §B.3)
  const int n = robot_count_;
  if (gathering_ && step - gather_start_step_ > gather_timeout())
    start_gathering(out, step);  // Algorithm 2 is stuck (e.g. a lost rebuild request): rebuild T

  if (gathering_) {
    // Convergecast of Algorithm 1: the leader's descendants are its children
    // (fresh heartbeats naming it as parent) and everything below them.
    descendants_.clear();
    int height = 0;
    for (const auto& [sender, heard] : announces_) {
      if (heard.msg.parent != self_.id || !fresh(step, heard.step, p_.announce_expiry_steps)) continue;
      descendants_.insert(sender);
      height = std::max(height, heard.msg.height + 1);
      for (int id : descendant_ids(heard.msg))
        if (id >= 0 && id < robot_count_ && id != self_.id) descendants_.insert(id);
    }
    const int count = static_cast<int>(descendants_.size());
    if (count > best_count_) {
      best_count_ = count;
      last_growth_step_ = step;
    }
    const int tree_timeout = p_.tree_timeout_steps > 0 ? p_.tree_timeout_steps : 2 * n + 5;
    // A follower the tree cannot reach (cut off by noise while everyone
    // stands still) would otherwise hold all of Algorithm 2 until the 2N + 5
    // timeout, long enough at large N for the stopped swarm to drift apart.
    // Run Algorithm 2 on the tree as it is once the convergecast stops
    // growing; the missing robots join later as leaves or head for the leader.
    const bool stalled =
        p_.scaled_timeouts && p_.tree_timeout_steps <= 0 && step - last_growth_step_ >= stall_steps(p_);
    int roster = 0;
    for (int i = 0; i < n; ++i) roster += i != self_.id && in_roster(i);
    if (!tree_ready_ && (count >= roster || step - gather_start_step_ >= tree_timeout || stalled)) {
      tree_ready_ = true;
      tree_ready_step_ = step;
    }
    tree_height_ = std::max(tree_height_, height);
    if (tree_ready_) {
      // Repeated every step (followers relay it too) so a lost copy only delays a robot.
      out.outbox.push_back(broadcast(TreeReadyMsg{epoch_}));
    } else if (step != gather_start_step_) {
      // start_gathering already sent this step's copy; repeating hops = 0 keeps
      // Algorithm 1 going if the first one was lost.
      out.outbox.push_back(broadcast(HopsMsg{epoch_, 0}));
    }

    const double end_radius = p_.gather_end_factor * p_.eta * p_.follower_range;
    if (all_followers([&](double r) { return r < end_radius; })) gathering_ = false;  // eq. (2): resume now
  }

  if (!gathering_ && obs.position) velocity = guidance_.update(*obs.position, goal_, obs.obstacle_echoes);
  if (p_.separation && p_.separation_leader_room && !gathering_) velocity = make_room(obs, velocity);

  // Velocity matching: broadcast this step's own command (eq. (26)). The
  // followers apply it one step late; in lockstep the leader does too, so a
  // stop or a start no longer shifts the formation by S_N·dt toward the
  // leader (docs/method-b.md §11).
  if (p_.leader_lockstep) {
    out.command.velocity = planned_;
    planned_ = velocity;
  } else {
    out.command.velocity = velocity;
  }
  out.outbox.push_back(broadcast(LeaderCommandMsg{step, velocity, gathering_, epoch_}));
  return out;
}

Vec3 KimLeader::make_room(const Observation& obs, const Vec3& velocity) const {
  // A follower within d_s ahead of the leader cannot open the gap when the
  // shared command already takes its whole speed (S_i = S_N in every shipped
  // world): its push forward is scaled away and the noise random-walks the
  // gap (docs/method-b.md §11). The leader lowers the broadcast speed until a
  // push of the missing distance, (d_s − d)/dt along the follower's bearing,
  // fits within the follower's S together with it. Everyone applies the
  // broadcast in the same step, so the followers behind foresee the slowdown.
  const double speed = velocity.norm();
  if (!(speed > 1e-9)) return velocity;
  const Vec3 direction = velocity / speed;
  const double ds = p_.standoff_distance();
  const double s_max = self_.max_speed;
  double room = speed;
  for (const NeighbourReading& n : obs.neighbours) {
    if (!(n.distance < ds) || !(n.distance > 1e-9)) continue;
    const double ahead = direction.dot(n.relative_position) / n.distance;  // cos of the bearing off the heading
    if (ahead <= 0.0) continue;
    // |room·direction + push·bearing| = S_i, solved for room (≥ 0).
    const double push = (ds - n.distance) / dt_;
    const double disc = s_max * s_max - push * push * (1.0 - ahead * ahead);
    room = std::min(room, disc > 0.0 ? std::max(0.0, std::sqrt(disc) - push * ahead) : 0.0);
  }
  return room < speed ? Vec3(room * direction) : velocity;
}

int KimLeader::gather_timeout() const {
  if (p_.gather_timeout_steps > 0) return p_.gather_timeout_steps;
  const int n = robot_count_;
  if (!p_.scaled_timeouts) return 20 * n + 60;
  // Depth-scaled: the tree phase is bounded by its own timeouts (the stall
  // rule above); Algorithm 2 then needs each level of T to travel at most one
  // link (< F_R) in turn, deepest first, and back up: about 2·(height + 1)
  // link traversals. Twice that, plus the tree phase, is a stuck gathering.
  if (!tree_ready_) return std::min(20 * n + 60, 2 * n + 5 + stall_steps(p_));
  const double hop = p_.follower_range / std::max(1e-9, self_.max_speed * dt_);
  // In double, saturated to int: a huge stall (above) or hop must not overflow it.
  const double travel = std::ceil(4.0 * (tree_height_ + 2) * hop) + stall_steps(p_);
  const double timeout = (tree_ready_step_ - gather_start_step_) + travel;
  return static_cast<int>(std::min(timeout, static_cast<double>(std::numeric_limits<int>::max())));
}

void KimLeader::status(std::span<double> out) const {
  const double values[5] = {gathering_ ? 1.0 : 0.0, gathering_ ? 3.0 : static_cast<double>(guidance_.mode()), 0.0,
                            -1.0, static_cast<double>(epoch_)};
  for (std::size_t i = 0; i < out.size() && i < 5; ++i) out[i] = values[i];
}

// ---------------------------------------------------------------------------
// Follower u_i.

KimFollower::KimFollower(const LeaderFlockingParams& params, const RobotSpec& self, int leader_id, double dt)
    : p_(params),
      self_(self),
      leader_id_(leader_id),
      dt_(dt),
      separation_distance_(params.standoff_distance()),
      meeting_distance_((params.meeting_distance > 0.0 ? params.meeting_distance : self.max_speed * dt) +
                        (params.separation ? separation_distance_ : 0.0)) {}

std::vector<int> KimFollower::children() const { return {children_.begin(), children_.end()}; }

std::vector<int> KimFollower::descendants() const { return {descendants_.begin(), descendants_.end()}; }

void KimFollower::reset_tree(int epoch) {
  epoch_ = epoch;
  epoch_start_step_ = current_step_;
  hops_ = -1;
  min_hops_ = -1;
  parent_ = -1;
  tree_ready_ = false;
  rebuild_requested_ = false;
  target_ = -1;
  via_ = -1;
  aim_valid_ = false;
  lost_steps_ = 0;
  hops_changed_ = false;
  announces_.clear();
  met_.clear();
  children_.clear();
  descendants_.clear();
  mode_ = FollowerMode::Building;
}

void KimFollower::adopt_hops(int sender, int sender_hops, const Observation& obs) {
  // Once Algorithm 2 runs the tree is frozen (children and travellers rely on
  // it); only a robot that never got a parent may still join, as a leaf.
  if (tree_ready_ && parent_ >= 0) return;
  if (sender == self_.id || sender_hops < 0) return;
  // Only a G-neighbour may become the parent (docs/method-b.md §B.2): a follower's sensing
  // range is F_R, so "sensed" is exactly "neighbour"; this rejects the leader's
  // long-range (L_R) radio when it is not a neighbour.
  if (!find_neighbour(obs.neighbours, sender)) return;
  // eq. (4). After repair_parent dropped a parent (hops = ∞ again) only robots
  // below our lowest hop count of this epoch qualify, or at it with a smaller
  // id: every robot of our own subtree is labelled above that count, and the id
  // order keeps two robots that lost their parents at the same time from
  // adopting each other. A known descendant never qualifies.
  bool better = false;
  if (hops_ >= 0) {
    better = sender_hops + 1 < hops_;
  } else if (min_hops_ < 0) {
    better = true;
  } else {
    better = !descendants_.count(sender) &&
             (sender_hops < min_hops_ || (sender_hops == min_hops_ && sender < self_.id));
  }
  if (!better) return;
  hops_ = sender_hops + 1;
  parent_ = sender;
  hops_changed_ = true;
  min_hops_ = min_hops_ < 0 ? hops_ : std::min(min_hops_, hops_);
}

void KimFollower::process_inbox(const Observation& obs, Decision& out) {
  for (const Message& m : obs.inbox) {
    if (const auto* c = m.payload.get_if<LeaderCommandMsg>()) {
      if (c->seq <= last_relayed_command_) continue;  // older or already seen (relayed copies)
      last_relayed_command_ = c->seq;
      last_command_step_ = c->seq;
      last_leader_velocity_ = c->velocity;
      if (c->gathering) {
        if (c->epoch > epoch_) reset_tree(c->epoch);
      } else if (c->epoch >= epoch_) {
        // Gathering over (docs/method-b.md §B.5: robots still en route switch to velocity
        // matching). A newer epoch means a whole gathering went by unheard.
        if (c->epoch > epoch_) reset_tree(c->epoch);
        mode_ = FollowerMode::Flocking;
      }
      // Flood the command once so robots out of the leader's direct reach get
      // it, one hop (one step) later per relay.
      if (p_.command_relay) out.outbox.push_back(broadcast(*c));
    } else if (const auto* h = m.payload.get_if<HopsMsg>()) {
      if (h->epoch > epoch_) reset_tree(h->epoch);
      if (h->epoch == epoch_) adopt_hops(m.sender, h->hops, obs);
    } else if (const auto* a = m.payload.get_if<TreeAnnounceMsg>()) {
      if (a->epoch > epoch_) reset_tree(a->epoch);
      if (a->epoch == epoch_) {
        // Stored whoever the named parent is: a traveller learns its next hop
        // from the heartbeat of the robot it has just met.
        announces_[m.sender] = Heard{obs.step, *a};
        // The heartbeat carries the sender's hop count: applying eq. (4) to it
        // repairs a lost HopsMsg (never from our own child).
        if (a->parent != self_.id) adopt_hops(m.sender, a->hops, obs);
      }
    } else if (const auto* r = m.payload.get_if<TreeReadyMsg>()) {
      if (r->epoch > epoch_) reset_tree(r->epoch);  // late joiner: the tree exists already
      if (r->epoch == epoch_) tree_ready_ = true;
    } else if (const auto* q = m.payload.get_if<RebuildRequestMsg>()) {
      // Flooded toward the leader, once per epoch per robot.
      if (q->epoch >= epoch_ && q->epoch > last_relayed_rebuild_epoch_) {
        last_relayed_rebuild_epoch_ = q->epoch;
        out.outbox.push_back(broadcast(*q));
      }
    }
  }
}

void KimFollower::update_tree_knowledge(const Observation& obs) {
  std::set<int> live;
  children_.clear();
  height_ = 0;
  for (const auto& [sender, heard] : announces_) {
    if (heard.msg.parent != self_.id || !fresh(obs.step, heard.step, p_.announce_expiry_steps)) continue;
    children_.insert(sender);
    height_ = std::max(height_, heard.msg.height + 1);
    live.insert(sender);
    const std::vector<int>& ids = descendant_ids(heard.msg);
    live.insert(ids.begin(), ids.end());
  }
  live.erase(self_.id);
  live.erase(leader_id_);
  if (tree_ready_) {
    // Once Algorithm 2 runs, a descendant stays one while a fresh heartbeat
    // from within our subtree still vouches for it, even when its own chain to
    // us is momentarily silent (a lost message, or it moved out of its
    // parent's radio range on its way to us) — unless it now announces a
    // parent outside our subtree.
    std::set<int> vouched;
    for (const auto& [sender, heard] : announces_) {
      if (!fresh(obs.step, heard.step, p_.announce_expiry_steps)) continue;
      if (!descendants_.count(sender) && !live.count(sender)) continue;
      vouched.insert(sender);
      const std::vector<int>& ids = descendant_ids(heard.msg);
      vouched.insert(ids.begin(), ids.end());
    }
    for (int d : descendants_) {
      if (live.count(d) || !vouched.count(d)) continue;
      const auto it = announces_.find(d);
      const bool elsewhere = it != announces_.end() && fresh(obs.step, it->second.step, p_.announce_expiry_steps) &&
                             it->second.msg.parent != self_.id && !descendants_.count(it->second.msg.parent);
      if (!elsewhere) live.insert(d);
    }
  }
  descendants_ = std::move(live);
  for (const NeighbourReading& n : obs.neighbours)
    if (n.distance <= meeting_distance_ && descendants_.count(n.id)) met_.insert(n.id);
}

Vec3 KimFollower::approach(const Vec3& relative, bool sensed) const {
  // docs/method-b.md §B.5: c = rel/‖rel‖, s = min(S_i, ‖rel‖/dt) — arrive exactly when close.
  const double dist = relative.norm();
  if (!(dist > 1e-12)) return Vec3::Zero();
  // With bodies kept apart the robot stops d_s short of a sensed robot it
  // goes to (the meeting radius grows by d_s to match). An unsensed aim (a
  // dead-reckoned or relayed position) is approached fully: the robot there
  // is sensed from F_R > d_s on, well before the bodies meet, while stopping
  // short of a wrong estimate could leave the robot standing out of range
  // for good (measured: a stalled run of scenario 4).
  const double travel = p_.separation && sensed ? std::max(0.0, dist - separation_distance_) : dist;
  return std::min(self_.max_speed, travel / dt_) * (relative / dist);
}

Vec3 KimFollower::separate(const Observation& obs, const Vec3& task, const Vec3& shared) const {
  // docs/method-b.md §11. Each sensed robot's position after this step is
  // predicted from its tracked velocity of the last step, with the part every
  // robot shares swapped for this step's: the leader command all of them
  // apply in flocking (the leader too, in lockstep), nothing while gathering.
  // So a stop or a start of the whole swarm is foreseen, and a traveller
  // keeps its own motion. Where a prediction comes closer than d_s, the command is moved
  // away along the predicted offset by the missing distance. In flocking, where
  // only the noise moves robots relative to each other, half of it for a
  // follower, which does the same for us (reciprocity, as in ORCA); all of it
  // for the leader, which does not avoid, and while gathering, where the
  // other's motion is only estimated (a robot that has just set off looks
  // still). One Jacobi pass over the neighbours.
  // While gathering, robots move on their own and a neighbour's velocity
  // may change by up to max_change·dt unforeseen within the step (as may
  // ours): the projection keeps that much more than d_s (measured: the last
  // contacts were two travellers converging on the same parent).
  const double ds = separation_distance_ + (mode_ == FollowerMode::Flocking ? 0.0 : p_.separation_max_change * dt_);
  const bool lockstep = mode_ == FollowerMode::Flocking;
  Vec3 correction = Vec3::Zero();
  const double beyond_sq = surely_beyond_sq(ds);
  for (const NeighbourReading& n : obs.neighbours) {
    const Vec3 predicted = predicted_offset(n.relative_position, n.velocity - last_shared_, shared, task, dt_,
                                            p_.separation_predict_braking);
    if (predicted.squaredNorm() >= beyond_sq) continue;
    const double d = predicted.norm();
    if (!(d < ds)) continue;
    Vec3 away = d > 1e-9 ? Vec3(predicted / d) : Vec3(n.distance > 1e-9 ? Vec3(n.relative_position / n.distance) : kUp);
    const double share = lockstep && n.id != leader_id_ ? 0.5 : 1.0;
    correction -= share * (ds - d) / dt_ * away;
  }
  // Keeping apart comes first: the task velocity is scaled down, not the
  // correction, when the sum exceeds S_i (the engine would scale both).
  const double s = self_.max_speed;
  const double c = correction.norm();
  if (c >= s) return correction * (s / c);
  Vec3 v = correction + task;
  if (v.norm() <= s) return v;
  const double a = task.squaredNorm(), b = 2.0 * correction.dot(task), k = correction.squaredNorm() - s * s;
  const double alpha = (-b + std::sqrt(std::max(0.0, b * b - 4.0 * a * k))) / (2.0 * a);
  return correction + std::clamp(alpha, 0.0, 1.0) * task;
}

Vec3 KimFollower::travel_velocity(const Observation& obs, bool& link_lost) {
  const bool was_holding = mode_ == FollowerMode::Holding;
  mode_ = FollowerMode::Travelling;
  if (target_ < 0) {
    target_ = parent_;  // the path p_1 = p(u), p_2 = p(p_1), … (docs/method-b.md §B.5)
    via_ = -1;          // aim_ already holds where the parent was last sensed
  }
  Vec3 velocity = Vec3::Zero();
  bool aimed = false;
  bool sensed = false;  // aim_ is a sensed robot's position (not relayed or dead-reckoned)
  // Walk along the path while the current hop is already met; bounded by the
  // path length (the number of robots we have heard from).
  for (std::size_t guard = 0; target_ >= 0 && guard <= announces_.size() + 1; ++guard) {
    const NeighbourReading* t = find_neighbour(obs.neighbours, target_);
    if (t && target_ == leader_id_) {
      aim_ = t->relative_position;
      aimed = sensed = true;
      aim_valid_ = true;
      if (t->distance <= meeting_distance_) {
        mode_ = FollowerMode::Holding;  // reached p_end = u_N: hold there
        return Vec3::Zero();
      }
      // Station keeping: noise pushed us off, or still on the way.
      if (was_holding) mode_ = FollowerMode::Holding;
      break;
    }
    if (t) {
      if (t->distance <= meeting_distance_) {
        // Met p_j: its heartbeat names p_{j+1}.
        const auto it = announces_.find(target_);
        const int next = it != announces_.end() ? it->second.msg.parent : -1;
        if (next >= 0 && next != self_.id && next != target_) {
          via_ = target_;
          target_ = next;
          continue;
        }
      }
      // Not met yet, or the next hop is not known yet: keep closing in.
      aim_ = t->relative_position;
      aimed = sensed = true;
      break;
    }
    // p_{j+1} not sensed: aim at it through the robot just met, which senses
    // its own parent and reports the offset in its heartbeat.
    if (via_ >= 0) {
      const NeighbourReading* v = find_neighbour(obs.neighbours, via_);
      const auto it = announces_.find(via_);
      if (v && it != announces_.end() && it->second.msg.parent == target_ && it->second.msg.parent_offset_valid) {
        aim_ = v->relative_position + it->second.msg.parent_offset;
        aimed = true;
      }
    }
    // The leader's position is tracked even when unseen (update_leader_estimate).
    if (!aimed && p_.dead_reckoning && target_ == leader_id_ && leader_estimate_valid_) {
      aim_ = leader_estimate_;
      aim_valid_ = true;
    }
    break;
  }
  if (aimed) {
    aim_valid_ = true;
  } else {
    // Neither the target nor the way to it is sensed: a broken link. Keep
    // going to where the target was last seen (dead-reckoned with our own
    // commands; noise is unknown) — standing still would let the process noise
    // random-walk us out of everyone's range.
    link_lost = true;
    if (!aim_valid_ || !p_.dead_reckoning) return Vec3::Zero();  // paper: the robot stops
  }
  velocity = approach(aim_, sensed);
  aim_ -= dt_ * velocity;
  return velocity;
}

void KimFollower::repair_parent(const Observation& obs) {
  // While T is still being built the graph keeps changing under process noise.
  // A parent that is no longer a G-neighbour cannot carry our convergecast to
  // the leader, so drop it and re-apply eq. (4) to the current neighbours' hop
  // counts (their heartbeats carry them). Our own children and descendants are
  // skipped, and adopt_hops only accepts robots labelled below our lowest hop
  // count (or at it, with a smaller id), so no loop can form through our subtree.
  // A parent that shows up among our own descendants means a loop formed from
  // stale hop counts: break it the same way.
  if (tree_ready_ || parent_ < 0) return;
  const bool lost = !find_neighbour(obs.neighbours, parent_) || descendants_.count(parent_) > 0;
  if (!(p_.parent_repair && lost) && !parent_silent(obs)) return;
  const int old_hops = hops_;
  hops_ = -1;
  parent_ = -1;
  if (find_neighbour(obs.neighbours, leader_id_)) adopt_hops(leader_id_, 0, obs);
  for (const auto& [sender, heard] : announces_) {
    if (!fresh(obs.step, heard.step, p_.announce_expiry_steps) || heard.msg.parent == self_.id) continue;
    adopt_hops(sender, heard.msg.hops, obs);
  }
  hops_changed_ = hops_ >= 0 && hops_ != old_hops;
}

Vec3 KimFollower::gathering_velocity(const Observation& obs, Decision& out) {
  repair_parent(obs);
  // A robot without a parent that senses the leader joins it directly: the
  // root's hop count is 0 by definition (eq. 4 with hops(u_N) = 0).
  if (p_.adopt_leader && parent_ < 0 && find_neighbour(obs.neighbours, leader_id_)) adopt_hops(leader_id_, 0, obs);
  update_tree_knowledge(obs);

  // Algorithm 1 line 9: forward a decreased hop count.
  if (hops_changed_) {
    out.outbox.push_back(broadcast(HopsMsg{epoch_, hops_}));
    hops_changed_ = false;
  }
  // Tree heartbeat: registers with the parent, convergecasts the subtree and
  // tells travellers where the next hop is.
  TreeAnnounceMsg beat;
  beat.epoch = epoch_;
  beat.hops = hops_;
  beat.parent = parent_;
  if (const NeighbourReading* p = parent_ >= 0 ? find_neighbour(obs.neighbours, parent_) : nullptr) {
    beat.parent_offset = p->relative_position;
    beat.parent_offset_valid = true;
  }
  // A new list only when the set changed: receivers may still hold the old one.
  if (!beat_descendants_ || !std::equal(beat_descendants_->begin(), beat_descendants_->end(), descendants_.begin(),
                                        descendants_.end()))
    beat_descendants_ = std::make_shared<const std::vector<int>>(descendants_.begin(), descendants_.end());
  beat.descendants = beat_descendants_;
  beat.height = height_;
  if (beat.parent_offset_valid && target_ < 0) {
    // Not travelling yet (standing still): remember where the parent is, so a
    // link that breaks before we set off still leaves a place to head for.
    aim_ = beat.parent_offset;
    aim_valid_ = true;
  }
  out.outbox.push_back(broadcast(std::move(beat)));

  if (!tree_ready_) {
    // Algorithm 2 line 1: the tree is built while all agents stop. The one
    // exception is a robot cut off from the tree (with its subtree, if any):
    // it has no path to the leader to preserve, and standing still would
    // leave it to the process noise, so it heads for the leader's estimated
    // position.
    mode_ = FollowerMode::Building;
    lost_steps_ = 0;
    if (p_.dead_reckoning && leader_estimate_valid_ && detached(obs)) return approach(leader_estimate_, false);
    return Vec3::Zero();
  }
  out.outbox.push_back(broadcast(TreeReadyMsg{epoch_}));  // keep the flood alive under loss

  bool link_lost = false;
  Vec3 velocity = Vec3::Zero();
  const bool all_met = std::includes(met_.begin(), met_.end(), descendants_.begin(), descendants_.end());
  if (!all_met) {
    // Algorithm 2 lines 6–7: a non-leaf moves only once all descendants met it.
    mode_ = FollowerMode::Waiting;
    // Line 10: a broken link — the parent we shall travel to is gone (or is
    // one of our own descendants: a loop, nobody would ever move).
    link_lost = parent_ < 0 || !find_neighbour(obs.neighbours, parent_) || descendants_.count(parent_) > 0;
  } else {
    velocity = travel_velocity(obs, link_lost);
  }
  link_lost = link_lost || parent_silent(obs);
  // Cut off from the tree altogether (no parent, e.g. a late joiner): head for
  // the leader's estimated position rather than drift.
  if (p_.dead_reckoning && link_lost && leader_estimate_valid_ && detached(obs))
    velocity = approach(leader_estimate_, false);

  if (!link_lost) {
    lost_steps_ = 0;
    return velocity;
  }
  // After a short grace (noise makes links near F_R flicker) ask the leader to
  // rebuild T, once per epoch.
  ++lost_steps_;
  const int grace = p_.rebuild_grace_steps > 0 ? p_.rebuild_grace_steps : std::max(1, p_.announce_expiry_steps);
  if (lost_steps_ >= grace && !rebuild_requested_) {
    rebuild_requested_ = true;
    last_relayed_rebuild_epoch_ = std::max(last_relayed_rebuild_epoch_, epoch_);
    out.outbox.push_back(broadcast(RebuildRequestMsg{epoch_, self_.id}));
  }
  return velocity;
}

bool KimFollower::parent_silent(const Observation& obs) const {
  // A live parent heartbeats every step of a gathering; one sensed but silent
  // for twice the expiry (loss makes single gaps common) has failed.
  if (!p_.parent_heartbeat || parent_ < 0 || parent_ == leader_id_) return false;
  // In 64 bits: the expiry may be as large as INT_MAX.
  const long long patience = 2LL * std::max(1, p_.announce_expiry_steps);
  const auto it = announces_.find(parent_);
  const int since = it == announces_.end() ? epoch_start_step_ : it->second.step;
  return static_cast<long long>(obs.step) - since > patience;
}

Vec3 KimFollower::cohesion_velocity(const Observation& obs) const {
  // Leaderless holding: springs of rest length F_R/2 to every sensed neighbour
  // keep links short of F_R against the process noise without piling robots up.
  if (obs.neighbours.empty()) return Vec3::Zero();
  const double rest = 0.5 * p_.follower_range;
  Vec3 v = Vec3::Zero();
  for (const NeighbourReading& n : obs.neighbours)
    if (n.distance > 1e-9) v += (n.distance - rest) * (n.relative_position / n.distance);
  v *= 0.5 / (dt_ * static_cast<double>(obs.neighbours.size()));
  const double speed = v.norm();
  if (speed > self_.max_speed) v *= self_.max_speed / speed;
  return v;
}

bool KimFollower::in_tree(int id, const Observation& obs) const {
  if (id == leader_id_) return true;
  const auto it = announces_.find(id);
  return it != announces_.end() && it->second.msg.hops >= 0 &&
         fresh(obs.step, it->second.step, p_.announce_expiry_steps);
}

void KimFollower::update_leader_estimate(const Observation& obs) {
  if (const NeighbourReading* l = find_neighbour(obs.neighbours, leader_id_)) {
    leader_estimate_ = l->relative_position;  // sensed: exact
    leader_estimate_valid_ = true;
    return;
  }
  // Not sensed: dead-reckon the relative position with both robots' known
  // motion over the last step — the leader's broadcast command (eq. 26 makes it
  // known one step late, which is exactly the step to integrate) minus our own
  // command. Only the process noise is unaccounted for. (The − 1 is on the left
  // because command_timeout_steps + 1 overflows for a timeout of INT_MAX.)
  const bool recent = obs.step - last_command_step_ - 1 <= p_.command_timeout_steps;
  const Vec3 leader_velocity = recent ? last_leader_velocity_ : Vec3::Zero();
  leader_estimate_ += dt_ * (leader_velocity - last_velocity_);
  // Dead reckoning drifts with the noise of both robots (σ·√(2k) per axis
  // after k steps), and a follower cut off long enough arrived at an empty
  // estimate (open migration, docs/method-b.md §5 item 5). A sensed neighbour
  // whose parent is the leader reports the leader's offset in this step's
  // heartbeat (sensed at the step before): its position now, minus its own
  // move since, plus that offset, plus the leader's move, is one step old.
  if (!p_.leader_from_heartbeats) return;
  Vec3 sum = Vec3::Zero();
  int count = 0;
  for (const NeighbourReading& n : obs.neighbours) {
    const auto it = announces_.find(n.id);
    if (it == announces_.end() || it->second.step != obs.step) continue;
    const TreeAnnounceMsg& a = it->second.msg;
    if (a.parent != leader_id_ || !a.parent_offset_valid) continue;
    sum += n.relative_position - dt_ * n.velocity + a.parent_offset + dt_ * leader_velocity;
    ++count;
  }
  if (count > 0) {
    leader_estimate_ = sum / static_cast<double>(count);
    leader_estimate_valid_ = true;
  }
}

bool KimFollower::detached(const Observation& obs) const {
  // In no tree and with no way into one: no parent, and no robot in sight that
  // belongs to the tree other than through us (our own subtree does not count),
  // for longer than Algorithm 1 needs to reach any robot connected to the
  // leader (N steps, one hop per step).
  if (parent_ >= 0) return false;
  for (const NeighbourReading& n : obs.neighbours)
    if (in_tree(n.id, obs) && !descendants_.count(n.id) && !children_.count(n.id)) return false;
  const int patience = p_.scaled_timeouts ? stall_steps(p_) : leader_id_ + 1;
  return obs.neighbours.empty() || obs.step - epoch_start_step_ > patience;
}

Decision KimFollower::decide(const Observation& obs) {
  Decision out;
  current_step_ = obs.step;
  if (first_step_ < 0) first_step_ = obs.step;
  process_inbox(obs, out);
  update_leader_estimate(obs);
  bool flocking_command = false;  // this step's command is the leader's (eq. 26)
  if (mode_ == FollowerMode::Flocking) {
    // eq. (26): apply the leader's command of step k − 1 (read now); keep the
    // last one through short outages, then stop rather than run away blind
    // (− 1 on the left, as in update_leader_estimate, so no timeout overflows).
    const bool recent = obs.step - last_command_step_ - 1 <= p_.command_timeout_steps;
    // A lost leader, not a short outage: silent (counted from our first step,
    // so the start of a run is no silence) far longer than any timeout of the
    // protocol — the leader broadcasts every step, gathering or not.
    const long long since = p_.leader_lost_steps > 0 ? std::max(last_command_step_, first_step_) : last_command_step_;
    const int lost_after = p_.leader_lost_steps > 0 ? p_.leader_lost_steps : p_.command_timeout_steps;
    const bool lost = obs.step - since - 1 >= static_cast<long long>(lost_after) && !recent;
    // Shared only once a command was heard (with the largest timeouts "recent"
    // holds from the start: FuzzRegressions' max_command_timeout.yaml).
    flocking_command = recent && last_command_step_ >= 0;
    out.command.velocity = recent                                 ? last_leader_velocity_
                           : (p_.cohere_when_leader_silent && lost) ? cohesion_velocity(obs)
                                                                    : Vec3::Zero();
    // Separation pushes outward only; without a pull the formation spreads
    // past η·F_R and eq. (3) calls gathering after gathering (docs/method-b.md §11).
    const NeighbourReading* leader = find_neighbour(obs.neighbours, leader_id_);
    const double keep = p_.separation_leader_radius;
    if (p_.separation && flocking_command && keep > 0.0 && leader && leader->distance > keep)
      out.command.velocity += 0.5 * (leader->distance - keep) / dt_ * (leader->relative_position / leader->distance);
  } else {
    out.command.velocity = gathering_velocity(obs, out);
  }
  if (p_.separation) {
    const Vec3 shared = mode_ == FollowerMode::Flocking && flocking_command ? last_leader_velocity_ : Vec3::Zero();
    Vec3 v = separate(obs, out.command.velocity, shared);
    // A follower that stands for the tree (building, or waiting for its
    // descendants) makes room, but not by backing away from a parent it is
    // already far from: that broke the link (a rebuild) or left it beyond
    // η·F_R of the leader, and open migration's gatherings took 14 % longer
    // (docs/method-b.md §11). It then gives way sideways or toward the parent.
    // (Its one contact at batch seed 21 was not the hold's: docs/method-b.md §11.)
    const double hold = p_.separation_parent_hold;
    if (hold > 0.0 && (mode_ == FollowerMode::Building || mode_ == FollowerMode::Waiting) && parent_ >= 0) {
      const NeighbourReading* parent = find_neighbour(obs.neighbours, parent_);
      if (parent && parent->distance > hold) {
        const Vec3 toward = parent->relative_position / parent->distance;
        const double along = v.dot(toward);
        if (along < 0.0) v -= along * toward;
      }
    }
    // Neighbours predict us from our last velocity with the shared part
    // swapped (separate above); what is our own must therefore change slowly.
    // (Limiting only the task, before the avoidance, was measured worse:
    // slower gathering and more failures, docs/method-b.md §11.)
    const double max_change = p_.separation_max_change * dt_;
    const Vec3 own = v - shared, last_own = last_velocity_ - last_shared_;
    // Braking stays free: a robot that must stop short of another cannot wait.
    // Braking is slowing down along the old direction, a point of the segment
    // [0, last_own]; whatever lies beyond the closest such point (speeding
    // up, and turning: a turn is not braking even when it loses speed) is the
    // change the neighbours could not foresee, and is limited.
    const double last_sq = last_own.squaredNorm();
    const Vec3 brake = last_sq > 1e-12 ? Vec3(std::clamp(own.dot(last_own) / last_sq, 0.0, 1.0) * last_own)
                                       : Vec3(Vec3::Zero());
    const Vec3 change = own - brake;
    if (max_change > 0.0 && change.norm() > max_change) v -= change * (1.0 - max_change / change.norm());
    // The floor: the rate limit may cut an escape short, and a robot pushed
    // by others on one side is driven into the robot on its other side (one
    // Jacobi pass sums pushes that cancel). Past the limit, no sensed robot
    // may be predicted closer than the floor, taking the whole share and one
    // robot after the other (three passes), whatever the neighbours foresee:
    // the floor is near the bodies, where an unforeseen move costs less than
    // a contact (docs/method-b.md §11).
    const double floor = std::min(p_.separation_floor, separation_distance_);
    const double floor_beyond_sq = surely_beyond_sq(floor);
    if (floor > 0.0)
      for (int pass = 0; pass < 3; ++pass)
        for (const NeighbourReading& n : obs.neighbours) {
          const Vec3 q = predicted_offset(n.relative_position, n.velocity - last_shared_, shared, v, dt_,
                                          p_.separation_predict_braking);
          if (q.squaredNorm() >= floor_beyond_sq) continue;
          const double d = q.norm();
          if (d < floor && d > 1e-9) v -= (floor - d) / dt_ * (q / d);
        }
    const double speed = v.norm();
    if (speed > self_.max_speed) v *= self_.max_speed / speed;
    out.command.velocity = v;
    last_shared_ = shared;
  }
  last_velocity_ = out.command.velocity;
  return out;
}

void KimFollower::status(std::span<double> out) const {
  const double values[5] = {mode_ != FollowerMode::Flocking ? 1.0 : 0.0, static_cast<double>(mode_),
                            static_cast<double>(hops_), static_cast<double>(parent_), static_cast<double>(epoch_)};
  for (std::size_t i = 0; i < out.size() && i < 5; ++i) out[i] = values[i];
}

}  // namespace flocksim
