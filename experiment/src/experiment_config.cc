#include "levyswarm/experiment/experiment_config.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <utility>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "levyswarm/agents/rng.h"
#include "levyswarm/config/loader.h"
// The scenario loader's checked YAML reader, so that both kinds of file fail alike.
#include "levyswarm/config/yaml_section.h"
#include "levyswarm/sim/atomic_file.h"
#include "levyswarm/sim/json_text.h"

namespace levyswarm::experiment {

using config::ConfigError;
using config::internal::closed;
using config::internal::left_open;
using config::internal::positive;
using config::internal::Section;
using Json = nlohmann::ordered_json;

namespace {

std::string read_text(const std::filesystem::path& file, const char* what) {
  std::optional<std::string> text = sim::read_file(file);
  if (!text) throw ConfigError(file.string() + ": cannot open the " + what);
  return *text;
}

// "1.5" for 1.5, "2" for 2, "0.8" for 0.8: the shortest text that reads back the same.
std::string number_id(double v, int min_decimals = 0) {
  char buf[32];
  for (int d = min_decimals; d <= 6; ++d) {
    std::snprintf(buf, sizeof buf, "%.*f", d, v);
    if (std::stod(buf) == v) return buf;
  }
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Free text (a name, a path).
void read_text_key(Section& s, std::string_view key, std::string& out) {
  YAML::Node n = s.raw(key);
  if (!n) return;
  if (!n.IsScalar()) s.fail(key, "expected text");
  out = n.Scalar();
}

std::vector<int> read_int_list(Section& s, std::string_view key, int lo, int hi) {
  std::vector<double> raw;
  s.read(key, raw, closed(lo, hi));
  std::vector<int> out;
  for (double v : raw) {
    if (v != std::floor(v)) s.fail(key, "expected integers in [" + std::to_string(lo) + ", " +
                                            std::to_string(hi) + "], got " + number_id(v, 1));
    out.push_back(static_cast<int>(v));
  }
  return out;
}

std::vector<std::string> read_strategies(Section& s) {
  std::vector<std::string> out;
  YAML::Node list = s.raw("strategies");
  const auto names = agents::strategy_names();
  if (!list) return {names.begin(), names.end()};
  std::string allowed = "a list of";
  for (std::size_t i = 0; i < names.size(); ++i) allowed += (i ? " | " : " ") + std::string(names[i]);
  if (!list.IsSequence() || list.size() == 0) s.fail("strategies", "expected " + allowed);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string v = list[i].IsScalar() ? list[i].Scalar() : "";
    if (std::find(names.begin(), names.end(), v) == names.end())
      s.fail("strategies", "item " + std::to_string(i) + ": expected " + allowed + ", got '" + v + "'");
    for (const auto& seen : out)
      if (seen == v) s.fail("strategies", "'" + v + "' is listed twice");
    out.push_back(v);
  }
  return out;
}

// alpha: a list of stability indices in (0, 2] and/or "auto".
struct AlphaValue {
  double alpha = 0;
  bool is_auto = false;
  int line = 0;  // of the item in the experiment file
};
std::vector<AlphaValue> read_alphas(Section& s) {
  std::vector<AlphaValue> out;
  YAML::Node list = s.raw("alpha");
  if (!list) return out;
  const char* allowed = "a list of numbers in (0, 2] or auto";
  if (!list.IsSequence() || list.size() == 0) s.fail("alpha", std::string("expected ") + allowed);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string v = list[i].IsScalar() ? list[i].Scalar() : "";
    const int line = list[i].Mark().line + 1;
    if (v == "auto") {
      out.push_back({0, true, line});
      continue;
    }
    char* end = nullptr;
    const double a = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !(a > 0 && a <= 2))
      s.fail("alpha", "item " + std::to_string(i) + ": expected " + allowed + ", got '" + v + "'");
    out.push_back({a, false, line});
  }
  return out;
}

// One key is the other or lies inside it ("controller.steps" and "controller.steps.alpha").
bool overlaps(const std::string& a, const std::string& b) {
  auto inside = [](const std::string& k, const std::string& p) {
    return k.size() > p.size() && k.compare(0, p.size(), p) == 0 && k[p.size()] == '.';
  };
  return a == b || inside(a, b) || inside(b, a);
}

