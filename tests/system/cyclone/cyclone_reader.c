// A Cyclone DDS reader of every topic of a levyswarm run: it joins as an observer (the world
// waits for its arena reader before step 0), decodes each sample, checks it against the bus's
// contract (idl/, DESIGN.md), and prints one JSON line of what it saw. Exit 0 only when the
// run finished and no check failed.
//
//   cyclone_reader --domain D --robots N [--timeout S] [--match-timeout S]
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bus.h"
#include "geometry_msgs/msg/TwistStamped.h"
#include "levyswarm_msgs/msg/Arena.h"
#include "levyswarm_msgs/msg/BeaconStates.h"
#include "levyswarm_msgs/msg/Claim.h"
#include "levyswarm_msgs/msg/ClaimAck.h"
#include "levyswarm_msgs/msg/GroundTruth.h"
#include "levyswarm_msgs/msg/RobotState.h"
#include "levyswarm_msgs/msg/RunStatus.h"
#include "levyswarm_msgs/msg/Sensors.h"
#include "rosgraph_msgs/msg/Clock.h"

#define PROGRAM "cyclone_reader"
#define MAX_ROBOTS 64
#define MAX_TARGETS 256
#define BATCH 64

enum kind { CLOCK, STATUS, ARENA, TRUTH, BEACONS, CLAIMS, ACKS, SENSORS, CMD, STATE, KINDS };
static const char* kind_names[KINDS] = {"clock", "status", "arena", "ground_truth", "beacons",
                                        "claims", "claim_acks", "sensors", "cmd_motion", "state"};

struct stream {
  enum kind kind;
  int robot;  // -1 for the swarm's topics
  dds_entity_t reader;
  uint64_t count;
  int64_t last_ns;    // the newest stamp seen, ns (-1: none)
  int64_t last_ns_before;  // cmd_motion: the stamp of the previous command, ns
  uint64_t last_step;
  uint64_t steps;     // sensors, cmd_motion: distinct steps (a resend repeats one)
  int any;
};

// What the checks need of the run, learnt from the samples themselves.
static struct {
  int robots;       // --robots, checked against rt/swarm/status
  int targets;      // from the first rt/swarm/beacons (-1: not yet)
  int64_t dt_ns;    // from rt/swarm/arena (0: not yet)
  double width, height, radius;
  int phase;        // the newest rt/swarm/status phase (-1: none)
  uint64_t status_step;
  uint64_t truth_step;  // the newest ground-truth step
  int truth_any;
  uint64_t claims_accepted;
  int found[MAX_TARGETS];
  int found_by[MAX_TARGETS];
  uint64_t errors;
} run = {.targets = -1, .phase = -1};

static void fail(const struct stream* s, const char* fmt, ...) {
  if (++run.errors > 20) return;  // the first few say enough
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, PROGRAM ": %s", kind_names[s->kind]);
  if (s->robot >= 0) fprintf(stderr, " of robot %d", s->robot);
  fprintf(stderr, ": ");
  vfprintf(stderr, fmt, ap);
  fprintf(stderr, "\n");
  va_end(ap);
}

// A header's stamp: valid, never older than the stream's newest (a resent frame repeats it).
static int64_t check_stamp(struct stream* s, int32_t sec, uint32_t nanosec) {
  if (sec < 0 || nanosec >= 1000000000u) fail(s, "invalid stamp %d s %u ns", sec, nanosec);
  const int64_t ns = bus_stamp_ns(sec, nanosec);
  if (s->any && ns < s->last_ns) fail(s, "stamp went back from %lld to %lld ns", (long long)s->last_ns, (long long)ns);
  s->last_ns = ns;
  return ns;
}

// A stamp is the simulated time of a step: step * dt, rounded to ns (bus::step_stamp).
static void check_step_stamp(struct stream* s, int64_t ns, uint64_t step) {
  if (run.dt_ns <= 0) return;
  const double want = (double)step * (double)run.dt_ns;
  if (fabs((double)ns - want) > 1.0 + 1e-12 * want)
    fail(s, "stamp %lld ns is not step %llu x dt", (long long)ns, (unsigned long long)step);
}

static int robot_ok(int32_t id) { return id >= 0 && id < run.robots; }
static int target_ok(int32_t id) { return run.targets < 0 ? id >= 0 : id >= 0 && id < run.targets; }

