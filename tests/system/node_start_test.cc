// Nodes started against peers that never stop sending: a real robot's hw_bridge sends frames
// whether or not anyone answers, and a restarted beacon joins a world that publishes its clock
// every step. Each node must come up and stop, every time. (CI once saw an agent stuck at
// start: Fast DDS holds a reader's lock while it calls the listener, and the agent took that
// reader's samples while holding the lock its listener waits for. The beacon did the same.)

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <gtest/gtest.h>

#include "agent_node.h"
#include "beacon_node.h"
#include "levyswarm/sim/trial.h"
#include "geometry_msgs/msg/TwistStampedPubSubTypes.h"
#include "levyswarm/bus/topics.h"
#include "levyswarm_msgs/msg/BeaconStatesPubSubTypes.h"
#include "levyswarm_msgs/msg/RunStatusPubSubTypes.h"
#include "levyswarm_msgs/msg/SensorsPubSubTypes.h"
#include "rosgraph_msgs/msg/ClockPubSubTypes.h"

namespace levyswarm {
namespace {

namespace dds = eprosima::fastdds::dds;
using namespace std::chrono_literals;

constexpr int kRounds = 60;

// participant_id as in a run: an automatic one could be the beacon's.
bus::BusOptions bus_options(const std::string& name, int participant_id = -1) {
  bus::BusOptions o;
  o.domain = LEVYSWARM_TEST_DOMAIN;
  o.name = name;
  o.participant_id = participant_id;
  return o;
}

// Writes burst samples, pauses 50 us, and again, until destroyed: every sample is a chance for
// a listener to run while the node starts. The write is delivered in this thread (one
// process) under the reader's lock: a reliable reader's delivery holds it long enough that a
// pump that barely pauses starves the node of that lock when it deletes the reader.
class Pump {
 public:
  template <class Write>
  Pump(int burst, Write write)
      : thread_([this, burst, write] {
          for (uint64_t i = 1; running_; ++i) {
            write(i);
            if (i % static_cast<uint64_t>(burst) == 0) std::this_thread::sleep_for(50us);
          }
        }) {}
  ~Pump() {
    running_ = false;
    thread_.join();
  }

