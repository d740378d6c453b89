#include "agent_node.h"

#include <algorithm>

#include <chrono>
#include <cstdio>
#include <deque>
#include <map>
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
#include "levyswarm/bus/sim_time.h"
#include "levyswarm/bus/topics.h"
#include "levyswarm/codec/codec.h"
#include "levyswarm_msgs/msg/ClaimAckPubSubTypes.h"
#include "levyswarm_msgs/msg/CommandBatchPubSubTypes.h"
#include "levyswarm_msgs/msg/ClaimPubSubTypes.h"
#include "levyswarm_msgs/msg/RobotStatePubSubTypes.h"
#include "levyswarm_msgs/msg/RunStatusPubSubTypes.h"
#include "levyswarm_msgs/msg/SensorsBatchPubSubTypes.h"
#include "levyswarm_msgs/msg/SensorsPubSubTypes.h"

namespace levyswarm::agent_node {

namespace dds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

namespace {

// A command given, kept for a resent frame of its step (sensors and commands travel best
// effort; a lost command is recovered that way).
struct Answer {
  uint64_t step = 0;
  geometry_msgs::msg::TwistStamped cmd;
  bool pending = false;  ///< held back until the beacon acknowledges the claim made with it
  int32_t target = -1;   ///< the claimed target, while pending
  Clock::time_point since;
};

struct Brain {
  int32_t id = -1;
  std::string frame_id;  ///< "robot_<id>", built once
  std::unique_ptr<agents::Brain> brain;
  bool dead = false;     ///< the brain failed: every frame from then on is refused
  // One command writer per step in flight, the answer to step k on writer k's slot: a
  // best-effort reader drops a sample older than one it has from the same writer, so answers
  // to consecutive steps on one writer are lost where the link reorders them.
  std::vector<bus::Publisher<geometry_msgs::msg::TwistStampedPubSubType>> cmd;
  int group = -1;  ///< with robots_per_topic > 1: its group's index in the node (commands go there)
  bus::Publisher<levyswarm_msgs::msg::RobotStatePubSubType> state_writer;  ///< rt/robot_<id>/state, for viewers
  int published_mode = -1;                  ///< the mode last written there; -1: none yet
  bool answered_any = false;
  uint64_t last_step = 0;
  // The last answers, oldest first: one, or d + 1 with an actuation delay of d (the world
  // has that many steps in flight).
  std::deque<Answer> answers;
  // Lockstep frames past the next one to answer, held until it comes (a lost frame is sent
  // again): a brain answers its frames in step order, or its stream would depend on the network.
  std::map<uint64_t, levyswarm_msgs::msg::Sensors> ahead;
  // The body's participant: a new one (a restarted bridge) counts its steps from 0 again.
  eprosima::fastrtps::rtps::GuidPrefix_t body;
};

// Robots whose frames and commands share topics (lockstep.robots_per_topic > 1). Commands given
// while a sample is handled go out together, one sample per step in flight.
struct Group {
  bus::RobotGroup range;
  std::vector<Brain*> brains;  // by id - range.first (a group is hosted whole)
  std::vector<bus::Publisher<levyswarm_msgs::msg::CommandBatchPubSubType>> cmd;  // one per step in flight
  std::vector<levyswarm_msgs::msg::CommandBatch> out;                            // not yet written, per slot
};

// The robots' brains. Each reader's own listener (bus::Participant::subscribe) takes its
// samples, under mutex_; nothing else takes them (see bus::OnData).
class Node {
 public:
  /// period, lag: physics steps between lockstep frames and from a frame to the step its
  /// answer acts at (d control steps); dt_ns: the physics step, which stamps lockstep frames.
  Node(uint64_t run_hash, uint64_t period, uint64_t lag, int64_t dt_ns)
      : others_(run_hash), period_(std::max<uint64_t>(period, 1)), lag_(lag), dt_ns_(dt_ns) {}
  bus::OtherRuns& others() { return others_; }

  // Before the brain's reader exists: its listener may run as soon as it does.
  Group& add_group(std::unique_ptr<Group> g) {
    std::lock_guard lock(mutex_);
    for (int32_t id = g->range.first; id <= g->range.last; ++id) g->brains.push_back(by_id_.at(id));
    groups_.push_back(std::move(g));
    return *groups_.back();
  }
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
    while (r->take_next_sample(&sensors_msg_, &info) == ReturnCode_t::RETCODE_OK)
      if (ours(info)) take_checked(b, sensors_msg_, info);
  }