void set_flow_style(YAML::Node n) {
  if (n.IsSequence()) {
    n.SetStyle(YAML::EmitterStyle::Flow);
    for (std::size_t i = 0; i < n.size(); ++i) set_flow_style(n[i]);
  } else if (n.IsMap()) {
    n.SetStyle(YAML::EmitterStyle::Flow);
    for (auto kv : n) set_flow_style(kv.second);
  }
}

// A value as one line of YAML that reads back as the same value.
std::string flow_text(const YAML::Node& n) {
  YAML::Node copy = YAML::Clone(n);
  set_flow_style(copy);
  YAML::Emitter out;
  out << copy;
  return out.c_str();
}

bool is_quoted(const YAML::Node& n) { return n.Tag() == "!"; }

// A plain scalar that reads as a number, e.g. "0.5", "10", "1e3".
std::optional<double> plain_number(const YAML::Node& n) {
  if (!n.IsScalar() || is_quoted(n)) return std::nullopt;
  const std::string& t = n.Scalar();
  double v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || end != t.data() + t.size()) return std::nullopt;
  return v;
}

// The JSON of a YAML value: numbers, true/false and null typed, quoted text as text.
Json json_of(const YAML::Node& n) {
  if (n.IsSequence()) {
    Json a = Json::array();
    for (std::size_t i = 0; i < n.size(); ++i) a.push_back(json_of(n[i]));
    return a;
  }
  if (n.IsMap()) {
    Json o = Json::object();
    for (const auto& kv : n) o[kv.first.Scalar()] = json_of(kv.second);
    return o;
  }
  if (!n.IsScalar()) return nullptr;
  const std::string& t = n.Scalar();
  if (is_quoted(n)) return t;
  if (t == "true" || t == "True" || t == "TRUE") return true;
  if (t == "false" || t == "False" || t == "FALSE") return false;
  long long i = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), i);
  if (ec == std::errc() && end == t.data() + t.size()) return i;
  if (const std::optional<double> v = plain_number(n)) return *v;
  return t;
}

// A `factors:` entry: a scenario key, its levels and each level's part of a condition id.
struct Factor {
  std::string key;
  std::vector<FactorSetting> levels;
  std::vector<std::string> id_parts;
};

// Why a key cannot be a factor (the trial overrides or another factor set it), or "".
std::string reserved_reason(const std::string& key, const ExperimentSpec& spec, bool alpha_swept) {
  if (key == "robots" || key == "targets") return "use the experiment's " + key + ": list (it is a factor already)";
  if (key == "seed") return "every trial's seed comes from first_seed: (the same across conditions)";
  if (key == "strategy") return "use strategies:";
  if (key == "max_time_s") return "the experiment's max_time_s: sets every trial's limit";
  if (key == "control_period_steps" && spec.control_period_steps)
    return "the experiment's control_period_steps: sets it";
  if (alpha_swept && overlaps(key, "controller.steps.alpha")) return "alpha: sweeps controller.steps.alpha already";
  return "";
}

// The shortest dotted tail of each key that no other key ends with: "k_rep", or
// "targets.range_m" beside "neighbours.range_m".
std::vector<std::string> short_names(const std::vector<std::string>& keys) {
  auto ends_with = [](const std::string& key, const std::string& tail) {
    return key == tail || (key.size() > tail.size() && key.compare(key.size() - tail.size(), tail.size(), tail) == 0 &&
                           key[key.size() - tail.size() - 1] == '.');
  };
  std::vector<std::string> out;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    std::string name = keys[i];
    for (std::size_t dot = keys[i].rfind('.'); dot != std::string::npos && dot > 0;
         dot = keys[i].rfind('.', dot - 1)) {
      const std::string tail = keys[i].substr(dot + 1);
      bool unique = true;
      for (std::size_t k = 0; k < keys.size(); ++k)
        if (k != i && ends_with(keys[k], tail)) unique = false;
      if (unique) {
        name = tail;
        break;
      }
    }
    out.push_back(name);
  }
  return out;
}

