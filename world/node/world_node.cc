#include "world_node.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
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
#include "levyswarm/bus/session.h"
#include "levyswarm/bus/sim_time.h"
#include "levyswarm/bus/topics.h"
#include "levyswarm/codec/codec.h"
#include "levyswarm/sim/lockstep.h"
#include "lockstep_inbox.h"
#include "peer_notice.h"
#include "levyswarm_msgs/msg/ArenaPubSubTypes.h"
#include "levyswarm_msgs/msg/BeaconStatesPubSubTypes.h"
#include "levyswarm_msgs/msg/CommandBatchPubSubTypes.h"
#include "levyswarm_msgs/msg/GroundTruthPubSubTypes.h"
#include "levyswarm_msgs/msg/RunStatusPubSubTypes.h"
#include "levyswarm_msgs/msg/SensorsBatchPubSubTypes.h"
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
      if (other_run ? other_run_names_.count(name) == 0 : count <= 0) continue;
      if (const auto range = bus::agent_robots_of(name); range && range->first <= robot && robot <= range->second)
        return true;
    }
    return false;
  }
  // Agent processes of this run known now (participants named agent_...), each of which
  // writes claims and reads their acks.
  int agent_processes() {
    std::lock_guard lock(mutex_);
    int n = 0;
    for (const auto& [name, count] : seen_)
      if (count > 0 && bus::agent_robots_of(name) && other_run_names_.count(name) == 0) ++n;
    return n;
  }
 private:
  std::mutex mutex_;
  std::map<std::string, int> seen_;
  std::set<std::string> other_run_names_;
};

// Hands what the bus's threads receive to the lockstep inbox. A robot's endpoints are its
// unit's: one robot's own topics, or a group's (lockstep.robots_per_topic > 1), found by pointer.
class InboxListener : public dds::DataReaderListener, public dds::DataWriterListener {
 public:
  using Notice = std::function<void(const std::string&)>;
  InboxListener(LockstepInbox& inbox, SeenParticipants& seen, int64_t dt_ns, Notice notice,
                const std::vector<bus::RobotGroup>& units, bool batched)
      : inbox_(inbox), seen_(seen), dt_ns_(dt_ns), notice_(std::move(notice)), units_(units), batched_(batched) {}

  void index_reader(dds::DataReader* r, int unit) { reader_unit_[r] = unit; }
  // A unit's sensors writer for one step in flight (slot), of window.
  void index_writer(dds::DataWriter* w, int unit, int slot, int window) {
    writer_unit_[w] = {unit, slot};
    sensors_counts_[unit].assign(static_cast<std::size_t>(window), 0);
  }

