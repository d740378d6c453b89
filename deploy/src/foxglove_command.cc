#include "foxglove_command.h"

#include "playback.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include <CLI/CLI.hpp>

#include "bus_tap.h"
#include "host_domains.h"
#include "levyswarm/bus/exit_codes.h"
#include "levyswarm/record/mcap_reader.h"
#include "levyswarm/process/command_line.h"
#include "levyswarm/process/process_flags.h"
#include "levyswarm/view/foxglove_service.h"
#include "recording_file.h"

namespace levyswarm::cli {

using Clock = std::chrono::steady_clock;

CLI::App* add_foxglove(CLI::App& app, FoxgloveOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "foxglove",
      "Serve a running swarm (or a recording, FILE.mcap) to Foxglove or Lichtblick over the Foxglove "
      "WebSocket protocol: every topic with its ROS 2 schema, a 3D scene, the simulated clock.");
  sub->add_option("recording", o.recording, "serve this MCAP recording instead of joining the bus")
      ->check(process::file_extension({".mcap"}))
      ->check(CLI::ExistingFile);
  o.bus.domain = -1;
  process::add_bus_flags(*sub, o.bus);
  sub->get_option("--domain")->description(
      "DDS domain id (0-232); default: the one that a levyswarm run on this host holds");
  sub->add_option("--host", o.host, "address to serve on")->capture_default_str();
  sub->add_option("--port", o.port, "TCP port (0: any free port)")->check(CLI::Range(0, 65535))->capture_default_str();
  sub->add_option("--rate", o.rate, "recording: simulated seconds per wall second")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_flag("--allow-partial", o.allow_partial,
                "recording: serve what a truncated file (no summary or footer) holds instead of refusing it");
  sub->add_flag("--wait-for-client", o.wait_for_client,
                "live: read the run's rt/swarm/arena only once the first client has subscribed (a run "
                "started with --observers 1 then waits for it before step 0)");
  sub->add_option("--max-backlog", o.max_backlog_mib, "MiB queued for a client before it is dropped")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--duration", o.duration_s, "stop after this many seconds (0: at Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  return sub;
}

int run_foxglove_command(const FoxgloveOptions& o, const std::atomic<bool>& stop) try {
  const char* who = "levyswarm foxglove";
  view::foxglove::ServerOptions so;
  so.host = o.host;
  so.port = o.port;
  so.max_backlog_bytes = static_cast<std::size_t>(o.max_backlog_mib * (1 << 20));
  so.who = who;
  const auto start = Clock::now();
  if (!o.recording.empty()) {
    auto opened = record::open_recording(o.recording, o.allow_partial);  // a bad file: one line, exit 2
    if (!opened.partial_note.empty()) std::fprintf(stderr, "%s: %s\n", who, opened.partial_note.c_str());
    so.name = "levyswarm " + std::filesystem::path(o.recording).filename().string();
    so.metadata = {{"source", "recording"}, {"file", o.recording}};
    view::foxglove::Server server(so);
    std::fprintf(stderr, "%s: %s on ws://%s:%d (playing starts when the first client connects)\n", who,
                 o.recording.c_str(), o.host.c_str(), server.port());
    // At the end the server stays up (the clients keep what they have) until Ctrl-C.
    play_until_stopped(stop, o.duration_s, start, [&](const std::atomic<bool>& halt) {
      view::foxglove::serve_recording(*opened.reader, server, {o.rate}, halt);
    });
    return stop ? bus::kExitInterrupted : bus::kExitOk;
  }
  bus::BusOptions bo = o.bus;
  if (bo.name.empty()) bo.name = "foxglove";
  std::fprintf(stderr, "%s\n", record::settle_observed_bus(bo, who).c_str());
  so.name = "levyswarm domain " + std::to_string(bo.domain);
  so.metadata = {{"source", "live"}, {"domain", std::to_string(bo.domain)}};
  view::foxglove::Server server(so);
  view::foxglove::BridgeSink sink(server);
  record::BusTap tap(bo, {&sink}, o.wait_for_client);
  std::fprintf(stderr, "%s: open ws://%s:%d in Foxglove or Lichtblick%s\n", who, o.host.c_str(), server.port(),
               o.wait_for_client ? " (the run's arena is read once the first client has subscribed)" : "");
  // The first client is ready once it has subscribed (a client subscribes in one burst after
  // the advertise; 0.2 s for the rest of it), or 3 s after it connected, subscribed or not.
  bool released = !o.wait_for_client;
  Clock::time_point connected{}, subscribed{};
  while (!wait_or_stop(stop, o.duration_s, start)) {
    if (released) continue;
    const auto now = Clock::now();
    if (connected == Clock::time_point{} && server.connections() > 0) connected = now;
    if (subscribed == Clock::time_point{} && server.subscriptions() > 0) subscribed = now;
    if ((subscribed != Clock::time_point{} && now - subscribed > std::chrono::milliseconds(200)) ||
        (connected != Clock::time_point{} && now - connected > std::chrono::seconds(3))) {
      tap.release_arena();
      released = true;
    }
  }
  tap.close();
  return stop ? bus::kExitInterrupted : bus::kExitOk;
} catch (const record::BadRecording& e) {
  std::fprintf(stderr, "levyswarm: %s\n", e.what());
  return bus::kExitUsage;
} catch (const std::invalid_argument& e) {
  std::fprintf(stderr, "%s\n", e.what());  // names "levyswarm foxglove" itself
  return bus::kExitUsage;
}

}  // namespace levyswarm::cli
