#include "levyswarm/config/overrides.h"

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "levyswarm/agents/rng.h"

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
  if (brain) a.insert(a.end(), {"--brain", *brain});
  return a;
}

PythonBrainSpec parse_python_brain(const std::string& spec) {
  const std::string form = "--brain '" + spec + "': expected python:FILE.py:CLASS";
  const std::string prefix = "python:";
  if (spec.rfind(prefix, 0) != 0) throw ConfigError(form + " (the only kind of brain besides the built-in one)");
  const auto colon = spec.rfind(':');
  PythonBrainSpec out{spec.substr(prefix.size(), colon - prefix.size()), spec.substr(colon + 1)};
  if (colon < prefix.size() || out.file.empty()) throw ConfigError(form);
  const auto is_identifier = [](const std::string& n) {
    if (n.empty() || std::isdigit(static_cast<unsigned char>(n[0]))) return false;
    for (char c : n)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
    return true;
  };
  if (!is_identifier(out.class_name))
    throw ConfigError(form + " ('" + out.class_name + "' is not a Python class name)");
  std::error_code ec;
  if (out.file.size() < 4 || out.file.substr(out.file.size() - 3) != ".py")
    throw ConfigError(form + " ('" + out.file + "' is not a .py file)");
  if (!std::filesystem::is_regular_file(out.file, ec) || !std::ifstream(out.file))
    throw ConfigError("--brain: cannot read " + out.file);
  return out;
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
  if (o.brain && !o.brain->empty()) {
    const PythonBrainSpec spec = parse_python_brain(*o.brain);
    std::ifstream in(spec.file);
    std::ostringstream text;
    text << in.rdbuf();
    run.brain = *o.brain;
    run.brain_file_hash = hash_name(text.str());
  }
  try {
    validate(run);
  } catch (const ConfigError& e) {
    throw ConfigError(file + " with the command line's overrides: " + e.what());
  }
  return run;
}

}  // namespace levyswarm::config
