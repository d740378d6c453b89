// Robot <id>'s brain in Cyclone DDS: the lockstep contract of agents/node/agent_node.cc from
// another vendor. Each rt/robot_<id>/sensors frame of a new step is answered by one
// geometry_msgs TwistStamped on rt/robot_<id>/cmd_motion whose header.stamp is the frame's
// (that is how the world knows the step it answers); the newest frame again means the command
// was lost, so the same command is sent again. Its own controller: forward at --speed, and a
// turn away from whatever the front IR sensors see. The run ends with rt/swarm/status's phase
// finished (2) or failed (3); one JSON line says what was answered.
//
//   cyclone_controller --domain D --id I [--speed M/S] [--timeout S]
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bus.h"
#include "geometry_msgs/msg/TwistStamped.h"
#include "levyswarm_msgs/msg/RunStatus.h"
#include "levyswarm_msgs/msg/Sensors.h"

#define PROGRAM "cyclone_controller"

// Forward unless an IR sensor in front (|angle| <= 60 deg: the first two and the last of the
// six in the paper's layout) sees something nearer than half its range; then turn on the spot,
// away from the nearer side.
static void control(const levyswarm_msgs_msg_Sensors* m, double speed_mps, double* v, double* w) {
  const uint32_t n = m->ir_ranges._length;
  const double* ir = m->ir_ranges._buffer;
  const double near = 0.5 * m->ir_max_range;
  const double front = n > 0 ? ir[0] : m->ir_max_range;
  const double left = n > 1 ? ir[1] : m->ir_max_range;
  const double right = n > 1 ? ir[n - 1] : m->ir_max_range;
  *v = speed_mps;
  *w = 0.0;
  if (front < near || left < near || right < near) {
    *v = 0.0;
    *w = left < right ? -2.0 : 2.0;  // rad/s, counter-clockwise positive
  }
}

int main(int argc, char** argv) {
  int domain = -1, id = -1;
  double speed = 0.3, timeout_s = 600;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!strcmp(argv[i], "--domain")) domain = atoi(argv[i + 1]);
    else if (!strcmp(argv[i], "--id")) id = atoi(argv[i + 1]);
    else if (!strcmp(argv[i], "--speed")) speed = atof(argv[i + 1]);
    else if (!strcmp(argv[i], "--timeout")) timeout_s = atof(argv[i + 1]);
    else {
      fprintf(stderr, PROGRAM ": unknown option %s (usage: --domain D --id I [--speed M/S] [--timeout S])\n", argv[i]);
      return 2;
    }
  }
  if (domain < 0 || id < 0) {
    fprintf(stderr, PROGRAM ": usage: --domain D --id I [--speed M/S] [--timeout S]\n");
    return 2;
  }
  char sensors_name[64], cmd_name[64], frame_id[32];
  snprintf(sensors_name, sizeof sensors_name, "rt/robot_%d/sensors", id);
  snprintf(cmd_name, sizeof cmd_name, "rt/robot_%d/cmd_motion", id);
  snprintf(frame_id, sizeof frame_id, "robot_%d", id);

  const dds_entity_t participant = bus_ok(PROGRAM, dds_create_participant((dds_domainid_t)domain, NULL, NULL), "participant");
  // The world's barrier waits for both: our command writer and our sensors reader matched.
  // Best effort both ways: a reliable reader of the sensors would never match the world's
  // best-effort writer.
  dds_qos_t* lockstep = bus_qos(BUS_LOCKSTEP, 1);
  dds_qos_t* state = bus_qos(BUS_STATE, 1);
  const dds_entity_t cmd = bus_ok(PROGRAM, dds_create_writer(participant,
      bus_ok(PROGRAM, bus_topic(participant, &geometry_msgs_msg_TwistStamped_desc, cmd_name), cmd_name),
      lockstep, NULL), cmd_name);
  const dds_entity_t status = bus_ok(PROGRAM, dds_create_reader(participant,
      bus_ok(PROGRAM, bus_topic(participant, &levyswarm_msgs_msg_RunStatus_desc, "rt/swarm/status"), "rt/swarm/status"),
      state, NULL), "rt/swarm/status");
  const dds_entity_t sensors = bus_ok(PROGRAM, dds_create_reader(participant,
      bus_ok(PROGRAM, bus_topic(participant, &levyswarm_msgs_msg_Sensors_desc, sensors_name), sensors_name),
      lockstep, NULL), sensors_name);
  dds_delete_qos(lockstep);
  dds_delete_qos(state);

  const dds_entity_t ws = bus_ok(PROGRAM, dds_create_waitset(participant), "waitset");
  dds_set_status_mask(sensors, DDS_DATA_AVAILABLE_STATUS);
  dds_set_status_mask(status, DDS_DATA_AVAILABLE_STATUS);
  dds_waitset_attach(ws, sensors, 0);
  dds_waitset_attach(ws, status, 1);

  geometry_msgs_msg_TwistStamped last = {0};
  last.header.frame_id = frame_id;
  int answered_any = 0, phase = -1;
  uint64_t last_step = 0, frames = 0, repeats = 0, stale = 0, turns = 0, bad = 0;
  const dds_time_t start = dds_time();
  while (phase < 2) {
    dds_waitset_wait(ws, NULL, 0, DDS_MSECS(200));
    void* sample = NULL;
    dds_sample_info_t info;
    while (dds_take(sensors, &sample, &info, 1, 1) == 1) {
      if (info.valid_data) {
        const levyswarm_msgs_msg_Sensors* m = sample;
        if (answered_any && m->step <= last_step) {
          // A resend: our command was lost; the same answer again. Older: nothing.
          if (m->step == last_step) {
            ++repeats;
            dds_write(cmd, &last);
          } else {
            ++stale;
          }
        } else if (!(m->dt > 0) || m->header.stamp.nanosec >= 1000000000u) {
          ++bad;  // unanswered: the world holds the body for the step
        } else {
          double v, w;
          control(m, speed, &v, &w);
          turns += w != 0.0;
          last.header.stamp = m->header.stamp;
          last.twist.linear.x = v;
          last.twist.angular.z = w;
          dds_write(cmd, &last);
          answered_any = 1;
          last_step = m->step;
          ++frames;
        }
      }
      dds_return_loan(sensors, &sample, 1);
      sample = NULL;
    }
    while (dds_take(status, &sample, &info, 1, 1) == 1) {
      if (info.valid_data) phase = ((const levyswarm_msgs_msg_RunStatus*)sample)->phase;
      dds_return_loan(status, &sample, 1);
      sample = NULL;
    }
    if (dds_time() - start > (dds_time_t)(timeout_s * 1e9)) {
      fprintf(stderr, PROGRAM ": the run did not end within %g s (phase %d)\n", timeout_s, phase);
      break;
    }
  }
  printf("{\"robot\":%d,\"phase\":%d,\"frames\":%llu,\"last_step\":%llu,\"repeats\":%llu,"
         "\"stale\":%llu,\"bad\":%llu,\"turns\":%llu}\n",
         id, phase, (unsigned long long)frames, (unsigned long long)last_step,
         (unsigned long long)repeats, (unsigned long long)stale, (unsigned long long)bad,
         (unsigned long long)turns);
  fflush(stdout);
  dds_delete(participant);
  return phase == 2 ? 0 : 1;
}