  // A group's sample: each frame as if on its robot's own topic, the answers in one sample.
  void on_group_sensors(Group& g, dds::DataReader* r) {
    std::lock_guard lock(mutex_);
    dds::SampleInfo info;
    while (r->take_next_sample(&batch_msg_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!ours(info)) continue;
      if (!bus::check_group_ids(batch_msg_.robot_ids(), batch_msg_.frames().size(), g.range)) {
        ++stats_.rejected_groups;
        continue;
      }
      for (std::size_t j = 0; j < batch_msg_.frames().size(); ++j)
        take_checked(*g.brains[static_cast<std::size_t>(batch_msg_.robot_ids()[j] - g.range.first)],
                     batch_msg_.frames()[j], info);
    }
    flush();
  }

  void on_acks(dds::DataReader* r) {
    std::lock_guard lock(mutex_);
    stats_.other_run += session_->take<levyswarm_msgs::msg::ClaimAckPubSubType>(
        r, [this](const levyswarm_msgs::msg::ClaimAck& a) {
          auto it = by_id_.find(a.robot_id());
          if (it == by_id_.end()) return;
          Brain& b = *it->second;
          for (Answer& ans : b.answers)
            if (ans.pending && ans.step == a.step() && ans.target == a.target_id()) {
              write(b, ans);
              ans.pending = false;
            }
        });
    flush();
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
    for (auto& b : brains_)
      for (Answer& a : b->answers)
        if (a.pending && now - a.since > std::chrono::duration<double>(timeout_s)) {
          ++stats_.ack_timeouts;
          write(*b, a);
          a.pending = false;
        }
    flush();
  }

