#include "raw_type.h"

#include <cstring>

#include <fastdds/rtps/common/SerializedPayload.h>

namespace levyswarm::record {

RawPubSubType::RawPubSubType(const std::string& type_name) {
  setName(type_name.c_str());
  m_typeSize = kMaxBytes;
  m_isGetKeyDefined = false;  // the bus's types are keyless
}

bool RawPubSubType::serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) {
  const auto* s = static_cast<RawSample*>(data);
  if (s->bytes.size() < 4 || s->bytes.size() > payload->max_size) return false;
  std::memcpy(payload->data, s->bytes.data(), s->bytes.size());
  payload->length = static_cast<uint32_t>(s->bytes.size());
  payload->encapsulation = (static_cast<unsigned char>(s->bytes[1]) & 1u) ? CDR_LE : CDR_BE;
  return true;
}

bool RawPubSubType::deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) {
  auto* s = static_cast<RawSample*>(data);
  s->bytes.assign(reinterpret_cast<const char*>(payload->data), payload->length);
  return true;
}

std::function<uint32_t()> RawPubSubType::getSerializedSizeProvider(void* data) {
  const auto size = static_cast<uint32_t>(static_cast<RawSample*>(data)->bytes.size());
  return [size] { return size; };
}

void* RawPubSubType::createData() { return new RawSample(); }

void RawPubSubType::deleteData(void* data) { delete static_cast<RawSample*>(data); }

bool RawPubSubType::getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) { return false; }

}  // namespace levyswarm::record
