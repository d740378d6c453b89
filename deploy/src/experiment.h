#pragma once
// `levyswarm experiment FILE.yaml [--jobs J] [--out DIR] [--embedded|--distributed]`: runs every
// trial of an experiment file, J at a time, writing each finished trial at once and atomically
// to DIR/trials/<key>.json; a rerun with the same DIR skips the trials already there.

#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/App.hpp>

#include "levyswarm/experiment/experiment_config.h"

namespace levyswarm::experiment {

struct ExperimentOptions {
  std::string file;        ///< the experiment YAML
  std::string out_dir;     ///< default results/<name>
  int jobs = 2;            ///< trials at a time
  bool embedded_flag = false;  ///< --embedded given (the default mode anyway)
  bool distributed = false;  ///< swarm trials through the launcher, one DDS domain per job
  bool quiet = false;      ///< no progress on stderr
};

CLI::App* add_experiment(CLI::App& app, ExperimentOptions& options);

/// Runs the experiment; returns the exit code (0 all done, 130 stopped, 1 trials failed).
int run_experiment_command(const ExperimentOptions& options, const std::atomic<bool>& stop);

/// The JSON record of one finished trial (one line): the experiment and condition, the factor
/// values, and the trial's result ("run": the run's JSON line, or the theory result). Throws
/// std::runtime_error for a run that says `"interrupted": true`: it is never stored as a result.
std::string trial_record(const ExperimentSpec& spec, const TrialSpec& t, const std::string& run_json);

/// Runs one theory trial and returns its result as a JSON object (one line).
std::string run_theory_trial(const ExperimentSpec& spec, const TrialSpec& t);

/// The trials of an output folder at a (re)start: those without a result, to run, and how many
/// have one and how many of these are censored.
struct FinishedTrials {
  std::vector<TrialSpec> pending;  ///< no file, an unreadable one, or an interrupted run's
  std::size_t finished = 0;        ///< trials with a result
  std::size_t censored = 0;        ///< of those, censored (not all found / budget exhausted)
};
FinishedTrials scan_trials(const std::vector<TrialSpec>& all, const std::filesystem::path& out_dir);

/// The folder DIR/trials of an output folder.
std::filesystem::path trials_dir(const std::filesystem::path& out_dir);

}  // namespace levyswarm::experiment
