#include "beacon_node.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "levyswarm/sim/atomic_file.h"
#include "levyswarm/sim/trial.h"
#include "levyswarm/bus/session.h"
#include "levyswarm/bus/sim_time.h"
#include "levyswarm/bus/run_status.h"
#include "levyswarm/bus/topics.h"
#include "levyswarm_msgs/msg/BeaconStatesPubSubTypes.h"
#include "levyswarm_msgs/msg/ClaimAckPubSubTypes.h"
#include "levyswarm_msgs/msg/ClaimPubSubTypes.h"
#include "levyswarm_msgs/msg/GroundTruthPubSubTypes.h"
#include "levyswarm_msgs/msg/RunStatusPubSubTypes.h"
#include "rosgraph_msgs/msg/ClockPubSubTypes.h"

namespace levyswarm::beacon_node {

namespace dds = eprosima::fastdds::dds;

namespace {

struct Pose {
  double x_m, y_m, z_m;
};
struct StepTruth {
  double time_s = 0.0;
  std::vector<Pose> bodies;
};
struct PendingClaim {
  int32_t robot;
  int32_t target;
};

// The persisted state: what was judged up to closed_step. Text, one line per target found at
// least once: id, last finder, its time and step, found now (0: re-armed), finds.
constexpr const char* kStateMagic = "levyswarm-beacon-state-2";

class Service {
 public:
  Service(const world::Scenario& sc, uint64_t run_hash, int period, int delay_steps, int64_t dt_ns,
          std::string state_file)
      : sc_(sc), run_hash_(run_hash), period_(period),
        lag_(static_cast<uint64_t>(delay_steps) * static_cast<uint64_t>(period)), dt_ns_(dt_ns),
        beacons_(world::make_beacons(sc)), state_file_(std::move(state_file)), others_(run_hash) {}

  bus::OtherRuns& others() { return others_; }

  // Loads the state file of this trial, if there is one; throws on a file of another trial.
  void restore() {
    if (state_file_.empty()) return;
    std::ifstream in(state_file_);
    if (!in) return;  // a first start
    std::string magic;
    uint64_t hash = 0;
    in >> magic >> std::hex >> hash >> std::dec;
    if (magic != kStateMagic)
      throw std::runtime_error("state file " + state_file_ + " is not a beacon state file");
    if (hash != run_hash_)
      throw std::runtime_error("state file " + state_file_ +
                               " is of another configuration; remove it to start afresh");
    uint64_t closed = 0;
    BeaconStats st;
    std::size_t found = 0;
    in >> closed >> st.claims >> st.accepted >> st.rejected >> st.late >> found;
    std::vector<world::Target> targets = beacons_.targets();
    for (std::size_t i = 0; i < found && in; ++i) {
      int32_t id = -1, by = -1;
      double at_s = 0;
      uint64_t at_step = 0;
      int now = 0;
      uint32_t finds = 0;
      in >> id >> by >> at_s >> at_step >> now >> finds;
      if (!in || id < 0 || id >= static_cast<int32_t>(targets.size()) || finds == 0)
        throw std::runtime_error("state file " + state_file_ + " is damaged (target line " +
                                 std::to_string(i + 1) + ")");
      targets[id].found = now != 0;
      targets[id].found_by = by;
      targets[id].found_at_s = at_s;
      targets[id].found_at_step = at_step;
      targets[id].finds = finds;
    }
    if (!in) throw std::runtime_error("state file " + state_file_ + " is damaged");
    beacons_ = world::BeaconSet(targets, beacons_.claim_distance(), beacons_.regrow_steps());
    stats_ = st;
    stats_.restored = true;
    stats_.restored_found = beacons_.found_count();
    closed_step_ = closed;
    closed_any_ = true;
    restored_ = true;
    restored_step_ = closed;
    awaiting_first_close_ = true;
  }

  void remove_state_file() {
    if (!state_file_.empty()) std::remove(state_file_.c_str());
  }

  // Before the readers exist: their listeners answer on these.
  // The session, before any of its readers exists: their listeners use it.
  void attach(bus::Session& session) {
    session_ = &session;
    states_ = session.publish<levyswarm_msgs::msg::BeaconStatesPubSubType>(bus::kBeaconsTopic, "state");
    acks_ = session.publish<levyswarm_msgs::msg::ClaimAckPubSubType>(bus::kClaimAcksTopic, "events");
  }

