// What a non-Fast-DDS peer needs to talk to levyswarm's bus (Cyclone DDS 0.10, C API): the
// ROS 2 type names, the QoS of each topic's profile in config/dds_profiles.xml, and XCDR1.
#pragma once

#include <stdint.h>

#include "dds/dds.h"

// One topic of the bus with the ROS 2 type name Fast DDS uses (fastddsgen -typeros2):
// "pkg::msg::Type" becomes "pkg::msg::dds_::Type_". idlc names it without "dds_::" and "_";
// without this, Fast DDS sees another type and never matches.
dds_entity_t bus_topic(dds_entity_t participant, const dds_topic_descriptor_t* desc,
                       const char* name);

// The profiles of config/dds_profiles.xml. Every one of them asks for XCDR1: Fast DDS 2.9
// matches a writer that offers only XCDR2 and then drops all it sends.
enum bus_profile {
  BUS_LOCKSTEP,  // sensors, cmd_motion: best effort, volatile
  BUS_EVENTS,    // ground truth, claims, acks: reliable, transient local
  BUS_STATE,     // clock, status, beacons, arena, robot state: reliable, transient local
};
// history_depth: the reader's or writer's own history (0: keep all).
dds_qos_t* bus_qos(enum bus_profile profile, int32_t history_depth);

// Seconds of a builtin_interfaces Time, and its nanoseconds as one integer.
int64_t bus_stamp_ns(int32_t sec, uint32_t nanosec);

// Prints "<program>: <what>" on stderr and exits 1 when rc is a DDS error.
dds_entity_t bus_ok(const char* program, dds_entity_t rc, const char* what);