// Each level's part of a condition id: NAME + number ("k_rep0.5"), NAME_text ("generator_cms"),
// or NAME_vI (the I-th value, 1-based) for lists, maps, long texts, and texts that would clash.
std::vector<std::string> id_parts(const std::string& name, const std::vector<YAML::Node>& values) {
  std::vector<std::string> labels;
  bool by_position = false;
  for (const YAML::Node& v : values) {
    if (const std::optional<double> x = plain_number(v)) {
      labels.push_back(number_id(*x));
      continue;
    }
    if (!v.IsScalar()) by_position = true;
    std::string text = v.IsScalar() ? v.Scalar() : "";
    for (char& ch : text)
      if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '_' || ch == '+' || ch == '-')) ch = '_';
    if (text.empty() || text.size() > 32) by_position = true;
    labels.push_back("_" + text);
  }
  for (std::size_t i = 0; i < labels.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (labels[i] == labels[k]) by_position = true;
  std::vector<std::string> out;
  for (std::size_t i = 0; i < labels.size(); ++i)
    out.push_back(name + (by_position ? "_v" + std::to_string(i + 1) : labels[i]));
  return out;
}

// A scenario key the experiment sets (a factor, a strategy's setting): a dotted path that the
// experiment's own keys do not set and that overlaps none set before it (each a key and how an
// error names it: "factors.KEY" or KEY).
void check_set_key(Section& s, const std::string& key, const ExperimentSpec& spec, bool alpha_swept,
                   const std::vector<std::pair<std::string, std::string>>& before) {
  try {
    config::internal::split_key_path(key);
  } catch (const ConfigError& e) {
    s.fail(key, e.problem());
  }
  if (const std::string why = reserved_reason(key, spec, alpha_swept); !why.empty()) s.fail(key, why);
  for (const auto& [other, named] : before)
    if (overlaps(other, key)) s.fail(key, "overlaps " + named + ": set each key once");
}

std::vector<Factor> read_factors(Section& root, const ExperimentSpec& spec, bool alpha_swept) {
  std::vector<Factor> out;
  YAML::Node map = root.raw("factors");
  if (!map) return out;
  if (!map.IsMap() || map.size() == 0)
    root.fail("factors", "expected a mapping of scenario keys to lists of values, e.g. "
                         "controller.potential_field.k_rep: [0.5, 2]");
  Section section(map, root.file(), "factors");  // refuses a key given twice
  std::vector<std::vector<YAML::Node>> values;
  for (const auto& kv : map) {
    Factor f;
    f.key = kv.first.Scalar();
    std::vector<std::pair<std::string, std::string>> before;
    for (const Factor& g : out) before.emplace_back(g.key, "factors." + g.key);
    check_set_key(section, f.key, spec, alpha_swept, before);
    const YAML::Node list = kv.second;
    if (!list.IsSequence() || list.size() == 0)
      section.fail(f.key, "expected a list of values, e.g. [0.5, 2] (one condition each)");
    values.emplace_back();
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node v = list[i];
      config::internal::check_unique_keys(v, *root.file(), section.key_path(f.key) + "[" + std::to_string(i) + "]");
      FactorSetting level{f.key, flow_text(v), sim::json_text(json_of(v)), v.Mark().line + 1};
      for (const FactorSetting& seen : f.levels)
        if (seen.yaml == level.yaml)
          section.fail_at(v, f.key, "item " + std::to_string(i) + ": " + level.yaml + " is listed twice");
      f.levels.push_back(level);
      values.back().push_back(v);
    }
    out.push_back(f);
  }
  std::vector<std::string> keys;
  for (const Factor& f : out) keys.push_back(f.key);
  const std::vector<std::string> names = short_names(keys);
  for (std::size_t j = 0; j < out.size(); ++j) out[j].id_parts = id_parts(names[j], values[j]);
  return out;
}

// `strategy_settings:`: for strategies of the list, a mapping of scenario keys to one value each;
// no key a factor sets, or the experiment's own keys.
void read_strategy_settings(Section& root, ExperimentSpec& spec, bool alpha_swept) {
  YAML::Node map = root.raw("strategy_settings");
  if (!map) return;
  if (!map.IsMap() || map.size() == 0)
    root.fail("strategy_settings", "expected a mapping of strategies to their keys, e.g. "
                                   "fixed: {controller.steps.fixed_step_m: 5}");
  Section section(map, root.file(), "strategy_settings");  // refuses a strategy given twice
  for (const auto& kv : map) {
    const std::string strategy = kv.first.Scalar();
    if (std::find(spec.strategies.begin(), spec.strategies.end(), strategy) == spec.strategies.end())
      section.fail(strategy, "not in strategies:");
    const YAML::Node keys = kv.second;
    if (!keys.IsMap() || keys.size() == 0)
      section.fail(strategy, "expected a mapping of scenario keys to values, e.g. {controller.steps.fixed_step_m: 5}");
    Section inner(keys, root.file(), section.key_path(strategy));
    std::vector<FactorSetting> settings;
    for (const auto& k : keys) {
      const std::string key = k.first.Scalar();
      std::vector<std::pair<std::string, std::string>> before;
      for (const std::string& f : spec.factor_keys) before.emplace_back(f, "factors." + f);
      for (const FactorSetting& s : settings) before.emplace_back(s.key, s.key);
      check_set_key(inner, key, spec, alpha_swept, before);
      const YAML::Node v = k.second;
      config::internal::check_unique_keys(v, *root.file(), inner.key_path(key));
      settings.push_back({key, flow_text(v), sim::json_text(json_of(v)), v.Mark().line + 1});
    }
    spec.strategy_settings[strategy] = settings;
  }
}