  enum class Input { kClaims, kTruth, kClock, kStatus };
  // Called by each reader's own listener (bus::Participant::subscribe), the only taker of its
  // samples (see bus::OnData).
  void heard(Input input, dds::DataReader* r) {
    std::lock_guard lock(mutex_);
    switch (input) {
      case Input::kClaims: take_claims(r); break;
      case Input::kTruth: take_truth(r); break;
      case Input::kClock: take_clock(r); break;
      case Input::kStatus: take_status(r); break;
    }
    close_ready_steps();
  }

  void publish_state() {
    levyswarm_msgs::msg::BeaconStates m;
    // Stamped with the simulated time of the last judged step (0 before any), so that a
    // recording logs it at that time (docs/recording-and-view.md).
    m.header().stamp(bus::step_stamp(closed_step_, sc_.config.dt_s));
    // Restored from a file, the beacon says nothing is closed until it closes a step itself:
    // the world waits for that rather than trusting a step from the file.
    m.closed(closed_any_ && !awaiting_first_close_);
    m.closed_step(closed_step_);
    m.claims_accepted(stats_.accepted);
    m.claims_rejected(stats_.rejected);
    m.claims_late(stats_.late);
    m.claim_writers(claim_writers_);
    m.ack_readers(ack_readers_);
    for (const auto& t : beacons_.targets()) {
      levyswarm_msgs::msg::BeaconState s;
      s.id(t.id);
      s.x(t.x_m);
      s.y(t.y_m);
      s.z(t.z_m);
      s.found(t.found);
      s.found_by(t.found_by);
      s.found_at(t.found_at_s);
      s.found_at_step(t.found_at_step);
      s.repel_radius(t.repel_radius_m);
      s.finds(t.finds);
      m.targets().push_back(s);
    }
    states_.write(m);
  }

  // Waits at most idle for the run's end; whether it ended (or stop was asked).
  bool wait_done(const std::atomic<bool>& stop, std::chrono::milliseconds idle) {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, idle, [&] { return done_ || stop.load(); });
    if (!error_.empty()) {
      if (refused_) throw bus::Refused(error_);
      throw std::runtime_error(error_);
    }
    return done_ || stop;
  }
  bool done() {
    std::lock_guard lock(mutex_);
    return done_;
  }

  // The claim writers and ack readers matched with this beacon, published when they change:
  // the world's discovery barrier waits until every agent is matched both ways, so that no
  // claim of step 0 can go unheard (or its ack, which releases the agent's command, unsent).
  // Readers of the acks matched now: a DDS call, never under the service's lock (see run_beacon).
  int ack_readers_matched() const { return acks_.matched_readers(); }

  void set_matches(uint32_t claim_writers, uint32_t ack_readers) {
    std::lock_guard lock(mutex_);
    if (claim_writers == claim_writers_ && ack_readers == ack_readers_) return;
    claim_writers_ = claim_writers;
    ack_readers_ = ack_readers;
    publish_state();
  }

  BeaconStats stats() {
    std::lock_guard lock(mutex_);
    return stats_;
  }

 private:
  void take_claims(dds::DataReader* r) {
    // Another run's brain or world on this domain is counted, never judged.
    stats_.other_run += session_->take<levyswarm_msgs::msg::ClaimPubSubType>(
        r, [this](const levyswarm_msgs::msg::Claim& c) {
      levyswarm_msgs::msg::ClaimAck ack;
      ack.robot_id(c.robot_id());
      ack.target_id(c.target_id());
      ack.step(c.step());
      acks_.write(ack);
      // A claim acts (is judged) at the step its answer acts at: d control steps after its
      // frame (sim::Lockstep's rule).
      const uint64_t acts_at = c.step() + lag_;
      // A brain's claim history is replayed to a restarted beacon: those were judged already.
      if (restored_ && acts_at <= restored_step_) return;
      // So is it when a link comes back after the participants lost each other (transient
      // local): a claim heard before is a copy, not a late claim.
      if (!heard_.insert({c.robot_id(), c.target_id(), c.step()}).second) return;
      ++stats_.claims;
      if (closed_any_ && acts_at <= closed_step_) {
        ++stats_.late;  // its step is judged already; accepting it now would change history
        ++stats_.rejected;
        return;
      }
      pending_[acts_at].push_back({c.robot_id(), c.target_id()});
    });
  }