  // Waits for the run's end, a new held command, or the next held command's timeout, at most
  // idle (a signal cannot wake a condition variable: that bounds how late a stop is seen).
  // Returns whether the run has ended. An agent used to wake every 50 ms: 200 agents waiting
  // for discovery then took 4000 wake-ups a second of a 2-core host.
  bool wait_done(const std::atomic<bool>& stop, double timeout_s, std::chrono::milliseconds idle) {
    std::unique_lock lock(mutex_);
    auto until = Clock::now() + idle;
    for (const auto& b : brains_)
      for (const Answer& a : b->answers)
        if (a.pending)
          until = std::min(until, a.since + std::chrono::duration_cast<Clock::duration>(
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
  // The lockstep's frames are stamped in simulated time (step x dt); a real-time body's
  // (hw_bridge) in wall time, and its lost frames are never sent again.
  bool lockstep_frame(const levyswarm_msgs::msg::Sensors& m) const {
    return bus::stamp_ns(m.header().stamp()) == static_cast<int64_t>(m.step()) * dt_ns_;
  }

  // A sample with data from this run's world. Another run's world on this domain is counted
  // and ignored: its frames would advance a brain's stream.
  bool ours(const dds::SampleInfo& info) {
    if (!info.valid_data) return false;
    if (!others_.from_other_run(info)) return true;
    ++stats_.other_run;
    return false;
  }

  void take_checked(Brain& b, const levyswarm_msgs::msg::Sensors& m, const dds::SampleInfo& info) {
    // A malformed frame never reaches the controller: unanswered, the body is held still.
    if (!bus::check_sensors(m)) {
      ++stats_.rejected_frames;
      return;
    }
    // The body is its participant: the world writes a robot's frames on several writers.
    const auto body = info.sample_identity.writer_guid().guidPrefix;
    if (body != b.body) {
      b.body = body;
      b.answered_any = false;
      b.ahead.clear();
      b.answers.clear();
    }
    take_frame(b, m);
  }

  // Answers frames in step order. A lockstep frame ahead of the next one to answer waits for
  // it, at most lag_ steps ahead (the world opens no step beyond that before it has this
  // robot's answer); one further ahead says the world gave up on the missing frame (it held
  // the robot): the brain moves on through the frames it holds.
  void take_frame(Brain& b, const levyswarm_msgs::msg::Sensors& m) {
    if (b.answered_any && m.step() <= b.last_step) {
      // A frame answers once: computing it again would advance the controller and its stream.
      // A frame again means our command was lost (or is held for an ack): repeat it.
      ++stats_.duplicate_frames;
      for (const Answer& a : b.answers)
        if (a.step == m.step() && !a.pending) write(b, a);
      return;
    }
    // A lockstep run starts at step 0: a later frame first (reordered by the link) waits for it.
    const uint64_t next = b.answered_any ? b.last_step + period_ : 0;
    if (lag_ == 0 || !lockstep_frame(m) || m.step() == next) {
      answer(b, m);
    } else if (m.step() <= next + lag_) {
      if (!b.ahead.emplace(m.step(), m).second) ++stats_.duplicate_frames;
      return;
    } else {
      ++stats_.skipped_gaps;
      while (!b.ahead.empty() && b.ahead.begin()->first < m.step()) {
        answer(b, b.ahead.begin()->second);
        b.ahead.erase(b.ahead.begin());
      }
      answer(b, m);
    }
    while (!b.ahead.empty() && b.ahead.begin()->first <= b.last_step + period_) {
      if (b.ahead.begin()->first > b.last_step) answer(b, b.ahead.begin()->second);
      b.ahead.erase(b.ahead.begin());
    }
  }

  void answer(Brain& b, const levyswarm_msgs::msg::Sensors& m) {
    b.answered_any = true;
    b.last_step = m.step();
    // A newer frame supersedes a command still held for a claim's ack when the body runs in
    // real time (hw_bridge): it must get fresh commands. The lockstep waits for every answer.
    if (!lockstep_frame(m))
      for (Answer& a : b.answers)
        if (a.pending) {
          ++stats_.superseded;
          a.pending = false;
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
    // Kept for resends: as many as the world has steps in flight.
    while (b.answers.size() > lag_ / period_) {
      if (b.answers.front().pending) ++stats_.superseded;  // the world gave up on it
      b.answers.pop_front();
    }
    Answer& a = b.answers.emplace_back();
    a.step = m.step();
    codec::to_msg(c, m.header().stamp(), b.frame_id, a.cmd);
    if (c.claim_target) {
      levyswarm_msgs::msg::Claim claim;
      claim.header().stamp(m.header().stamp());
      claim.robot_id(b.id);
      claim.target_id(*c.claim_target);
      claim.step(m.step());
      ++stats_.claims;
      a.pending = true;
      a.target = *c.claim_target;
      a.since = Clock::now();
      rearm_ = true;  // the waiting loop must now also watch this command's timeout
      cv_.notify_all();
      claims_.write(claim);
      publish_mode(b, m);
      return;
    }
    write(b, a);
    publish_mode(b, m);
  }

  void write(Brain& b, const Answer& a) {
    if (b.group < 0) {
      b.cmd[static_cast<std::size_t>((a.step / period_) % b.cmd.size())].write(a.cmd);
      return;
    }
    Group& g = *groups_[static_cast<std::size_t>(b.group)];
    auto& out = g.out[static_cast<std::size_t>((a.step / period_) % g.out.size())];
    out.robot_ids().push_back(b.id);
    out.commands().push_back(a.cmd);
  }

  // Writes the groups' commands given since the last flush (nothing without groups).
  void flush() {
    for (auto& g : groups_)
      for (std::size_t w = 0; w < g->out.size(); ++w) {
        auto& out = g->out[w];
        if (out.robot_ids().empty()) continue;
        g->cmd[w].write(out);
        out.robot_ids().clear();
        out.commands().clear();
      }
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
  const uint64_t period_;
  const uint64_t lag_;
  const int64_t dt_ns_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<std::unique_ptr<Brain>> brains_;
  std::vector<std::unique_ptr<Group>> groups_;
  std::unordered_map<int32_t, Brain*> by_id_;
  bus::Session* session_ = nullptr;
  bus::Publisher<levyswarm_msgs::msg::ClaimPubSubType> claims_;
  bool done_ = false;
  bool rearm_ = false;  // a command was held: the waiting loop recomputes its deadline
  std::string error_;
  AgentStats stats_;
  levyswarm_msgs::msg::Sensors sensors_msg_;
  levyswarm_msgs::msg::SensorsBatch batch_msg_;
  agents::SensorFrame frame_;  // the decoded sample, under mutex_ (keeps its capacity)
  levyswarm_msgs::msg::RobotState state_msg_;
};

}  // namespace

std::vector<bus::RobotGroup> hosted_groups(const AgentNodeOptions& o) {
  if (o.robots_per_topic <= 1) return {};
  std::vector<int32_t> ids = o.robot_ids;
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::vector<bus::RobotGroup> hosted;
  std::size_t j = 0;
  for (const bus::RobotGroup& g : bus::robot_groups(o.robots, o.robots_per_topic)) {
    const std::size_t start = j;
    while (j < ids.size() && ids[j] <= g.last) ++j;
    if (j == start) continue;
    if (j - start != static_cast<std::size_t>(g.last - g.first + 1))
      throw std::invalid_argument("robots " + std::to_string(g.first) + "-" + std::to_string(g.last) +
                                  " share their topics (lockstep.robots_per_topic = " +
                                  std::to_string(o.robots_per_topic) + "): one agent process must host all of them");
    hosted.push_back(g);
  }
  if (j != ids.size())
    throw std::invalid_argument("robot " + std::to_string(ids[j]) + " does not exist: the run has " +
                                std::to_string(o.robots) + " robots");
  return hosted;
}

AgentStats run_agents(const agents::BrainFactory& brains, uint64_t run_hash,
                      const AgentNodeOptions& o, const std::atomic<bool>& stop) {
  if (o.robot_ids.empty()) throw std::runtime_error("no robot ids to host");
  // The node outlives the session: DDS threads may call its listener until then. The world
  // tells this run's brains from another's by the run hash the session announces.
  const uint64_t period = static_cast<uint64_t>(std::max(o.control_period_steps, 1));
  Node node(run_hash, period, period * static_cast<uint64_t>(std::max(o.actuation_delay_steps, 0)), o.dt_ns);
  bus::Session session(o.bus, bus::identity_of(bus::Role::kAgent, o.robot_ids.front(), o.robot_ids.back()),
                       run_hash, node.others());
  node.attach(session);
  std::vector<dds::DataReader*> readers;
  readers.push_back(session.subscribe<levyswarm_msgs::msg::ClaimAckPubSubType>(
      bus::kClaimAcksTopic, "events", [&node](dds::DataReader* r) { node.on_acks(r); }));
  readers.push_back(session.subscribe<levyswarm_msgs::msg::RunStatusPubSubType>(
      bus::kStatusTopic, "state", [&node](dds::DataReader* r) { node.on_status(r); }));
  const int window = std::max(o.actuation_delay_steps, 0) + 1;
  const std::vector<bus::RobotGroup> groups = hosted_groups(o);
  for (int32_t id : o.robot_ids) {
    auto b = std::make_unique<Brain>();
    b->id = id;
    b->frame_id = "robot_" + std::to_string(id);
    b->brain = brains(id, o.seed);
    for (std::size_t g = 0; g < groups.size(); ++g)
      if (groups[g].first <= id && id <= groups[g].last) b->group = static_cast<int>(g);
    for (int w = 0; w < window && groups.empty(); ++w)
      b->cmd.push_back(session.publish<geometry_msgs::msg::TwistStampedPubSubType>(bus::cmd_motion_topic(id), "lockstep"));
    b->state_writer = session.publish<levyswarm_msgs::msg::RobotStatePubSubType>(bus::robot_state_topic(id), "state");
    Brain& brain = node.add(std::move(b));
    if (groups.empty())
      readers.push_back(session.subscribe<levyswarm_msgs::msg::SensorsPubSubType>(
          bus::sensors_topic(id), "lockstep",
          [&node, &brain](dds::DataReader* r) { node.on_sensors(brain, r); }));
  }
  // A group's reader last: its listener may answer for any of the group's brains.
  for (const bus::RobotGroup& range : groups) {
    auto g = std::make_unique<Group>();
    g->range = range;
    g->out.resize(static_cast<std::size_t>(window));
    for (int w = 0; w < window; ++w)
      g->cmd.push_back(session.publish<levyswarm_msgs::msg::CommandBatchPubSubType>(bus::group_cmd_motion_topic(range), "lockstep"));
    Group& group = node.add_group(std::move(g));
    readers.push_back(session.subscribe<levyswarm_msgs::msg::SensorsBatchPubSubType>(
        bus::group_sensors_topic(range), "lockstep",
        [&node, &group](dds::DataReader* r) { node.on_group_sensors(group, r); }));
  }
  while (!node.wait_done(stop, o.claim_ack_timeout_s, std::chrono::milliseconds(200))) {
    if (stop) break;
    node.flush_overdue(o.claim_ack_timeout_s);
  }
  for (auto* r : readers) r->set_listener(nullptr);
  return node.stats();
}

}  // namespace levyswarm::agent_node
