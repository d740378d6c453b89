#include "bus.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

dds_entity_t bus_topic(dds_entity_t participant, const dds_topic_descriptor_t* desc,
                       const char* name) {
  // "a::msg::T" -> "a::msg::dds_::T_"
  const char* tn = desc->m_typename;
  const char* last = strrchr(tn, ':');
  char ros[256];
  if (!last || snprintf(ros, sizeof ros, "%.*s:dds_::%s_", (int)(last - tn), tn, last + 1) >=
                   (int)sizeof ros) {
    fprintf(stderr, "bus: cannot make a ROS 2 type name of %s\n", tn);
    exit(1);
  }
  dds_topic_descriptor_t d = *desc;  // Cyclone copies what it needs of it
  d.m_typename = ros;
  return dds_create_topic(participant, &d, name, NULL, NULL);
}

dds_qos_t* bus_qos(enum bus_profile profile, int32_t history_depth) {
  dds_qos_t* q = dds_create_qos();
  if (profile == BUS_LOCKSTEP) {
    dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  } else {
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  }
  if (history_depth > 0) dds_qset_history(q, DDS_HISTORY_KEEP_LAST, history_depth);
  else dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q, 1, &xcdr1);
  return q;
}

int64_t bus_stamp_ns(int32_t sec, uint32_t nanosec) {
  return (int64_t)sec * 1000000000 + (int64_t)nanosec;
}

dds_entity_t bus_ok(const char* program, dds_entity_t rc, const char* what) {
  if (rc < 0) {
    fprintf(stderr, "%s: %s: %s\n", program, what, dds_strretcode(rc));
    exit(1);
  }
  return rc;
}
