#pragma once
// Foxglove's side of a run: a tap sink that puts every bus topic on a Foxglove server (its ROS 2
// schema, the CDR bytes as the bus carries them) beside the 3D scene and the clock; the same for
// a recording; and a tap sink that adds the scene to an MCAP recording.

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

#include "bus_tap.h"
#include "levyswarm/record/mcap_reader.h"
#include "levyswarm/view/foxglove_scene.h"
#include "levyswarm/view/foxglove_server.h"

namespace levyswarm::view::foxglove {

/// "rt/swarm/ground_truth" -> "/swarm/ground_truth" (the ROS 2 name, as `ros2 topic list` and
/// foxglove_bridge show it); a name without the "rt/" prefix as it is.
std::string ros_topic_name(std::string_view dds_topic);

/// The newest message of each latched (transient local) channel, for a client that subscribes
/// after it came, as a ROS 2 subscriber of such a topic gets it; and the scene so far.
class Latched {
 public:
  void keep(uint32_t channel_id, uint64_t time_ns, std::string_view bytes);
  void mark(uint32_t channel_id);  ///< a latched channel
  bool latched(uint32_t channel_id) const;
  /// Sends what a new subscriber of channel_id needs at once (server.on_subscribe's callback).
  void greet(uint32_t channel_id, const std::function<void(uint64_t, std::string_view)>& send) const;
  void set_scene(uint32_t scene_channel_id, const SceneStream* scene) {
    scene_channel_ = scene_channel_id;
    scene_ = scene;
  }

 private:
  mutable std::mutex mutex_;
  std::map<uint32_t, std::pair<uint64_t, std::string>> last_;
  uint32_t scene_channel_ = 0;
  const SceneStream* scene_ = nullptr;
};

/// Live: every topic the tap finds, the scene and the clock.
class BridgeSink : public record::TapSink {
 public:
  explicit BridgeSink(Server& server);
  ~BridgeSink() override;
  BridgeSink(const BridgeSink&) = delete;
  BridgeSink& operator=(const BridgeSink&) = delete;
  void on_channel(const record::TapChannel& channel) override;
  void on_message(const record::TapChannel& channel, int64_t log_time_ns, std::string_view bytes) override;

 private:
  Server& server_;
  uint32_t scene_channel_ = 0, transforms_channel_ = 0;
  SceneStream scene_;
  std::map<int, uint32_t> channels_;  // TapChannel::index -> channel id
  int64_t clock_ns_ = -1;
  Latched latched_;
};

struct PlaybackRate {
  double rate = 1.0;  ///< simulated seconds per wall second (> 0)
};

/// A recording on the server: its channels (with their recorded schemas), then its messages paced
/// by their log times, from the first client's connection; the scene is built from the recorded
/// topics if the file holds none. The last message's state stays on the clients until stop.
void serve_recording(const record::McapReader& reader, Server& server, const PlaybackRate& rate,
                     const std::atomic<bool>& stop);

/// Adds the scene and the transforms to a recording, as channels of their own.
class SceneRecordSink : public record::TapSink {
 public:
  explicit SceneRecordSink(record::McapSink& mcap);
  void on_channel(const record::TapChannel&) override {}
  void on_message(const record::TapChannel& channel, int64_t log_time_ns, std::string_view bytes) override;

 private:
  record::McapSink& mcap_;
  uint16_t scene_channel_ = 0, transforms_channel_ = 0;
  SceneStream scene_;
};

}  // namespace levyswarm::view::foxglove
