#pragma once
// The world's half of the distributed lockstep, without DDS (world_node.cc's listener feeds it
// from the bus's threads): which robots are matched, the commands that answer the open step
// with their deadline and the resends to silent robots, and the beacon service's state.

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <vector>

#include "levyswarm/bus/sample_check.h"
#include "levyswarm/world/world.h"
#include "levyswarm_msgs/msg/BeaconStates.h"

namespace levyswarm::world_node {

/// The wait before the next resend to a robot still silent: twice the last, at most 1 s.
std::chrono::nanoseconds next_resend_interval(std::chrono::nanoseconds last);

class LockstepInbox {
 public:
  using Clock = std::chrono::steady_clock;

  /// simulated[i]: robot i's body is this world's (else a bridge's: never waited for).
  explicit LockstepInbox(const std::vector<bool>& simulated);

  /// Matched readers of robot i's sensors / writers of its commands (a count of 0: gone).
  void set_sensors_matched(int robot, int count);
  void set_cmd_matched(int robot, int count);
  void set_matches(int robot, int sensors, int cmd);

  /// A command from robot for step k, with bus::check_command's verdict (k is unused for
  /// kBadStamp). Only an accepted command for the open step, the robot's first, is kept; a
  /// rejected one for the open step holds the robot still for it. Everything else is counted.
  void offer(int robot, bus::CommandVerdict verdict, uint64_t k, const world::BodyCommand& c);
  /// The beacon service's latest state.
  void offer_beacons(const levyswarm_msgs::msg::BeaconStates& m);

  /// Which of a robot's two topics are matched: bit 0 its commands, bit 1 its sensors.
  int matched_topics(int robot);
  /// Simulated robots whose cmd reader or sensors writer is not matched yet (empty: all here).
  std::vector<int> missing_robots();
  bool has_beacons();

  /// Waits until every simulated robot's two topics and the beacon are matched; gives up after
  /// patience without any of them newly matched (patience runs from the last progress).
  bool wait_discovery(Clock::duration patience, const std::atomic<bool>& stop);

  /// Opens step k for commands.
  void expect(uint64_t k);

  /// Waits for every command of the open step until deadline, and fills out (one per robot;
  /// held where missing). A robot whose command writer is gone is not waited for. After
  /// resend_after, then at next_resend_interval's schedule, the simulated robots still silent
  /// are handed to resend (outside the lock). Returns how many robots were held.
  uint64_t collect(Clock::time_point deadline, std::chrono::nanoseconds resend_after,
                   const std::function<void(const std::vector<int>&)>& resend,
                   std::vector<world::BodyCommand>& out, const std::atomic<bool>& stop);

  /// Waits until the beacon has judged every claim of step k; its state into out.
  bool wait_closed(uint64_t k, Clock::time_point deadline, levyswarm_msgs::msg::BeaconStates& out,
                   const std::atomic<bool>& stop);

  uint64_t stale();     ///< commands for a step not open, or a second one for a step
  uint64_t rejected();  ///< commands refused by check_command
  /// Refused commands by CommandVerdict (index 0 unused).
  std::array<uint64_t, 4> rejected_by();
  uint64_t resends();   ///< sensor frames sent again to robots that had not answered

 private:
  std::vector<int> missing_nts() const;  // missing_robots with mutex_ held

  const std::vector<bool> simulated_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<int> cmd_matched_;
  std::vector<int> sensors_matched_;
  std::vector<bool> have_;
  std::size_t outstanding_ = 0;  // commands of the open step not yet here
  std::vector<world::BodyCommand> commands_;
  uint64_t waiting_step_ = 0;
  bool waiting_ = false;
  uint64_t stale_ = 0;
  uint64_t resends_ = 0;
  std::array<uint64_t, 4> rejected_by_{};
  levyswarm_msgs::msg::BeaconStates beacons_;
  bool have_beacons_ = false;
};

}  // namespace levyswarm::world_node
