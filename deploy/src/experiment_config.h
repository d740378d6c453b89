#pragma once
// Experiment files (config/experiments/*.yaml): a base scenario, the factors swept, the
// strategies, trials and seeds. Loaded with the scenario loader's checks: an unknown key, a wrong
// type or an out-of-range value is a config::ConfigError "FILE:LINE: KEY: problem (allowed: ...)".

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "experiment_theory.h"
#include "process_flags.h"

namespace levyswarm::experiment {

enum class Kind {
  kSwarm,   ///< trials of the robot search (embedded or distributed)
  kTheory,  ///< Viswanathan's idealised search (experiment_theory.h)
};

/// One condition: a point of the factor grid (swarm: robots x targets x alpha; theory:
/// lambda/r_v x mu).
struct Condition {
  std::string id;             ///< e.g. "r10-t8", "r10-t8-a1.5", "lr100-mu2.00"
  int robots = 0;             ///< swarm
  int targets = 0;            ///< swarm
  std::optional<double> alpha;  ///< swarm: stability index; unset = the scenario's (or auto)
  bool alpha_auto = false;    ///< swarm: alpha "auto" (eqs. 3-5)
  double lambda_over_rv = 0;  ///< theory
  double mu = 0;              ///< theory
};

/// The whole experiment, as read from its file.
struct ExperimentSpec {
  std::string name;            ///< also the default output folder results/<name>
  std::string description;
  Kind kind = Kind::kSwarm;
  std::filesystem::path file;  ///< the experiment file
  std::string text;            ///< its text (recorded in the output folder)
  uint64_t hash = 0;           ///< hash of the experiment's text and its scenario's
  int trials = 20;             ///< per condition and strategy
  uint64_t first_seed = 1;     ///< trial i (0-based) has seed first_seed + i, for every strategy
  std::string x_factor;        ///< the figures' x axis: robots | targets | alpha | mu
  std::vector<Condition> conditions;

  // Swarm experiments.
  std::filesystem::path scenario_file;  ///< resolved against the experiment file's folder
  std::string scenario_text;
  std::vector<std::string> strategies;  ///< "levy+apf", "levy", "fixed"
  double max_time_s = 3600;             ///< each trial's time limit, in simulated seconds
  std::optional<int> control_period_steps;

  // Theory experiments: every param except mu and lambda/r_v, which the conditions set.
  TheoryParams theory;
};

/// Loads an experiment file. Throws config::ConfigError.
ExperimentSpec load_experiment(const std::filesystem::path& file);

/// Parses experiment text; `file` names it in messages and anchors the scenario path.
ExperimentSpec parse_experiment(std::string_view yaml, const std::filesystem::path& file);

/// One trial to run.
struct TrialSpec {
  std::size_t condition = 0;  ///< index into ExperimentSpec::conditions
  std::string strategy;       ///< swarm; empty for theory
  uint64_t seed = 0;
  std::string key;            ///< file stem in DIR/trials: "<condition>-<strategy>-s<seed>"
};

/// Every trial of the experiment, condition-major, then strategy, then seed.
std::vector<TrialSpec> enumerate_trials(const ExperimentSpec& spec);

/// The scenario YAML a swarm condition runs: the base scenario's text, with
/// controller.steps.alpha replaced when the condition sets alpha (else the text unchanged).
std::string condition_scenario_text(const ExperimentSpec& spec, const Condition& c);

/// The command-line overrides of a swarm trial (seed, robots, targets, strategy, max time).
cli::RunOverrides trial_overrides(const ExperimentSpec& spec, const TrialSpec& t);

/// The theory params of a condition.
TheoryParams theory_params(const ExperimentSpec& spec, const Condition& c);

}  // namespace levyswarm::experiment
