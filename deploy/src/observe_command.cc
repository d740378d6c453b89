#include "observe_command.h"

#include "playback.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include <CLI/CLI.hpp>

#include "bus_replay.h"
#include "bus_tap.h"
#include "host_domains.h"
#include "launcher.h"
#include "levyswarm/bus/exit_codes.h"
#include "levyswarm/bus/topics.h"
#include "levyswarm/record/mcap_reader.h"
#include "levyswarm/process/command_line.h"
#include "levyswarm/process/process_flags.h"
#include "levyswarm/view/foxglove_service.h"
#include "levyswarm/view/view_service.h"
#include "recording_file.h"

namespace levyswarm::cli {

using Clock = std::chrono::steady_clock;

CLI::App* add_view(CLI::App& app, ViewOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "view",
      "Serve a live view of a running swarm (or of a recording, --open) on a web page on "
      "localhost: arena, obstacles, targets, robots with heading, controller state and trails.");
  o.bus.domain = -1;
  process::add_bus_flags(*sub, o.bus);
  sub->get_option("--domain")->description(
      "DDS domain id (0-232); default: the one that a levyswarm run on this host holds");
  sub->add_option("--open", o.recording, "play this MCAP recording instead of joining the bus")
      ->check(process::file_extension({".mcap"}))
      ->check(CLI::ExistingFile);
  sub->add_flag("--allow-partial", o.allow_partial,
                "recording: play what a truncated file (no summary or footer) holds instead of refusing it");
  sub->add_option("--host", o.host, "address to serve on")->capture_default_str();
  sub->add_option("--port", o.port, "TCP port of the page (0: any free port)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  sub->add_option("--rate", o.rate, "recording: simulated seconds per wall second")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_flag("--loop", o.loop, "recording: play it again from the start at the end");
  sub->add_option("--duration", o.duration_s, "stop after this many seconds (0: at Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  return sub;
}

// Opens a recording for view or replay, printing what a partial one holds; a bad or refused file
// is a bad input file: exit code 2, as for a bad scenario (docs/exit-codes.md).
std::unique_ptr<record::McapReader> open_for(const std::string& file, bool allow_partial, const char* who) {
  auto opened = record::open_recording(file, allow_partial);
  if (!opened.partial_note.empty()) std::fprintf(stderr, "%s: %s\n", who, opened.partial_note.c_str());
  return std::move(opened.reader);
}

int run_view_command(const ViewOptions& o, const std::atomic<bool>& stop) try {
  view::ViewModel model;
  view::WebServerOptions wo{o.host, o.port};
  const auto start = Clock::now();
  if (!o.recording.empty()) {
    // A bad file is one line, before the page is up.
    const auto reader = open_for(o.recording, o.allow_partial, "levyswarm view");
    view::ViewPublisher publisher(model, wo, std::filesystem::path(o.recording).filename().string(), false);
    std::fprintf(stderr, "levyswarm view: %s on %s (playing starts when the first page connects)\n",
                 o.recording.c_str(), publisher.url().c_str());
    // At the end of the recording its last frame stays on the page until Ctrl-C.
    play_until_stopped(stop, o.duration_s, start, [&](const std::atomic<bool>& halt) {
      // From its start for the first page, not from wherever it got to before anyone looked.
      while (!halt && publisher.connections() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      view::play_recording(*reader, model, {o.rate, o.loop}, halt);
    });
    return stop ? bus::kExitInterrupted : bus::kExitOk;
  }
  bus::BusOptions bo = o.bus;
  if (bo.name.empty()) bo.name = "view";
  std::fprintf(stderr, "%s\n", record::settle_observed_bus(bo, "levyswarm view").c_str());
  view::ViewSink sink(model);
  record::BusTap tap(bo, {&sink});
  view::ViewPublisher publisher(model, wo, "domain " + std::to_string(bo.domain), true);
  std::fprintf(stderr, "levyswarm view: the page is on %s\n", publisher.url().c_str());
  while (!wait_or_stop(stop, o.duration_s, start)) {
  }
  tap.close();
  return stop ? bus::kExitInterrupted : bus::kExitOk;
} catch (const record::BadRecording& e) {
  std::fprintf(stderr, "levyswarm: %s\n", e.what());
  return bus::kExitUsage;
} catch (const std::invalid_argument& e) {
  std::fprintf(stderr, "%s\n", e.what());  // names "levyswarm view" itself
  return bus::kExitUsage;
}

CLI::App* add_replay(CLI::App& app, ReplayCommandOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "replay", "Republish an MCAP recording on the bus, topic by topic, paced by its simulated time.");
  sub->add_option("file", o.file, "the recording (.mcap)")
      ->required()
      ->check(CLI::ExistingFile)
      ->check(process::file_extension({".mcap"}));
  o.bus.domain = -1;
  process::add_bus_flags(*sub, o.bus);
  sub->get_option("--domain")->description(
      "DDS domain id (0-232); default: a free one on this host (printed, with the view command to watch it)");
  sub->add_flag("--allow-partial", o.allow_partial,
                "replay what a truncated file (no summary or footer) holds instead of refusing it");
  sub->add_option("--rate", o.rate, "simulated seconds per wall second (0: as fast as possible)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--wait-for-readers", o.wait_for_readers_s,
                  "seconds to wait for every topic to have a reader (a recorder, a viewer) before starting")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  return sub;
}

int run_replay_command(const ReplayCommandOptions& o, const std::atomic<bool>& stop) try {
  const auto reader = open_for(o.file, o.allow_partial, "levyswarm replay");
  bus::BusOptions bo = o.bus;
  // A domain of its own, held like a run's, so that `levyswarm view` with no --domain finds it
  // and no run on this host takes it meanwhile.
  const bool given = bo.domain >= 0;
  if (given)
    mark_domains_in_use(bo.domain, 1);
  else
    bo.domain = claim_free_domain(10, 200, 1);
  std::fprintf(stderr, "levyswarm replay: DDS domain %d (%s); watch it with: levyswarm view --domain %d\n",
               bo.domain, given ? "given by --domain" : "a free one on this host", bo.domain);
  const auto s = record::replay(*reader, bo, {o.rate, o.wait_for_readers_s}, stop);
  std::fprintf(stderr, "levyswarm replay: %llu messages on %llu topics republished on domain %d\n",
               static_cast<unsigned long long>(s.messages), static_cast<unsigned long long>(s.channels),
               bo.domain);
  if (s.skipped_messages)
    std::fprintf(stderr, "levyswarm replay: %llu messages of %llu channels that are not bus topics (the 3D "
                         "scene) not republished\n",
                 static_cast<unsigned long long>(s.skipped_messages),
                 static_cast<unsigned long long>(s.skipped_channels));
  return stop ? bus::kExitInterrupted : bus::kExitOk;
} catch (const record::BadRecording& e) {
  std::fprintf(stderr, "levyswarm: %s\n", e.what());
  return bus::kExitUsage;
}

struct RunObserver::Impl {
  view::ViewModel model;
  std::unique_ptr<record::McapSink> mcap;
  std::unique_ptr<view::foxglove::SceneRecordSink> scene;  // Foxglove's 3D scene in the recording
  std::unique_ptr<view::ViewSink> view_sink;
  std::unique_ptr<record::BusTap> tap;
  std::unique_ptr<view::ViewPublisher> publisher;
};

RunObserver::RunObserver(const ObserverOptions& o, bus::BusOptions bo, bool quiet)
    : impl_(std::make_unique<Impl>()) {
  std::vector<record::TapSink*> sinks;
  if (!o.record_file.empty()) {
    impl_->mcap = std::make_unique<record::McapSink>(o.record_file);
    sinks.push_back(impl_->mcap.get());
    impl_->scene = std::make_unique<view::foxglove::SceneRecordSink>(*impl_->mcap);
    sinks.push_back(impl_->scene.get());
  }
  if (o.view) {
    impl_->view_sink = std::make_unique<view::ViewSink>(impl_->model);
    sinks.push_back(impl_->view_sink.get());
    impl_->publisher = std::make_unique<view::ViewPublisher>(impl_->model, view::WebServerOptions{o.view_host, o.view_port},
                                                             "domain " + std::to_string(bo.domain), true);
    std::fprintf(stderr, "levyswarm: live view on %s\n", impl_->publisher->url().c_str());
  }
  if (!quiet && impl_->mcap) std::fprintf(stderr, "levyswarm: recording the bus to %s\n", o.record_file.c_str());
  bo.name = "observer";
  bo.participant_id = bus::kObserverParticipantId;
  impl_->tap = std::make_unique<record::BusTap>(bo, sinks);
}

RunObserver::~RunObserver() {
  if (impl_->tap) impl_->tap->close();
}

void RunObserver::finish() {
  impl_->tap->close();
  if (impl_->mcap) impl_->mcap->close();
}

std::string RunObserver::view_url() const { return impl_->publisher ? impl_->publisher->url() : ""; }

}  // namespace levyswarm::cli
