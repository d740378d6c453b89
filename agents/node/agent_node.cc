#include "agent_node.h"

#include <algorithm>

#include <chrono>
#include <cstdio>
#include <limits>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "geometry_msgs/msg/TwistStampedPubSubTypes.h"
#include "levyswarm/bus/run_status.h"
#include "levyswarm/bus/sample_check.h"
#include "levyswarm/bus/session.h"
#include "levyswarm/bus/topics.h"
#include "levyswarm/codec/codec.h"
#include "levyswarm_msgs/msg/ClaimAckPubSubTypes.h"
#include "levyswarm_msgs/msg/ClaimPubSubTypes.h"
#include "levyswarm_msgs/msg/RobotStatePubSubTypes.h"
#include "levyswarm_msgs/msg/RunStatusPubSubTypes.h"
#include "levyswarm_msgs/msg/SensorsPubSubTypes.h"

namespace levyswarm::agent_node {

namespace dds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

namespace {

struct Brain {
  int32_t id = -1;
  std::string frame_id;  ///< "robot_<id>", built once
  std::unique_ptr<agents::Brain> brain;
  bool dead = false;     ///< the brain failed: every frame from then on is refused
  bus::Publisher<geometry_msgs::msg::TwistStampedPubSubType> cmd;
  bus::Publisher<levyswarm_msgs::msg::RobotStatePubSubType> state_writer;  ///< rt/robot_<id>/state, for viewers
  int published_mode = -1;                  ///< the mode last written there; -1: none yet
  bool answered_any = false;
  uint64_t last_step = 0;
  // The command that answered last_step, repeated when the world sends that frame again
  // (sensors and commands travel best effort; a lost command is recovered that way).
  geometry_msgs::msg::TwistStamped last_cmd;
  // The body's sensors writer: a new one (a restarted bridge) counts its steps from 0 again.
  eprosima::fastrtps::rtps::InstanceHandle_t body;
  // A command held back until the beacon acknowledges this step's claim.
  std::optional<geometry_msgs::msg::TwistStamped> pending;
  int32_t pending_target = -1;
  Clock::time_point pending_since;
};

// The robots' brains. Each reader's own listener (bus::Participant::subscribe) takes its
// samples, under mutex_; nothing else takes them (see bus::OnData).
class Node {
 public:
  explicit Node(uint64_t run_hash) : others_(run_hash) {}
  bus::OtherRuns& others() { return others_; }

  // Before the brain's reader exists: its listener may run as soon as it does.
  Brain& add(std::unique_ptr<Brain> b) {
    std::lock_guard lock(mutex_);
    by_id_[b->id] = b.get();
    brains_.push_back(std::move(b));
    return *brains_.back();
  }
  // The session, before any of its readers exists: their listeners use it.
  void attach(bus::Session& session) {
    session_ = &session;
    claims_ = session.publish<levyswarm_msgs::msg::ClaimPubSubType>(bus::kClaimsTopic, "events");
  }

