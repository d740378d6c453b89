// levyswarm-bus-probe: an intruder for the security tests (tests/system/security_tests.py). It
// joins a domain (with or without an identity), tries to read robot R's sensors and to command
// robot R, answering every sensor frame it sees with a forged command of the same step, and
// prints one JSON line with what it achieved. With --silent it is a peer that matches and never
// answers; with --reliable-sensors, a reader whose QoS never matches. With --group A-B it reads
// and commands the group of robots A..B instead (lockstep.robots_per_topic).

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "geometry_msgs/msg/TwistStampedPubSubTypes.h"
#include "levyswarm/bus/participant.h"
#include "levyswarm/bus/topics.h"
#include "levyswarm_msgs/msg/ClaimPubSubTypes.h"
#include "levyswarm_msgs/msg/CommandBatchPubSubTypes.h"
#include "levyswarm_msgs/msg/SensorsBatchPubSubTypes.h"
#include "levyswarm_msgs/msg/SensorsPubSubTypes.h"
#include "levyswarm/process/process_flags.h"

namespace levyswarm {
namespace {

namespace dds = ::eprosima::fastdds::dds;

class Probe : public dds::DataReaderListener, public dds::DataWriterListener {
 public:
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
    if (s.current_count > 0) ++matched;
  }
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
    if (s.current_count > 0) ++matched;
  }
  void on_data_available(dds::DataReader* r) override {
    levyswarm_msgs::msg::Sensors m;
    dds::SampleInfo info;
    while (r->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++frames;
      if (!cmd || silent) continue;
      geometry_msgs::msg::TwistStamped t;
      t.header().stamp(m.header().stamp());
      t.twist().linear().x(0.3);
      t.twist().angular().z(2.5);
      if (bad) {
        // Every kind of bad command in turn, never a good one.
        const int kind = frames % 5;
        if (kind == 0) t.twist().linear().x(std::nan(""));
        if (kind == 1) t.twist().angular().z(INFINITY);
        if (kind == 2) t.twist().linear().x(1e300);
        if (kind == 3) t.header().stamp().nanosec(t.header().stamp().nanosec() + 1);
        if (kind == 4) t.header().stamp(previous_stamp);  // a step already over
        // The world sends a frame again to a robot that has not answered it: the stale stamp
        // is that of the last *other* step.
        if (m.step() != current_step) {
          previous_stamp = current_stamp;
          current_stamp = m.header().stamp();
          current_step = m.step();
        }
        if (claims) {
          levyswarm_msgs::msg::Claim c;
          c.robot_id(99999);  // a robot that does not exist
          c.target_id(0);
          c.step(m.step());
          claims->write(&c);
        }
      }
      if (cmd->write(&t)) ++forged;
    }
  }
  bool bad = false;
  bool silent = false;  // a matched command writer that never writes
  builtin_interfaces::msg::Time previous_stamp;
  builtin_interfaces::msg::Time current_stamp;
  uint64_t current_step = UINT64_MAX;
  dds::DataWriter* claims = nullptr;
  std::atomic<int> matched{0};
  std::atomic<int> frames{0};
  std::atomic<int> forged{0};
  dds::DataWriter* cmd = nullptr;
};

// The same intruder for a group's topics: every SensorsBatch answered with one CommandBatch of
// forged commands; with --bad, a malformed one in turn: an id short, or a robot of another group.
class GroupProbe : public Probe {
 public:
  void on_data_available(dds::DataReader* r) override {
    if (!grouped) return Probe::on_data_available(r);
    levyswarm_msgs::msg::SensorsBatch m;
    dds::SampleInfo info;
    while (r->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || m.frames().empty()) continue;
      ++frames;
      if (!cmd || silent) continue;
      levyswarm_msgs::msg::CommandBatch out;
      for (std::size_t j = 0; j < m.frames().size(); ++j) {
        geometry_msgs::msg::TwistStamped t;
        t.header().stamp(m.frames()[j].header().stamp());
        t.twist().linear().x(0.3);
        out.robot_ids().push_back(m.robot_ids()[j]);
        out.commands().push_back(t);
      }
      if (bad && frames % 2 == 0) out.robot_ids().pop_back();
      if (bad && frames % 2 == 1) out.robot_ids().back() = group.last + 1;
      if (cmd->write(&out)) ++forged;
    }
  }
  bus::RobotGroup group;
  bool grouped = false;
};

std::string quoted(std::string s) {
  for (auto& c : s)
    if (c == '"' || c == '\\') c = '\'';
  return "\"" + s + "\"";
}

}  // namespace
}  // namespace levyswarm

