#pragma once
// `levyswarm run SCENARIO.yaml [--embedded] ...`: one trial, ending with one JSON line.

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

#include <CLI/App.hpp>

#include "levyswarm/config/loader.h"

namespace levyswarm::cli {

struct RunOptions {
  std::string scenario_file;
  bool embedded = false;
  std::optional<uint64_t> seed;
  std::optional<int> robots;
  std::optional<int> targets;
  std::optional<std::string> strategy;
  std::optional<double> max_time_s;
  std::string trajectory_file;  ///< CSV of every body's pose per step, if set
  std::string picture_file;     ///< .png or .svg of the arena and paths, if set
  bool quiet = false;           ///< no progress on stderr
};

CLI::App* add_run(CLI::App& app, RunOptions& options);

/// The scenario file with the command line's overrides applied and validated.
config::RunConfig resolve_run_config(const RunOptions& options);

/// Runs the trial, prints its JSON line on stdout; returns the process exit code.
int run_command(const RunOptions& options, const std::atomic<bool>& stop_requested);

}  // namespace levyswarm::cli
