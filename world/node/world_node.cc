#include "world_node.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "geometry_msgs/msg/TwistStampedPubSubTypes.h"
#include "levyswarm/bus/run_status.h"
#include "levyswarm/bus/sample_check.h"
#include "levyswarm/bus/sim_time.h"
#include "levyswarm/bus/topics.h"
#include "levyswarm/sim/lockstep.h"
#include "lockstep_inbox.h"
#include "peer_notice.h"
#include "levyswarm_msgs/msg/ArenaPubSubTypes.h"
#include "levyswarm_msgs/msg/BeaconStatesPubSubTypes.h"
#include "levyswarm_msgs/msg/GroundTruthPubSubTypes.h"
#include "levyswarm_msgs/msg/RunStatusPubSubTypes.h"
#include "levyswarm_msgs/msg/SensorsPubSubTypes.h"
#include "rosgraph_msgs/msg/ClockPubSubTypes.h"

namespace levyswarm::world_node {

namespace dds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

namespace {

std::chrono::nanoseconds seconds(double s) {
  return std::chrono::nanoseconds(static_cast<int64_t>(s * 1e9));
}

// Names of the participants this one has discovered, so that a failed discovery barrier can
// tell "the robot's process was never seen" from "seen, but its topics did not match", and the
// run each announced (bus::run_user_data), so that another run's brain is told apart.
class SeenParticipants : public bus::OtherRuns {
 public:
  using bus::OtherRuns::OtherRuns;

  void on_participant_discovery(dds::DomainParticipant* p,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    std::lock_guard lock(mutex_);
    const std::string name = info.info.m_participantName.to_string();
    const auto& data = info.info.m_userData;
    const auto hash = bus::run_hash_of(std::vector<uint8_t>(data.begin(), data.end()));
    if (info.status == Status::DISCOVERED_PARTICIPANT) {
      ++seen_[name];
      if (hash && *hash != run_hash()) other_run_names_.insert(name);
    } else if (info.status == Status::REMOVED_PARTICIPANT || info.status == Status::DROPPED_PARTICIPANT) {
      --seen_[name];
    }
    bus::OtherRuns::on_participant_discovery(p, std::move(info));
  }
  // Whether a participant named agent_<robot>, or agent_<first>-<last> with robot in that
  // range, is known now; with other_run, whether one announcing another run was ever seen.
  bool has_agent_of(int robot, bool other_run = false) {
    std::lock_guard lock(mutex_);
    for (const auto& [name, count] : seen_) {
      int first = -1, last = -1;
      if (other_run ? other_run_names_.count(name) == 0 : count <= 0) continue;
      const int fields = std::sscanf(name.c_str(), "agent_%d-%d", &first, &last);
      if (fields == 1 && first == robot) return true;
      if (fields == 2 && first <= robot && robot <= last) return true;
    }
    return false;
  }
  // Agent processes of this run known now (participants named agent_...), each of which
  // writes claims and reads their acks.
  int agent_processes() {
    std::lock_guard lock(mutex_);
    int n = 0;
    for (const auto& [name, count] : seen_)
      if (count > 0 && name.rfind("agent_", 0) == 0 && other_run_names_.count(name) == 0) ++n;
    return n;
  }
 private:
  std::mutex mutex_;
  std::map<std::string, int> seen_;
  std::set<std::string> other_run_names_;
};

// Hands what the bus's threads receive to the lockstep inbox: a robot's endpoints by pointer.
class InboxListener : public dds::DataReaderListener, public dds::DataWriterListener {
 public:
  using Notice = std::function<void(const std::string&)>;
  InboxListener(LockstepInbox& inbox, SeenParticipants& seen, int64_t dt_ns, Notice notice)
      : inbox_(inbox), seen_(seen), dt_ns_(dt_ns), notice_(std::move(notice)) {}

  void index_reader(dds::DataReader* r, int robot) { reader_robot_[r] = robot; }
  void index_writer(dds::DataWriter* w, int robot) { writer_robot_[w] = robot; }