int main(int argc, char** argv) {
  using namespace levyswarm;
  CLI::App app{"levyswarm-bus-probe: an intruder that tries to read and command one robot "
               "(for the security tests)"};
  bus::BusOptions bo;
  int robot = 0;
  double seconds = 10;
  bo.name = "intruder";
  GroupProbe probe;
  process::add_bus_flags(app, bo);
  app.add_option("--enclave", bo.name, "participant name (the enclave used with --security)");
  app.add_option("--participant-id", bo.participant_id,
                 "RTPS participant id (default 3: between the launcher's and the first agent's)");
  std::string run_hash;
  app.add_option("--run-hash", run_hash,
                 "announce this run hash (16 hex digits) in the participant's user data, as a "
                 "process of another run does");
  app.add_option("--robot", robot, "the robot to read and command")->check(CLI::NonNegativeNumber);
  app.add_option("--seconds", seconds, "how long to try, wall-clock")->check(CLI::PositiveNumber);
  app.add_flag("--silent", probe.silent,
               "match robot R's command reader and sensors writer, but never send a command "
               "(a peer whose samples never arrive)");
  bool reliable_sensors = false;
  app.add_flag("--reliable-sensors", reliable_sensors,
               "read the sensors as RELIABLE (what ROS 2 tools ask for by default): never matches");
  app.add_flag("--bad", probe.bad,
               "send only bad commands (NaN, Inf, huge, bad stamp, stale) and claims for an "
               "unknown robot");
  std::string group;
  app.add_option("--group", group, "A-B: read and command the group of robots A..B (lockstep.robots_per_topic) "
                                   "instead of --robot");
  CLI11_PARSE(app, argc, argv);
  if (!group.empty() && std::sscanf(group.c_str(), "%d-%d", &probe.group.first, &probe.group.last) != 2) {
    std::fprintf(stderr, "levyswarm-bus-probe: --group %s: give A-B\n", group.c_str());
    return 2;
  }
  probe.grouped = !group.empty();
  const auto& stop = process::install_stop_signals();
  std::string participant = "created", writer = "created", reader = "created";
  std::unique_ptr<bus::Participant> p;
  try {
    if (!run_hash.empty()) bo.run_hash = std::stoull(run_hash, nullptr, 16);
    if (bo.participant_id < 0) bo.participant_id = 3;  // between the launcher's (2) and agent 0's (4)
    p = std::make_unique<bus::Participant>(bo);
  } catch (const std::exception& e) {
    participant = std::string("refused: ") + e.what();
  }
  if (p) {
    try {
      probe.cmd = group.empty() ? p->writer<geometry_msgs::msg::TwistStampedPubSubType>(bus::cmd_motion_topic(robot),
                                                                                         "lockstep", &probe)
                                : p->writer<levyswarm_msgs::msg::CommandBatchPubSubType>(
                                      bus::group_cmd_motion_topic(probe.group), "lockstep", &probe);
    } catch (const std::exception& e) {
      writer = std::string("refused: ") + e.what();
    }
    if (probe.bad) probe.claims = p->writer<levyswarm_msgs::msg::ClaimPubSubType>(bus::kClaimsTopic, "events");
    try {
      if (!group.empty()) {
        p->reader<levyswarm_msgs::msg::SensorsBatchPubSubType>(bus::group_sensors_topic(probe.group), "lockstep",
                                                               &probe);
      } else if (reliable_sensors) {
        eprosima::fastdds::dds::DataReaderQos qos;
        p->subscriber()->get_datareader_qos_from_profile("lockstep", qos);
        qos.reliability().kind = eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
        if (!p->subscriber()->create_datareader(
                p->topic<levyswarm_msgs::msg::SensorsPubSubType>(bus::sensors_topic(robot)), qos, &probe))
          reader = "refused: cannot create the reliable reader";
      } else {
        p->reader<levyswarm_msgs::msg::SensorsPubSubType>(bus::sensors_topic(robot), "lockstep", &probe);
      }
    } catch (const std::exception& e) {
      reader = std::string("refused: ") + e.what();
    }
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!stop && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::string discovered = "0";
  if (p) {
    std::vector<eprosima::fastrtps::rtps::InstanceHandle_t> handles;
    p->get()->get_discovered_participants(handles);
    discovered = std::to_string(handles.size());
  }
  std::printf("{\"participant\":%s,\"writer\":%s,\"reader\":%s,\"discovered_participants\":%s,"
              "\"matched\":%d,\"frames\":%d,\"forged\":%d}\n",
              quoted(participant).c_str(), quoted(writer).c_str(), quoted(reader).c_str(),
              discovered.c_str(), probe.matched.load(), probe.frames.load(), probe.forged.load());
  p.reset();
  return EXIT_SUCCESS;
}
