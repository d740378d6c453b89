#pragma once
// The world's half of the distributed lockstep, without DDS (world_node.cc's listener feeds it
// from the bus's threads): which robots are matched, the commands that answer the open steps
// (one, or d + 1 with an actuation delay of d) with their deadline and the resends to silent
// robots timed by each robot's measured round trip, and the beacon service's state.

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <utility>
#include <vector>

#include "levyswarm/bus/sample_check.h"
#include "levyswarm/world/world.h"
#include "levyswarm_msgs/msg/BeaconStates.h"

namespace levyswarm::world_node {

/// The wait before the next resend to a robot still silent: twice the last, at most 1 s.
std::chrono::nanoseconds next_resend_interval(std::chrono::nanoseconds last);

/// One robot's answer time, smoothed as TCP smooths a round trip (RFC 6298): the wait before
/// its frame is sent again is the smoothed time plus four deviations, never below a floor.
/// (TCP's backed-off wait kept until the next sample made every loss cost more, measured: 165
/// against 67 ms per step at d = 3 through 20 +/- 5 ms and 10% loss; it is not kept.)
class RoundTrip {
 public:
  void sample(std::chrono::nanoseconds rtt);
  bool measured() const { return measured_; }
  /// max(floor, srtt + 4 rttvar), at most 1 s; the floor before any sample.
  std::chrono::nanoseconds resend_after(std::chrono::nanoseconds floor) const;
  double smoothed_ms() const { return srtt_ns_ / 1e6; }

 private:
  bool measured_ = false;
  double srtt_ns_ = 0;
  double rttvar_ns_ = 0;
};

/// Control steps in a row a robot may miss, its command writer matched, before the world stops
/// waiting for it (a peer whose samples never arrive: XCDR2 only, a QoS mismatch, a dead process).
inline constexpr int kSilentAfterMisses = 3;

/// A robot the lockstep stopped waiting for, or waits for again.
struct PeerChange {
  enum class Kind : uint8_t {
    kSilent,     ///< matched, but missed silent_after steps in a row: no longer waited for
    kAnswers,    ///< a silent robot's command arrived for the open step: waited for again
    kRematched,  ///< a silent robot's command writers changed: waited for again
  };
  int robot = 0;
  uint64_t step = 0;  ///< the control step it was decided at
  Kind kind = Kind::kSilent;
};

class LockstepInbox {
 public:
  using Clock = std::chrono::steady_clock;

  /// simulated[i]: robot i's body is this world's (else a bridge's: never waited for). Steps are
  /// opened every control_period physics steps; a command for any other step is foreign. Up to
  /// window steps are open at once (an actuation delay of d: d + 1), collected oldest first.
  explicit LockstepInbox(const std::vector<bool>& simulated, int control_period = 1,
                         int silent_after = kSilentAfterMisses, int window = 1);

  /// Matched readers of robot i's sensors / writers of its commands (a count of 0: gone).
  void set_sensors_matched(int robot, int count);
  void set_cmd_matched(int robot, int count);
  void set_matches(int robot, int sensors, int cmd);

  /// A command from robot for step k, with bus::check_command's verdict (k is unused for
  /// kBadStamp). Only an accepted command for an open step, the robot's first, is kept (and
  /// timed: its robot's round trip); a rejected one for an open step holds the robot still for
  /// it. Everything else is counted: stale (a step over, or a second answer) or foreign (a step
  /// this run never opened).
  void offer(int robot, bus::CommandVerdict verdict, uint64_t k, const agents::BodyCommand& c);
  /// A command from a participant of another run: dropped, counted (other_run).
  void offer_other_run();
  /// A beacon state from a participant of another run: dropped, counted.
  void offer_other_run_beacons();
  /// The beacon service's latest state.
  void offer_beacons(const levyswarm_msgs::msg::BeaconStates& m);

  /// Which of a robot's two topics are matched: bit 0 its commands, bit 1 its sensors.
  int matched_topics(int robot);
  /// Simulated robots whose cmd reader or sensors writer is not matched yet (empty: all here).
  std::vector<int> missing_robots();
  bool has_beacons();

  /// Waits until every simulated robot's two topics and the beacon are matched; gives up after
  /// patience without any of them newly matched (patience runs from the last progress).
  /// agent_processes (if set) counts the agent processes of this run seen now: the beacon must
  /// report at least that many claim writers and claim-ack readers matched (claims and acks
  /// decide the result as much as sensors and commands do).
  bool wait_discovery(Clock::duration patience, const std::atomic<bool>& stop,
                      const std::function<int()>& agent_processes = {});
  /// Claim writers and ack readers short of agents (agents: as counted for wait_discovery);
  /// both -1 while no beacon state is here.
  std::pair<int, int> beacon_pairs_missing(int agents);
  /// The beacon's latest state (default-constructed before the first).
  levyswarm_msgs::msg::BeaconStates latest_beacons();