static void on_sample(struct stream* s, const void* v) {
  switch (s->kind) {
    case CLOCK: {
      const rosgraph_msgs_msg_Clock* m = v;
      const int64_t ns = check_stamp(s, m->clock.sec, m->clock.nanosec);
      if (run.dt_ns > 0 && ns % run.dt_ns > 1 && run.dt_ns - ns % run.dt_ns > 1)
        fail(s, "clock %lld ns is not a whole step", (long long)ns);
      break;
    }
    case STATUS: {
      const levyswarm_msgs_msg_RunStatus* m = v;
      if ((int)m->robots != run.robots) fail(s, "robots %u, expected %d", m->robots, run.robots);
      if (m->phase > 3) fail(s, "phase %u out of range", m->phase);
      if (run.phase >= 0 && m->phase < run.phase) fail(s, "phase went back from %d to %u", run.phase, m->phase);
      if (s->any && m->step < run.status_step) fail(s, "step went back");
      run.phase = m->phase;
      run.status_step = m->step;
      break;
    }
    case ARENA: {
      const levyswarm_msgs_msg_Arena* m = v;
      if (!(m->width > 0 && m->height > 0 && m->robot_radius > 0 && m->dt > 0 && m->max_time > 0))
        fail(s, "width %g height %g radius %g dt %g max_time %g", m->width, m->height,
             m->robot_radius, m->dt, m->max_time);
      if (m->walls._length == 0) fail(s, "no walls");
      for (uint32_t i = 0; i < m->obstacles._length; ++i)
        if (m->obstacles._buffer[i].shape > 1) fail(s, "obstacle %u: shape %u", i, m->obstacles._buffer[i].shape);
      run.dt_ns = llround(m->dt * 1e9);
      run.width = m->width;
      run.height = m->height;
      run.radius = m->robot_radius;
      break;
    }
    case TRUTH: {
      const levyswarm_msgs_msg_GroundTruth* m = v;
      const int64_t ns = check_stamp(s, m->header.stamp.sec, m->header.stamp.nanosec);
      check_step_stamp(s, ns, m->step);
      // Reliable, keep all: every step, each once, in order.
      if (s->any && m->step != s->last_step + 1)
        fail(s, "step %llu after %llu", (unsigned long long)m->step, (unsigned long long)s->last_step);
      s->last_step = m->step;
      if ((int)m->bodies._length != run.robots) fail(s, "%u bodies", m->bodies._length);
      for (uint32_t i = 0; i < m->bodies._length; ++i) {
        const levyswarm_msgs_msg_BodyPose* b = &m->bodies._buffer[i];
        if (b->id != (int32_t)i) fail(s, "body %u has id %d", i, b->id);
        const double slack = 0.5;  // m: a body is inside the walls, give or take its radius
        if (run.width > 0 && !(b->x > -slack && b->x < run.width + slack && b->y > -slack &&
                               b->y < run.height + slack && isfinite(b->yaw)))
          fail(s, "body %d at (%g, %g) outside the arena", b->id, b->x, b->y);
      }
      run.truth_step = m->step;
      run.truth_any = 1;
      break;
    }
    case BEACONS: {
      const levyswarm_msgs_msg_BeaconStates* m = v;
      check_stamp(s, m->header.stamp.sec, m->header.stamp.nanosec);
      if (run.targets < 0) run.targets = (int)m->targets._length;
      if ((int)m->targets._length != run.targets || run.targets > MAX_TARGETS)
        fail(s, "%u targets, earlier %d", m->targets._length, run.targets);
      if (s->any && m->claims_accepted < run.claims_accepted) fail(s, "claims_accepted went back");
      run.claims_accepted = m->claims_accepted;
      uint64_t found = 0;
      for (uint32_t i = 0; i < m->targets._length && i < MAX_TARGETS; ++i) {
        const levyswarm_msgs_msg_BeaconState* t = &m->targets._buffer[i];
        if (t->id != (int32_t)i) fail(s, "target %u has id %d", i, t->id);
        if (t->found ? !robot_ok(t->found_by) || t->found_at < 0 : t->found_by != -1)
          fail(s, "target %d: found %d by %d at %g s", t->id, t->found, t->found_by, t->found_at);
        if (run.found[i] && !t->found) fail(s, "target %d was found, now is not", t->id);
        run.found[i] = t->found;
        run.found_by[i] = t->found_by;
        found += t->found;
      }
      if (found != m->claims_accepted)
        fail(s, "%llu found, %llu claims accepted", (unsigned long long)found, (unsigned long long)m->claims_accepted);
      break;
    }
    case CLAIMS: {
      const levyswarm_msgs_msg_Claim* m = v;
      const int64_t ns = check_stamp(s, m->header.stamp.sec, m->header.stamp.nanosec);
      check_step_stamp(s, ns, m->step);
      if (!robot_ok(m->robot_id) || !target_ok(m->target_id))
        fail(s, "robot %d target %d", m->robot_id, m->target_id);
      break;
    }
    case ACKS: {
      const levyswarm_msgs_msg_ClaimAck* m = v;
      if (!robot_ok(m->robot_id) || !target_ok(m->target_id))
        fail(s, "robot %d target %d", m->robot_id, m->target_id);
      break;
    }
    case SENSORS: {
      const levyswarm_msgs_msg_Sensors* m = v;
      const int64_t ns = check_stamp(s, m->header.stamp.sec, m->header.stamp.nanosec);
      check_step_stamp(s, ns, m->step);
      if (s->any && m->step < s->last_step) fail(s, "step went back");
      if (!s->any || m->step > s->last_step) ++s->steps;
      s->last_step = m->step;
      if (!(m->dt > 0 && m->ir_max_range > 0) || m->ir_ranges._length == 0)
        fail(s, "dt %g ir_max_range %g, %u IR sensors", m->dt, m->ir_max_range, m->ir_ranges._length);
      for (uint32_t i = 0; i < m->ir_ranges._length; ++i)
        if (!(m->ir_ranges._buffer[i] >= 0 && m->ir_ranges._buffer[i] <= m->ir_max_range))
          fail(s, "IR %u reads %g", i, m->ir_ranges._buffer[i]);
      for (uint32_t i = 0; i < m->neighbours._length; ++i) {
        const levyswarm_msgs_msg_NeighbourReading* n = &m->neighbours._buffer[i];
        if (!(n->id == -1 || (robot_ok(n->id) && n->id != s->robot)) || !(n->range >= 0) || !isfinite(n->bearing))
          fail(s, "neighbour %d at %g m, %g rad", n->id, n->range, n->bearing);
      }
      for (uint32_t i = 0; i < m->beacons._length; ++i) {
        const levyswarm_msgs_msg_BeaconReading* b = &m->beacons._buffer[i];
        if (!target_ok(b->target_id) || !(b->range >= 0) || !isfinite(b->bearing))
          fail(s, "beacon %d at %g m, %g rad", b->target_id, b->range, b->bearing);
      }
      if (isnan(m->clearance_below) || isnan(m->clearance_above)) fail(s, "NaN clearance");
      break;
    }
    case CMD: {
      const geometry_msgs_msg_TwistStamped* m = v;
      const int64_t ns = check_stamp(s, m->header.stamp.sec, m->header.stamp.nanosec);
      if (run.dt_ns > 0 && ns % run.dt_ns != 0) fail(s, "stamp %lld ns is not a step", (long long)ns);
      if (!s->any || ns > s->last_ns_before) ++s->steps;
      s->last_ns_before = ns;
      char frame[32];
      snprintf(frame, sizeof frame, "robot_%d", s->robot);
      if (!m->header.frame_id || strcmp(m->header.frame_id, frame) != 0)
        fail(s, "frame_id '%s'", m->header.frame_id ? m->header.frame_id : "");
      if (!isfinite(m->twist.linear.x) || !isfinite(m->twist.angular.z) || fabs(m->twist.linear.x) > 100 ||
          fabs(m->twist.angular.z) > 100)
        fail(s, "command %g m/s %g rad/s", m->twist.linear.x, m->twist.angular.z);
      break;
    }
    case STATE: {
      const levyswarm_msgs_msg_RobotState* m = v;
      check_stamp(s, m->header.stamp.sec, m->header.stamp.nanosec);
      if (m->robot_id != s->robot || m->mode > 4) fail(s, "robot_id %d mode %u", m->robot_id, m->mode);
      if (s->any && m->step < s->last_step) fail(s, "step went back");
      s->last_step = m->step;
      break;
    }
    case KINDS: break;
  }
  s->any = 1;
  ++s->count;
}