  // A robot's endpoints matched with a participant of another run (an agent started with other
  // flags: its user data announces another run hash) do not count, or the discovery barrier
  // could pass on an agent that is about to refuse the run (seen under load: exit 4, not 3).
  void on_subscription_matched(dds::DataReader* r,
                               const dds::SubscriptionMatchedStatus& s) override {
    if (auto it = reader_robot_.find(r); it != reader_robot_.end())
      inbox_.set_cmd_matched(it->second, own_run(foreign_writers_, it->second, s.last_publication_handle,
                                                 s.current_count_change, s.current_count));
  }
  void on_publication_matched(dds::DataWriter* w, const dds::PublicationMatchedStatus& s) override {
    if (auto it = writer_robot_.find(w); it != writer_robot_.end())
      inbox_.set_sensors_matched(it->second, own_run(foreign_readers_, it->second, s.last_subscription_handle,
                                                     s.current_count_change, s.current_count));
  }
  // A match count less the matches of robot's endpoint with another run's (counted in foreign).
  int own_run(std::map<int, int>& foreign, int robot, const dds::InstanceHandle_t& remote, int change,
              int count) {
    std::lock_guard lock(foreign_mutex_);
    int& f = foreign[robot];
    if (change != 0 && seen_.of_other_run(eprosima::fastrtps::rtps::iHandle2GUID(remote).guidPrefix))
      f = std::max(0, f + change);
    return std::max(0, count - f);
  }
  // A reader that can never match a robot's sensors (a ROS 2 tool asking for reliable, say):
  // named once per robot and policy, with what it asked for.
  void on_offered_incompatible_qos(dds::DataWriter* w, const dds::OfferedIncompatibleQosStatus& s) override {
    auto it = writer_robot_.find(w);
    if (it == writer_robot_.end() || !notice_ || s.total_count == 0) return;
    {
      std::lock_guard lock(noticed_mutex_);
      if (!noticed_.insert({it->second, s.last_policy_id}).second) return;
    }
    const dds::DataWriterQos& q = w->get_qos();
    notice_(incompatible_reader_notice(it->second, w->get_topic()->get_name(), s.last_policy_id,
                                       q.reliability().kind == dds::RELIABLE_RELIABILITY_QOS,
                                       q.durability().kind != dds::VOLATILE_DURABILITY_QOS));
  }

  void on_data_available(dds::DataReader* r) override {
    auto it = reader_robot_.find(r);
    if (it == reader_robot_.end()) return;
    geometry_msgs::msg::TwistStamped msg;
    dds::SampleInfo info;
    while (r->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      // Never acted on: a brain of another run (its participant announced another run hash).
      if (seen_.from_other_run(info)) {
        inbox_.offer_other_run();
        continue;
      }
      uint64_t k = 0;
      const bus::CommandVerdict verdict = bus::check_command(msg, dt_ns_, k);
      const auto& tw = msg.twist();
      world::BodyCommand c;
      c.linear_mps = tw.linear().x();
      c.angular_radps = tw.angular().z();
      c.vertical_mps = tw.linear().z();
      inbox_.offer(it->second, verdict, k, c);
    }
  }

  void take_beacons(dds::DataReader* r) {
    levyswarm_msgs::msg::BeaconStates msg;
    dds::SampleInfo info;
    while (r->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      // Another run's beacon never judges this run's claims.
      if (seen_.from_other_run(info)) {
        inbox_.offer_other_run_beacons();
        continue;
      }
      inbox_.offer_beacons(msg);
    }
  }