  // A robot's endpoints matched with a participant of another run (an agent started with other
  // flags: its user data announces another run hash) do not count, or the discovery barrier
  // could pass on an agent that is about to refuse the run (seen under load: exit 4, not 3).
  void on_subscription_matched(dds::DataReader* r,
                               const dds::SubscriptionMatchedStatus& s) override {
    if (auto it = reader_unit_.find(r); it != reader_unit_.end()) {
      const int count = own_run(foreign_writers_, it->second, s.last_publication_handle, s.current_count_change,
                                s.current_count);
      for (int robot : robots_of(it->second)) inbox_.set_cmd_matched(robot, count);
    }
  }
  void on_publication_matched(dds::DataWriter* w, const dds::PublicationMatchedStatus& s) override {
    if (auto it = writer_unit_.find(w); it != writer_unit_.end()) {
      const int count = sensors_matched(w, own_run(foreign_readers_, sensor_key(w), s.last_subscription_handle,
                                                   s.current_count_change, s.current_count));
      for (int robot : robots_of(it->second.unit)) inbox_.set_sensors_matched(robot, count);
    }
  }
  // The readers a unit's frames reach: the fewest of any of its writers (one per step in flight).
  int sensors_matched(dds::DataWriter* w, int count) {
    std::lock_guard lock(foreign_mutex_);
    const SensorsWriter& of = writer_unit_.at(w);
    auto& counts = sensors_counts_[of.unit];
    counts[static_cast<std::size_t>(of.slot)] = count;
    return *std::min_element(counts.begin(), counts.end());
  }
  int sensor_key(dds::DataWriter* w) const {
    const SensorsWriter& of = writer_unit_.at(w);
    return of.unit * (config::kMaxActuationDelaySteps + 1) + of.slot;
  }
  // A match count less the matches of a unit's endpoint with another run's (counted in foreign).
  int own_run(std::map<int, int>& foreign, int key, const dds::InstanceHandle_t& remote, int change, int count) {
    std::lock_guard lock(foreign_mutex_);
    int& f = foreign[key];
    if (change != 0 && seen_.of_other_run(eprosima::fastrtps::rtps::iHandle2GUID(remote).guidPrefix))
      f = std::max(0, f + change);
    return std::max(0, count - f);
  }
  // A reader that can never match a robot's sensors (a ROS 2 tool asking for reliable, say):
  // named once per unit and policy, with what it asked for.
  void on_offered_incompatible_qos(dds::DataWriter* w, const dds::OfferedIncompatibleQosStatus& s) override {
    auto it = writer_unit_.find(w);
    if (it == writer_unit_.end() || !notice_ || s.total_count == 0) return;
    const int robot = units_[static_cast<std::size_t>(it->second.unit)].first;
    {
      std::lock_guard lock(noticed_mutex_);
      if (!noticed_.insert({robot, s.last_policy_id}).second) return;
    }
    const dds::DataWriterQos& q = w->get_qos();
    notice_(incompatible_reader_notice(robot, w->get_topic()->get_name(), s.last_policy_id,
                                       q.reliability().kind == dds::RELIABLE_RELIABILITY_QOS,
                                       q.durability().kind != dds::VOLATILE_DURABILITY_QOS));
  }

  void on_data_available(dds::DataReader* r) override {
    auto it = reader_unit_.find(r);
    if (it == reader_unit_.end()) return;
    if (batched_) return take_group(r, units_[static_cast<std::size_t>(it->second)]);
    geometry_msgs::msg::TwistStamped msg;
    dds::SampleInfo info;
    while (r->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) offer(units_[static_cast<std::size_t>(it->second)].first, msg, info);
  }

  // Samples of a group whose ids do not pair with its commands (none of them applied).
  uint64_t bad_groups() const { return bad_groups_; }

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

  // Takes the unit's current match counts from its endpoints (matches made before the
  // listener was set were never called back).
  void sync_matches(dds::DataWriter* sensors, dds::DataReader* cmd, int unit) {
    dds::PublicationMatchedStatus p;
    dds::SubscriptionMatchedStatus s;
    sensors->get_publication_matched_status(p);
    cmd->get_subscription_matched_status(s);
    const int sensors_count =
        sensors_matched(sensors, own_run(foreign_readers_, sensor_key(sensors), p.last_subscription_handle, 0,
                                         p.current_count));
    const int cmd_count = own_run(foreign_writers_, unit, s.last_publication_handle, 0, s.current_count);
    for (int robot : robots_of(unit)) inbox_.set_matches(robot, sensors_count, cmd_count);
    dds::OfferedIncompatibleQosStatus q;
    sensors->get_offered_incompatible_qos_status(q);
    on_offered_incompatible_qos(sensors, q);
  }

 private:
  std::vector<int> robots_of(int unit) const {
    const bus::RobotGroup& g = units_[static_cast<std::size_t>(unit)];
    std::vector<int> robots;
    for (int i = g.first; i <= g.last; ++i) robots.push_back(i);
    return robots;
  }

  void offer(int robot, const geometry_msgs::msg::TwistStamped& msg, const dds::SampleInfo& info) {
    // Never acted on: a brain of another run (its participant announced another run hash).
    if (seen_.from_other_run(info)) {
      inbox_.offer_other_run();
      return;
    }
    uint64_t k = 0;
    const bus::CommandVerdict verdict = bus::check_command(msg, dt_ns_, k);
    inbox_.offer(robot, verdict, k, codec::from_msg(msg));
  }