static void take_all(struct stream* s) {
  void* samples[BATCH];
  dds_sample_info_t infos[BATCH];
  for (;;) {
    memset(samples, 0, sizeof samples);  // NULL: Cyclone lends its buffers
    const dds_return_t n = dds_take(s->reader, samples, infos, BATCH, BATCH);
    if (n <= 0) return;
    for (dds_return_t i = 0; i < n; ++i)
      if (infos[i].valid_data) on_sample(s, samples[i]);
    dds_return_loan(s->reader, samples, n);
  }
}

static const struct {
  const dds_topic_descriptor_t* desc;
  const char* name;  // printf format; %d is the robot
  enum bus_profile profile;
} topics[KINDS] = {
    [CLOCK] = {&rosgraph_msgs_msg_Clock_desc, "rt/clock", BUS_STATE},
    [STATUS] = {&levyswarm_msgs_msg_RunStatus_desc, "rt/swarm/status", BUS_STATE},
    [ARENA] = {&levyswarm_msgs_msg_Arena_desc, "rt/swarm/arena", BUS_STATE},
    [TRUTH] = {&levyswarm_msgs_msg_GroundTruth_desc, "rt/swarm/ground_truth", BUS_EVENTS},
    [BEACONS] = {&levyswarm_msgs_msg_BeaconStates_desc, "rt/swarm/beacons", BUS_STATE},
    [CLAIMS] = {&levyswarm_msgs_msg_Claim_desc, "rt/swarm/claims", BUS_EVENTS},
    [ACKS] = {&levyswarm_msgs_msg_ClaimAck_desc, "rt/swarm/claim_acks", BUS_EVENTS},
    [SENSORS] = {&levyswarm_msgs_msg_Sensors_desc, "rt/robot_%d/sensors", BUS_LOCKSTEP},
    [CMD] = {&geometry_msgs_msg_TwistStamped_desc, "rt/robot_%d/cmd_motion", BUS_LOCKSTEP},
    [STATE] = {&levyswarm_msgs_msg_RobotState_desc, "rt/robot_%d/state", BUS_STATE},
};

