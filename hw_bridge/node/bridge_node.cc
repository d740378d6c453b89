#include "bridge_node.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <stdexcept>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "geometry_msgs/msg/TwistStampedPubSubTypes.h"
#include "levyswarm/bus/sim_time.h"
#include "levyswarm/bus/topics.h"
#include "levyswarm/codec/codec.h"
#include "levyswarm/hw_bridge/bridge_loop.h"
#include "levyswarm_msgs/msg/SensorsPubSubTypes.h"
#include "rosgraph_msgs/msg/ClockPubSubTypes.h"

namespace levyswarm::bridge_node {

namespace dds = eprosima::fastdds::dds;
using Steady = std::chrono::steady_clock;

namespace {

int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

double steady_s() { return std::chrono::duration<double>(Steady::now().time_since_epoch()).count(); }

// Commands from the bus, handed to the loop under one mutex. Called by each reader's own
// listener (bus::Participant::subscribe).
class Inbox {
 public:
  explicit Inbox(hw_bridge::BridgeLoop& loop) : loop_(loop) {}
  void take_commands(dds::DataReader* r) {
    geometry_msgs::msg::TwistStamped msg;
    dds::SampleInfo info;
    while (r->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const agents::BodyCommand c = codec::from_msg(msg);
      std::lock_guard lock(mutex_);
      if (loop_.offer(c, bus::stamp_ns(msg.header().stamp()), wall_ns())) {
        ++arrivals_;
        cv_.notify_all();
      }
    }
  }
  // The world publishes rt/clock every step: hearing it is what says the swarm runs.
  void take_clock(dds::DataReader* r) {
    rosgraph_msgs::msg::Clock msg;
    dds::SampleInfo info;
    bool heard = false;
    while (r->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) heard |= info.valid_data;
    if (!heard) return;
    std::lock_guard lock(mutex_);
    loop_.world_heard(wall_ns());
  }
  std::mutex& mutex() { return mutex_; }
  // Waits until deadline or a new command; true if one came.
  bool wait(Steady::time_point deadline, uint64_t& seen) {
    std::unique_lock lock(mutex_);
    cv_.wait_until(lock, deadline, [&] { return arrivals_ != seen; });
    const bool fresh = arrivals_ != seen;
    seen = arrivals_;
    return fresh;
  }

