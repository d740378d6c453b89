#pragma once
// Experiment files (config/experiments/*.yaml): a base scenario, the factors swept (robots,
// targets, alpha and any scenario key), the strategies, trials and seeds. Loaded with the scenario loader's checks: an unknown key, a wrong
// type or an out-of-range value is a config::ConfigError "FILE:LINE: KEY: problem (allowed: ...)".

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "levyswarm/experiment/experiment_theory.h"
#include "levyswarm/config/overrides.h"

namespace levyswarm::experiment {

enum class Kind {
  kSwarm,   ///< trials of the robot search (embedded or distributed)
  kTheory,  ///< Viswanathan's idealised search (experiment_theory.h)
};

/// One level of a `factors:` entry: a scenario key and the value a condition gives it.
struct FactorSetting {
  std::string key;   ///< dotted path into the scenario YAML, e.g. "controller.potential_field.k_rep"
  std::string yaml;  ///< the value as one line of YAML (flow), as written into the scenario
  std::string json;  ///< the value as JSON text (number, true/false, string, list or object)
  int line = 0;      ///< line of the value in the experiment file
};

/// One condition: a point of the factor grid (swarm: robots x targets x alpha x factors;
/// theory: lambda/r_v x mu).
struct Condition {
  std::string id;             ///< e.g. "r10-t8", "r10-t8-a1.5", "r10-t8-k_rep2", "lr100-mu2.00"
  int robots = 0;             ///< swarm
  int targets = 0;            ///< swarm
  std::optional<double> alpha;  ///< swarm: stability index; unset = the scenario's (or auto)
  bool alpha_auto = false;    ///< swarm: alpha "auto" (eqs. 3-5)
  /// swarm: the scenario keys of `factors:` this condition sets, in the file's order.
  std::vector<FactorSetting> settings;
  double lambda_over_rv = 0;  ///< theory
  double mu = 0;              ///< theory
};

/// How the report tests the experiment's comparisons, declared in its file (`analysis:`) before
/// the trials run, so that no margin, level or seed is chosen after seeing the results.
struct AnalysisSpec {
  bool declared = false;             ///< the file has an analysis: section
  double alpha = 0.05;               ///< family-wise error rate of each table (Holm)
  /// Equivalence margin of a comparison A vs B, as a fraction of B's RMST (B: the later
  /// strategy of the file's list; along x, the later condition). 0: no equivalence claims.
  double equivalence_margin = 0;
  int resamples = 10000;             ///< bootstrap resamples and Monte Carlo permutation draws
  uint64_t seed = 1;                 ///< the generator of both (each comparison mixes its name)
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
  /// The figures' x axis: robots | targets | alpha | a key of factors: | mu. The conditions
  /// are ordered with it varying fastest, so that neighbours along x are adjacent.
  std::string x_factor;
  std::vector<Condition> conditions;
  AnalysisSpec analysis;

  // Swarm experiments.
  std::filesystem::path scenario_file;  ///< resolved against the experiment file's folder
  std::string scenario_text;
  std::vector<std::string> strategies;  ///< "levy+apf", "levy", "fixed"
  double max_time_s = 3600;             ///< each trial's time limit, in simulated seconds
  std::optional<int> control_period_steps;
  std::vector<std::string> factor_keys;  ///< the scenario keys of `factors:`, in the file's order
  /// `strategy_settings:`: scenario keys set for one strategy alone (e.g. each strategy at its
  /// tuned parameter), after the condition's; a trial of that strategy runs a scenario of its
  /// own. Keyed by strategy name, each in the file's order.
  std::map<std::string, std::vector<FactorSetting>> strategy_settings;
  /// The scenario's targets regrow (sensors.targets.regrow_s > 0, in every condition): a trial
  /// runs to max_time_s and its measure is finds per hour, not the search time.
  bool revisitable = false;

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

/// Whether a swarm condition runs a derived scenario (it sets alpha or a key of factors:).
bool has_derived_scenario(const Condition& c);
/// Whether a trial of `strategy` in condition c runs a derived scenario (c's, or the strategy's
/// settings).
bool has_derived_scenario(const ExperimentSpec& spec, const Condition& c, const std::string& strategy);

/// The stem of that derived scenario's file in DIR/scenarios: c.id, or c.id-STRATEGY when the
/// strategy has settings of its own.
std::string scenario_id(const ExperimentSpec& spec, const Condition& c, const std::string& strategy);

/// The scenario YAML a swarm condition runs: the base scenario's YAML with controller.steps.alpha
/// and the condition's factor keys set (maps created where absent), under a comment that says
/// so; the base scenario's text unchanged when the condition sets nothing.
std::string condition_scenario_text(const ExperimentSpec& spec, const Condition& c);
/// The same for a trial of `strategy`: its `strategy_settings:` set after the condition's.
std::string condition_scenario_text(const ExperimentSpec& spec, const Condition& c, const std::string& strategy);

/// The command-line overrides of a swarm trial (seed, robots, targets, strategy, max time).
config::RunOverrides trial_overrides(const ExperimentSpec& spec, const TrialSpec& t);

/// The theory params of a condition.
TheoryParams theory_params(const ExperimentSpec& spec, const Condition& c);

/// Hash of one trial's resolved configuration: swarm, the scenario file it runs (its text with
/// the condition's settings), every override (seed, robots, targets, strategy, time limit) and
/// what the loader derives (the strategy's step parameters, alpha auto, FL's mean step, the
/// arena, dt); theory, every param and the seed. Defaults compiled into the code are the code
/// fingerprint's (source_fingerprint.h). Throws config::ConfigError.
uint64_t resolved_hash(const ExperimentSpec& spec, const TrialSpec& t, const std::filesystem::path& scenario_file);

}  // namespace levyswarm::experiment
