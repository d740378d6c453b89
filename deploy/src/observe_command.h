#pragma once
// Watching and replaying a swarm: `levyswarm view` (live from the bus, or a recording),
// `levyswarm replay FILE.mcap` (republish a recording on the bus), and the observer that
// `levyswarm run --record/--view` starts beside its processes.

#include <atomic>
#include <memory>
#include <string>

#include <CLI/App.hpp>

#include "levyswarm/bus/participant.h"

namespace levyswarm::cli {

struct ViewOptions {
  bus::BusOptions bus;
  std::string host = "127.0.0.1";
  int port = 8765;
  std::string recording;   ///< non-empty: play this .mcap instead of joining the bus
  double rate = 1.0;       ///< recording: simulated seconds per wall second
  bool loop = false;       ///< recording: play again from the start at the end
  bool allow_partial = false;  ///< recording: play what a truncated file holds instead of refusing it
  double duration_s = 0;   ///< stop after this many wall seconds (0: at Ctrl-C)
};

CLI::App* add_view(CLI::App& app, ViewOptions& options);
int run_view_command(const ViewOptions& options, const std::atomic<bool>& stop);

struct ReplayCommandOptions {
  std::string file;
  bus::BusOptions bus;
  double rate = 1.0;
  double wait_for_readers_s = 5.0;
  bool allow_partial = false;  ///< replay what a truncated file holds instead of refusing it
};

CLI::App* add_replay(CLI::App& app, ReplayCommandOptions& options);
int run_replay_command(const ReplayCommandOptions& options, const std::atomic<bool>& stop);

/// What `levyswarm run` observes of its own swarm.
struct ObserverOptions {
  std::string record_file;  ///< .mcap, or empty
  bool view = false;
  std::string view_host = "127.0.0.1";
  int view_port = 8765;
};

/// A recorder and/or a live view on one participant of the run's bus.
class RunObserver {
 public:
  RunObserver(const ObserverOptions& options, bus::BusOptions bus, bool quiet);
  ~RunObserver();
  /// Finishes the recording (throws its first write error).
  void finish();
  std::string view_url() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace levyswarm::cli
