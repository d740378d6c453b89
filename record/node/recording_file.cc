#include "recording_file.h"

#include <cstdio>
#include <cstring>

#include "levyswarm/bus/topics.h"
#include "levyswarm_msgs/msg/ArenaPubSubTypes.h"

namespace levyswarm::record {

namespace {

// The run's time limit (s) from its first recorded rt/swarm/arena, or a negative number.
double recorded_time_limit_s(const McapReader& reader) {
  for (const auto& m : reader.messages()) {
    const auto ch = reader.channels().find(m.channel_id);
    if (ch == reader.channels().end() || ch->second.topic != bus::kArenaTopic) continue;
    levyswarm_msgs::msg::ArenaPubSubType type;
    levyswarm_msgs::msg::Arena arena;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(m.data.size()));
    std::memcpy(payload.data, m.data.data(), m.data.size());
    payload.length = static_cast<uint32_t>(m.data.size());
    if (type.deserialize(&payload, &arena)) return arena.max_time();
  }
  return -1;
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

std::string describe_recovered(const McapReader& reader) {
  const auto& s = reader.statistics();
  const double t0 = static_cast<double>(s.message_start_ns) * 1e-9;
  const double t1 = static_cast<double>(s.message_end_ns) * 1e-9;
  std::string line = std::to_string(s.message_count) + " messages, t = " + fixed(t0, 2) + " .. " + fixed(t1, 2) +
                     " simulated s";
  if (const double limit = recorded_time_limit_s(reader); limit > 0)
    line += " of the run's time limit " + fixed(limit, 2) + " s";
  line += " (" + std::to_string(reader.read_bytes()) + " of " + std::to_string(reader.file_bytes()) +
          " bytes readable; how many messages the whole run had is not known)";
  return line;
}

OpenedRecording open_recording(const std::filesystem::path& file, bool allow_partial) {
  OpenedRecording r;
  // A complete file is read strictly; only a file without its end is read again as a partial.
  try {
    r.reader = std::make_unique<McapReader>(file, false);
    return r;
  } catch (const BadRecording&) {
    auto partial = std::make_unique<McapReader>(file, true);  // throws for other faults again
    if (partial->complete()) throw;
    const std::string what = describe_recovered(*partial);
    if (!allow_partial)
      throw BadRecording(file.string() + ": truncated recording (no summary or footer); --allow-partial uses what "
                         "can be recovered: " + what);
    r.partial_note = file.string() + " is truncated: recovered " + what;
    r.reader = std::move(partial);
    return r;
  }
}

}  // namespace levyswarm::record
