#pragma once
// `levyswarm sample-steps`: prints raw step-length generator values, one per line.

#include <cstdint>
#include <iosfwd>
#include <string>

#include <CLI/App.hpp>

#include "levyswarm/agents/step_length.h"

namespace levyswarm::cli {

struct SampleStepsOptions {
  std::string generator = "mantegna";  ///< mantegna | cms | power-law | fixed
  agents::StepLengthParams params;     ///< params.generator is set from generator
  uint64_t count = 10000;
  uint64_t seed = 1;
  uint32_t robot_id = 0;  ///< the stream is (seed, robot id), as a robot's would be
  /// Print a summary of step lengths in metres (|z| x unit, capped) instead of raw values:
  /// mean, quantiles, the capped fraction and the fixed-length baseline's step.
  bool summary = false;
  /// Take the generator and its parameters from this scenario's Levy controller.
  std::string scenario;
};

/// Adds the subcommand and its flags to app; the returned options are filled on parse.
CLI::App* add_sample_steps(CLI::App& app, SampleStepsOptions& options);

/// Writes count signed values (before |z| and capping), each on its own line, to out; with
/// summary, one JSON object of step lengths in metres. Throws std::invalid_argument for
/// out-of-range parameters and config::ConfigError for a bad scenario.
void run_sample_steps(const SampleStepsOptions& options, std::ostream& out);

}  // namespace levyswarm::cli