// Loads a condition's derived scenario with its trials' overrides, for every strategy (one parse
// for the strategies that share it); an error is reported at the line of the experiment's value
// it is about, the strategy's own settings included.
// Returns whether its trials' targets regrow (the same for every strategy: strategy settings
// cannot change the measure).
bool check_condition(Section& root, const ExperimentSpec& spec, const config::RunConfig& base,
                     const Condition& c, int alpha_line) {
  std::set<bool> regrows;
  std::vector<std::string> keys;
  std::vector<std::string> names;
  std::vector<int> lines;
  if (c.alpha || c.alpha_auto) {
    keys.push_back("controller.steps.alpha");
    names.push_back("alpha");
    lines.push_back(alpha_line);
  }
  for (const FactorSetting& s : c.settings) {
    keys.push_back(s.key);
    names.push_back("factors." + s.key);
    lines.push_back(s.line);
  }
  const std::size_t condition_keys = keys.size();
  std::map<std::string, config::RunConfig> loaded;  // by scenario_id
  for (const std::string& strategy : spec.strategies) {
    keys.resize(condition_keys);
    names.resize(condition_keys);
    lines.resize(condition_keys);
    if (const auto it = spec.strategy_settings.find(strategy); it != spec.strategy_settings.end())
      for (const FactorSetting& s : it->second) {
        keys.push_back(s.key);
        names.push_back("strategy_settings." + strategy + "." + s.key);
        lines.push_back(s.line);
      }
    try {
      const std::string id = scenario_id(spec, c, strategy);
      auto at = loaded.find(id);
      if (at == loaded.end()) {
        config::RunConfig run =
            has_derived_scenario(spec, c, strategy)
                ? config::parse_run_config(condition_scenario_text(spec, c, strategy),
                                           spec.scenario_file.string() + " (condition " + id + ")")
                : base;
        run.scenario.robot_count = c.robots;
        run.scenario.target_count = c.targets;
        run.scenario.max_time_s = spec.max_time_s;
        if (spec.control_period_steps) run.control_period_steps = *spec.control_period_steps;
        at = loaded.emplace(id, std::move(run)).first;
      }
      config::RunConfig run = at->second;
      run.strategy = agents::strategy_from_string(strategy);
      config::validate(run);
      regrows.insert(run.scenario.targets.regrow_s > 0);
    } catch (const ConfigError& e) {
      const int i = config::error_key_index(e, keys);
      std::string problem = e.problem();
      if (!e.key().empty() && (i < 0 || e.key() != keys[static_cast<std::size_t>(i)]))
        problem = e.key() + ": " + problem;
      // A constraint between keys may hold for other combinations: name this one.
      if (e.key().empty() || i < 0) problem += " (condition " + c.id + ")";
      if (i >= 0) {
        const auto k = static_cast<std::size_t>(i);
        throw ConfigError(*root.file(), lines[k], names[k], problem);
      }
      // Not about a key the experiment sets: the robot or target count with the base scenario.
      root.fail(root.has("robots") ? "robots" : root.has("targets") ? "targets" : "scenario", problem);
    }
  }
  if (regrows.size() > 1)
    root.fail("strategy_settings", "sensors.targets.regrow_s: some strategies' targets regrow and others' do not "
                                   "(condition " + c.id + "); the measure must be one");
  return regrows.count(true) > 0;
}

