#include "lockstep_inbox.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace levyswarm::world_node {

std::chrono::nanoseconds next_resend_interval(std::chrono::nanoseconds last) {
  return std::min<std::chrono::nanoseconds>(2 * last, std::chrono::seconds(1));
}

void RoundTrip::sample(std::chrono::nanoseconds rtt) {
  const double r = static_cast<double>(rtt.count());
  if (!measured_) {
    srtt_ns_ = r;
    rttvar_ns_ = r / 2;
    measured_ = true;
    return;
  }
  rttvar_ns_ = 0.75 * rttvar_ns_ + 0.25 * std::abs(srtt_ns_ - r);
  srtt_ns_ = 0.875 * srtt_ns_ + 0.125 * r;
}

std::chrono::nanoseconds RoundTrip::resend_after(std::chrono::nanoseconds floor) const {
  const auto rto = measured_ ? std::chrono::nanoseconds(static_cast<int64_t>(srtt_ns_ + 4 * rttvar_ns_)) : floor;
  return std::clamp<std::chrono::nanoseconds>(rto, floor, std::max<std::chrono::nanoseconds>(floor, std::chrono::seconds(1)));
}

LockstepInbox::LockstepInbox(const std::vector<bool>& simulated, int control_period, int silent_after, int window)
    : simulated_(simulated),
      control_period_(static_cast<uint64_t>(std::max(control_period, 1))),
      silent_after_(std::max(silent_after, 1)),
      cmd_matched_(simulated.size(), 0),
      sensors_matched_(simulated.size(), 0),
      missed_(simulated.size(), 0),
      silent_(simulated.size(), false),
      round_trip_(simulated.size()),
      slots_(static_cast<std::size_t>(std::max(window, 1))) {
  for (Slot& s : slots_) {
    s.have.assign(simulated.size(), false);
    s.counted.assign(simulated.size(), false);
    s.resent.assign(simulated.size(), false);
    s.interval.resize(simulated.size());
    s.due.resize(simulated.size());
    s.commands.resize(simulated.size());
  }
}

LockstepInbox::Slot& LockstepInbox::slot_for(uint64_t k) {
  return slots_[(k / control_period_) % slots_.size()];
}

LockstepInbox::Slot* LockstepInbox::open_slot(uint64_t k) {
  Slot& s = slot_for(k);
  return s.open && s.step == k ? &s : nullptr;
}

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
      changes_.push_back({static_cast<int>(i), newest_step_, PeerChange::Kind::kRematched});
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
  Slot* open = open_slot(k);
  // A bad command never reaches the physics; the robot is held for the step instead.
  if (verdict != bus::CommandVerdict::kAccepted) {
    ++rejected_by_[static_cast<std::size_t>(verdict)];
    // A bad answer to an open step is still its answer: held, and not waited for.
    if (verdict != bus::CommandVerdict::kBadStamp && open && !open->have[i]) {
      open->commands[i] = agents::BodyCommand{};
      open->commands[i].held = true;
      arrived(*open, i);
    }
    return;
  }
  // No brain of this run answers a step before the world opened it.
  if (!opened_any_ || k > newest_step_ || k % control_period_ != 0) {
    ++foreign_;
    return;
  }
  // A command answers exactly one step, once.
  if (!open || open->have[i]) {
    ++stale_;
    // A step open or just closed keeps its answers: another one is another brain's.
    const Slot& s = slot_for(k);
    const agents::BodyCommand& kept = s.commands[i];
    if (s.step == k && s.have[i] && !kept.held &&
        (kept.linear_mps != c.linear_mps || kept.angular_radps != c.angular_radps ||
         kept.vertical_mps != c.vertical_mps))
      ++conflicting_;
    return;
  }
  open->commands[i] = c;
  // Timed only when its frame went out once (Karn's rule: an answer to a resent frame could
  // answer either copy), but for a robot never timed: its first answer, from the first send,
  // is at worst one resend wait too long, where a robot slower than the floor would otherwise
  // never be timed and be resent to every step.
  if (!open->resent[i] || !round_trip_[i].measured()) round_trip_[i].sample(Clock::now() - open->sent_at);
  arrived(*open, i);
}