 private:
  std::atomic<bool> running_{true};
  std::thread thread_;
};

// Waits up to 10 s for a valid sample on r (discovery takes well under 1 s here).
template <class Sample>
bool heard(dds::DataReader* r) {
  Sample s;
  dds::SampleInfo info;
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < until) {
    bool any = false;
    while (r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) any |= info.valid_data;
    if (any) return true;
    std::this_thread::sleep_for(2ms);
  }
  return false;
}

template <class Sample>
void drain(dds::DataReader* r) {
  Sample s;
  dds::SampleInfo info;
  while (r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
  }
}

// The node's result, if it comes within limit. A deadlocked thread cannot be joined: else the
// test says failure (what) and ends the process.
template <class T>
T within(std::future<T>& node, std::chrono::seconds limit, const std::string& what) {
  if (node.wait_for(limit) != std::future_status::ready) {
    std::fprintf(stderr, "FAIL: %s\n", what.c_str());
    std::fflush(stderr);
    std::_Exit(1);
  }
  return node.get();
}

// Stops a node and waits 5 s for it.
template <class T>
T stop_within_5_s(std::atomic<bool>& stop, std::future<T>& node, const char* what, int round) {
  stop = true;
  return within(node, 5s, std::string(what) + " did not return within 5 s of stop in round " +
                              std::to_string(round) + " (stuck: a deadlock)");
}

TEST(AgentNode, StartsAnswersAndStopsWhileFramesPourIn) {
  bus::Participant body(bus_options("bridge_0", bus::kLastBridgeParticipantId));
  auto* sensors = body.writer<levyswarm_msgs::msg::SensorsPubSubType>(bus::sensors_topic(0), "lockstep");
  auto* cmd = body.reader<geometry_msgs::msg::TwistStampedPubSubType>(bus::cmd_motion_topic(0), "lockstep");
  // Bursts of 64: best effort, a frame's delivery is short. The old agent hung within 60
  // starts in 9 of 10 runs with bursts, in 4 of 12 with a pause after every write.
  Pump pump(64, [sensors](uint64_t step) {
    levyswarm_msgs::msg::Sensors m;
    m.step(step);
    m.dt(0.032);
    m.ir_max_range(0.3);
    m.ir_ranges(std::vector<double>(8, 0.3));
    m.header().stamp().sec(static_cast<int32_t>(step / 10));
    m.header().stamp().nanosec(static_cast<uint32_t>(step % 10) * 100000000u);
    m.clearance_below(1e9);
    m.clearance_above(1e9);
    sensors->write(&m);
  });
  agent_node::AgentNodeOptions o;
  o.bus = bus_options("");
  o.robot_ids = {0};
  for (int round = 0; round < kRounds; ++round) {
    std::atomic<bool> stop{false};
    auto agent = std::async(std::launch::async,
                            [&] { return agent_node::run_agents(agents::controller_brains(agents::ControllerParams{}), 7, o, stop); });
    const bool answered = heard<geometry_msgs::msg::TwistStamped>(cmd);
    const agent_node::AgentStats s = stop_within_5_s(stop, agent, "run_agents", round);
    ASSERT_TRUE(answered) << "round " << round << ": no command in 10 s";
    EXPECT_GT(s.frames, 0u) << "round " << round;
    EXPECT_EQ(s.rejected_frames, 0u) << "round " << round;
    // What the agent sent before it stopped must not be taken for the next round's answer.
    std::this_thread::sleep_for(20ms);
    drain<geometry_msgs::msg::TwistStamped>(cmd);
  }
}

TEST(BeaconNode, StartsAndStopsWhileTheClockPoursIn) {
  const config::RunConfig run = config::parse_run_config("robots: 2\ntargets: 2\n", "two.yaml");
  const sim::Trial trial = sim::make_trial(run);
  bus::Participant world(bus_options("world", bus::kWorldParticipantId));
  auto* clock = world.writer<rosgraph_msgs::msg::ClockPubSubType>(bus::kClockTopic, "state");
  auto* states = world.reader<levyswarm_msgs::msg::BeaconStatesPubSubType>(bus::kBeaconsTopic, "state");
  Pump pump(1, [clock](uint64_t step) {
    rosgraph_msgs::msg::Clock c;
    c.clock().sec(static_cast<int32_t>(step / 10));
    c.clock().nanosec(static_cast<uint32_t>(step % 10) * 100000000u);
    clock->write(&c);
  });
  beacon_node::BeaconNodeOptions o;
  o.bus = bus_options("");
  for (int round = 0; round < kRounds; ++round) {
    std::atomic<bool> stop{false};
    auto beacon = std::async(std::launch::async, [&] {
      return beacon_node::run_beacon(trial.scenario, config::run_hash(run), o, stop);
    });
    // Its first state comes just before its readers are made: they then hear the clock.
    const bool up = heard<levyswarm_msgs::msg::BeaconStates>(states);
    if (up) std::this_thread::sleep_for(20ms);
    const beacon_node::BeaconStats s = stop_within_5_s(stop, beacon, "run_beacon", round);
    ASSERT_TRUE(up) << "round " << round << ": no beacon state in 10 s";
    EXPECT_EQ(s.claims, 0u);
    std::this_thread::sleep_for(20ms);
    drain<levyswarm_msgs::msg::BeaconStates>(states);
  }
}

// Runs a node that must end by itself, within 10 s.
template <class Run>
auto ends_within_10_s(const char* what, Run run) {
  auto node = std::async(std::launch::async, run);
  return within(node, 10s, std::string(what) + " did not end by itself within 10 s");
}

// The world's rt/swarm/status, as it says it for a run of config_hash in phase.
void say_status(dds::DataWriter* w, uint64_t config_hash, bus::RunPhase phase) {
  levyswarm_msgs::msg::RunStatus s;
  s.seed(1);
  s.config_hash(config_hash);
  s.robots(2);
  s.phase(static_cast<uint8_t>(phase));
  w->write(&s);
}

// Both hear rt/swarm/status from the moment they start (transient local: said before they
// came): a run of another configuration is refused, a finished run ends them.
TEST(AgentNode, RefusesAnotherConfigurationAndEndsWithTheRun) {
  bus::Participant world(bus_options("world", bus::kWorldParticipantId));
  auto* status = world.writer<levyswarm_msgs::msg::RunStatusPubSubType>(bus::kStatusTopic, "state");
  agent_node::AgentNodeOptions o;
  o.bus = bus_options("");
  o.robot_ids = {0};
  const std::atomic<bool> never{false};
  auto agent = [&] { return agent_node::run_agents(agents::controller_brains(agents::ControllerParams{}), 7, o, never); };
  say_status(status, 8, bus::RunPhase::kRunning);
  try {
    ends_within_10_s("an agent told of another configuration", agent);
    ADD_FAILURE() << "an agent of configuration 7 served a world of configuration 8";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("different configuration"), std::string::npos) << e.what();
  }
  say_status(status, 7, bus::RunPhase::kFinished);
  EXPECT_EQ(ends_within_10_s("an agent told the run is finished", agent).frames, 0u);
}

TEST(BeaconNode, RefusesAnotherConfigurationAndEndsWithTheRun) {
  const config::RunConfig run = config::parse_run_config("robots: 2\ntargets: 2\n", "two.yaml");
  const sim::Trial trial = sim::make_trial(run);
  const uint64_t hash = config::run_hash(run);
  bus::Participant world(bus_options("world", bus::kWorldParticipantId));
  auto* status = world.writer<levyswarm_msgs::msg::RunStatusPubSubType>(bus::kStatusTopic, "state");
  beacon_node::BeaconNodeOptions o;
  o.bus = bus_options("");
  const std::atomic<bool> never{false};
  auto beacon = [&] { return beacon_node::run_beacon(trial.scenario, hash, o, never); };
  say_status(status, hash + 1, bus::RunPhase::kRunning);
  try {
    ends_within_10_s("a beacon told of another configuration", beacon);
    ADD_FAILURE() << "the beacon served a world of another configuration";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("different configuration"), std::string::npos) << e.what();
  }
  say_status(status, hash, bus::RunPhase::kFinished);
  EXPECT_EQ(ends_within_10_s("a beacon told the run is finished", beacon).claims, 0u);
}

}  // namespace
}  // namespace levyswarm
