#pragma once
// A scenario file's overrides from a command line (the value every process of a run is given, so
// that all resolve the same configuration), and the file resolved with them. No flag parsing here
// (levyswarm/process/process_flags.h adds the flags).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "levyswarm/config/loader.h"

namespace levyswarm::config {

/// Command-line overrides of a scenario file.
struct RunOverrides {
  std::optional<uint64_t> seed;
  std::optional<int> robots;
  std::optional<int> targets;
  std::optional<std::string> strategy;
  std::optional<double> max_time_s;
  std::optional<int> control_period_steps;
  /// --brain python:FILE:CLASS: the robots' brain, instead of the paper's controller.
  std::optional<std::string> brain;
  /// `--set KEY=VALUE` (repeatable): scenario keys set in the file's YAML before it is read,
  /// in order; the flags above win over them.
  std::vector<std::string> sets;

  /// The same overrides as flags, to hand to a child process.
  std::vector<std::string> as_args() const;
};

/// The scenario file with the --set settings and the overrides applied and validated; throws
/// ConfigError (a bad setting: "--set KEY: problem"; a bad brain: "--brain: problem").
config::RunConfig resolve_run_config(const std::string& file, const RunOverrides& o);

/// A brain spec split: "python:FILE:CLASS" gives {FILE, CLASS}; throws ConfigError naming the
/// expected form otherwise (CLASS a Python identifier, FILE an existing .py file).
struct PythonBrainSpec {
  std::string file;
  std::string class_name;
};
PythonBrainSpec parse_python_brain(const std::string& spec);

}  // namespace levyswarm::config