  void take_truth(dds::DataReader* r) {
    stats_.other_run += session_->take<levyswarm_msgs::msg::GroundTruthPubSubType>(
        r, [this](const levyswarm_msgs::msg::GroundTruth& g) {
      StepTruth t;
      t.time_s = g.time();
      for (const auto& b : g.bodies()) {
        if (b.id() < 0) continue;
        if (static_cast<std::size_t>(b.id()) >= t.bodies.size()) t.bodies.resize(b.id() + 1, {NAN, NAN, NAN});
        t.bodies[b.id()] = {b.x(), b.y(), b.z()};
      }
      truth_by_step_[g.step()] = std::move(t);
    });
  }

  void take_clock(dds::DataReader* r) {
    stats_.other_run += session_->take<rosgraph_msgs::msg::ClockPubSubType>(
        r, [this](const rosgraph_msgs::msg::Clock& c) {
      const int64_t ns = bus::stamp_ns(c.clock());
      if (ns > 0) clock_step_ = std::max<uint64_t>(clock_step_, static_cast<uint64_t>(ns / dt_ns_));
      // A file whose last judged step the world has not reached is from an earlier run.
      if (restored_ && awaiting_first_close_ && clock_step_ <= restored_step_ && error_.empty()) {
        error_ = "state file " + state_file_ + " is from an earlier run (step " +
                 std::to_string(restored_step_) + ", the world is at " + std::to_string(clock_step_) +
                 "); remove it";
        done_ = true;
        cv_.notify_all();
      }
    });
  }

  void take_status(dds::DataReader* r) {
    const bus::StatusVerdict v = session_->take_status(*r);
    if (!v.error.empty()) {
      error_ = v.error;
      refused_ = true;
    }
    if (v.ends_run) done_ = true;
    cv_.notify_all();
  }

  // Judges every control step the clock has passed whose ground truth is here.
  void close_ready_steps() {
    bool changed = false;
    bool judged = false;
    while (true) {
      uint64_t next = closed_any_ ? closed_step_ + period_ : 0;
      // Restarted: the steps since the file's last judged claim had none, and their truth may
      // have left the world's history; resume at the oldest truth still held.
      if (restored_ && !truth_by_step_.empty() && truth_by_step_.begin()->first > next &&
          truth_by_step_.find(next) == truth_by_step_.end())
        next = truth_by_step_.begin()->first;
      if (clock_step_ <= next) break;  // the world has not moved past it: commands still coming
      auto truth = truth_by_step_.find(next);
      if (truth == truth_by_step_.end()) break;
      // Claims of steps skipped on a restart could no longer be judged.
      for (auto it = pending_.begin(); it != pending_.end() && it->first < next;) {
        stats_.rejected += it->second.size();
        stats_.late += it->second.size();
        it = pending_.erase(it);
      }
      // Revisitable targets regrow at this step before its claims are judged, as in the
      // embedded lockstep (sim::Lockstep::step).
      if (beacons_.rearm(next) > 0) judged = true;
      auto claims = pending_.find(next);
      if (claims != pending_.end()) {
        auto& list = claims->second;
        std::stable_sort(list.begin(), list.end(),
                         [](const PendingClaim& a, const PendingClaim& b) { return a.robot < b.robot; });
        for (const auto& c : list) {
          if (c.robot < 0 || static_cast<std::size_t>(c.robot) >= truth->second.bodies.size()) {
            ++stats_.rejected;
            continue;
          }
          const Pose& p = truth->second.bodies[c.robot];
          const auto result = beacons_.claim(c.robot, c.target, p.x_m, p.y_m, p.z_m, next,
                                             truth->second.time_s,
                                             sc_.config.targets.sensing_range_m);
          if (result == world::ClaimResult::kAccepted) ++stats_.accepted;
          if (result == world::ClaimResult::kTooFar || result == world::ClaimResult::kUnknownTarget)
            ++stats_.rejected;
        }
        pending_.erase(claims);
        judged = true;
      }
      truth_by_step_.erase(truth_by_step_.begin(), std::next(truth));
      closed_step_ = next;
      closed_any_ = true;
      changed = true;
    }
    // Persisted before it is published: a restart never goes back on a published verdict.
    if (judged) persist();
    if (changed) awaiting_first_close_ = false;
    if (changed) publish_state();
  }