  // Takes the robot's current match counts from its endpoints (matches made before the
  // listener was set were never called back).
  void sync_matches(dds::DataWriter* sensors, dds::DataReader* cmd, int robot) {
    dds::PublicationMatchedStatus p;
    dds::SubscriptionMatchedStatus s;
    sensors->get_publication_matched_status(p);
    cmd->get_subscription_matched_status(s);
    inbox_.set_matches(robot, own_run(foreign_readers_, robot, p.last_subscription_handle, 0, p.current_count),
                       own_run(foreign_writers_, robot, s.last_publication_handle, 0, s.current_count));
    dds::OfferedIncompatibleQosStatus q;
    sensors->get_offered_incompatible_qos_status(q);
    on_offered_incompatible_qos(sensors, q);
  }

 private:
  LockstepInbox& inbox_;
  SeenParticipants& seen_;
  const int64_t dt_ns_;
  const Notice notice_;
  std::mutex noticed_mutex_;
  std::set<std::pair<int, uint32_t>> noticed_;  // (robot, QoS policy id) already named
  std::mutex foreign_mutex_;
  std::map<int, int> foreign_writers_;  // by robot: its cmd reader's matches with another run
  std::map<int, int> foreign_readers_;  // by robot: its sensors writer's matches with another run
  std::unordered_map<dds::DataReader*, int> reader_robot_;
  std::unordered_map<dds::DataWriter*, int> writer_robot_;
};

void fill_sensors(const world::SensorReadings& r, uint64_t k, double dt_s, double control_dt_s,
                  double ir_max_range_m, const std::string& frame_id, levyswarm_msgs::msg::Sensors& m) {
  m.header().stamp(bus::step_stamp(k, dt_s));
  m.header().frame_id(frame_id);
  m.step(k);
  m.dt(control_dt_s);
  m.ir_ranges(r.ir_ranges_m);
  m.ir_max_range(ir_max_range_m);
  auto& ns = m.neighbours();
  ns.resize(r.neighbours.size());
  for (std::size_t i = 0; i < r.neighbours.size(); ++i) {
    ns[i].id(r.neighbours[i].id);
    ns[i].range(r.neighbours[i].range_m);
    ns[i].bearing(r.neighbours[i].bearing_rad);
    ns[i].elevation(r.neighbours[i].elevation_rad);
  }
  auto& bs = m.beacons();
  bs.resize(r.beacons.size());
  for (std::size_t i = 0; i < r.beacons.size(); ++i) {
    bs[i].target_id(r.beacons[i].target_id);
    bs[i].range(r.beacons[i].range_m);
    bs[i].bearing(r.beacons[i].bearing_rad);
    bs[i].elevation(r.beacons[i].elevation_rad);
    bs[i].repelling(r.beacons[i].repelling);
  }
  m.clearance_below(r.clearance_below_m);
  m.clearance_above(r.clearance_above_m);
}

// The beacon set as the beacon service reports it; ids and positions are the scenario's.
world::BeaconSet beacons_from(const world::Scenario& sc, const levyswarm_msgs::msg::BeaconStates& m,
                              uint64_t& accepted, uint64_t& rejected) {
  world::BeaconSet base = world::make_beacons(sc);
  std::vector<world::Target> targets = base.targets();
  for (const auto& s : m.targets()) {
    if (s.id() < 0 || s.id() >= static_cast<int32_t>(targets.size())) continue;
    auto& t = targets[s.id()];
    t.found = s.found();
    t.found_by = s.found_by();
    t.found_at_s = s.found_at();
    t.found_at_step = s.found_at_step();
  }
  accepted = m.claims_accepted();
  rejected = m.claims_rejected();
  return world::BeaconSet(targets);
}

levyswarm_msgs::msg::Obstacle obstacle_msg(const world::Obstacle& o) {
  levyswarm_msgs::msg::Obstacle m;
  m.shape(o.kind == world::ShapeKind::kBox ? 0 : 1);
  m.x(o.x_m);
  m.y(o.y_m);
  m.yaw(o.yaw_rad);
  m.half_x(o.half_x_m);
  m.half_y(o.half_y_m);
  m.radius(o.radius_m);
  m.height(o.height_m);
  return m;
}

// The fixed scene, for viewers and recorders (nothing in the lockstep reads it).
levyswarm_msgs::msg::Arena arena_msg(const world::Scenario& sc) {
  levyswarm_msgs::msg::Arena m;
  m.header().stamp(bus::step_stamp(0, sc.config.dt_s));
  m.header().frame_id("world");
  m.seed(sc.seed);
  m.width(sc.config.arena.width_m);
  m.height(sc.config.arena.height_m);
  m.robot_radius(sc.config.robot.radius_m);
  m.sensing_range(sc.config.targets.sensing_range_m);
  m.dt(sc.config.dt_s);
  m.max_time(sc.config.max_time_s);
  for (const auto& w : sc.walls) m.walls().push_back(obstacle_msg(w));
  for (const auto& o : sc.obstacles) m.obstacles().push_back(obstacle_msg(o));
  m.depth(sc.config.underwater.enabled ? sc.config.underwater.depth_m : 0.0);
  return m;
}

}  // namespace

sim::RunResult run_world(const sim::Trial& trial, uint64_t run_hash, const WorldNodeOptions& o,
                         const std::atomic<bool>& stop) {
  const auto node_start = Clock::now();
  const world::Scenario& sc = trial.scenario;
  const auto& cfg = sc.config;
  const int n = static_cast<int>(sc.robot_starts.size());
  const int period = trial.control_period_steps;
  const int64_t dt_ns = std::llround(cfg.dt_s * 1e9);
  if (dt_ns <= 0 || std::abs(static_cast<double>(dt_ns) - cfg.dt_s * 1e9) > 1e-3)
    throw std::runtime_error("dt_s must be a whole number of nanoseconds on the bus");

  bus::BusOptions bo = o.bus;
  bo.name = "world";
  bo.participant_id = bus::kWorldParticipantId;
  // The inbox outlives the participant: DDS threads may call its listener until the
  // participant's entities are deleted.
  std::vector<bool> simulated(static_cast<std::size_t>(n), o.simulated_ids.empty());
  for (int32_t id : o.simulated_ids) {
    if (id < 0 || id >= n)
      throw std::runtime_error("cannot simulate robot " + std::to_string(id) + ": the run has " +
                               std::to_string(n) + " robots");
    simulated[static_cast<std::size_t>(id)] = true;
  }
  LockstepInbox inbox(simulated, period);
  SeenParticipants seen(run_hash);  // outlives the participant, whose threads call it
  InboxListener listener(inbox, seen, dt_ns, o.on_notice);
  bo.discovery_listener = &seen;
  bo.run_hash = run_hash;
  bus::Participant participant(bo);
  std::vector<dds::DataWriter*> sensors(n);
  std::vector<dds::DataReader*> commands(n);
  std::vector<std::string> frame_ids(n);
  for (int i = 0; i < n; ++i) {
    frame_ids[i] = "robot_" + std::to_string(i);
    if (!simulated[static_cast<std::size_t>(i)]) continue;  // its body is a bridge's
    // No listener yet: a robot matched while the inbox's maps are still filling would be
    // looked up in a map being written to, not found, and its match never counted (one robot
    // in three runs was then "missing" for good when the agents started with the world).
    sensors[i] = participant.writer<levyswarm_msgs::msg::SensorsPubSubType>(bus::sensors_topic(i),
                                                                           "lockstep");
    listener.index_writer(sensors[i], i);
    commands[i] = participant.reader<geometry_msgs::msg::TwistStampedPubSubType>(
        bus::cmd_motion_topic(i), "lockstep");
    listener.index_reader(commands[i], i);
  }
  for (int i = 0; i < n; ++i) {
    if (!simulated[static_cast<std::size_t>(i)]) continue;
    sensors[i]->set_listener(&listener);
    commands[i]->set_listener(&listener);
    listener.sync_matches(sensors[i], commands[i], i);  // what matched before the listener
  }
  // Heard from the reader's first moment: the beacon's first state may be waiting for it.
  participant.subscribe<levyswarm_msgs::msg::BeaconStatesPubSubType>(
      bus::kBeaconsTopic, "state", [&listener](dds::DataReader* r) { listener.take_beacons(r); });
  dds::DataWriter* clock = participant.writer<rosgraph_msgs::msg::ClockPubSubType>(bus::kClockTopic, "state");
  dds::DataWriter* truth = participant.writer<levyswarm_msgs::msg::GroundTruthPubSubType>(
      bus::kGroundTruthTopic, "events");
  dds::DataWriter* status = participant.writer<levyswarm_msgs::msg::RunStatusPubSubType>(
      bus::kStatusTopic, "state");

  auto publish_status = [&](bus::RunPhase phase, uint64_t step) {
    levyswarm_msgs::msg::RunStatus s;
    s.seed(sc.seed);
    s.config_hash(run_hash);
    s.robots(static_cast<uint32_t>(n));
    s.phase(static_cast<uint8_t>(phase));
    s.step(step);
    status->write(&s);
  };
  publish_status(bus::RunPhase::kWaiting, 0);
  dds::DataWriter* arena = participant.writer<levyswarm_msgs::msg::ArenaPubSubType>(
      bus::kArenaTopic, "state");
  {
    levyswarm_msgs::msg::Arena a = arena_msg(sc);
    arena->write(&a);
  }

  // Discovery barrier: every robot's two topics matched, and the beacon heard from.
  const auto barrier_start = Clock::now();
  if (!inbox.wait_discovery(std::chrono::duration_cast<Clock::duration>(seconds(o.discovery_timeout_s)),
                            stop, [&seen] { return seen.agent_processes(); })) {
    publish_status(bus::RunPhase::kFailed, 0);
    if (stop) throw std::runtime_error("stopped while waiting for discovery");
    std::string missing;
    const auto ids = inbox.missing_robots();
    for (std::size_t i = 0; i < ids.size() && i < 40; ++i)
      missing += (missing.empty() ? "" : ", ") + std::to_string(ids[i]);
    if (ids.size() > 40) missing += ", ... (" + std::to_string(ids.size()) + " in all)";
    // Why, for the first few: never seen, or seen with a topic unmatched (a discovery bug,
    // or a permissions file that does not grant the topic).
    std::string why;
    for (std::size_t i = 0; i < ids.size() && i < 3; ++i) {
      const int m = inbox.matched_topics(ids[i]);
      why += (why.empty() ? " (" : "; ") + std::string("robot ") + std::to_string(ids[i]) + ": ";
      if (!seen.has_agent_of(ids[i]) && seen.has_agent_of(ids[i], true))
        why += "an agent answered with another configuration (its run hash differs: started with "
               "other flags or another --seed?)";
      else if (!seen.has_agent_of(ids[i])) why += "no agent process seen";
      else why += std::string("agent seen, ") + (m & 1 ? "" : "its cmd_motion writer") +
                  (m == 0 ? " and " : "") + (m & 2 ? "" : "its sensors reader") + " unmatched";
    }
    if (!why.empty()) missing += why + ")";
    const auto waited = std::chrono::duration<double>(Clock::now() - barrier_start).count();
    std::string what = "after " + std::to_string(static_cast<int>(waited)) + " s of discovery (the last " +
                       std::to_string(static_cast<int>(o.discovery_timeout_s)) +
                       " s without a new match) on domain " + std::to_string(bo.domain) + ", missing: ";
    if (!ids.empty()) what += "robots " + missing;
    if (!inbox.has_beacons()) what += std::string(ids.empty() ? "" : "; ") + "the beacon service";
    const int agents = seen.agent_processes();
    if (const auto [writers, readers] = inbox.beacon_pairs_missing(agents); writers > 0 || readers > 0)
      what += std::string(ids.empty() ? "" : "; ") + "the beacon service matched with " +
              std::to_string(agents - writers) + " of " + std::to_string(agents) +
              " agent processes' claim writers and " + std::to_string(agents - readers) + " of " +
              std::to_string(agents) + " claim-ack readers";
    throw DiscoveryFailed(what);
  }
  // The run's own recorder or view: it subscribes to the arena after the ground truth.
  for (const auto deadline = Clock::now() + seconds(o.discovery_timeout_s);;) {
    dds::PublicationMatchedStatus matched;
    arena->get_publication_matched_status(matched);
    if (matched.current_count >= o.observers) break;
    if (stop || Clock::now() >= deadline) {
      publish_status(bus::RunPhase::kFailed, 0);
      throw std::runtime_error(stop ? "stopped while waiting for the recorder or view"
                                    : "the run's recorder or view did not join within the discovery timeout");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  publish_status(bus::RunPhase::kRunning, 0);
  StepTiming timing;
  timing.discovery_s = std::chrono::duration<double>(Clock::now() - node_start).count();
  std::vector<double> cycle_ms;  // wall time of each control cycle, per physics step
  Clock::time_point cycle_start;

  sim::Lockstep core(trial);
  uint64_t claims_accepted = 0, claims_rejected = 0;
  // One message per robot, kept for the step: a silent robot gets the very same frame again.
  // Their sequences keep their capacity from step to step.
  std::vector<levyswarm_msgs::msg::Sensors> sensors_msgs(n);
  levyswarm_msgs::msg::GroundTruth truth_msg;
  levyswarm_msgs::msg::BeaconStates beacon_msg;
  rosgraph_msgs::msg::Clock clock_msg;
  const double control_dt_s = core.control_dt_s();
  uint64_t held = 0;
  std::map<int, sim::HeldRobot> held_by_robot;
  uint64_t last_control = 0;
  bool any_control = false;

  // The brains answer on the bus: every simulated robot's frame out, its command back (or held
  // at the deadline); claims go to the beacon service, whose verdict arrives before the next step.
  const auto resend = [&](const std::vector<int>& silent) {
    for (int i : silent) sensors[i]->write(&sensors_msgs[i]);
  };
  const sim::Lockstep::Decide ask = [&](const std::vector<world::SensorReadings>& readings,
                                        std::vector<world::BodyCommand>& body_commands) {
    const world::WorldState& state = core.state();
    const uint64_t k = state.step;
    const auto now = Clock::now();
    if (k > 0) cycle_ms.push_back(std::chrono::duration<double, std::milli>(now - cycle_start).count() / period);
    cycle_start = now;
    inbox.expect(k);
    truth_msg.step(k);
    truth_msg.time(state.time_s);
    truth_msg.header().stamp(bus::step_stamp(k, cfg.dt_s));
    truth_msg.bodies().resize(n);
    for (int i = 0; i < n; ++i) {
      auto& b = truth_msg.bodies()[i];
      b.id(i);
      b.x(state.bodies[i].x_m);
      b.y(state.bodies[i].y_m);
      b.z(state.bodies[i].z_m);
      b.yaw(state.bodies[i].yaw_rad);
    }
    truth->write(&truth_msg);
    for (int i = 0; i < n; ++i) {
      if (!simulated[static_cast<std::size_t>(i)]) continue;
      fill_sensors(readings[i], k, cfg.dt_s, control_dt_s, cfg.ir.max_range_m, frame_ids[i],
                   sensors_msgs[i]);
      sensors[i]->write(&sensors_msgs[i]);
    }
    held += inbox.collect(Clock::now() + seconds(o.step_deadline_s), seconds(o.resend_after_s),
                          resend, body_commands, stop);
    for (const PeerChange& c : inbox.take_peer_changes())
      if (o.on_notice) o.on_notice(peer_change_notice(c, kSilentAfterMisses, o.step_deadline_s));
    for (int i = 0; i < n; ++i) {
      if (!body_commands[i].held) continue;
      auto [it, first] = held_by_robot.try_emplace(i);
      if (first) it->second.first_held_s = state.time_s;
      it->second.held_steps += static_cast<uint64_t>(period);
      it->second.last_held_s = state.time_s;
    }
    last_control = k;
    any_control = true;
  };

  const auto wall_start = Clock::now();
  for (;;) {
    if (stop) break;
    const uint64_t k = core.state().step;
    // The claims of the last control step are judged before anything else depends on them.
    if (any_control && k == last_control + 1) {
      if (!inbox.wait_closed(last_control, Clock::now() + seconds(o.beacon_timeout_s), beacon_msg,
                             stop)) {
        if (stop) break;
        publish_status(bus::RunPhase::kFailed, k);
        throw std::runtime_error("the beacon service did not judge the claims of step " +
                                 std::to_string(last_control) + " within " +
                                 std::to_string(o.beacon_timeout_s) + " s");
      }
      core.set_beacons(beacons_from(sc, beacon_msg, claims_accepted, claims_rejected));
    }
    if (core.finished()) break;
    core.step(ask);
    const world::WorldState& state = core.state();
    if (o.pace > 0) {
      const auto due = wall_start + seconds(state.time_s / o.pace);
      while (!stop && Clock::now() < due)
        std::this_thread::sleep_until(std::min(due, Clock::now() + std::chrono::milliseconds(50)));
    }
    if (state.step == 1) {
      timing.first_step_s = std::chrono::duration<double>(Clock::now() - node_start).count();
      timing.first_step_unix_s =
          std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    }
    clock_msg.clock(bus::step_stamp(state.step, cfg.dt_s));
    clock->write(&clock_msg);
    if (o.on_step) o.on_step(state);
    if (o.on_progress && state.step % 250 == 0) o.on_progress(core.progress());
  }
  const auto wall_end = Clock::now();
  publish_status(bus::RunPhase::kFinished, core.state().step);
  // Every brain and the beacon stop on this sample; on a lossy link it may need a resend, which
  // only a live writer makes, so the world waits (bounded) for them to acknowledge it.
  status->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(3, 0));
  if (o.on_timing) {
    timing.steps = core.state().step;
    timing.resends = inbox.resends();
    timing.loop_s = std::chrono::duration<double>(wall_end - wall_start).count();
    if (!cycle_ms.empty()) {
      std::sort(cycle_ms.begin(), cycle_ms.end());
      timing.step_ms_median = cycle_ms[cycle_ms.size() / 2];
      timing.step_ms_p99 = cycle_ms[std::min(cycle_ms.size() - 1, cycle_ms.size() * 99 / 100)];
    }
    o.on_timing(timing);
  }

  sim::RunResult r =
      core.result("distributed", std::chrono::duration<double>(wall_end - wall_start).count());
  r.claims_accepted = claims_accepted;
  r.claims_rejected = claims_rejected;
  r.held_commands = held;
  r.rejected_commands = inbox.rejected();
  RunLosses losses{held, {}, r.rejected_commands, inbox.foreign(), inbox.conflicting(), inbox.other_run(), inbox.other_run_beacons()};
  losses.late_claims = inbox.latest_beacons().claims_late();
  for (auto& [id, h] : held_by_robot) {
    h.id = id;
    r.held_robots.push_back(h);
    losses.held_ids.push_back(id);
  }
  r.incomplete_reason = incomplete_reason(losses);
  r.complete = r.incomplete_reason.empty();
  if (o.on_commands) {
    const auto by = inbox.rejected_by();
    o.on_commands({by[static_cast<std::size_t>(bus::CommandVerdict::kBadStamp)],
                   by[static_cast<std::size_t>(bus::CommandVerdict::kNonFinite)],
                   by[static_cast<std::size_t>(bus::CommandVerdict::kOutOfRange)], inbox.stale()});
  }
  return r;
}

}  // namespace levyswarm::world_node
