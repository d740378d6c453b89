#include "levyswarm/view/view_service.h"

#include <algorithm>
#include <chrono>
#include <deque>
#include <map>
#include <stdexcept>
#include <utility>


std::string_view levyswarm_view_file(std::string_view name);  // generated (view_files.cc)

namespace levyswarm::view {

using Clock = std::chrono::steady_clock;

std::string_view view_page() { return levyswarm_view_file("index.html"); }

ViewPublisher::ViewPublisher(const ViewModel& model, const WebServerOptions& options, std::string source,
                             bool live)
    : model_(model), server_(options, std::string(view_page())), source_(std::move(source)), live_(live),
      host_(options.host) {
  // A page opened late draws the trails from before it came.
  server_.set_greeting([this] { return model_.trails_json(); });
  thread_ = std::thread([this] { loop(); });
}

ViewPublisher::~ViewPublisher() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

std::string ViewPublisher::url() const {
  return "http://" + host_ + ":" + std::to_string(server_.port()) + "/";
}

void ViewPublisher::loop() {
  uint64_t scene_version = ~uint64_t{0};
  uint64_t frame_version = ~uint64_t{0};
  // Simulated against wall time over the last two seconds: the real-time factor shown.
  std::deque<std::pair<Clock::time_point, double>> history;
  Clock::time_point last_sent{};
  while (!stop_) {
    const auto now = Clock::now();
    uint64_t v = 0;
    std::string scene = model_.scene_json(v);
    if (v != scene_version) {
      scene_version = v;
      server_.publish_scene(std::move(scene));
    }
    const double sim = model_.sim_time_s();
    history.emplace_back(now, sim);
    while (history.size() > 2 && now - history.front().first > std::chrono::seconds(2)) history.pop_front();
    double rtf = 0;
    const double wall = std::chrono::duration<double>(now - history.front().first).count();
    if (wall > 0.2) rtf = std::max(0.0, (sim - history.front().second) / wall);
    const uint64_t fv = model_.frame_version();
    // A frame when something changed, and once a second regardless (the rtf falls to 0).
    if (fv != frame_version || now - last_sent > std::chrono::seconds(1)) {
      frame_version = fv;
      last_sent = now;
      server_.publish_frame(model_.frame_json(rtf, live_, source_));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

void play_recording(const record::McapReader& reader, ViewModel& model, const PlaybackOptions& o,
                    const std::atomic<bool>& stop) {
  if (!(o.rate > 0)) throw std::runtime_error("playback rate must be > 0");
  std::map<uint16_t, std::string> ros_names;  // channel -> schema name
  for (const auto& [id, ch] : reader.channels()) {
    auto it = reader.schemas().find(ch.schema_id);
    if (it != reader.schemas().end() && ch.message_encoding == "cdr") ros_names[id] = it->second.name;
  }
  do {
    model.reset();
    const auto start = Clock::now();
    const uint64_t t0 = reader.statistics().message_start_ns;
    for (const auto& m : reader.messages()) {
      if (stop) return;
      auto it = ros_names.find(m.channel_id);
      if (it == ros_names.end()) continue;
      if (m.log_time_ns > t0) {
        const auto due = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                                     static_cast<double>(m.log_time_ns - t0) * 1e-9 / o.rate));
        while (!stop && Clock::now() < due)
          std::this_thread::sleep_until(std::min(due, Clock::now() + std::chrono::milliseconds(50)));
      }
      model.feed(it->second, m.data);
    }
  } while (o.loop && !stop);
}

}  // namespace levyswarm::view
