#pragma once
// A DDS type that keeps a sample's serialized bytes as they are on the wire: the 4-byte
// encapsulation header and the CDR stream, which is what MCAP's "cdr" message encoding holds.
// It matches writers and readers of the named type (Fast DDS matches by type name).

#include <cstdint>
#include <string>

#include <fastdds/dds/topic/TopicDataType.hpp>

namespace levyswarm::record {

struct RawSample {
  std::string bytes;  ///< encapsulation header + CDR
};

class RawPubSubType : public eprosima::fastdds::dds::TopicDataType {
 public:
  /// type_name as on the bus, e.g. "levyswarm_msgs::msg::dds_::GroundTruth_".
  explicit RawPubSubType(const std::string& type_name);
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override;

  /// Largest payload accepted, in bytes.
  static constexpr uint32_t kMaxBytes = 16u << 20;
};

}  // namespace levyswarm::record