 private:
  hw_bridge::BridgeLoop& loop_;
  std::mutex mutex_;
  std::condition_variable cv_;
  uint64_t arrivals_ = 0;
};

}  // namespace

// One function on purpose (~140 lines): the tick, the link's state and the motors' deadline are
// one thread's locals that lose() and apply() share; the decisions are BridgeLoop's (tested).
BridgeStats run_bridge(const BridgeConfig& cfg, hw_bridge::Driver& driver, const BridgeNodeOptions& o,
                       const std::atomic<bool>& stop) {
  auto log = [&](const std::string& line) {
    if (o.log) o.log(line);
  };
  hw_bridge::BridgeLoop loop(cfg.loop);
  Inbox inbox(loop);  // outlives the participant: DDS threads may call it until then
  bus::BusOptions bo = o.bus;
  const auto me = bus::identity_of(bus::Role::kBridge, o.robot_id);
  if (bo.name.empty()) bo.name = me.name;
  if (bo.participant_id < 0) bo.participant_id = me.participant_id;
  bus::Participant participant(bo);
  auto* sensors = participant.writer<levyswarm_msgs::msg::SensorsPubSubType>(bus::sensors_topic(o.robot_id),
                                                                            "lockstep");
  auto* cmd = participant.subscribe<geometry_msgs::msg::TwistStampedPubSubType>(
      bus::cmd_motion_topic(o.robot_id), "lockstep", [&inbox](dds::DataReader* r) { inbox.take_commands(r); });
  auto* clock = participant.subscribe<rosgraph_msgs::msg::ClockPubSubType>(
      bus::kClockTopic, "state", [&inbox](dds::DataReader* r) { inbox.take_clock(r); });

  BridgeStats stats;
  const std::string frame_id = "robot_" + std::to_string(o.robot_id);
  const auto period = std::chrono::duration_cast<Steady::duration>(std::chrono::duration<double>(cfg.loop.period_s()));
  bool connected = false;
  Steady::time_point next_attempt = Steady::now();
  hw_bridge::MotorState last_state = loop.state();
  levyswarm_msgs::msg::Sensors msg;
  hw_bridge::SensorFrame reading;
  int64_t last_frame_ns = 0;
  uint64_t seen_commands = 0;
  Steady::time_point last_good_read = Steady::now();
  const auto robot_timeout =
      std::chrono::duration_cast<Steady::duration>(std::chrono::duration<double>(cfg.robot_timeout_s));

  auto lose = [&](const std::string& why) {
    const bool confirmed = driver.stop();
    log("lost " + driver.describe() + ": " + why + (confirmed ? "; motors stopped (confirmed)" : "; stop not confirmed: " + driver.last_error()) + ", reconnecting");
    driver.disconnect();
    connected = false;
    ++stats.robot_lost;
    std::lock_guard lock(inbox.mutex());
    loop.reset_command();
  };
  // Applies what the loop decides now; logs each change of the motors' state.
  auto apply = [&] {
    agents::BodyCommand c;
    hw_bridge::MotorState state;
    {
      dds::SubscriptionMatchedStatus st;
      cmd->get_subscription_matched_status(st);
      std::lock_guard lock(inbox.mutex());
      c = loop.decide(wall_ns(), st.current_count > 0);
      state = loop.state();
    }
    if (state != last_state && (state != hw_bridge::MotorState::kNoCommandYet || last_state == hw_bridge::MotorState::kCommanded))
      log(state == hw_bridge::MotorState::kCommanded ? "motors follow the commands"
                                                     : std::string("motors stopped: ") + hw_bridge::to_string(state));
    last_state = state;
    if (connected && !driver.write(c)) lose(driver.last_error());
  };

  auto next_tick = Steady::now();
  while (!stop) {
    if (!connected && Steady::now() >= next_attempt) {
      connected = driver.connect(cfg.connect_timeout_s);
      next_attempt = Steady::now() + std::chrono::duration_cast<Steady::duration>(std::chrono::duration<double>(cfg.retry_period_s));
      if (connected) {
        log("connected to " + driver.describe());
        last_good_read = Steady::now();
      }
      else if (driver.refused())
        throw std::runtime_error(driver.last_error());
      else if (stats.robot_lost == 0 && loop.counters().frames == 0)
        log("cannot reach the robot yet: " + driver.last_error());
    }
    if (connected) {
      driver.tick(steady_s());
      // A read waits for the robot, but never past the command's deadline: a dead agent's robot
      // is stopped on time, not after the answer.
      double read_timeout = 0.8 * cfg.loop.period_s();
      {
        std::lock_guard lock(inbox.mutex());
        if (const auto d = loop.next_deadline_ns())
          read_timeout = std::clamp(static_cast<double>(*d - wall_ns()) * 1e-9, 0.0, read_timeout);
      }
      if (driver.read(reading, read_timeout)) {
        const auto id = loop.next_frame(wall_ns());
        reading.step = id.step;
        reading.time_s = static_cast<double>(id.stamp_ns) * 1e-9;
        // Real time: the controller advances by the time that really passed.
        const double dt = last_frame_ns ? static_cast<double>(id.stamp_ns - last_frame_ns) * 1e-9 : cfg.loop.period_s();
        reading.dt_s = std::clamp(dt, 0.0, 2.0 * cfg.loop.period_s());
        last_frame_ns = id.stamp_ns;
        // Exact nanoseconds: the command echoes the stamp of the frame it answers.
        builtin_interfaces::msg::Time stamp;
        stamp.sec(static_cast<int32_t>(id.stamp_ns / 1000000000));
        stamp.nanosec(static_cast<uint32_t>(id.stamp_ns % 1000000000));
        codec::to_msg(reading, stamp, frame_id, msg);
        sensors->write(&msg);
        last_good_read = Steady::now();
      } else if (Steady::now() - last_good_read > robot_timeout) {
        // One late answer skips a frame; only a silence this long loses the robot.
        lose(driver.last_error());
      }
    }
    apply();
    // Until the next tick, a fresh command goes to the motors at once.
    next_tick += period;
    const auto now = Steady::now();
    if (next_tick < now) next_tick = now;  // fell behind (slow robot link): do not burst
    // ... and the moment the latest command times out, the motors stop (a deadline, not the tick).
    while (!stop && Steady::now() < next_tick) {
      auto wake = std::min(next_tick, Steady::now() + std::chrono::milliseconds(50));
      std::optional<int64_t> deadline;
      {
        std::lock_guard lock(inbox.mutex());
        deadline = loop.next_deadline_ns();
      }
      bool due = false;
      if (deadline) {
        const auto at = Steady::now() + std::chrono::nanoseconds(*deadline - wall_ns());
        if (at <= wake) {
          wake = at;
          due = true;
        }
      }
      if (inbox.wait(wake, seen_commands) || due) apply();
    }
  }
  cmd->set_listener(nullptr);
  clock->set_listener(nullptr);
  if (connected) {
    // The stop is confirmed by the robot (read back, or acknowledged) before the link closes,
    // and the link closes without losing it (half-close, drain).
    if (driver.stop())
      log("stopped the motors of " + driver.describe() + " (confirmed by the robot)");
    else
      log("stop of " + driver.describe() + " NOT confirmed: " + driver.last_error());
    driver.disconnect();
  }
  std::lock_guard lock(inbox.mutex());
  stats.loop = loop.counters();
  return stats;
}

}  // namespace levyswarm::bridge_node
