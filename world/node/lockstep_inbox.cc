#include "lockstep_inbox.h"

#include <algorithm>
#include <limits>

namespace levyswarm::world_node {

std::chrono::nanoseconds next_resend_interval(std::chrono::nanoseconds last) {
  return std::min<std::chrono::nanoseconds>(2 * last, std::chrono::seconds(1));
}

LockstepInbox::LockstepInbox(const std::vector<bool>& simulated, int control_period, int silent_after)
    : simulated_(simulated),
      control_period_(static_cast<uint64_t>(std::max(control_period, 1))),
      silent_after_(std::max(silent_after, 1)),
      cmd_matched_(simulated.size(), 0),
      sensors_matched_(simulated.size(), 0),
      have_(simulated.size(), false),
      missed_(simulated.size(), 0),
      silent_(simulated.size(), false),
      commands_(simulated.size()) {}

void LockstepInbox::set_sensors_matched(int robot, int count) {
  std::lock_guard lock(mutex_);
  sensors_matched_[static_cast<std::size_t>(robot)] = count;
  cv_.notify_all();
}

// Another set of command writers is another peer (a restarted agent, or the real one beside a
// writer that never delivers): waited for again, from a clean count.
void LockstepInbox::set_cmd_matched_nts(std::size_t i, int count) {
  if (count != cmd_matched_[i]) {
    missed_[i] = 0;
    if (silent_[i]) {
      silent_[i] = false;
      changes_.push_back({static_cast<int>(i), waiting_step_, PeerChange::Kind::kRematched});
    }
  }
  cmd_matched_[i] = count;
}

void LockstepInbox::set_cmd_matched(int robot, int count) {
  std::lock_guard lock(mutex_);
  set_cmd_matched_nts(static_cast<std::size_t>(robot), count);
  cv_.notify_all();  // also wakes a step waiting for a robot that just left
}

void LockstepInbox::set_matches(int robot, int sensors, int cmd) {
  std::lock_guard lock(mutex_);
  sensors_matched_[static_cast<std::size_t>(robot)] = sensors;
  set_cmd_matched_nts(static_cast<std::size_t>(robot), cmd);
  cv_.notify_all();
}

void LockstepInbox::offer(int robot, bus::CommandVerdict verdict, uint64_t k,
                          const agents::BodyCommand& c) {
  const auto i = static_cast<std::size_t>(robot);
  std::lock_guard lock(mutex_);
  // A bad command never reaches the physics; the robot is held for the step instead.
  if (verdict != bus::CommandVerdict::kAccepted) {
    ++rejected_by_[static_cast<std::size_t>(verdict)];
    // A bad answer to the open step is still its answer: held, and not waited for.
    if (verdict != bus::CommandVerdict::kBadStamp && waiting_ && k == waiting_step_ && !have_[i]) {
      commands_[i] = agents::BodyCommand{};
      commands_[i].held = true;
      arrived(i);
    }
    return;
  }
  // No brain of this run answers a step before the world opened it.
  if (k > waiting_step_ || k % control_period_ != 0) {
    ++foreign_;
    return;
  }
  // A command answers exactly one step, once.
  if (k != waiting_step_ || !waiting_ || have_[i]) {
    ++stale_;
    // The step just closed or still open keeps its answers: another one is another brain's.
    const agents::BodyCommand& kept = commands_[i];
    if (k == waiting_step_ && have_[i] && !kept.held &&
        (kept.linear_mps != c.linear_mps || kept.angular_radps != c.angular_radps ||
         kept.vertical_mps != c.vertical_mps))
      ++conflicting_;
    return;
  }
  commands_[i] = c;
  arrived(i);
}

void LockstepInbox::arrived(std::size_t i) {
  const bool counted = waited_for(i);
  have_[i] = true;
  // Wake the step loop once per step, not once per command: with 100 robots that is 99
  // context switches fewer on a machine whose cores are busy with the agents.
  if (counted && outstanding_ > 0 && --outstanding_ == 0) cv_.notify_all();
}

void LockstepInbox::offer_other_run() {
  std::lock_guard lock(mutex_);
  ++other_run_;
}

void LockstepInbox::offer_beacons(const levyswarm_msgs::msg::BeaconStates& m) {
  std::lock_guard lock(mutex_);
  beacons_ = m;
  have_beacons_ = true;
  cv_.notify_all();
}

int LockstepInbox::matched_topics(int robot) {
  std::lock_guard lock(mutex_);
  const auto i = static_cast<std::size_t>(robot);
  return (cmd_matched_[i] > 0 ? 1 : 0) | (sensors_matched_[i] > 0 ? 2 : 0);
}

std::vector<int> LockstepInbox::missing_robots() {
  std::lock_guard lock(mutex_);
  return missing_nts();
}

std::vector<int> LockstepInbox::missing_nts() const {
  std::vector<int> missing;
  for (std::size_t i = 0; i < cmd_matched_.size(); ++i)
    if (simulated_[i] && (cmd_matched_[i] <= 0 || sensors_matched_[i] <= 0))
      missing.push_back(static_cast<int>(i));
  return missing;
}

bool LockstepInbox::has_beacons() {
  std::lock_guard lock(mutex_);
  return have_beacons_;
}

// Patience runs from the last progress, not from the start: 200 agent processes start in waves
// for half a minute on a 2-core host, longer under load (one run here had its last two waves
// unstarted when a fixed 60 s ran out).
std::pair<int, int> LockstepInbox::beacon_pairs_missing(int agents) {
  std::lock_guard lock(mutex_);
  return pairs_missing_nts(agents);
}

std::pair<int, int> LockstepInbox::pairs_missing_nts(int agents) const {
  if (!have_beacons_) return {-1, -1};
  return {std::max(0, agents - static_cast<int>(beacons_.claim_writers())),
          std::max(0, agents - static_cast<int>(beacons_.ack_readers()))};
}

levyswarm_msgs::msg::BeaconStates LockstepInbox::latest_beacons() {
  std::lock_guard lock(mutex_);
  return beacons_;
}

bool LockstepInbox::wait_discovery(Clock::duration patience, const std::atomic<bool>& stop,
                                   const std::function<int()>& agent_processes) {
  std::unique_lock lock(mutex_);
  int progress = std::numeric_limits<int>::min();
  auto deadline = Clock::now() + patience;
  for (;;) {
    // Fewer missing is progress: the beacon counts as one, each robot's two topics as one, and
    // each claim writer or ack reader the beacon lacks as one (1: everyone is here).
    const int agents = agent_processes ? agent_processes() : 0;
    const auto [writers, readers] = pairs_missing_nts(agents);
    const int present = (have_beacons_ ? 1 - writers - readers : -2 * agents) -
                        static_cast<int>(missing_nts().size());
    if (present == 1) return true;
    if (present > progress) {
      progress = present;
      deadline = Clock::now() + patience;
    }
    if (stop || Clock::now() >= deadline) return false;
    cv_.wait_until(lock, std::min(deadline, Clock::now() + std::chrono::milliseconds(100)));
  }
}

void LockstepInbox::expect(uint64_t k) {
  std::lock_guard lock(mutex_);
  waiting_step_ = k;
  waiting_ = true;
  std::fill(have_.begin(), have_.end(), false);
  // Only those waited for: a step with a dead or silent robot still ends on the last answer.
  outstanding_ = 0;
  for (std::size_t i = 0; i < have_.size(); ++i)
    if (waited_for(i)) ++outstanding_;
}

uint64_t LockstepInbox::collect(Clock::time_point deadline, std::chrono::nanoseconds resend_after,
                                const std::function<void(const std::vector<int>&)>& resend,
                                std::vector<agents::BodyCommand>& out, const std::atomic<bool>& stop) {
  std::unique_lock lock(mutex_);
  auto complete = [this] {
    for (std::size_t i = 0; i < have_.size(); ++i)
      if (!have_[i] && waited_for(i)) return false;
    return true;
  };
  auto next_resend = Clock::now() + resend_after;
  std::vector<int> silent;
  while (!complete() && !stop) {
    const auto now = Clock::now();
    if (now >= deadline) break;
    if (now >= next_resend) {
      silent.clear();
      for (std::size_t i = 0; i < have_.size(); ++i)
        if (!have_[i] && waited_for(i)) silent.push_back(static_cast<int>(i));
      resends_ += silent.size();
      lock.unlock();
      resend(silent);
      lock.lock();
      resend_after = next_resend_interval(resend_after);
      next_resend = Clock::now() + resend_after;
      continue;
    }
    cv_.wait_until(lock, std::min(deadline, next_resend));
  }
  waiting_ = false;
  if (!stop) note_misses();
  uint64_t held = 0;
  for (std::size_t i = 0; i < have_.size(); ++i) {
    if (have_[i]) {
      out[i] = commands_[i];
    } else {
      out[i] = agents::BodyCommand{};
      out[i].held = true;
    }
    // A real robot's stand-in (not simulated here) is still by design, not held.
    if (!simulated_[i]) out[i].held = false;
    if (out[i].held) ++held;
  }
  return held;
}

// A matched robot that misses silent_after steps in a row is no longer waited for; its next
// answer to an open step makes it waited for again.
void LockstepInbox::note_misses() {
  for (std::size_t i = 0; i < have_.size(); ++i) {
    if (!simulated_[i]) continue;
    if (have_[i]) {
      missed_[i] = 0;
      if (silent_[i]) {
        silent_[i] = false;
        changes_.push_back({static_cast<int>(i), waiting_step_, PeerChange::Kind::kAnswers});
      }
    } else if (waited_for(i) && ++missed_[i] >= silent_after_) {
      silent_[i] = true;
      changes_.push_back({static_cast<int>(i), waiting_step_, PeerChange::Kind::kSilent});
    }
  }
}

std::vector<PeerChange> LockstepInbox::take_peer_changes() {
  std::lock_guard lock(mutex_);
  std::vector<PeerChange> out;
  out.swap(changes_);
  return out;
}

bool LockstepInbox::wait_closed(uint64_t k, Clock::time_point deadline,
                                levyswarm_msgs::msg::BeaconStates& out, const std::atomic<bool>& stop) {
  std::unique_lock lock(mutex_);
  while (!(have_beacons_ && beacons_.closed() && beacons_.closed_step() >= k)) {
    if (stop || Clock::now() >= deadline) return false;
    cv_.wait_until(lock, std::min(deadline, Clock::now() + std::chrono::milliseconds(100)));
  }
  out = beacons_;
  return true;
}

uint64_t LockstepInbox::stale() {
  std::lock_guard lock(mutex_);
  return stale_;
}

uint64_t LockstepInbox::foreign() {
  std::lock_guard lock(mutex_);
  return foreign_;
}

void LockstepInbox::offer_other_run_beacons() {
  std::lock_guard lock(mutex_);
  ++other_run_beacons_;
}

uint64_t LockstepInbox::other_run_beacons() {
  std::lock_guard lock(mutex_);
  return other_run_beacons_;
}

uint64_t LockstepInbox::other_run() {
  std::lock_guard lock(mutex_);
  return other_run_;
}

uint64_t LockstepInbox::conflicting() {
  std::lock_guard lock(mutex_);
  return conflicting_;
}

uint64_t LockstepInbox::rejected() {
  std::lock_guard lock(mutex_);
  return rejected_by_[1] + rejected_by_[2] + rejected_by_[3];
}

std::array<uint64_t, 4> LockstepInbox::rejected_by() {
  std::lock_guard lock(mutex_);
  return rejected_by_;
}

uint64_t LockstepInbox::resends() {
  std::lock_guard lock(mutex_);
  return resends_;
}

}  // namespace levyswarm::world_node
