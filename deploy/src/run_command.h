#pragma once
// `levyswarm run SCENARIO.yaml [--embedded] ...`: one trial, ending with one JSON line.

#include <atomic>
#include <string>

#include <CLI/App.hpp>

#include "launcher.h"
#include "observe_command.h"
#include "levyswarm/process/process_flags.h"

namespace levyswarm::cli {

struct RunOptions {
  bool embedded = false;
  std::string trajectory_file;  ///< CSV of every body's pose per step, if set
  std::string picture_file;     ///< .png or .svg of the arena and paths, if set
  LaunchOptions launch;         ///< scenario, overrides, and the distributed mode's options
  bool multicast = false;       ///< distributed: multicast discovery instead of a local server
  ObserverOptions observe;      ///< distributed: --record FILE.mcap, --view
  double view_linger_s = -1;    ///< after the run, keep the view this many s (-1: until Ctrl-C)
  /// Distributed: readers of rt/swarm/arena from outside (ROS 2 tools, another DDS vendor's
  /// programs, recorders of one's own) the world waits for before step 0, beside --record/--view.
  int observers = 0;
  bool discovery_timeout_given = false;  ///< --discovery-timeout was on the command line
  bool start_gap_given = false;          ///< --start-gap was on the command line
};

CLI::App* add_run(CLI::App& app, RunOptions& options);

/// Runs the trial, prints its JSON line on stdout; returns the process exit code.
int run_command(const RunOptions& options, const std::atomic<bool>& stop_requested);

}  // namespace levyswarm::cli
