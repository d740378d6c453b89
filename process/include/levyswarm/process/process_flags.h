#pragma once
// Flags every levyswarm process shares: the run's overrides (so that every process of a
// distributed run resolves the same configuration; config/overrides.h applies them), the bus
// options, the stop signals.

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <CLI/App.hpp>

#include "levyswarm/bus/participant.h"
#include "levyswarm/config/overrides.h"

namespace levyswarm::process {

/// --seed, --robots, --targets, --strategy, --max-time, --control-period and --set.
void add_override_flags(CLI::App& app, config::RunOverrides& o);
void add_bus_flags(CLI::App& app, bus::BusOptions& o);
/// The bus options as flags, to hand to a child process.
std::vector<std::string> bus_args(const bus::BusOptions& o);

/// SIGINT and SIGTERM set the returned flag (a clean stop); SIGPIPE is ignored.
const std::atomic<bool>& install_stop_signals();

/// Parses "3", "0-49" or "0-4,7,9" into ids; throws std::invalid_argument with the text.
std::vector<int32_t> parse_id_list(const std::string& text);

}  // namespace levyswarm::process
