#pragma once
// The one codec between a robot's in-memory frame and command (agents/sensor_frame.h) and their
// bus messages (STYLE.md item 16). The world, the agent and the bridge convert here and nowhere
// else; tests/unit/codec/codec_test.cc round-trips every field. Checking a sample is the bus's
// (levyswarm/bus/sample_check.h): decode after the check says it is fit.

#include <string>

#include "builtin_interfaces/msg/Time.h"
#include "geometry_msgs/msg/TwistStamped.h"
#include "levyswarm/agents/sensor_frame.h"
#include "levyswarm_msgs/msg/Sensors.h"

namespace levyswarm::codec {

/// rt/robot_<id>/sensors from a body's frame. stamp is the body's clock for f.time_s: the
/// lockstep's step stamp (exact nanoseconds), or a real body's wall time; frame_id "robot_<id>".
/// m's sequences keep their capacity (a world writes one message per robot and step).
void to_msg(const agents::SensorFrame& f, const builtin_interfaces::msg::Time& stamp,
            const std::string& frame_id, levyswarm_msgs::msg::Sensors& m);

/// The frame a brain acts on; time_s is read from the stamp. f's vectors keep their capacity.
void from_msg(const levyswarm_msgs::msg::Sensors& m, agents::SensorFrame& f);

/// rt/robot_<id>/cmd_motion from a brain's answer; stamp is the stamp of the frame it answers.
/// held is not sent: a held command is one that never arrived.
void to_msg(const agents::BodyCommand& c, const builtin_interfaces::msg::Time& stamp,
            const std::string& frame_id, geometry_msgs::msg::TwistStamped& m);

/// The body command as sent (bus::check_command says whether to obey it).
agents::BodyCommand from_msg(const geometry_msgs::msg::TwistStamped& m);

}  // namespace levyswarm::codec
