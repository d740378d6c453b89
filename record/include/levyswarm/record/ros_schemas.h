#pragma once
// The schemas of the bus's types for MCAP, from the IDL in idl/ (embedded at build time), and
// the few facts about a CDR payload a recorder needs without decoding it.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace levyswarm::record {

struct RosSchema {
  std::string name;      ///< ROS resource name, e.g. "levyswarm_msgs/msg/GroundTruth"
  std::string encoding;  ///< "ros2idl"
  /// The type's IDL, then each IDL it includes (recursively, once), each after a line of 80
  /// '=' and a line "IDL: <resource name>", as the MCAP registry's ros2idl encoding says.
  std::string data;
  /// The struct's first member is a std_msgs/Header or a builtin_interfaces/Time (then the
  /// payload starts with a stamp).
  bool starts_with_stamp = false;
};

/// "levyswarm_msgs::msg::dds_::GroundTruth_" -> "levyswarm_msgs/msg/GroundTruth"; empty if the
/// name is not a ROS 2 DDS type name.
std::string ros_name_of_dds_type(std::string_view dds_type_name);
/// The inverse.
std::string dds_type_of_ros_name(std::string_view ros_name);

/// The schema of a ROS resource name whose IDL is in idl/; nullopt otherwise.
std::optional<RosSchema> ros2idl_schema(std::string_view ros_name);

/// The stamp (builtin_interfaces/Time) at the start of a CDR payload (4-byte encapsulation
/// header, then sec and nanosec), in nanoseconds; nullopt if too short or a negative time.
std::optional<int64_t> leading_stamp_ns(std::string_view cdr);

}  // namespace levyswarm::record
