#include "bus_tap.h"

#include <chrono>
#include <cstring>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>

#include "levyswarm/bus/topics.h"
#include "levyswarm/record/ros_schemas.h"
#include "levyswarm_msgs/msg/RunStatusPubSubTypes.h"
#include "raw_type.h"

namespace levyswarm::record {

namespace dds = eprosima::fastdds::dds;

void McapSink::on_channel(const TapChannel& c) {
  if (!error_.empty()) return;
  try {
    uint16_t schema_id = 0;
    if (const auto schema = ros2idl_schema(c.ros_name)) {
      auto it = schema_ids_.find(schema->name);
      if (it == schema_ids_.end())
        it = schema_ids_.emplace(schema->name, writer_.add_schema(schema->name, schema->encoding, schema->data)).first;
      schema_id = it->second;
    }
    const uint16_t id = writer_.add_channel(
        schema_id, c.topic, "cdr",
        {{"dds_type", c.dds_type},
         {"reliability", c.reliable ? "reliable" : "best_effort"},
         {"durability", c.transient_local ? "transient_local" : "volatile"}});
    if (channel_ids_.size() <= static_cast<std::size_t>(c.index)) {
      channel_ids_.resize(c.index + 1, 0);
      sequences_.resize(c.index + 1, 0);
    }
    channel_ids_[c.index] = id;
  } catch (const std::exception& e) {
    error_ = e.what();
  }
}

void McapSink::on_message(const TapChannel& c, int64_t t, std::string_view bytes) {
  if (!error_.empty() || static_cast<std::size_t>(c.index) >= channel_ids_.size()) return;
  try {
    writer_.write(channel_ids_[c.index], sequences_[c.index]++, static_cast<uint64_t>(t),
                  static_cast<uint64_t>(t), bytes);
  } catch (const std::exception& e) {
    // A DDS thread must not throw: the error ends the recording and close() reports it.
    error_ = e.what();
  }
}

uint16_t McapSink::add_extra_channel(const std::string& topic, const std::string& message_encoding,
                                     const std::string& schema_name, const std::string& schema_encoding,
                                     const std::string& schema) {
  if (!error_.empty()) return 0;
  try {
    const uint16_t schema_id = writer_.add_schema(schema_name, schema_encoding, schema);
    const uint16_t id = writer_.add_channel(schema_id, topic, message_encoding, {});
    extra_sequences_[id] = 0;
    return id;
  } catch (const std::exception& e) {
    error_ = e.what();
    return 0;
  }
}

void McapSink::write_extra(uint16_t id, int64_t t, std::string_view bytes) {
  const auto it = extra_sequences_.find(id);
  if (!error_.empty() || it == extra_sequences_.end()) return;
  try {
    writer_.write(id, it->second++, static_cast<uint64_t>(t), static_cast<uint64_t>(t), bytes);
  } catch (const std::exception& e) {
    error_ = e.what();
  }
}

void McapSink::close() {
  if (!error_.empty()) throw std::runtime_error(error_);
  writer_.close();
}

BusTap::BusTap(bus::BusOptions bo, std::vector<TapSink*> sinks) : BusTap(std::move(bo), std::move(sinks), false) {}

BusTap::BusTap(bus::BusOptions bo, std::vector<TapSink*> sinks, bool hold_arena)
    : sinks_(std::move(sinks)), arena_held_(hold_arena) {
  if (bo.name.empty()) bo.name = "tap";
  bo.discovery_listener = this;
  bo.super_client = true;  // a tap has no endpoints of its own to be told about
  participant_ = std::make_unique<bus::Participant>(bo);
  subscriber_ = participant_->get()->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (!subscriber_) throw bus::BusError("cannot create a DDS subscriber");
  // Readers are made here, never in a discovery callback (Fast DDS's own threads).
  thread_ = std::thread([this] {
    while (!stop_) {
      subscribe_pending();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
}

BusTap::~BusTap() {
  close();
  participant_.reset();
}

void BusTap::on_publisher_discovery(dds::DomainParticipant*,
                                    eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) {
  if (info.status != eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
  Discovered d;
  d.topic = info.info.topicName().to_string();
  d.type = info.info.typeName().to_string();
  d.reliable = info.info.m_qos.m_reliability.kind == dds::RELIABLE_RELIABILITY_QOS;
  d.transient_local = info.info.m_qos.m_durability.kind != dds::VOLATILE_DURABILITY_QOS;
  std::lock_guard lock(pending_mutex_);
  pending_.push_back(std::move(d));
}

// A reader is matched by a remote writer only when the writer's participant has processed the
// reader's announcement, some time after the reader is made; a world that waits for its
// observers starts when they read the arena. So the arena is subscribed last: after the ground
// truth, the clock and the claims' topics, and after the beacon's first state has arrived, which
// proves that the beacon has matched this tap. The beacons' reader is made after the claims' and
// the acks' readers: the beacon processes the tap's announcements in order, so its acks writer
// has matched too by then (under load, or with a short run, the beacon's topics were recorded
// empty: the run ended before its writers found this tap). A bus without some of these (a replay
// of part of a run) waits 5 s at most for each.
bool BusTap::ready_to_subscribe(const std::string& topic) {
  const auto now = std::chrono::steady_clock::now();
  const auto waited = [&](std::chrono::steady_clock::time_point since) {
    return now - since >= std::chrono::seconds(5);
  };
  const auto known = [&](const char* t) { return known_topics_.count(t) > 0; };
  if (topic == bus::kBeaconsTopic)
    return (known(bus::kClaimsTopic) && known(bus::kClaimAcksTopic)) || waited(start_);
  if (topic != bus::kArenaTopic) return true;
  if (arena_held_) return false;
  const bool rest_known = known(bus::kGroundTruthTopic) && known(bus::kClockTopic) && known(bus::kBeaconsTopic) &&
                          known(bus::kClaimsTopic) && known(bus::kClaimAcksTopic);
  if (!rest_known) return waited(start_);
  return beacons_heard_ || waited(beacons_subscribed_);
}

void BusTap::subscribe_pending() {
  std::vector<Discovered> todo;
  {
    std::lock_guard lock(pending_mutex_);
    todo.swap(pending_);
  }
  std::vector<Discovered> later;
  for (const auto& d : todo) {
    if (stop_) return;
    if (known_topics_.count(d.topic)) continue;  // one reader per topic: the first writer decides
    if (!ready_to_subscribe(d.topic)) {
      later.push_back(d);
      continue;
    }
    known_topics_[d.topic] = true;
    if (d.topic == bus::kBeaconsTopic) beacons_subscribed_ = std::chrono::steady_clock::now();
    // Fast DDS calls on_publisher_discovery with its discovery lock held, and creating a reader
    // takes that lock: nothing here holds mutex_ while it talks to Fast DDS.
    auto* dp = participant_->get();
    if (dp->find_type(d.type).empty()) {
      dds::TypeSupport type(new RawPubSubType(d.type));
      if (type.register_type(dp) != ReturnCode_t::RETCODE_OK) continue;
    }
    dds::Topic* topic = dp->create_topic(d.topic, d.type, dds::TOPIC_QOS_DEFAULT);
    if (!topic) continue;
    dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
    qos.reliability().kind = d.reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
    qos.durability().kind = d.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
    qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = 256;
    // Payloads of any size, allocated as they come (the raw type has no fixed size).
    qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE;
    qos.data_sharing().off();
    Subscription* sub = nullptr;
    {
      std::lock_guard lock(mutex_);
      if (closed_) return;
      sub = &subscriptions_[d.topic];
      sub->channel.topic = d.topic;
      sub->channel.dds_type = d.type;
      sub->channel.ros_name = ros_name_of_dds_type(d.type);
      sub->channel.reliable = d.reliable;
      sub->channel.transient_local = d.transient_local;
      const auto schema = ros2idl_schema(sub->channel.ros_name);
      sub->stamped = schema && schema->starts_with_stamp;
      sub->status = d.topic == bus::kStatusTopic;
      sub->beacons = d.topic == bus::kBeaconsTopic;
      sub->channel.index = static_cast<int>(stats_.topics);
      if (!schema) ++stats_.without_schema;
      ++stats_.topics;
      for (auto* s : sinks_) s->on_channel(sub->channel);
      sub->listener = std::make_unique<bus::OnData>([this, sub](dds::DataReader* r) { take(*sub, r); });
    }
    // Its listener from the first moment: nothing arrives unheard (transient local history
    // comes at once), and only the listener takes (bus::OnData).
    dds::DataReader* reader =
        subscriber_->create_datareader(topic, qos, sub->listener.get(), dds::StatusMask::data_available());
    std::lock_guard lock(mutex_);
    sub->reader = reader;
  }
  if (!later.empty()) {
    std::lock_guard lock(pending_mutex_);
    pending_.insert(pending_.end(), later.begin(), later.end());
  }
}

// Takes with no lock of ours held: Fast DDS holds the reader's while it calls the listener,
// and close() takes from its own thread (see bus::OnData).
void BusTap::take(const Subscription& sub, dds::DataReader* reader) {
  RawSample sample;
  dds::SampleInfo info;
  while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    std::lock_guard lock(mutex_);
    if (closed_) return;
    int64_t t = latest_ns_;
    if (sub.stamped) {
      if (const auto s = leading_stamp_ns(sample.bytes)) t = *s;
    }
    latest_ns_ = std::max(latest_ns_, t);
    for (auto* s : sinks_) s->on_message(sub.channel, t, sample.bytes);
    ++stats_.messages;
    if (sub.status) note_status(sample.bytes);
    if (sub.beacons) beacons_heard_ = true;
  }
}

void BusTap::note_status(const std::string& bytes) {
  levyswarm_msgs::msg::RunStatusPubSubType type;
  levyswarm_msgs::msg::RunStatus status;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  if (!type.deserialize(&payload, &status)) return;
  const auto phase = static_cast<bus::RunPhase>(status.phase());
  if (phase == bus::RunPhase::kFinished || phase == bus::RunPhase::kFailed) swarm_finished_ = true;
}

void BusTap::close() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  std::vector<std::pair<dds::DataReader*, const Subscription*>> readers;
  {
    std::lock_guard lock(mutex_);
    if (closed_) return;
    for (const auto& [topic, s] : subscriptions_)
      if (s.reader) readers.emplace_back(s.reader, &s);
  }
  // No more callbacks; then whatever the readers still hold goes to the sinks (after a callback
  // still running, which holds the reader).
  for (auto [r, s] : readers) {
    r->set_listener(nullptr);
    take(*s, r);
  }
  std::lock_guard lock(mutex_);
  closed_ = true;
}

TapStats BusTap::stats() {
  std::lock_guard lock(mutex_);
  return stats_;
}

}  // namespace levyswarm::record
