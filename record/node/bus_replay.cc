#include "bus_replay.h"

#include <chrono>
#include <map>
#include <stdexcept>
#include <thread>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>

#include "levyswarm/record/mcap_reader.h"
#include "levyswarm/record/ros_schemas.h"
#include "raw_type.h"

namespace levyswarm::record {

namespace dds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

ReplayStats replay(const McapReader& reader, bus::BusOptions bo, const ReplayOptions& o,
                   const std::atomic<bool>& stop) {
  if (o.rate < 0) throw std::runtime_error("replay rate must be >= 0");
  if (bo.name.empty()) bo.name = "replay";
  bus::Participant participant(bo);
  auto* dp = participant.get();
  dds::Publisher* publisher = dp->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  if (!publisher) throw bus::BusError("replay: cannot create a DDS publisher");

  ReplayStats stats;
  std::map<uint16_t, dds::DataWriter*> writers;
  for (const auto& [id, ch] : reader.channels()) {
    std::string type;
    if (auto it = ch.metadata.find("dds_type"); it != ch.metadata.end()) type = it->second;
    if (type.empty() && reader.schemas().count(ch.schema_id))
      type = dds_type_of_ros_name(reader.schemas().at(ch.schema_id).name);
    if (ch.message_encoding != "cdr" || type.empty()) {
      ++stats.skipped_channels;
      continue;
    }
    if (dp->find_type(type).empty()) {
      dds::TypeSupport ts(new RawPubSubType(type));
      ts.register_type(dp);
    }
    dds::Topic* topic = dp->create_topic(ch.topic, type, dds::TOPIC_QOS_DEFAULT);
    if (!topic) throw bus::BusError("replay: cannot create topic " + ch.topic);
    auto md = [&](const char* key) {
      auto it = ch.metadata.find(key);
      return it == ch.metadata.end() ? std::string() : it->second;
    };
    dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
    qos.reliability().kind =
        md("reliability") == "best_effort" ? dds::BEST_EFFORT_RELIABILITY_QOS : dds::RELIABLE_RELIABILITY_QOS;
    qos.durability().kind =
        md("durability") == "volatile" ? dds::VOLATILE_DURABILITY_QOS : dds::TRANSIENT_LOCAL_DURABILITY_QOS;
    qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = 64;
    qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE;
    qos.data_sharing().off();
    qos.publish_mode().kind = dds::ASYNCHRONOUS_PUBLISH_MODE;
    dds::DataWriter* w = publisher->create_datawriter(topic, qos);
    if (!w) throw bus::BusError("replay: cannot create a writer on " + ch.topic);
    writers[id] = w;
    ++stats.channels;
  }

  // Optionally wait until every topic has a reader (a recorder or viewer started alongside).
  const auto wait_until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(o.wait_for_readers_s));
  while (!stop && Clock::now() < wait_until) {
    bool all = true;
    for (const auto& [id, w] : writers) {
      dds::PublicationMatchedStatus s;
      w->get_publication_matched_status(s);
      all = all && s.current_count > 0;
    }
    if (all) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  RawSample sample;
  const auto start = Clock::now();
  const uint64_t t0 = reader.messages().empty() ? 0 : reader.statistics().message_start_ns;
  for (const auto& m : reader.messages()) {
    if (stop) break;
    auto it = writers.find(m.channel_id);
    if (it == writers.end()) {
      ++stats.skipped_messages;
      continue;
    }
    if (o.rate > 0 && m.log_time_ns > t0) {
      const auto due = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                                   static_cast<double>(m.log_time_ns - t0) * 1e-9 / o.rate));
      while (!stop && Clock::now() < due)
        std::this_thread::sleep_until(std::min(due, Clock::now() + std::chrono::milliseconds(50)));
    }
    sample.bytes.assign(m.data);
    if (it->second->write(&sample)) ++stats.messages;
  }
  // Let the asynchronous writers deliver what is queued before the participant goes.
  for (const auto& [id, w] : writers) w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  return stats;
}

}  // namespace levyswarm::record
