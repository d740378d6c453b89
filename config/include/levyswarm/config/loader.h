#pragma once
// Scenario files (YAML) into the plain structs of world/ and agents/ (STYLE item 6). The loader
// is the one place that validates: an unknown key, a wrong type or an out-of-range value is a
// ConfigError whose message names the file, the line, the key and what is allowed.

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "levyswarm/agents/controller.h"
#include "levyswarm/world/scenario_config.h"

namespace levyswarm::config {

/// Bad configuration; what() is one line: "FILE:LINE: KEY: problem (allowed: ...)".
class ConfigError : public std::runtime_error {
 public:
  /// An error as one line of text, with no key of its own.
  explicit ConfigError(const std::string& message);
  /// "FILE:LINE: KEY: problem"; an empty file, a line <= 0 or an empty key is left out.
  ConfigError(std::string_view file, int line, std::string_view key, std::string_view problem);

  /// The dotted path of the key the error is about ("controller.steps.alpha"); may be empty.
  const std::string& key() const { return key_; }
  /// The message without "FILE:LINE: KEY: " (all of it when there is no key).
  const std::string& problem() const { return problem_; }

 private:
  std::string key_;
  std::string problem_;
};

/// One `--set KEY=VALUE` of the command line: a scenario key, set in the file's YAML before it
/// is read.
struct KeySetting {
  std::string key;    ///< dotted path, e.g. "controller.potential_field.k_rep"
  std::string value;  ///< YAML text: a scalar ("2", "cms", "true") or flow ("[1, 2]", "{a: 1}")
};

/// Parses "KEY=VALUE" (split at the first '='); throws ConfigError "--set KEY: problem".
KeySetting parse_key_setting(std::string_view text);

/// Wall-clock limits of the distributed lockstep (they never change a result that completes;
/// a robot that misses a deadline is held still for that step and counted).
struct LockstepConfig {
  double discovery_timeout_s = 60.0;  ///< barrier: wait this long without a new match, in s
  double step_deadline_s = 5.0;       ///< a robot's time to answer one step, in seconds
  double beacon_timeout_s = 10.0;     ///< the beacon's time to judge a step's claims, in seconds
  /// Sensors and commands go best effort (config/dds_profiles.xml): the world sends a step's
  /// sensors again to a robot that has not answered after this long, in seconds (doubling up to
  /// 1 s), and the robot repeats the command it gave.
  double resend_after_s = 0.05;
  /// Robots whose sensor frames (and commands) travel in one sample per step: 1 is one pair of
  /// topics per robot (rt/robot_<id>/..., what ROS 2 tools read); K > 1 groups robots
  /// 0..K-1, K..2K-1, ... on rt/swarm/robots_<first>_<last>/... (bus::robot_groups), so that a
  /// step is a sample per group instead of per robot (thousands of robots; docs/distributed.md).
  /// An agent process then hosts whole groups. It never changes a result.
  int robots_per_topic = 1;
};

/// The largest lockstep.actuation_delay_steps: the world keeps this many steps in flight.
inline constexpr int kMaxActuationDelaySteps = 32;

/// One run's configuration: the scenario (world side) and the controller (robot side).
struct RunConfig {
  std::string source;              ///< file name, for messages and results
  uint64_t seed = 1;               ///< trial seed
  world::ScenarioConfig scenario;
  /// The controller before the strategy is applied (see controller_for).
  agents::ControllerParams controller;
  agents::Strategy strategy = agents::Strategy::kLevyApf;
  /// alpha: auto in the file: the exponent of eqs. 3-5 from the target density and r_v.
  bool alpha_auto = false;
  /// controller.steps.fixed_step_m given as a number; otherwise FL walks the mean step of the
  /// Levy generator (controller_for).
  bool fixed_step_given = false;
  /// controller.steps.max_step_m: diagonal in the file: the cap is the arena's diagonal (the
  /// box's, underwater), resolved for every strategy (controller_for).
  bool max_step_diagonal = false;
  /// Physics steps per control step: sensors are read and commands given every
  /// control_period_steps x dt_s (like Webots' controller step); 1 = every physics step.
  int control_period_steps = 1;
  LockstepConfig lockstep;
  /// lockstep.actuation_delay_steps: the command computed from control step k's sensors acts
  /// at control step k + d (a robot's sense-to-act latency; docs/multi-host.md). Unlike the
  /// lockstep's wall-clock limits it is part of the simulation: it changes the result.
  int actuation_delay_steps = 0;
  /// Hash of the file's text, so that processes can check they run the same scenario.
  uint64_t source_hash = 0;
  /// The --set settings applied to the file's YAML, in order (later ones win).
  std::vector<KeySetting> settings;
  /// The robots' brain: empty for the paper's controller, or "python:FILE:CLASS" (--brain;
  /// docs/python.md). The strategy's parameters still reach it.
  std::string brain;
  /// Hash of the brain's file text (0 without one): every process runs the same file.
  uint64_t brain_file_hash = 0;
};

/// Hash of everything that decides a run (the file's text, its --set settings and every
/// override); processes of one distributed run compare it to refuse a mismatched configuration.
uint64_t run_hash(const RunConfig& run);

/// Parses a scenario file with `settings` applied to its YAML. Throws ConfigError; an error
/// about a set key reads "--set KEY: problem".
RunConfig load_run_config(const std::filesystem::path& file,
                          const std::vector<KeySetting>& settings = {});

/// Parses YAML text; source_name stands for the file in messages. Throws ConfigError.
RunConfig parse_run_config(std::string_view yaml, std::string_view source_name,
                           const std::vector<KeySetting>& settings = {});

/// Which of `keys` (dotted paths) an error is about: the first that equals the error's key,
/// holds it or lies inside it; for an error with no key (a constraint between keys), the first
/// named in its message. -1 if none.
int error_key_index(const ConfigError& error, const std::vector<std::string>& keys);

/// The controller every robot of the run uses: the strategy applied, the IR layout taken from
/// the body, and an auto alpha resolved from target density (targets per arena area) and the
/// sensing range (agents/auto_exponent.h).
agents::ControllerParams controller_for(const RunConfig& run);

/// The Levy controller (strategy levy) of the run, auto alpha resolved: the walk whose mean
/// step FL takes unless controller.steps.fixed_step_m is given.
agents::ControllerParams levy_controller_for(const RunConfig& run);

/// Checks the run as a whole (scenario, controller and the constraints between them); throws
/// ConfigError naming the keys. Called by load/parse and again after command-line overrides.
void validate(const RunConfig& run);

}  // namespace levyswarm::config
