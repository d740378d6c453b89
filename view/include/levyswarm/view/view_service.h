#pragma once
// The live view's parts that meet the bus and the recordings: a tap sink that feeds the model,
// a recording player, and the publisher that pushes the model to the pages about 20 times a
// second with the real-time factor it measures.

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "bus_tap.h"
#include "levyswarm/record/mcap_reader.h"
#include "levyswarm/view/view_model.h"
#include "levyswarm/view/web_server.h"

namespace levyswarm::view {

/// Feeds a tap's messages to a model.
class ViewSink : public record::TapSink {
 public:
  explicit ViewSink(ViewModel& model) : model_(model) {}
  void on_channel(const record::TapChannel&) override {}
  void on_message(const record::TapChannel& c, int64_t, std::string_view bytes) override {
    model_.feed(c.ros_name, bytes);
  }

 private:
  ViewModel& model_;
};

/// The page, embedded at build time.
std::string_view view_page();

/// Serves the page and pushes the model's scene and frames until destroyed.
class ViewPublisher {
 public:
  /// Throws std::runtime_error if the port cannot be bound.
  ViewPublisher(const ViewModel& model, const WebServerOptions& options, std::string source, bool live);
  ~ViewPublisher();
  int port() const { return server_.port(); }
  std::string url() const;
  /// Pages that have connected so far.
  std::size_t connections() const { return server_.connections(); }

 private:
  void loop();
  const ViewModel& model_;
  WebServer server_;
  std::string source_;
  bool live_;
  std::string host_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

struct PlaybackOptions {
  double rate = 1.0;  ///< simulated seconds per wall second (> 0)
  bool loop = false;  ///< start again at the end
};

/// Plays a recording (record::open_recording) into the model, paced by its log times, until the
/// end (or stop).
void play_recording(const record::McapReader& reader, ViewModel& model, const PlaybackOptions& o,
                    const std::atomic<bool>& stop);

}  // namespace levyswarm::view
