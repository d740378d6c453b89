#pragma once
// Flags every levyswarm process shares: the run's overrides (so that every process of a
// distributed run resolves the same configuration) and the bus options.

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <CLI/App.hpp>

#include "levyswarm/bus/participant.h"
#include "levyswarm/config/loader.h"

namespace levyswarm::sim {

/// Command-line overrides of a scenario file.
struct RunOverrides {
  std::optional<uint64_t> seed;
  std::optional<int> robots;
  std::optional<int> targets;
  std::optional<std::string> strategy;
  std::optional<double> max_time_s;
  std::optional<int> control_period_steps;
  /// `--set KEY=VALUE` (repeatable): scenario keys set in the file's YAML before it is read,
  /// in order; the flags above win over them.
  std::vector<std::string> sets;

  /// The same overrides as flags, to hand to a child process.
  std::vector<std::string> as_args() const;
};

void add_override_flags(CLI::App& app, RunOverrides& o);
void add_bus_flags(CLI::App& app, bus::BusOptions& o);
/// The bus options as flags, to hand to a child process.
std::vector<std::string> bus_args(const bus::BusOptions& o);

/// The scenario file with the --set settings and the overrides applied and validated; throws
/// ConfigError (a bad setting: "--set KEY: problem").
config::RunConfig resolve_run_config(const std::string& file, const RunOverrides& o);

/// SIGINT and SIGTERM set the returned flag (a clean stop); SIGPIPE is ignored.
const std::atomic<bool>& install_stop_signals();

/// Parses "3", "0-49" or "0-4,7,9" into ids; throws std::invalid_argument with the text.
std::vector<int32_t> parse_id_list(const std::string& text);

}  // namespace levyswarm::sim