void read_swarm(Section& root, ExperimentSpec& spec) {
  std::string scenario;
  read_text_key(root, "scenario", scenario);
  if (scenario.empty()) root.fail("scenario", "required: the base scenario file, e.g. ../paper.yaml");
  spec.scenario_file = spec.file.parent_path() / scenario;
  spec.scenario_text = read_text(spec.scenario_file, "scenario file");
  // The base scenario must load on its own: its errors name its own file and line.
  const config::RunConfig base = config::parse_run_config(spec.scenario_text, spec.scenario_file.string());
  spec.strategies = read_strategies(root);
  root.read("max_time_s", spec.max_time_s, positive());
  if (root.has("control_period_steps")) {
    int period = 1;
    root.read("control_period_steps", period, closed(1, 1000));
    spec.control_period_steps = period;
  }
  std::vector<int> robots = {base.scenario.robot_count};
  std::vector<int> targets = {base.scenario.target_count};
  if (root.has("robots")) robots = read_int_list(root, "robots", 1, 100000);
  if (root.has("targets")) targets = read_int_list(root, "targets", 0, 100000);
  std::vector<AlphaValue> alphas = read_alphas(root);
  const bool sweep_alpha = !alphas.empty();
  if (!sweep_alpha) alphas.push_back({});
  const std::vector<Factor> factors = read_factors(root, spec, sweep_alpha);
  for (const Factor& f : factors) spec.factor_keys.push_back(f.key);
  read_strategy_settings(root, spec, sweep_alpha);

  spec.x_factor = robots.size() > 1 ? "robots" : targets.size() > 1 ? "targets" : sweep_alpha ? "alpha" : "robots";
  if (robots.size() == 1 && targets.size() == 1 && !sweep_alpha)
    for (const Factor& f : factors)
      if (f.levels.size() > 1) {
        spec.x_factor = f.key;
        break;
      }
  if (root.has("x")) {
    std::vector<std::string> allowed = {"robots", "targets", "alpha"};
    allowed.insert(allowed.end(), spec.factor_keys.begin(), spec.factor_keys.end());
    std::string x;
    read_text_key(root, "x", x);
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    if (std::find(allowed.begin(), allowed.end(), x) == allowed.end())
      root.fail("x", "expected one of: " + list + "; got '" + x + "'");
    spec.x_factor = x;
  } else {
    root.raw("x");
  }

  // The grid: axes robots, targets, alpha, then each factor; x varies fastest.
  std::vector<std::size_t> sizes = {robots.size(), targets.size(), alphas.size()};
  for (const Factor& f : factors) sizes.push_back(f.levels.size());
  std::size_t x_axis = spec.x_factor == "robots" ? 0 : spec.x_factor == "targets" ? 1 : 2;
  for (std::size_t j = 0; j < factors.size(); ++j)
    if (factors[j].key == spec.x_factor) x_axis = 3 + j;
  std::vector<std::size_t> order;
  for (std::size_t a = 0; a < sizes.size(); ++a)
    if (a != x_axis) order.push_back(a);
  order.push_back(x_axis);
  std::vector<std::size_t> at(sizes.size(), 0);
  std::set<std::string> ids;
  for (bool more = true; more;) {
    Condition c;
    c.robots = robots[at[0]];
    c.targets = targets[at[1]];
    c.id = "r" + std::to_string(c.robots) + "-t" + std::to_string(c.targets);
    const AlphaValue& a = alphas[at[2]];
    if (sweep_alpha) {
      c.alpha_auto = a.is_auto;
      if (!a.is_auto) c.alpha = a.alpha;
      // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "-a" + std::string here.
      c.id += "-a";
      c.id += a.is_auto ? std::string("auto") : number_id(a.alpha);
    }
    for (std::size_t j = 0; j < factors.size(); ++j) {
      c.settings.push_back(factors[j].levels[at[3 + j]]);
      c.id += "-";
      c.id += factors[j].id_parts[at[3 + j]];
    }
    if (!ids.insert(c.id).second)
      root.fail("factors", "two conditions get the id '" + c.id + "': give the values distinct names");
    const bool regrows = check_condition(root, spec, base, c, a.line);
    if (spec.conditions.empty()) {
      spec.revisitable = regrows;
    } else if (regrows != spec.revisitable) {
      root.fail(root.has("factors") ? "factors" : "scenario",
                "sensors.targets.regrow_s: the targets of condition " + c.id + (regrows ? " regrow" : " do not regrow") +
                    " and those of " + spec.conditions.front().id + (regrows ? " do not" : " do") +
                    "; an experiment measures finds per hour (targets regrow) or search times, not both");
    }
    spec.conditions.push_back(c);
    // The next grid point, the last axis of `order` fastest.
    more = false;
    for (std::size_t k = order.size(); k-- > 0;) {
      if (++at[order[k]] < sizes[order[k]]) {
        more = true;
        break;
      }
      at[order[k]] = 0;
    }
  }
}

