#pragma once
// A tap on a running swarm: joins the bus, discovers every topic its writers publish, takes
// their raw CDR payloads and hands them to sinks (the MCAP recorder, the live view). Times are
// simulated: a message that starts with a stamp (Header or Time) is timed by it, any other by
// the newest stamp seen so far.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include "levyswarm/bus/participant.h"
#include "levyswarm/record/mcap_writer.h"

namespace levyswarm::record {

struct TapStats {
  uint64_t messages = 0;        ///< handed to the sinks
  uint64_t topics = 0;          ///< topics subscribed
  uint64_t without_schema = 0;  ///< topics whose type has no IDL in idl/
};

/// One topic of the tap.
struct TapChannel {
  std::string topic;
  std::string dds_type;      ///< e.g. "levyswarm_msgs::msg::dds_::GroundTruth_"
  std::string ros_name;      ///< e.g. "levyswarm_msgs/msg/GroundTruth"; empty if not ROS-named
  bool reliable = false;     ///< the writer's reliability
  bool transient_local = false;
  int index = 0;             ///< 0, 1, ... in order of discovery
};

/// Receives the tap's topics and messages, on DDS threads, one call at a time.
class TapSink {
 public:
  virtual ~TapSink() = default;
  virtual void on_channel(const TapChannel& channel) = 0;
  /// bytes: the encapsulation header and CDR; log_time_ns: simulated time.
  virtual void on_message(const TapChannel& channel, int64_t log_time_ns, std::string_view bytes) = 0;
};

/// Writes what a tap hears to an MCAP file.
class McapSink : public TapSink {
 public:
  explicit McapSink(const std::filesystem::path& file) : writer_(file) {}
  void on_channel(const TapChannel& channel) override;
  void on_message(const TapChannel& channel, int64_t log_time_ns, std::string_view bytes) override;
  /// Finishes the file (summary, fsync, rename); throws the first write error, if any.
  void close();
  uint64_t messages() const { return writer_.message_count(); }
  /// A channel that is not on the bus (the Foxglove scene, built by another sink of the same
  /// tap): its own schema and message encoding; returns the id for write_extra. Call it from a
  /// sink's callback, as the tap calls sinks one at a time.
  uint16_t add_extra_channel(const std::string& topic, const std::string& message_encoding,
                             const std::string& schema_name, const std::string& schema_encoding,
                             const std::string& schema);
  void write_extra(uint16_t channel_id, int64_t log_time_ns, std::string_view bytes);

 private:
  McapWriter writer_;
  std::map<uint16_t, uint32_t> extra_sequences_;
  std::map<std::string, uint16_t> schema_ids_;
  std::vector<uint16_t> channel_ids_;  // by TapChannel::index
  std::vector<uint32_t> sequences_;
  std::string error_;
};

// The tap hears discovery as its participant's listener, and each topic's data through that
// topic's reader's own listener.
class BusTap : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  /// Joins the bus (bus.name defaults to "tap") and feeds sinks (which must outlive the tap).
  /// Throws bus::BusError with one line.
  BusTap(bus::BusOptions bus, std::vector<TapSink*> sinks);
  /// hold_arena: rt/swarm/arena is not subscribed until release_arena(), so that a world
  /// started with --observers waits for it (e.g. until a Foxglove client has connected).
  BusTap(bus::BusOptions bus, std::vector<TapSink*> sinks, bool hold_arena);
  void release_arena() { arena_held_ = false; }
  ~BusTap() override;
  BusTap(const BusTap&) = delete;
  BusTap& operator=(const BusTap&) = delete;

  /// Hands what the readers still hold to the sinks, then stops. Idempotent.
  void close();
  TapStats stats();
  /// rt/swarm/status has said the run finished or failed.
  bool swarm_finished() const { return swarm_finished_; }

  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* p,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;

 private:
  struct Discovered {
    std::string topic;
    std::string type;
    bool reliable = false;
    bool transient_local = false;
  };
  struct Subscription {
    TapChannel channel;
    bool stamped = false;  ///< timed by its leading stamp
    bool status = false;   ///< rt/swarm/status
    bool beacons = false;  ///< rt/swarm/beacons
    std::unique_ptr<bus::OnData> listener;
    eprosima::fastdds::dds::DataReader* reader = nullptr;  ///< null until made
  };
  void subscribe_pending();
  bool ready_to_subscribe(const std::string& topic);
  void take(const Subscription& sub, eprosima::fastdds::dds::DataReader* reader);
  void note_status(const std::string& bytes);

  std::mutex pending_mutex_;  // only around pending_: taken inside Fast DDS's discovery
  std::vector<Discovered> pending_;
  std::map<std::string, bool> known_topics_;  // the subscribing thread's own
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point beacons_subscribed_;  // when the beacons' reader was made
  std::mutex mutex_;  // subscriptions, sinks, stats
  std::map<std::string, Subscription> subscriptions_;  // by topic; a node never moves
  std::vector<TapSink*> sinks_;
  int64_t latest_ns_ = 0;
  TapStats stats_;
  bool closed_ = false;

  std::unique_ptr<bus::Participant> participant_;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::atomic<bool> stop_{false};
  std::atomic<bool> swarm_finished_{false};
  std::atomic<bool> beacons_heard_{false};  // a beacon state has arrived
  std::atomic<bool> arena_held_{false};
  std::thread thread_;
};

}  // namespace levyswarm::record