  /// Opens step k for commands (its frames go out now); the window must have room (collect).
  void expect(uint64_t k);

  /// Waits for every command of the oldest open step until deadline, closes it and fills out
  /// (one per robot; held where missing). A robot whose command writer is gone, or that is
  /// silent (missed silent_after steps in a row, see take_peer_changes), is not waited for.
  /// Meanwhile, in every open step, a simulated robot still silent is handed to resend (with
  /// the step, outside the lock) once its round trip (RoundTrip::resend_after, at least
  /// resend_after) has passed since the step's frames went out, then at next_resend_interval's
  /// schedule: a lost frame is sent again while the steps before it are still collected.
  /// Returns how many robots were held.
  using Resend = std::function<void(uint64_t step, const std::vector<int>& robots)>;
  uint64_t collect(Clock::time_point deadline, std::chrono::nanoseconds resend_after, const Resend& resend,
                   std::vector<agents::BodyCommand>& out, const std::atomic<bool>& stop);

  /// Waits until the beacon has judged every claim of step k; its state into out.
  bool wait_closed(uint64_t k, Clock::time_point deadline, levyswarm_msgs::msg::BeaconStates& out,
                   const std::atomic<bool>& stop);

  /// Robots that went silent or answer again since the last call, in the order they did.
  std::vector<PeerChange> take_peer_changes();

  uint64_t stale();     ///< commands for a step already over, or a second one for a step
  uint64_t foreign();   ///< commands for a step this run has not opened (later, or not a control step)
  uint64_t other_run();  ///< commands from a participant that announced another run
  uint64_t other_run_beacons();  ///< beacon states from a participant of another run
  /// Second answers to a step that differ from the one kept (two brains for one robot): a
  /// repeat of the same answer, as a resent frame gets, is only stale.
  uint64_t conflicting();
  uint64_t rejected();  ///< commands refused by check_command
  /// Refused commands by CommandVerdict (index 0 unused).
  std::array<uint64_t, 4> rejected_by();
  uint64_t resends();   ///< sensor frames sent again to robots that had not answered
  /// The smoothed answer time of the robots measured so far, their median in ms (0: none).
  double median_round_trip_ms();

 private:
  // One open (or just closed) step: the answers that came for it.
  struct Slot {
    uint64_t step = 0;
    bool open = false;
    Clock::time_point sent_at;           // when its frames went out
    std::vector<bool> have;
    std::vector<bool> counted;           // waited for when it opened (in outstanding)
    std::vector<bool> resent;            // its frame (or an earlier one) went out again: no round-trip sample
    std::vector<std::chrono::nanoseconds> interval;  // the wait before its next resend
    std::vector<Clock::time_point> due;  // when it is resent, if still silent
    std::vector<agents::BodyCommand> commands;
    std::size_t outstanding = 0;         // counted answers not yet here
  };
  std::vector<int> missing_nts() const;  // missing_robots with mutex_ held
  std::pair<int, int> pairs_missing_nts(int agents) const;
  Slot& slot_for(uint64_t k);            // the slot step k uses (open or not)
  Slot* open_slot(uint64_t k);           // the open slot of step k, or null

  bool waited_for(std::size_t i) const {  // with mutex_ held
    return simulated_[i] && cmd_matched_[i] > 0 && !silent_[i];
  }
  void set_cmd_matched_nts(std::size_t i, int count);
  void arrived(Slot& s, std::size_t i);  // robot i's answer to s is in
  void note_misses(const Slot& s);       // at the end of a step: who missed it, who went silent

  const std::vector<bool> simulated_;
  const uint64_t control_period_;
  const int silent_after_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<int> cmd_matched_;
  std::vector<int> sensors_matched_;
  std::vector<int> missed_;    // control steps in a row the robot was waited for in vain
  std::vector<bool> silent_;   // not waited for until it answers again
  std::vector<RoundTrip> round_trip_;
  std::vector<PeerChange> changes_;
  std::vector<Slot> slots_;    // by (step / control period) % window
  std::size_t oldest_ = 0;     // slot collected next
  std::size_t open_count_ = 0;
  uint64_t newest_step_ = 0;   // the last step opened
  bool opened_any_ = false;
  Slot* collecting_ = nullptr;  // the slot collect waits on
  // collect's working lists, kept so that a step allocates nothing (only collect uses them).
  std::vector<Slot*> open_scratch_;
  std::vector<int> silent_scratch_;
  std::vector<bool> asked_scratch_;
  uint64_t stale_ = 0;
  uint64_t foreign_ = 0;
  uint64_t other_run_ = 0;
  uint64_t other_run_beacons_ = 0;
  uint64_t conflicting_ = 0;
  uint64_t resends_ = 0;
  std::array<uint64_t, 4> rejected_by_{};
  levyswarm_msgs::msg::BeaconStates beacons_;
  bool have_beacons_ = false;
};

}  // namespace levyswarm::world_node