void read_theory(Section& root, ExperimentSpec& spec) {
  std::vector<double> mus;
  std::vector<double> ratios;
  root.read("mu", mus, left_open(1.0, 10.0));
  root.read("lambda_over_rv", ratios, left_open(1.0, 1e9));
  if (mus.empty()) root.fail("mu", "required: a list of exponents in (1, 10]");
  if (ratios.empty()) root.fail("lambda_over_rv", "required: a list of ratios > 1");
  TheoryParams& p = spec.theory;
  root.read("sensing_range_m", p.sensing_range_m, positive());
  root.read("targets_in_box", p.targets_in_box, closed(1, 10000000));
  root.read("finds_per_trial", p.finds, closed(1, 100000000));
  root.read("max_flights_per_trial", p.max_flights);
  if (p.max_flights < 1) root.fail("max_flights_per_trial", "expected an integer >= 1");
  spec.x_factor = "mu";
  root.read("x", spec.x_factor, {"mu"});
  for (double ratio : ratios)
    for (double mu : mus) {
      Condition c;
      c.lambda_over_rv = ratio;
      c.mu = mu;
      c.id = "lr" + number_id(ratio) + "-mu" + number_id(mu, 2);
      spec.conditions.push_back(c);
    }
}

void read_analysis(Section& root, AnalysisSpec& a) {
  if (!root.has("analysis")) return;
  Section s = root.child("analysis");
  a.declared = true;
  s.read("alpha", a.alpha, left_open(0.0, 0.5));
  s.read("equivalence_margin", a.equivalence_margin, closed(0.0, 1.0));
  s.read("bootstrap_resamples", a.resamples, closed(100, 10000000));
  s.read("seed", a.seed);
  s.finish();
}

}  // namespace

ExperimentSpec parse_experiment(std::string_view yaml, const std::filesystem::path& file) {
  auto name = std::make_shared<const std::string>(file.string());
  const YAML::Node doc = config::internal::load_document(yaml, *name);
  config::internal::check_unique_keys(doc, *name, "");
  if (!doc.IsMap()) throw ConfigError(*name + ": expected a mapping of experiment keys");
  ExperimentSpec spec;
  spec.file = file;
  spec.text = std::string(yaml);
  Section root(doc, name, "");
  read_text_key(root, "name", spec.name);
  if (spec.name.empty()) root.fail("name", "required: the experiment's name (also results/<name>)");
  for (char ch : spec.name)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_'))
      root.fail("name", "expected letters, digits, '-' and '_' only, got '" + spec.name + "'");
  read_text_key(root, "description", spec.description);
  std::string kind = "swarm";
  root.read("kind", kind, {"swarm", "theory"});
  spec.kind = kind == "swarm" ? Kind::kSwarm : Kind::kTheory;
  root.read("trials", spec.trials, closed(1, 100000));
  root.read("first_seed", spec.first_seed);
  read_analysis(root, spec.analysis);
  if (spec.kind == Kind::kSwarm) {
    read_swarm(root, spec);
  } else {
    read_theory(root, spec);
  }
  root.finish();
  spec.hash = mix64(hash_name(spec.text) ^ mix64(hash_name(spec.scenario_text)));
  return spec;
}

ExperimentSpec load_experiment(const std::filesystem::path& file) {
  return parse_experiment(read_text(file, "experiment file"), file);
}

std::vector<TrialSpec> enumerate_trials(const ExperimentSpec& spec) {
  std::vector<TrialSpec> out;
  const std::vector<std::string> none = {""};
  const auto& strategies = spec.kind == Kind::kSwarm ? spec.strategies : none;
  for (std::size_t c = 0; c < spec.conditions.size(); ++c)
    for (const auto& s : strategies)
      for (int i = 0; i < spec.trials; ++i) {
        TrialSpec t;
        t.condition = c;
        t.strategy = s;
        t.seed = spec.first_seed + static_cast<uint64_t>(i);
        t.key = spec.conditions[c].id + (s.empty() ? "" : "-" + s) + "-s" + std::to_string(t.seed);
        out.push_back(t);
      }
  return out;
}