void LockstepInbox::arrived(Slot& s, std::size_t i) {
  s.have[i] = true;
  // Wake the step loop once per step, not once per command: with 100 robots that is 99
  // context switches fewer on a machine whose cores are busy with the agents.
  if (s.counted[i] && s.outstanding > 0 && --s.outstanding == 0 && collecting_ == &s) cv_.notify_all();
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
  Slot& s = slot_for(k);
  if (s.open) throw std::logic_error("lockstep inbox: step " + std::to_string(k) + " opened before step " +
                                     std::to_string(s.step) + " was collected");
  s.step = k;
  s.open = true;
  s.sent_at = Clock::now();
  std::fill(s.have.begin(), s.have.end(), false);
  std::fill(s.resent.begin(), s.resent.end(), false);
  // Only those waited for: a step with a dead or silent robot still ends on the last answer.
  s.outstanding = 0;
  for (std::size_t i = 0; i < s.have.size(); ++i) {
    s.counted[i] = waited_for(i);
    if (s.counted[i]) ++s.outstanding;
    s.interval[i] = std::chrono::nanoseconds(0);  // set from the round trip at the first collect
  }
  if (open_count_ == 0) oldest_ = static_cast<std::size_t>(&s - slots_.data());
  ++open_count_;
  newest_step_ = k;
  opened_any_ = true;
}

uint64_t LockstepInbox::collect(Clock::time_point deadline, std::chrono::nanoseconds resend_after,
                                const Resend& resend, std::vector<agents::BodyCommand>& out,
                                const std::atomic<bool>& stop) {
  std::unique_lock lock(mutex_);
  if (open_count_ == 0) throw std::logic_error("lockstep inbox: no open step to collect");
  Slot& s = slots_[oldest_];
  collecting_ = &s;
  const std::size_t n = s.have.size();
  // The open steps, oldest first; each robot's first resend waits its round trip from the send.
  std::vector<Slot*>& open = open_scratch_;
  open.clear();
  for (std::size_t j = 0; j < open_count_; ++j) {
    Slot& o = slots_[(oldest_ + j) % slots_.size()];
    open.push_back(&o);
    for (std::size_t i = 0; i < n; ++i)
      if (o.interval[i].count() == 0) {
        o.interval[i] = round_trip_[i].resend_after(resend_after);
        o.due[i] = o.sent_at + o.interval[i];
      }
  }
  std::vector<int>& silent = silent_scratch_;
  std::vector<bool>& asked = asked_scratch_;  // robots already resent a frame in this pass
  asked.resize(n);
  while (!stop) {
    const auto now = Clock::now();
    auto next = deadline;
    bool complete = true;
    std::fill(asked.begin(), asked.end(), false);
    for (std::size_t j = 0; j < open.size(); ++j) {
      Slot& o = *open[j];
      silent.clear();
      for (std::size_t i = 0; i < n; ++i) {
        if (o.have[i] || !waited_for(i)) continue;
        if (j == 0) complete = false;
        // Only a robot's earliest missing frame goes out again: it answers in step order, so
        // the later ones wait for it anyway, and a burst of them could overtake it on a link
        // that reorders (a best-effort reader drops a sample older than one it has).
        if (asked[i]) continue;
        asked[i] = true;
        if (o.due[i] <= now) {
          silent.push_back(static_cast<int>(i));
          // Its answer, and those to later frames, may now wait for this resend: none of them
          // is a round-trip sample.
          for (std::size_t later = j; later < open.size(); ++later) open[later]->resent[i] = true;
          o.interval[i] = next_resend_interval(o.interval[i]);
          o.due[i] = now + o.interval[i];
        }
        next = std::min(next, o.due[i]);
      }
      if (!silent.empty()) {
        resends_ += silent.size();
        const uint64_t step = o.step;
        lock.unlock();
        resend(step, silent);
        lock.lock();
      }
    }
    if (complete || Clock::now() >= deadline) break;
    cv_.wait_until(lock, next);
  }
  s.open = false;
  collecting_ = nullptr;
  --open_count_;
  oldest_ = (oldest_ + 1) % slots_.size();
  if (!stop) note_misses(s);
  uint64_t held = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (s.have[i]) {
      out[i] = s.commands[i];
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
void LockstepInbox::note_misses(const Slot& s) {
  for (std::size_t i = 0; i < s.have.size(); ++i) {
    if (!simulated_[i]) continue;
    if (s.have[i]) {
      missed_[i] = 0;
      if (silent_[i]) {
        silent_[i] = false;
        changes_.push_back({static_cast<int>(i), s.step, PeerChange::Kind::kAnswers});
      }
    } else if (waited_for(i) && ++missed_[i] >= silent_after_) {
      silent_[i] = true;
      changes_.push_back({static_cast<int>(i), s.step, PeerChange::Kind::kSilent});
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

double LockstepInbox::median_round_trip_ms() {
  std::lock_guard lock(mutex_);
  std::vector<double> ms;
  for (const RoundTrip& r : round_trip_)
    if (r.measured()) ms.push_back(r.smoothed_ms());
  if (ms.empty()) return 0.0;
  std::nth_element(ms.begin(), ms.begin() + static_cast<std::ptrdiff_t>(ms.size() / 2), ms.end());
  return ms[ms.size() / 2];
}

}  // namespace levyswarm::world_node
