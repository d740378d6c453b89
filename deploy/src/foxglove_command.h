#pragma once
// `levyswarm foxglove [FILE.mcap]`: a Foxglove WebSocket server on a running swarm's bus (the
// same choice of domain and Discovery Server as `levyswarm view`), or on a recording.

#include <atomic>
#include <string>

#include <CLI/App.hpp>

#include "levyswarm/bus/participant.h"

namespace levyswarm::cli {

struct FoxgloveOptions {
  bus::BusOptions bus;
  std::string recording;       ///< non-empty: serve this .mcap instead of joining the bus
  std::string host = "127.0.0.1";
  int port = 8765;             ///< Foxglove's default; 0: any free port
  double rate = 1.0;           ///< recording: simulated seconds per wall second
  bool allow_partial = false;  ///< recording: serve what a truncated file holds
  bool wait_for_client = false;  ///< live: read rt/swarm/arena only once a client has connected
  double max_backlog_mib = 16;   ///< a client with more queued is dropped, MiB
  double duration_s = 0;       ///< stop after this many wall seconds (0: at Ctrl-C)
};

CLI::App* add_foxglove(CLI::App& app, FoxgloveOptions& options);
int run_foxglove_command(const FoxgloveOptions& options, const std::atomic<bool>& stop);

}  // namespace levyswarm::cli