bool has_derived_scenario(const Condition& c) { return c.alpha || c.alpha_auto || !c.settings.empty(); }

bool has_derived_scenario(const ExperimentSpec& spec, const Condition& c, const std::string& strategy) {
  return has_derived_scenario(c) || spec.strategy_settings.count(strategy) > 0;
}

std::string scenario_id(const ExperimentSpec& spec, const Condition& c, const std::string& strategy) {
  return spec.strategy_settings.count(strategy) ? c.id + "-" + strategy : c.id;
}

std::string condition_scenario_text(const ExperimentSpec& spec, const Condition& c) {
  return condition_scenario_text(spec, c, "");
}

std::string condition_scenario_text(const ExperimentSpec& spec, const Condition& c, const std::string& strategy) {
  if (!has_derived_scenario(spec, c, strategy)) return spec.scenario_text;
  YAML::Node doc = YAML::Load(spec.scenario_text);
  std::string sets;
  if (c.alpha || c.alpha_auto) {
    doc["controller"]["steps"]["alpha"] = c.alpha_auto ? std::string("auto") : number_id(*c.alpha);
    sets = std::string("controller.steps.alpha: ") + (c.alpha_auto ? "auto" : number_id(*c.alpha));
  }
  auto apply = [&](const std::vector<FactorSetting>& settings) {
    for (const FactorSetting& s : settings) {
      config::internal::set_key_path(doc, s.key, YAML::Load(s.yaml));
      sets += (sets.empty() ? "" : ", ") + s.key + ": " + config::internal::printable(s.yaml);
    }
  };
  apply(c.settings);
  std::string whose;
  if (const auto it = spec.strategy_settings.find(strategy); it != spec.strategy_settings.end()) {
    apply(it->second);
    whose = ", strategy " + strategy;
  }
  YAML::Emitter out;
  out << doc;
  return std::string("# ") + spec.scenario_file.filename().string() + " with " + sets + " (experiment " +
         spec.name + whose + ")\n" + out.c_str() + "\n";
}

config::RunOverrides trial_overrides(const ExperimentSpec& spec, const TrialSpec& t) {
  const Condition& c = spec.conditions[t.condition];
  config::RunOverrides o;
  o.seed = t.seed;
  o.robots = c.robots;
  o.targets = c.targets;
  o.strategy = t.strategy;
  o.max_time_s = spec.max_time_s;
  o.control_period_steps = spec.control_period_steps;
  return o;
}

TheoryParams theory_params(const ExperimentSpec& spec, const Condition& c) {
  TheoryParams p = spec.theory;
  p.mu = c.mu;
  p.lambda_over_rv = c.lambda_over_rv;
  return p;
}

uint64_t resolved_hash(const ExperimentSpec& spec, const TrialSpec& t, const std::filesystem::path& scenario_file) {
  uint64_t h = mix64(hash_name(spec.kind == Kind::kSwarm ? "swarm" : "theory"));
  const auto add = [&h](uint64_t v) { h = mix64(h ^ v); };
  const auto add_double = [&add](double v) {
    uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    add(bits);
  };
  if (spec.kind == Kind::kTheory) {
    const TheoryParams p = theory_params(spec, spec.conditions[t.condition]);
    for (double v : {p.mu, p.lambda_over_rv, p.sensing_range_m}) add_double(v);
    add(static_cast<uint64_t>(p.targets_in_box));
    add(static_cast<uint64_t>(p.finds));
    add(p.max_flights);
    add(t.seed);
    return h;
  }
  const config::RunConfig run = config::resolve_run_config(scenario_file.string(), trial_overrides(spec, t));
  add(config::run_hash(run));  // the scenario's text, its settings and every override
  // What the loader derives from it: the strategy's controller, alpha auto, FL's mean step.
  const agents::ControllerParams c = config::controller_for(run);
  for (double v : {c.steps.alpha, c.steps.mu, c.steps.fixed_step_m, c.steps.length_unit_m,
                   c.steps.max_step_m, c.steps.power_law_min, c.steps.power_law_max})
    add_double(v);
  add(static_cast<uint64_t>(c.steps.mantegna_n));
  add(static_cast<uint64_t>(c.steps.generator));
  for (double v : {run.scenario.arena.width_m, run.scenario.arena.height_m, run.scenario.max_time_s,
                   run.scenario.dt_s})
    add_double(v);
  return h;
}

}  // namespace levyswarm::experiment