static void open_stream(dds_entity_t participant, struct stream* s, enum kind k, int robot) {
  char name[64];
  snprintf(name, sizeof name, topics[k].name, robot);
  s->kind = k;
  s->robot = robot;
  s->last_ns = -1;
  const dds_entity_t topic = bus_ok(PROGRAM, bus_topic(participant, topics[k].desc, name), name);
  // Our own history keeps every sample (keep all): the checks want each one. The writer's
  // depth is the profile's; a reader's is its own and needs not match.
  dds_qos_t* q = bus_qos(topics[k].profile, 0);
  s->reader = bus_ok(PROGRAM, dds_create_reader(participant, topic, q, NULL), name);
  dds_delete_qos(q);
}

// Waits until each reader has matched a writer (every topic has one in a run), at most
// timeout_s; a topic still without one is an error, and the run goes on without it.
static void wait_for_writers(struct stream* streams, int n, double timeout_s) {
  const dds_time_t deadline = dds_time() + (dds_time_t)(timeout_s * 1e9);
  int missing = n;
  while (missing > 0 && dds_time() < deadline) {
    missing = 0;
    for (int i = 0; i < n; ++i) {
      dds_subscription_matched_status_t st;
      if (dds_get_subscription_matched_status(streams[i].reader, &st) < 0 || st.current_count == 0) ++missing;
    }
    if (missing) dds_sleepfor(DDS_MSECS(10));
  }
  for (int i = 0; i < n && missing; ++i) {
    dds_subscription_matched_status_t st;
    if (dds_get_subscription_matched_status(streams[i].reader, &st) < 0 || st.current_count == 0)
      fail(&streams[i], "no writer matched within %g s", timeout_s);
  }
}