  void persist() {
    if (state_file_.empty()) return;
    std::ostringstream out;
    out << kStateMagic << ' ' << std::hex << run_hash_ << std::dec << '\n'
        << closed_step_ << ' ' << stats_.claims << ' ' << stats_.accepted << ' ' << stats_.rejected
        << ' ' << stats_.late << ' ' << ever_found() << '\n';
    out.precision(17);
    for (const auto& t : beacons_.targets())
      if (t.finds > 0)
        out << t.id << ' ' << t.found_by << ' ' << t.found_at_s << ' ' << t.found_at_step << ' ' << t.found
            << ' ' << t.finds << '\n';
    sim::write_file_atomically(state_file_, out.str());
  }

  std::size_t ever_found() const {
    std::size_t n = 0;
    for (const auto& t : beacons_.targets()) n += t.finds > 0;
    return n;
  }

  const world::Scenario& sc_;
  const uint64_t run_hash_;
  const uint64_t period_;
  const uint64_t lag_;  // physics steps from a claim's frame to the step it is judged at
  const int64_t dt_ns_;
  world::BeaconSet beacons_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bus::Session* session_ = nullptr;
  bus::Publisher<levyswarm_msgs::msg::BeaconStatesPubSubType> states_;
  bus::Publisher<levyswarm_msgs::msg::ClaimAckPubSubType> acks_;
  std::map<uint64_t, std::vector<PendingClaim>> pending_;
  std::map<uint64_t, StepTruth> truth_by_step_;
  uint64_t clock_step_ = 0;
  uint64_t closed_step_ = 0;
  bool closed_any_ = false;
  bool restored_ = false;
  uint64_t restored_step_ = 0;
  bool awaiting_first_close_ = false;
  const std::string state_file_;
  bus::OtherRuns others_;  // the participant's discovery listener
  bool done_ = false;
  std::string error_;
  bool refused_ = false;  // error_ is the world's: another configuration
  BeaconStats stats_;
  std::set<std::tuple<int32_t, int32_t, uint64_t>> heard_;  // (robot, target, step) of each claim
  uint32_t claim_writers_ = 0;
  uint32_t ack_readers_ = 0;
};

}  // namespace

BeaconStats run_beacon(const world::Scenario& sc, uint64_t run_hash, const BeaconNodeOptions& o,
                       const std::atomic<bool>& stop) {
  const int64_t dt_ns = std::llround(sc.config.dt_s * 1e9);
  // The service outlives the session: DDS threads may call it until then.
  Service service(sc, run_hash, o.control_period_steps, o.actuation_delay_steps, dt_ns, o.state_file);
  service.restore();
  bus::Session session(o.bus, bus::identity_of(bus::Role::kBeacon), run_hash, service.others());
  service.attach(session);
  // The first state (nothing found, nothing closed) tells the world the beacon is up.
  service.publish_state();
  using Input = Service::Input;
  auto heard = [&service](Input input) {
    return [&service, input](dds::DataReader* r) { service.heard(input, r); };
  };
  dds::DataReader* readers[] = {
      session.subscribe<levyswarm_msgs::msg::ClaimPubSubType>(bus::kClaimsTopic, "events",
                                                                  heard(Input::kClaims)),
      session.subscribe<levyswarm_msgs::msg::GroundTruthPubSubType>(
          bus::kGroundTruthTopic, "events", heard(Input::kTruth)),
      session.subscribe<rosgraph_msgs::msg::ClockPubSubType>(bus::kClockTopic, "state",
                                                                 heard(Input::kClock)),
      session.subscribe<levyswarm_msgs::msg::RunStatusPubSubType>(bus::kStatusTopic, "state",
                                                                      heard(Input::kStatus))};
  // Matches are read here, outside the service's lock (a DDS call under it could wait on a
  // reader's lock that a listener holds while it waits for the service: a deadlock).
  while (!service.wait_done(stop, std::chrono::milliseconds(50))) {
    dds::SubscriptionMatchedStatus claims;
    readers[0]->get_subscription_matched_status(claims);
    service.set_matches(static_cast<uint32_t>(std::max(0, claims.current_count)),
                        static_cast<uint32_t>(std::max(0, service.ack_readers_matched())));
  }
  const bool done = service.done();
  for (auto* r : readers) r->set_listener(nullptr);
  // The run is over: nothing to restore, and a next run must not start from it.
  if (done) service.remove_state_file();
  return service.stats();
}

}  // namespace levyswarm::beacon_node
