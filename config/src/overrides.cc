#include "levyswarm/config/overrides.h"

#include <cstdio>

namespace levyswarm::config {

namespace {
std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
}  // namespace

std::vector<std::string> RunOverrides::as_args() const {
  std::vector<std::string> a;
  if (seed) a.insert(a.end(), {"--seed", std::to_string(*seed)});
  if (robots) a.insert(a.end(), {"--robots", std::to_string(*robots)});
  if (targets) a.insert(a.end(), {"--targets", std::to_string(*targets)});
  if (strategy) a.insert(a.end(), {"--strategy", *strategy});
  if (max_time_s) a.insert(a.end(), {"--max-time", number(*max_time_s)});
  if (control_period_steps)
    a.insert(a.end(), {"--control-period", std::to_string(*control_period_steps)});
  for (const std::string& s : sets) a.insert(a.end(), {"--set", s});
  return a;
}

RunConfig resolve_run_config(const std::string& file, const RunOverrides& o) {
  std::vector<KeySetting> settings;
  for (const std::string& s : o.sets) settings.push_back(parse_key_setting(s));
  RunConfig run = load_run_config(file, settings);
  if (o.seed) run.seed = *o.seed;
  if (o.robots) run.scenario.robot_count = *o.robots;
  if (o.targets) run.scenario.target_count = *o.targets;
  if (o.strategy) run.strategy = agents::strategy_from_string(*o.strategy);
  if (o.max_time_s) run.scenario.max_time_s = *o.max_time_s;
  if (o.control_period_steps) run.control_period_steps = *o.control_period_steps;
  try {
    validate(run);
  } catch (const ConfigError& e) {
    throw ConfigError(file + " with the command line's overrides: " + e.what());
  }
  return run;
}

}  // namespace levyswarm::config
