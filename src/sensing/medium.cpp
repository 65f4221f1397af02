#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "flocksim/sensing.hpp"

namespace flocksim {

Medium::Medium(const CommsConfig& config, int robot_count, std::uint64_t seed) : config_(config), rng_(seed) {
  if (config_.delay_steps < 0) throw std::invalid_argument("Medium: delay_steps must be >= 0");
  for (const bool leader_end : {false, true}) {
    const LinkQuality q = config_.link(leader_end);
    if (q.delay_steps < 0) throw std::invalid_argument("Medium: delay_steps must be >= 0");
    if (!(q.loss_probability >= 0.0 && q.loss_probability <= 1.0))
      throw std::invalid_argument("Medium: loss_probability must be in [0, 1]");
  }
  if (robot_count < 0) throw std::invalid_argument("Medium: robot_count must be >= 0");
  inboxes_.resize(static_cast<std::size_t>(robot_count));
}

void Medium::set_faults(const std::vector<char>* disabled, const std::vector<std::pair<int, int>>* cut) {
  disabled_ = disabled;
  cut_ = cut;
}

void Medium::send(int sender, std::vector<Message>& outbox, int step, const std::vector<Vec3>& positions,
                  const std::vector<RobotSpec>& robots, const World& world, const SpatialGrid& grid,
                  const std::vector<int>* known_audience) {
  if (outbox.empty()) return;
  const int n = static_cast<int>(inboxes_.size());
  if (sender < 0 || sender >= n || static_cast<std::size_t>(sender) >= robots.size() ||
      static_cast<std::size_t>(sender) >= positions.size()) {
    throw std::out_of_range("Medium::send: sender " + std::to_string(sender) + " out of range");
  }
  auto is_disabled = [&](int j) {
    return disabled_ && static_cast<std::size_t>(j) < disabled_->size() && (*disabled_)[static_cast<std::size_t>(j)];
  };
  if (is_disabled(sender)) {
    outbox.clear();
    return;
  }
  const Vec3& origin = positions[static_cast<std::size_t>(sender)];
  const double range = robots[static_cast<std::size_t>(sender)].comm_range;
  const bool sender_leads = robots[static_cast<std::size_t>(sender)].leader;
  const LinkQuality peer = config_.link(sender_leads);
  const LinkQuality to_leader = config_.link(true);

  auto reachable = [&](int j) {
    if (j == sender || j < 0 || j >= n || static_cast<std::size_t>(j) >= positions.size()) return false;
    if (is_disabled(j)) return false;
    if (cut_ && std::binary_search(cut_->begin(), cut_->end(), std::pair<int, int>(std::min(sender, j), std::max(sender, j))))
      return false;
    const Vec3& pj = positions[static_cast<std::size_t>(j)];
    // A radio link through an obstacle is a scenario choice (comms.line_of_sight):
    // Kim's acoustic links need it, Method A's network does not.
    return world.offset(origin, pj).norm() < range && !(config_.line_of_sight && world.sight_blocked(origin, pj));
  };

  // The broadcast audience is the same for every message of this outbox, so it
  // is computed at most once per call, and only if some message is a broadcast.
  bool audience_ready = false;
  auto audience = [&]() -> const std::vector<int>& {
    if (known_audience != nullptr) return *known_audience;
    if (!audience_ready) {
      scratch_.clear();
      grid.query(origin, range, scratch_);
      std::size_t w = 0;
      for (int j : scratch_) {
        if (reachable(j)) scratch_[w++] = j;
      }
      scratch_.resize(w);
      audience_ready = true;
    }
    return scratch_;
  };

  // Drawing only when loss is possible keeps the RNG sequence a function of the
  // delivery count alone, so lossless runs consume no randomness.
  auto enqueue = [&](int receiver, const Message& message) {
    const LinkQuality& q = robots[static_cast<std::size_t>(receiver)].leader ? to_leader : peer;
    if (q.loss_probability > 0.0 && rng_.uniform() < q.loss_probability) return;
    // In 64 bits: delay_steps may be as large as INT_MAX, and such a message is
    // simply never due (step k is an int), not due at a wrapped, earlier step.
    const int due = static_cast<int>(
        std::min<long long>(std::numeric_limits<int>::max(), static_cast<long long>(step) + 1 + q.delay_steps));
    pending_.push_back(Pending{due, receiver, message});
  };

  for (Message& message : outbox) {
    message.sender = sender;
    if (message.receiver == kBroadcast) {
      for (int j : audience()) enqueue(j, message);
    } else if (reachable(message.receiver)) {
      enqueue(message.receiver, message);
    }
  }
  outbox.clear();
}

void Medium::deliver(int step) {
  for (auto& box : inboxes_) box.clear();
  // In-place stable compaction: due messages leave in send order, the rest keep theirs.
  std::size_t w = 0;
  for (std::size_t r = 0; r < pending_.size(); ++r) {
    Pending& p = pending_[r];
    if (p.due_step <= step) {
      inboxes_[static_cast<std::size_t>(p.receiver)].push_back(std::move(p.message));
      ++delivered_;
    } else {
      if (w != r) pending_[w] = std::move(p);
      ++w;
    }
  }
  pending_.erase(pending_.begin() + static_cast<std::ptrdiff_t>(w), pending_.end());
}

std::span<const Message> Medium::inbox(int i) const {
  if (i < 0 || static_cast<std::size_t>(i) >= inboxes_.size()) {
    throw std::out_of_range("Medium::inbox: robot " + std::to_string(i) + " out of range");
  }
  return inboxes_[static_cast<std::size_t>(i)];
}

}  // namespace flocksim