int main(int argc, char** argv) {
  int domain = -1;
  double timeout_s = 300, match_timeout_s = 30;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!strcmp(argv[i], "--domain")) domain = atoi(argv[i + 1]);
    else if (!strcmp(argv[i], "--robots")) run.robots = atoi(argv[i + 1]);
    else if (!strcmp(argv[i], "--timeout")) timeout_s = atof(argv[i + 1]);
    else if (!strcmp(argv[i], "--match-timeout")) match_timeout_s = atof(argv[i + 1]);
    else {
      fprintf(stderr, PROGRAM ": unknown option %s (usage: --domain D --robots N [--timeout S] [--match-timeout S])\n", argv[i]);
      return 2;
    }
  }
  if (domain < 0 || run.robots <= 0 || run.robots > MAX_ROBOTS) {
    fprintf(stderr, PROGRAM ": usage: --domain D --robots N (1..%d) [--timeout S] [--match-timeout S]\n", MAX_ROBOTS);
    return 2;
  }
  const dds_entity_t participant = bus_ok(PROGRAM, dds_create_participant((dds_domainid_t)domain, NULL, NULL), "participant");
  static struct stream streams[KINDS + 3 * MAX_ROBOTS];
  int n = 0;
  // The arena last: the world waits for a reader of it, and by then every other reader exists.
  const enum kind swarm[] = {CLOCK, STATUS, TRUTH, BEACONS, CLAIMS, ACKS};
  for (size_t k = 0; k < sizeof swarm / sizeof swarm[0]; ++k) open_stream(participant, &streams[n++], swarm[k], -1);
  for (int r = 0; r < run.robots; ++r)
    for (enum kind k = SENSORS; k <= STATE; ++k) open_stream(participant, &streams[n++], k, r);
  // Before the arena: every reader has its writer. The world starts once it sees our arena
  // reader; a reader whose writer we have not yet discovered would miss the first steps.
  wait_for_writers(streams, n, match_timeout_s);
  open_stream(participant, &streams[n++], ARENA, -1);

  const dds_entity_t ws = bus_ok(PROGRAM, dds_create_waitset(participant), "waitset");
  for (int i = 0; i < n; ++i) {
    dds_set_status_mask(streams[i].reader, DDS_DATA_AVAILABLE_STATUS);
    dds_waitset_attach(ws, streams[i].reader, i);
  }
  const dds_time_t start = dds_time();
  dds_time_t ended = 0;  // when the run's last status came; a little longer for the rest
  while (1) {
    dds_waitset_wait(ws, NULL, 0, DDS_MSECS(100));
    // The arena first: the stamps' checks need dt.
    take_all(&streams[n - 1]);
    for (int i = 0; i < n - 1; ++i) take_all(&streams[i]);
    const dds_time_t now = dds_time();
    if (!ended && run.phase >= 2) ended = now;
    if (ended && now - ended > DDS_SECS(2)) break;
    if (now - start > (dds_time_t)(timeout_s * 1e9)) {
      fprintf(stderr, PROGRAM ": no finished run within %g s (phase %d)\n", timeout_s, run.phase);
      ++run.errors;
      break;
    }
  }
  if (run.phase != 2) {
    fprintf(stderr, PROGRAM ": the run's last status has phase %d, not 2 (finished)\n", run.phase);
    ++run.errors;
  }
  // The final status counts the steps taken; the last ground truth is the pose before the last.
  if (run.truth_any && run.status_step != run.truth_step + 1) {
    fprintf(stderr, PROGRAM ": the final status is at step %llu, the last ground truth at %llu\n",
            (unsigned long long)run.status_step, (unsigned long long)run.truth_step);
    ++run.errors;
  }
  // One JSON line: samples per topic (the robots' topics added up, and the fewest of a robot),
  // the final status and targets, the errors.
  printf("{\"counts\":{");
  for (enum kind k = CLOCK; k < KINDS; ++k) {
    uint64_t total = 0, fewest = UINT64_MAX;
    for (int i = 0; i < n; ++i)
      if (streams[i].kind == k) {
        total += streams[i].count;
        if (streams[i].count < fewest) fewest = streams[i].count;
      }
    printf("%s\"%s\":%llu", k ? "," : "", kind_names[k], (unsigned long long)total);
    if (k >= SENSORS) printf(",\"%s_fewest\":%llu", kind_names[k], (unsigned long long)fewest);
    if (k == SENSORS || k == CMD) {
      uint64_t steps = UINT64_MAX;
      for (int i = 0; i < n; ++i)
        if (streams[i].kind == k && streams[i].steps < steps) steps = streams[i].steps;
      printf(",\"%s_steps_fewest\":%llu", kind_names[k], (unsigned long long)steps);
    }
  }
  printf("},\"phase\":%d,\"step\":%llu,\"last_truth_step\":%llu,\"claims_accepted\":%llu,\"found\":[",
         run.phase, (unsigned long long)run.status_step, (unsigned long long)run.truth_step,
         (unsigned long long)run.claims_accepted);
  for (int i = 0; i < run.targets && i < MAX_TARGETS; ++i) printf("%s%s", i ? "," : "", run.found[i] ? "true" : "false");
  printf("],\"found_by\":[");
  for (int i = 0; i < run.targets && i < MAX_TARGETS; ++i) printf("%s%d", i ? "," : "", run.found_by[i]);
  printf("],\"errors\":%llu}\n", (unsigned long long)run.errors);
  fflush(stdout);
  dds_delete(participant);
  return run.errors ? 1 : 0;
}
