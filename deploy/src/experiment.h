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
  bool rerun_stale = false;  ///< run again trials made by other code or another resolved scenario
};

CLI::App* add_experiment(CLI::App& app, ExperimentOptions& options);

/// Runs the experiment; returns the exit code (0 all done, 130 stopped, 1 trials failed).
int run_experiment_command(const ExperimentOptions& options, const std::atomic<bool>& stop);

/// The JSON record of one finished trial (one line): the experiment and condition, the factor
/// values, the provenance ("code": this binary's fingerprint, commit, dirty flag and build;
/// "scenario_hash": resolved_hash of the trial, 16 hex digits) and the trial's result ("run":
/// the run's JSON line, or the theory result). Throws std::runtime_error for a run that says
/// `"interrupted": true` or `"complete": false`: it is never stored as a result.
std::string trial_record(const ExperimentSpec& spec, const TrialSpec& t, const std::string& run_json,
                         uint64_t resolved_hash);

/// Runs one theory trial and returns its result as a JSON object (one line).
std::string run_theory_trial(const ExperimentSpec& spec, const TrialSpec& t);

/// A finished trial that this binary would not have made: other code, or another resolved
/// scenario (a default or the scenario file changed).
struct StaleTrial {
  TrialSpec trial;
  std::string fingerprint;  ///< the record's code fingerprint ("" in a record without one)
  std::string commit;       ///< the record's commit
  bool same_scenario = true;  ///< its scenario_hash is the trial's resolved_hash
};

/// The trials of an output folder at a (re)start: those without a result, to run, those with a
/// result of this code and scenario (how many, how many censored), and the stale ones.
struct FinishedTrials {
  std::vector<TrialSpec> pending;  ///< no file, an unreadable one, or an interrupted run's
  std::size_t finished = 0;        ///< trials with a current result
  std::size_t censored = 0;        ///< of those, censored (not all found / budget exhausted)
  std::vector<StaleTrial> stale;   ///< results of other code or another resolved scenario
};
/// resolved_hashes[i]: resolved_hash of all[i] (the seed mixed in), as trial_record stores it.
FinishedTrials scan_trials(const std::vector<TrialSpec>& all, const std::filesystem::path& out_dir,
                           const std::vector<uint64_t>& resolved_hashes);

/// The one line a resume with stale trials stops with: how many, the first one's fingerprint and
/// commit against this binary's, and the way out (--rerun-stale, another --out).
std::string stale_message(const std::filesystem::path& out_dir, const FinishedTrials& f);

/// The folder DIR/trials of an output folder.
std::filesystem::path trials_dir(const std::filesystem::path& out_dir);

}  // namespace levyswarm::experiment