  void on_sensors(Brain& b, dds::DataReader* r) {
    std::lock_guard lock(mutex_);
    dds::SampleInfo info;
    // One sample buffer for the node (under mutex_): its sequences keep their capacity, so a
    // step allocates nothing here.
    while (r->take_next_sample(&sensors_msg_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      // Another run's world on this domain: its frames would advance this brain's stream.
      if (others_.from_other_run(info)) {
        ++stats_.other_run;
        continue;
      }
      // A malformed frame never reaches the controller: unanswered, the body is held still.
      if (!bus::check_sensors(sensors_msg_)) {
        ++stats_.rejected_frames;
        continue;
      }
      if (info.publication_handle != b.body) {
        b.body = info.publication_handle;
        b.answered_any = false;
      }
      answer(b, sensors_msg_);
    }
  }

  void on_acks(dds::DataReader* r) {
    std::lock_guard lock(mutex_);
    stats_.other_run += session_->take<levyswarm_msgs::msg::ClaimAckPubSubType>(
        r, [this](const levyswarm_msgs::msg::ClaimAck& a) {
          auto it = by_id_.find(a.robot_id());
          if (it == by_id_.end()) return;
          Brain& b = *it->second;
          if (b.pending && a.step() == b.last_step && a.target_id() == b.pending_target) {
            b.cmd.write(*b.pending);
            b.pending.reset();
          }
        });
  }

  void on_status(dds::DataReader* r) {
    std::lock_guard lock(mutex_);
    const bus::StatusVerdict v = session_->take_status(*r);
    if (!v.error.empty()) error_ = v.error;
    if (v.ends_run) done_ = true;
    cv_.notify_all();
  }

  // Answers every command whose claim was never acknowledged, after the timeout.
  void flush_overdue(double timeout_s) {
    std::lock_guard lock(mutex_);
    const auto now = Clock::now();
    for (auto& b : brains_) {
      if (b->pending && now - b->pending_since > std::chrono::duration<double>(timeout_s)) {
        ++stats_.ack_timeouts;
        b->cmd.write(*b->pending);
        b->pending.reset();
      }
    }
  }

  // Waits for the run's end, a new held command, or the next held command's timeout, at most
  // idle (a signal cannot wake a condition variable: that bounds how late a stop is seen).
  // Returns whether the run has ended. An agent used to wake every 50 ms: 200 agents waiting
  // for discovery then took 4000 wake-ups a second of a 2-core host.
  bool wait_done(const std::atomic<bool>& stop, double timeout_s, std::chrono::milliseconds idle) {
    std::unique_lock lock(mutex_);
    auto until = Clock::now() + idle;
    for (const auto& b : brains_)
      if (b->pending)
        until = std::min(until, b->pending_since + std::chrono::duration_cast<Clock::duration>(
                                                       std::chrono::duration<double>(timeout_s)));
    rearm_ = false;
    cv_.wait_until(lock, until, [&] { return done_ || stop || rearm_; });
    if (!error_.empty()) throw bus::Refused(error_);  // only a status of another configuration
    return done_;
  }

  AgentStats stats() {
    std::lock_guard lock(mutex_);
    AgentStats out = stats_;
    for (const auto& b : brains_)
      if (const auto* c = b->brain->counters()) out.controller.emplace_back(b->id, *c);
    std::sort(out.controller.begin(), out.controller.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    std::sort(out.faults.begin(), out.faults.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
    return out;
  }

 private:
  void answer(Brain& b, const levyswarm_msgs::msg::Sensors& m) {
    // A frame answers once: computing it again would advance the controller and its stream.
    // The newest frame again means our command was lost (or is held for an ack): repeat it.
    if (b.answered_any && m.step() <= b.last_step) {
      ++stats_.duplicate_frames;
      if (m.step() == b.last_step && !b.pending) b.cmd.write(b.last_cmd);
      return;
    }
    b.answered_any = true;
    b.last_step = m.step();
    // A newer frame supersedes a command still held for a claim's ack. Lockstep never sends
    // one before the answer; a real-time body (hw_bridge) does, and must get fresh commands.
    if (b.pending) {
      ++stats_.superseded;
      b.pending.reset();
    }
    ++stats_.frames;
    codec::from_msg(m, frame_);
    agents::MotionCommand c;
    if (!b.dead) {
      try {
        c = b.brain->step(frame_, frame_.dt_s);
      } catch (const agents::BrainFault& e) {
        b.dead = true;
        stats_.faults.push_back({b.id, m.step(), e.what()});
        std::fprintf(stderr, "levyswarm-agent: %s; robot %d is held still from now on\n", e.what(), b.id);
      }
    }
    // A dead brain's answer is one the world refuses at once (bus::check_command): held now,
    // not after the step deadline.
    if (b.dead) c = agents::MotionCommand{{std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0, false}, {}};
    geometry_msgs::msg::TwistStamped t;
    codec::to_msg(c, m.header().stamp(), b.frame_id, t);
    if (c.claim_target) {
      levyswarm_msgs::msg::Claim claim;
      claim.header().stamp(m.header().stamp());
      claim.robot_id(b.id);
      claim.target_id(*c.claim_target);
      claim.step(m.step());
      ++stats_.claims;
      b.last_cmd = t;
      b.pending = t;
      b.pending_target = *c.claim_target;
      b.pending_since = Clock::now();
      rearm_ = true;  // the waiting loop must now also watch this command's timeout
      cv_.notify_all();
      claims_.write(claim);
      publish_mode(b, m);
      return;
    }
    b.last_cmd = t;
    b.cmd.write(t);
    publish_mode(b, m);
  }

  // The controller's mode, for viewers and recorders: after the command (the world waits for
  // that), and only when it changed (transient local keeps the latest for late joiners); a
  // write per step cost every agent a serialisation and a reliable-history insert.
  void publish_mode(Brain& b, const levyswarm_msgs::msg::Sensors& m) {
    const int mode = static_cast<int>(b.brain->mode());
    if (mode == b.published_mode) return;
    b.published_mode = mode;
    state_msg_.header().stamp(m.header().stamp());
    state_msg_.header().frame_id(b.frame_id);
    state_msg_.robot_id(b.id);
    state_msg_.step(m.step());
    state_msg_.mode(static_cast<uint8_t>(mode));
    b.state_writer.write(state_msg_);
  }

  bus::OtherRuns others_;  // the participant's discovery listener
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<std::unique_ptr<Brain>> brains_;
  std::unordered_map<int32_t, Brain*> by_id_;
  bus::Session* session_ = nullptr;
  bus::Publisher<levyswarm_msgs::msg::ClaimPubSubType> claims_;
  bool done_ = false;
  bool rearm_ = false;  // a command was held: the waiting loop recomputes its deadline
  std::string error_;
  AgentStats stats_;
  levyswarm_msgs::msg::Sensors sensors_msg_;
  agents::SensorFrame frame_;  // the decoded sample, under mutex_ (keeps its capacity)
  levyswarm_msgs::msg::RobotState state_msg_;
};

}  // namespace

AgentStats run_agents(const agents::BrainFactory& brains, uint64_t run_hash,
                      const AgentNodeOptions& o, const std::atomic<bool>& stop) {
  if (o.robot_ids.empty()) throw std::runtime_error("no robot ids to host");
  // The node outlives the session: DDS threads may call its listener until then. The world
  // tells this run's brains from another's by the run hash the session announces.
  Node node(run_hash);
  bus::Session session(o.bus, bus::identity_of(bus::Role::kAgent, o.robot_ids.front(), o.robot_ids.back()),
                       run_hash, node.others());
  node.attach(session);
  std::vector<dds::DataReader*> readers;
  readers.push_back(session.subscribe<levyswarm_msgs::msg::ClaimAckPubSubType>(
      bus::kClaimAcksTopic, "events", [&node](dds::DataReader* r) { node.on_acks(r); }));
  readers.push_back(session.subscribe<levyswarm_msgs::msg::RunStatusPubSubType>(
      bus::kStatusTopic, "state", [&node](dds::DataReader* r) { node.on_status(r); }));
  for (int32_t id : o.robot_ids) {
    auto b = std::make_unique<Brain>();
    b->id = id;
    b->frame_id = "robot_" + std::to_string(id);
    b->brain = brains(id, o.seed);
    b->cmd = session.publish<geometry_msgs::msg::TwistStampedPubSubType>(bus::cmd_motion_topic(id), "lockstep");
    b->state_writer = session.publish<levyswarm_msgs::msg::RobotStatePubSubType>(bus::robot_state_topic(id), "state");
    Brain& brain = node.add(std::move(b));
    readers.push_back(session.subscribe<levyswarm_msgs::msg::SensorsPubSubType>(
        bus::sensors_topic(id), "lockstep",
        [&node, &brain](dds::DataReader* r) { node.on_sensors(brain, r); }));
  }
  while (!node.wait_done(stop, o.claim_ack_timeout_s, std::chrono::milliseconds(200))) {
    if (stop) break;
    node.flush_overdue(o.claim_ack_timeout_s);
  }
  for (auto* r : readers) r->set_listener(nullptr);
  return node.stats();
}

}  // namespace levyswarm::agent_node