  // One sample answers for robots of the group: each command as if on its robot's own topic.
  void take_group(dds::DataReader* r, const bus::RobotGroup& g) {
    // Its own buffer: the transports' threads may call two groups' readers at once.
    levyswarm_msgs::msg::CommandBatch batch;
    dds::SampleInfo info;
    while (r->take_next_sample(&batch, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (!bus::check_group_ids(batch.robot_ids(), batch.commands().size(), g)) {
        ++bad_groups_;
        continue;
      }
      for (std::size_t j = 0; j < batch.commands().size(); ++j) offer(batch.robot_ids()[j], batch.commands()[j], info);
    }
  }

  LockstepInbox& inbox_;
  SeenParticipants& seen_;
  const int64_t dt_ns_;
  const Notice notice_;
  const std::vector<bus::RobotGroup>& units_;
  const bool batched_;
  std::mutex noticed_mutex_;
  std::set<std::pair<int, uint32_t>> noticed_;  // (robot, QoS policy id) already named
  std::mutex foreign_mutex_;
  std::map<int, int> foreign_writers_;  // by unit: its cmd reader's matches with another run
  std::map<int, int> foreign_readers_;  // by sensor_key: a sensors writer's matches with another run
  std::unordered_map<dds::DataReader*, int> reader_unit_;
  struct SensorsWriter {
    int unit = 0;
    int slot = 0;  // the step in flight it writes
  };
  std::unordered_map<dds::DataWriter*, SensorsWriter> writer_unit_;
  std::map<int, std::vector<int>> sensors_counts_;  // by unit, by slot: own-run readers matched
  std::atomic<uint64_t> bad_groups_{0};
};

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
    t.finds = s.finds();
  }
  accepted = m.claims_accepted();
  rejected = m.claims_rejected();
  return world::BeaconSet(targets, base.claim_distance(), base.regrow_steps());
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

namespace {

// One run of the world process, in the order it happens: the endpoints (construction), the
// discovery barrier (await_swarm), the step driver (drive) and the result (finish). Members are
// declared so that whatever the bus's threads call (inbox, seen, listener) outlives the
// participant.
class WorldRun {
 public:
  WorldRun(const sim::Trial& trial, uint64_t run_hash, const WorldNodeOptions& o, const std::atomic<bool>& stop);
  /// Returns once every simulated robot's two topics and the beacon are matched, and the
  /// observers have joined; throws DiscoveryFailed naming who is missing.
  void await_swarm();
  /// Steps until every target is found, the time limit, or a stop.
  void drive();
  /// The run's result, with the bus's losses; publishes "finished" first.
  sim::RunResult finish();

 private:
  void open_robot_endpoints();
  void publish_status(bus::RunPhase phase, uint64_t step);
  [[noreturn]] void fail_discovery(Clock::time_point barrier_start);
  // One control step on the bus: ground truth and frames out, commands back (or held).
  void ask(const std::vector<agents::SensorFrame>& frames, std::vector<agents::BodyCommand>& commands);
  // The beacon's verdict on the last control step's claims; false on a stop.
  bool take_verdict(uint64_t k);
  std::size_t slot_of(uint64_t k) const;
  // Step k's frames of robots to the brains again, on their units' writers of k's slot.
  void resend(uint64_t k, const std::vector<int>& robots);

  const sim::Trial& trial_;
  const world::Scenario& sc_;
  const WorldNodeOptions& o_;
  const std::atomic<bool>& stop_;
  const uint64_t run_hash_;
  const int n_;
  const int period_;
  const int window_;  // control steps in flight: the actuation delay + 1
  const Clock::time_point node_start_ = Clock::now();
  std::vector<bool> simulated_;
  const bool batched_;                 // lockstep.robots_per_topic > 1: a group's frames in one sample
  std::vector<bus::RobotGroup> units_;  // the simulated robots, by the topics they share
  std::vector<int> unit_of_;            // by robot: its unit, -1 if not simulated
  LockstepInbox inbox_;
  SeenParticipants seen_;
  InboxListener listener_;
  std::unique_ptr<bus::Session> session_;
  std::vector<std::vector<dds::DataWriter*>> sensors_;  // [slot][unit]: one writer per step in flight
  std::vector<dds::DataReader*> commands_;               // [unit]
  std::vector<std::string> frame_ids_;
  bus::Publisher<rosgraph_msgs::msg::ClockPubSubType> clock_;
  bus::Publisher<levyswarm_msgs::msg::GroundTruthPubSubType> truth_;
  bus::Publisher<levyswarm_msgs::msg::RunStatusPubSubType> status_;
  bus::Publisher<levyswarm_msgs::msg::ArenaPubSubType> arena_;

  sim::Lockstep core_;
  StepTiming timing_;
  std::vector<double> cycle_ms_;  // wall time of each control cycle, per physics step
  Clock::time_point cycle_start_;
  Clock::time_point wall_start_, wall_end_;
  uint64_t claims_accepted_ = 0, claims_rejected_ = 0;
  // One message per robot and step in flight, kept until the step's answers are in: a silent
  // robot gets the very same frame again. Their sequences keep their capacity.
  std::vector<std::vector<levyswarm_msgs::msg::Sensors>> sensors_msgs_;  // [slot][robot], one robot per unit
  std::vector<std::vector<levyswarm_msgs::msg::SensorsBatch>> batch_msgs_;  // [slot][unit], groups
  levyswarm_msgs::msg::SensorsBatch resend_msg_;  // a group's silent robots' frames
  levyswarm_msgs::msg::GroundTruth truth_msg_;
  levyswarm_msgs::msg::BeaconStates beacon_msg_;
  rosgraph_msgs::msg::Clock clock_msg_;
  uint64_t held_ = 0;
  std::map<int, sim::HeldRobot> held_by_robot_;
  uint64_t last_control_ = 0;
  bool any_control_ = false;
};

// The slot of a step's frames among those in flight.
std::size_t WorldRun::slot_of(uint64_t k) const {
  return static_cast<std::size_t>((k / static_cast<uint64_t>(period_)) % static_cast<uint64_t>(window_));
}

int64_t whole_dt_ns(double dt_s) {
  const int64_t dt_ns = std::llround(dt_s * 1e9);
  if (dt_ns <= 0 || std::abs(static_cast<double>(dt_ns) - dt_s * 1e9) > 1e-3)
    throw std::runtime_error("dt_s must be a whole number of nanoseconds on the bus");
  return dt_ns;
}

std::vector<bool> simulated_robots(const std::vector<int32_t>& ids, int n) {
  std::vector<bool> simulated(static_cast<std::size_t>(n), ids.empty());
  for (int32_t id : ids) {
    if (id < 0 || id >= n)
      throw std::runtime_error("cannot simulate robot " + std::to_string(id) + ": the run has " +
                               std::to_string(n) + " robots");
    simulated[static_cast<std::size_t>(id)] = true;
  }
  return simulated;
}

WorldRun::WorldRun(const sim::Trial& trial, uint64_t run_hash, const WorldNodeOptions& o,
                   const std::atomic<bool>& stop)
    : trial_(trial),
      sc_(trial.scenario),
      o_(o),
      stop_(stop),
      run_hash_(run_hash),
      n_(static_cast<int>(trial.scenario.robot_starts.size())),
      period_(trial.control_period_steps),
      window_(trial.actuation_delay_steps + 1),
      simulated_(simulated_robots(o.simulated_ids, n_)),
      batched_(o.robots_per_topic > 1),
      units_(simulated_units(o.simulated_ids, n_, o.robots_per_topic)),
      unit_of_(static_cast<std::size_t>(n_), -1),
      inbox_(simulated_, period_, kSilentAfterMisses, window_),
      seen_(run_hash),
      listener_(inbox_, seen_, whole_dt_ns(trial.scenario.config.dt_s), o.on_notice, units_, batched_),
      core_(trial),
      sensors_msgs_(static_cast<std::size_t>(window_),
                    std::vector<levyswarm_msgs::msg::Sensors>(batched_ ? 0 : static_cast<std::size_t>(n_))),
      batch_msgs_(static_cast<std::size_t>(window_),
                  std::vector<levyswarm_msgs::msg::SensorsBatch>(batched_ ? units_.size() : 0)) {
  session_ = std::make_unique<bus::Session>(o.bus, bus::identity_of(bus::Role::kWorld), run_hash, seen_);
  open_robot_endpoints();
  // Heard from the reader's first moment: the beacon's first state may be waiting for it.
  session_->subscribe<levyswarm_msgs::msg::BeaconStatesPubSubType>(
      bus::kBeaconsTopic, "state", [this](dds::DataReader* r) { listener_.take_beacons(r); });
  clock_ = session_->publish<rosgraph_msgs::msg::ClockPubSubType>(bus::kClockTopic, "state");
  truth_ = session_->publish<levyswarm_msgs::msg::GroundTruthPubSubType>(bus::kGroundTruthTopic, "events");
  status_ = session_->publish<levyswarm_msgs::msg::RunStatusPubSubType>(bus::kStatusTopic, "state");
  publish_status(bus::RunPhase::kWaiting, 0);
  arena_ = session_->publish<levyswarm_msgs::msg::ArenaPubSubType>(bus::kArenaTopic, "state");
  arena_.write(arena_msg(sc_));
}

void WorldRun::open_robot_endpoints() {
  const std::size_t units = units_.size();
  sensors_.assign(static_cast<std::size_t>(window_), std::vector<dds::DataWriter*>(units, nullptr));
  commands_.assign(units, nullptr);
  frame_ids_.resize(static_cast<std::size_t>(n_));
  for (int i = 0; i < n_; ++i) frame_ids_[i] = "robot_" + std::to_string(i);
  auto& p = session_->participant();
  for (std::size_t u = 0; u < units; ++u) {
    const bus::RobotGroup& g = units_[u];
    for (int i = g.first; i <= g.last; ++i) unit_of_[static_cast<std::size_t>(i)] = static_cast<int>(u);
    // No listener yet: a robot matched while the inbox's maps are still filling would be
    // looked up in a map being written to, not found, and its match never counted (one robot
    // in three runs was then "missing" for good when the agents started with the world).
    // With steps in flight, one writer per step in flight: a best-effort reader drops a
    // sample older than one it has from the same writer, so on a link that reorders, frames
    // of consecutive steps on one writer would be lost (measured: d = 1 through 20 +/- 5 ms
    // went from 47 to 565 ms per step).
    for (int w = 0; w < window_; ++w) {
      sensors_[w][u] = batched_ ? p.writer<levyswarm_msgs::msg::SensorsBatchPubSubType>(bus::group_sensors_topic(g), "lockstep")
                                : p.writer<levyswarm_msgs::msg::SensorsPubSubType>(bus::sensors_topic(g.first), "lockstep");
      listener_.index_writer(sensors_[w][u], static_cast<int>(u), w, window_);
      if (!batched_) continue;
      auto& batch = batch_msgs_[static_cast<std::size_t>(w)][u];
      for (int i = g.first; i <= g.last; ++i) batch.robot_ids().push_back(i);
      batch.frames().resize(batch.robot_ids().size());
    }
    commands_[u] = batched_ ? p.reader<levyswarm_msgs::msg::CommandBatchPubSubType>(bus::group_cmd_motion_topic(g), "lockstep")
                            : p.reader<geometry_msgs::msg::TwistStampedPubSubType>(bus::cmd_motion_topic(g.first), "lockstep");
    listener_.index_reader(commands_[u], static_cast<int>(u));
  }
  for (std::size_t u = 0; u < units; ++u) {
    for (int w = 0; w < window_; ++w) sensors_[w][u]->set_listener(&listener_);
    commands_[u]->set_listener(&listener_);
    for (int w = 0; w < window_; ++w)
      listener_.sync_matches(sensors_[w][u], commands_[u], static_cast<int>(u));  // what matched before the listener
  }
}

void WorldRun::publish_status(bus::RunPhase phase, uint64_t step) {
  levyswarm_msgs::msg::RunStatus s;
  s.seed(sc_.seed);
  s.config_hash(run_hash_);
  s.robots(static_cast<uint32_t>(n_));
  s.phase(static_cast<uint8_t>(phase));
  s.step(step);
  status_.write(s);
}

void WorldRun::await_swarm() {
  // Discovery barrier: every robot's two topics matched, and the beacon heard from.
  const auto barrier_start = Clock::now();
  if (!inbox_.wait_discovery(std::chrono::duration_cast<Clock::duration>(seconds(o_.discovery_timeout_s)), stop_,
                             [this] { return seen_.agent_processes(); }))
    fail_discovery(barrier_start);
  // The run's own recorder or view: it subscribes to the arena after the ground truth.
  for (const auto deadline = Clock::now() + seconds(o_.discovery_timeout_s);;) {
    if (arena_.matched_readers() >= o_.observers) break;
    if (stop_ || Clock::now() >= deadline) {
      publish_status(bus::RunPhase::kFailed, 0);
      throw std::runtime_error(stop_ ? "stopped while waiting for the recorder or view"
                                     : "the run's recorder or view did not join within the discovery timeout");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  publish_status(bus::RunPhase::kRunning, 0);
  timing_.discovery_s = std::chrono::duration<double>(Clock::now() - node_start_).count();
}

void WorldRun::fail_discovery(Clock::time_point barrier_start) {
  publish_status(bus::RunPhase::kFailed, 0);
  if (stop_) throw std::runtime_error("stopped while waiting for discovery");
  std::string missing;
  const auto ids = inbox_.missing_robots();
  for (std::size_t i = 0; i < ids.size() && i < 40; ++i)
    missing += (missing.empty() ? "" : ", ") + std::to_string(ids[i]);
  if (ids.size() > 40) missing += ", ... (" + std::to_string(ids.size()) + " in all)";
  // Why, for the first few: never seen, or seen with a topic unmatched (a discovery bug,
  // or a permissions file that does not grant the topic).
  std::string why;
  for (std::size_t i = 0; i < ids.size() && i < 3; ++i) {
    const int m = inbox_.matched_topics(ids[i]);
    why += (why.empty() ? " (" : "; ") + std::string("robot ") + std::to_string(ids[i]) + ": ";
    if (!seen_.has_agent_of(ids[i]) && seen_.has_agent_of(ids[i], true))
      why += "an agent answered with another configuration (its run hash differs: started with "
             "other flags or another --seed?)";
    else if (!seen_.has_agent_of(ids[i])) why += "no agent process seen";
    else why += std::string("agent seen, ") + (m & 1 ? "" : "its cmd_motion writer") +
                (m == 0 ? " and " : "") + (m & 2 ? "" : "its sensors reader") + " unmatched";
  }
  if (!why.empty()) missing += why + ")";
  const auto waited = std::chrono::duration<double>(Clock::now() - barrier_start).count();
  std::string what = "after " + std::to_string(static_cast<int>(waited)) + " s of discovery (the last " +
                     std::to_string(static_cast<int>(o_.discovery_timeout_s)) +
                     " s without a new match) on domain " + std::to_string(session_->options().domain) + ", missing: ";
  if (!ids.empty()) what += "robots " + missing;
  if (!inbox_.has_beacons()) what += std::string(ids.empty() ? "" : "; ") + "the beacon service";
  const int agents = seen_.agent_processes();
  if (const auto [writers, readers] = inbox_.beacon_pairs_missing(agents); writers > 0 || readers > 0)
    what += std::string(ids.empty() ? "" : "; ") + "the beacon service matched with " +
            std::to_string(agents - writers) + " of " + std::to_string(agents) +
            " agent processes' claim writers and " + std::to_string(agents - readers) + " of " +
            std::to_string(agents) + " claim-ack readers";
  throw DiscoveryFailed(what);
}

// The brains answer on the bus: every simulated robot's frame out, its command back (or held
// at the deadline); claims go to the beacon service, whose verdict arrives before the next step.
void WorldRun::ask(const std::vector<agents::SensorFrame>& frames, std::vector<agents::BodyCommand>& body_commands) {
  const world::WorldState& state = core_.state();
  const auto& cfg = sc_.config;
  const uint64_t k = state.step;
  const auto now = Clock::now();
  if (k > 0) cycle_ms_.push_back(std::chrono::duration<double, std::milli>(now - cycle_start_).count() / period_);
  cycle_start_ = now;
  inbox_.expect(k);
  truth_msg_.step(k);
  truth_msg_.time(state.time_s);
  truth_msg_.header().stamp(bus::step_stamp(k, cfg.dt_s));
  truth_msg_.bodies().resize(static_cast<std::size_t>(n_));
  for (int i = 0; i < n_; ++i) {
    auto& b = truth_msg_.bodies()[i];
    b.id(i);
    b.x(state.bodies[i].x_m);
    b.y(state.bodies[i].y_m);
    b.z(state.bodies[i].z_m);
    b.yaw(state.bodies[i].yaw_rad);
  }
  truth_.write(truth_msg_);
  const auto stamp = bus::step_stamp(k, cfg.dt_s);
  const auto& writers = sensors_[slot_of(k)];
  for (std::size_t u = 0; u < units_.size(); ++u) {
    const bus::RobotGroup& g = units_[u];
    if (batched_) {
      auto& batch = batch_msgs_[slot_of(k)][u];
      for (int i = g.first; i <= g.last; ++i) codec::to_msg(frames[i], stamp, frame_ids_[i], batch.frames()[i - g.first]);
      writers[u]->write(&batch);
    } else {
      auto& msg = sensors_msgs_[slot_of(k)][static_cast<std::size_t>(g.first)];
      codec::to_msg(frames[g.first], stamp, frame_ids_[g.first], msg);
      writers[u]->write(&msg);
    }
  }
  // With an actuation delay the answers that act now are to frames sent d control steps ago
  // (sim::Lockstep's rule); until the first of them, the bodies stand still.
  const std::optional<uint64_t> answered = core_.answered_step();
  if (!answered) return;
  const auto resend = [this](uint64_t step, const std::vector<int>& silent) { this->resend(step, silent); };
  held_ += inbox_.collect(Clock::now() + seconds(o_.step_deadline_s), seconds(o_.resend_after_s), resend,
                          body_commands, stop_);
  for (const PeerChange& c : inbox_.take_peer_changes())
    if (o_.on_notice) o_.on_notice(peer_change_notice(c, kSilentAfterMisses, o_.step_deadline_s));
  for (int i = 0; i < n_; ++i) {
    if (!body_commands[i].held) continue;
    auto [it, first] = held_by_robot_.try_emplace(i);
    if (first) it->second.first_held_s = state.time_s;
    it->second.held_steps += static_cast<uint64_t>(period_);
    it->second.last_held_s = state.time_s;
  }
  last_control_ = k;
  any_control_ = true;
}

void WorldRun::resend(uint64_t k, const std::vector<int>& robots) {
  const auto& writers = sensors_[slot_of(k)];
  if (!batched_) {
    for (int i : robots)
      writers[static_cast<std::size_t>(unit_of_[i])]->write(&sensors_msgs_[slot_of(k)][static_cast<std::size_t>(i)]);
    return;
  }
  // A group's silent robots only, consecutive ones in one sample: the others have answered,
  // and their brains would only repeat themselves.
  for (std::size_t j = 0; j < robots.size();) {
    const int u = unit_of_[robots[j]];
    const bus::RobotGroup& g = units_[static_cast<std::size_t>(u)];
    const auto& asked = batch_msgs_[slot_of(k)][static_cast<std::size_t>(u)];
    resend_msg_.robot_ids().clear();
    resend_msg_.frames().clear();
    for (; j < robots.size() && unit_of_[robots[j]] == u; ++j) {
      resend_msg_.robot_ids().push_back(robots[j]);
      resend_msg_.frames().push_back(asked.frames()[static_cast<std::size_t>(robots[j] - g.first)]);
    }
    writers[static_cast<std::size_t>(u)]->write(&resend_msg_);
  }
}

bool WorldRun::take_verdict(uint64_t k) {
  if (!inbox_.wait_closed(last_control_, Clock::now() + seconds(o_.beacon_timeout_s), beacon_msg_, stop_)) {
    if (stop_) return false;
    publish_status(bus::RunPhase::kFailed, k);
    throw std::runtime_error("the beacon service did not judge the claims of step " + std::to_string(last_control_) +
                             " within " + std::to_string(o_.beacon_timeout_s) + " s");
  }
  core_.set_beacons(beacons_from(sc_, beacon_msg_, claims_accepted_, claims_rejected_));
  return true;
}

void WorldRun::drive() {
  const sim::Lockstep::Decide decide = [this](const std::vector<agents::SensorFrame>& frames,
                                              std::vector<agents::BodyCommand>& commands) { ask(frames, commands); };
  wall_start_ = Clock::now();
  for (;;) {
    if (stop_) break;
    const uint64_t k = core_.state().step;
    // The claims of the last control step are judged before anything else depends on them.
    if (any_control_ && k == last_control_ + 1 && !take_verdict(k)) break;
    if (core_.finished()) break;
    core_.step(decide);
    const world::WorldState& state = core_.state();
    if (o_.pace > 0) {
      const auto due = wall_start_ + seconds(state.time_s / o_.pace);
      while (!stop_ && Clock::now() < due)
        std::this_thread::sleep_until(std::min(due, Clock::now() + std::chrono::milliseconds(50)));
    }
    if (state.step == 1) {
      timing_.first_step_s = std::chrono::duration<double>(Clock::now() - node_start_).count();
      timing_.first_step_unix_s =
          std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    }
    clock_msg_.clock(bus::step_stamp(state.step, sc_.config.dt_s));
    clock_.write(clock_msg_);
    if (o_.on_step) o_.on_step(state);
    if (o_.on_progress && state.step % 250 == 0) o_.on_progress(core_.progress());
  }
  wall_end_ = Clock::now();
}

sim::RunResult WorldRun::finish() {
  publish_status(bus::RunPhase::kFinished, core_.state().step);
  // Every brain and the beacon stop on this sample; on a lossy link it may need a resend, which
  // only a live writer makes, so the world waits (bounded) for them to acknowledge it.
  status_.get()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(3, 0));
  const double loop_s = std::chrono::duration<double>(wall_end_ - wall_start_).count();
  if (o_.on_timing) {
    timing_.steps = core_.state().step;
    timing_.resends = inbox_.resends();
    timing_.round_trip_ms_median = inbox_.median_round_trip_ms();
    timing_.loop_s = loop_s;
    if (!cycle_ms_.empty()) {
      std::sort(cycle_ms_.begin(), cycle_ms_.end());
      timing_.step_ms_median = cycle_ms_[cycle_ms_.size() / 2];
      timing_.step_ms_p99 = cycle_ms_[std::min(cycle_ms_.size() - 1, cycle_ms_.size() * 99 / 100)];
    }
    o_.on_timing(timing_);
  }
  sim::RunResult r = core_.result("distributed", loop_s);
  r.claims_accepted = claims_accepted_;
  r.claims_rejected = claims_rejected_;
  r.held_commands = held_;
  r.rejected_commands = inbox_.rejected() + listener_.bad_groups();
  RunLosses losses{held_, {}, r.rejected_commands, inbox_.foreign(), inbox_.conflicting(), inbox_.other_run(),
                   inbox_.other_run_beacons()};
  losses.late_claims = inbox_.latest_beacons().claims_late();
  for (auto& [id, h] : held_by_robot_) {
    h.id = id;
    r.held_robots.push_back(h);
    losses.held_ids.push_back(id);
  }
  r.incomplete_reason = incomplete_reason(losses);
  r.complete = r.incomplete_reason.empty();
  if (o_.on_commands) {
    const auto by = inbox_.rejected_by();
    o_.on_commands({by[static_cast<std::size_t>(bus::CommandVerdict::kBadStamp)],
                    by[static_cast<std::size_t>(bus::CommandVerdict::kNonFinite)],
                    by[static_cast<std::size_t>(bus::CommandVerdict::kOutOfRange)], inbox_.stale(),
                    listener_.bad_groups()});
  }
  return r;
}

}  // namespace

std::vector<bus::RobotGroup> simulated_units(const std::vector<int32_t>& simulated_ids, int robots,
                                             int robots_per_topic) {
  const std::vector<bool> simulated = simulated_robots(simulated_ids, robots);
  if (robots_per_topic > 1) {
    if (!simulated_ids.empty())
      throw std::invalid_argument("lockstep.robots_per_topic > 1 needs a world that simulates every robot: "
                                  "a real robot's bridge speaks rt/robot_<id>/ topics");
    return bus::robot_groups(robots, robots_per_topic);
  }
  std::vector<bus::RobotGroup> units;
  for (int i = 0; i < robots; ++i)
    if (simulated[static_cast<std::size_t>(i)]) units.push_back({i, i});
  return units;
}

sim::RunResult run_world(const sim::Trial& trial, uint64_t run_hash, const WorldNodeOptions& o,
                         const std::atomic<bool>& stop) {
  WorldRun run(trial, run_hash, o, stop);
  run.await_swarm();
  run.drive();
  return run.finish();
}

}  // namespace levyswarm::world_node
