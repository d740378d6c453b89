#include "levyswarm/experiment/experiment_config.h"

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "experiment.h"

namespace levyswarm::experiment {
namespace {

const std::filesystem::path kDir = std::filesystem::path(LEVYSWARM_CONFIG_DIR) / "experiments";

std::string error_of(const std::string& yaml) {
  try {
    parse_experiment(yaml, kDir / "bad.yaml");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ExperimentConfig, Fig8IsPairedAcrossStrategies) {
  const ExperimentSpec s = load_experiment(kDir / "fig8.yaml");
  EXPECT_EQ(s.name, "fig8");
  ASSERT_EQ(s.conditions.size(), 6u);
  EXPECT_EQ(s.conditions[3].id, "r10-t8");
  EXPECT_EQ(s.strategies, (std::vector<std::string>{"levy+apf", "levy", "fixed"}));
  const auto trials = enumerate_trials(s);
  EXPECT_EQ(trials.size(), 6u * 3u * 20u);
  std::set<std::string> keys;
  std::set<uint64_t> seeds_lp;
  std::set<uint64_t> seeds_fl;
  for (const auto& t : trials) {
    keys.insert(t.key);
    if (t.condition == 0 && t.strategy == "levy+apf") seeds_lp.insert(t.seed);
    if (t.condition == 0 && t.strategy == "fixed") seeds_fl.insert(t.seed);
  }
  EXPECT_EQ(keys.size(), trials.size()) << "trial keys must be unique (one file each)";
  EXPECT_EQ(seeds_lp.size(), 20u);
  EXPECT_EQ(seeds_lp, seeds_fl);
  const config::RunOverrides o = trial_overrides(s, trials[0]);
  EXPECT_EQ(*o.robots, 10);
  EXPECT_EQ(*o.targets, 1);
  EXPECT_EQ(*o.max_time_s, 3600.0);
}

TEST(ExperimentConfig, EveryShippedFileLoads) {
  EXPECT_EQ(load_experiment(kDir / "fig9.yaml").conditions.size(), 7u);
  const ExperimentSpec a = load_experiment(kDir / "alpha.yaml");
  ASSERT_EQ(a.conditions.size(), 8u);
  EXPECT_EQ(a.conditions[1].id, "r10-t8-a0.8");
  EXPECT_TRUE(a.conditions[7].alpha_auto);
  EXPECT_NE(condition_scenario_text(a, a.conditions[1]).find("alpha: 0.8"), std::string::npos);
  EXPECT_NE(condition_scenario_text(a, a.conditions[7]).find("alpha: auto"), std::string::npos);
  const ExperimentSpec t = load_experiment(kDir / "theory.yaml");
  EXPECT_EQ(t.conditions.size(), 60u);
  EXPECT_EQ(t.conditions[0].id, "lr10-mu1.10");
  EXPECT_EQ(enumerate_trials(t)[0].key, "lr10-mu1.10-s1");
}

TEST(ExperimentConfig, TheAnalysisIsDeclaredInTheFile) {
  const ExperimentSpec s = load_experiment(kDir / "fig8.yaml");
  EXPECT_TRUE(s.analysis.declared);
  EXPECT_DOUBLE_EQ(s.analysis.alpha, 0.05);
  EXPECT_DOUBLE_EQ(s.analysis.equivalence_margin, 0.15);
  EXPECT_EQ(s.analysis.resamples, 10000);
  EXPECT_EQ(s.analysis.seed, 1u);
  const std::string base = "name: x\nscenario: ../paper.yaml\n";
  const ExperimentSpec none = parse_experiment(base, kDir / "x.yaml");
  EXPECT_FALSE(none.analysis.declared);
  EXPECT_DOUBLE_EQ(none.analysis.equivalence_margin, 0) << "no margin, no equivalence claims";
  const std::string e = error_of(base + "analysis:\n  equivalence_margin: 2\n");
  EXPECT_NE(e.find("bad.yaml:4: analysis.equivalence_margin"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  EXPECT_NE(error_of(base + "analysis:\n  margin: 0.1\n").find("analysis"), std::string::npos);
  EXPECT_NE(error_of(base + "analysis:\n  alpha: 0\n").find("analysis.alpha"), std::string::npos);
}

TEST(ExperimentConfig, ErrorsAreOneLineWithFileLineAndKey) {
  const std::string base = "name: x\nscenario: ../paper.yaml\n";
  EXPECT_NE(error_of(base + "trails: 20\n").find("bad.yaml:3: trails"), std::string::npos)
      << error_of(base + "trails: 20\n");
  EXPECT_NE(error_of(base + "strategies: [levy, walk]\n").find("strategies: item 1"), std::string::npos);
  EXPECT_NE(error_of(base + "alpha: [0.5, 2.5]\n").find("alpha: item 1"), std::string::npos);
  EXPECT_NE(error_of(base + "robots: [2.5]\n").find("robots"), std::string::npos);
  EXPECT_NE(error_of("scenario: ../paper.yaml\n").find("name: required"), std::string::npos);
  EXPECT_NE(error_of("name: x\n").find("scenario: required"), std::string::npos);
  EXPECT_NE(error_of("name: x\nscenario: nowhere.yaml\n").find("cannot open"), std::string::npos);
  EXPECT_NE(error_of("name: x\nkind: theory\nmu: [0.9]\nlambda_over_rv: [10]\n").find("mu"), std::string::npos);
  for (const auto& e : {error_of(base + "trails: 20\n"), error_of("name: x\n")})
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

// The condition ids and scenario texts of the code before `factors:` (commit e75f071),
// recomputed here: robots x targets x alpha, alpha written into controller.steps.
struct OldCondition {
  std::string id;
  std::string text;
};
std::vector<OldCondition> old_conditions(const std::filesystem::path& file) {
  const YAML::Node doc = YAML::LoadFile(file.string());
  const std::filesystem::path scenario_file = file.parent_path() / doc["scenario"].as<std::string>();
  std::ifstream in(scenario_file);
  std::ostringstream scenario_text;
  scenario_text << in.rdbuf();
  const YAML::Node base = YAML::Load(scenario_text.str());
  std::vector<int> robots = {base["robots"].as<int>()};
  std::vector<int> targets = {base["targets"].as<int>()};
  if (doc["robots"]) robots = doc["robots"].as<std::vector<int>>();
  if (doc["targets"]) targets = doc["targets"].as<std::vector<int>>();
  std::vector<std::string> alphas = {""};
  if (doc["alpha"]) alphas = doc["alpha"].as<std::vector<std::string>>();
  std::vector<OldCondition> out;
  for (int r : robots)
    for (int t : targets)
      for (const std::string& a : alphas) {
        OldCondition c{"r" + std::to_string(r) + "-t" + std::to_string(t), scenario_text.str()};
        if (!a.empty()) {
          // The old number_id: the shortest decimal text that reads back the same.
          std::string text = a;
          if (a != "auto") {
            char buf[32];
            for (int d = 0; d <= 6; ++d) {
              std::snprintf(buf, sizeof buf, "%.*f", d, std::stod(a));
              if (std::stod(buf) == std::stod(a)) break;
            }
            text = buf;
          }
          c.id += "-a" + text;
          YAML::Node d = YAML::Load(scenario_text.str());
          d["controller"]["steps"]["alpha"] = text;
          YAML::Emitter e;
          e << d;
          c.text = "# " + scenario_file.filename().string() + " with controller.steps.alpha: " + text +
                   " (experiment " + doc["name"].as<std::string>() + ")\n" + e.c_str() + "\n";
        }
        out.push_back(c);
      }
  return out;
}

TEST(ExperimentConfig, TodaysFilesKeepTheirConditionsAndScenarios) {
  for (const char* name : {"fig8.yaml", "fig9.yaml", "alpha.yaml", "underwater.yaml"}) {
    const ExperimentSpec s = load_experiment(kDir / name);
    const std::vector<OldCondition> old = old_conditions(kDir / name);
    ASSERT_EQ(s.conditions.size(), old.size()) << name;
    for (std::size_t i = 0; i < old.size(); ++i) {
      EXPECT_EQ(s.conditions[i].id, old[i].id) << name;
      EXPECT_EQ(condition_scenario_text(s, s.conditions[i]), old[i].text) << name << " " << old[i].id;
      EXPECT_TRUE(s.conditions[i].settings.empty());
    }
  }
}

// An experiment on ../paper.yaml with these lines added.
std::string sweep(const std::string& lines) {
  return "name: sweep\nscenario: ../paper.yaml\nstrategies: [levy+apf, levy]\ntrials: 3\nfirst_seed: 7\n" + lines;
}

TEST(ExperimentConfig, FactorsAreACrossProductWithTheirOwnIds) {
  const ExperimentSpec s = parse_experiment(sweep("robots: [5, 10]\n"
                                                  "factors:\n"
                                                  "  controller.potential_field.k_rep: [0.5, 2, 8]\n"
                                                  "  sensors.targets.pheromone_radius_m: [1, 3]\n"
                                                  "x: controller.potential_field.k_rep\n"),
                                            kDir / "sweep.yaml");
  EXPECT_EQ(s.x_factor, "controller.potential_field.k_rep");
  EXPECT_EQ(s.factor_keys, (std::vector<std::string>{"controller.potential_field.k_rep",
                                                     "sensors.targets.pheromone_radius_m"}));
  ASSERT_EQ(s.conditions.size(), 2u * 3u * 2u);
  std::set<std::tuple<int, double, double>> seen;
  std::set<std::string> ids;
  for (const Condition& c : s.conditions) {
    ASSERT_EQ(c.settings.size(), 2u);
    // The derived scenario, read by the scenario loader, holds the condition's values.
    const config::RunConfig run = config::parse_run_config(condition_scenario_text(s, c), c.id);
    seen.insert({c.robots, run.controller.potential_field.k_rep, run.scenario.targets.pheromone_radius_m});
    ids.insert(c.id);
    EXPECT_EQ(run.scenario.robot_count, 10) << "robots stay an override of the trial";
  }
  EXPECT_EQ(seen.size(), 12u) << "every combination once";
  EXPECT_EQ(ids.size(), 12u);
  EXPECT_TRUE(ids.count("r10-t8-k_rep0.5-pheromone_radius_m3")) << *ids.begin();
  // x varies fastest: each run of three neighbours shares everything else.
  for (std::size_t i = 0; i < s.conditions.size(); i += 3)
    for (std::size_t k = 1; k < 3; ++k) {
      EXPECT_EQ(s.conditions[i + k].robots, s.conditions[i].robots);
      EXPECT_EQ(s.conditions[i + k].settings[1].yaml, s.conditions[i].settings[1].yaml);
      EXPECT_NE(s.conditions[i + k].settings[0].yaml, s.conditions[i].settings[0].yaml);
    }
  const std::string text = condition_scenario_text(s, s.conditions[0]);
  EXPECT_EQ(text.rfind("# paper.yaml with controller.potential_field.k_rep: 0.5, "
                       "sensors.targets.pheromone_radius_m: 1 (experiment sweep)\n", 0), 0u) << text;
}

TEST(ExperimentConfig, SeedsArePairedAcrossEveryCondition) {
  const ExperimentSpec s = parse_experiment(
      sweep("targets: [4, 8]\nfactors:\n  controller.potential_field.k_rep: [0.5, 2]\n"), kDir / "sweep.yaml");
  ASSERT_EQ(s.conditions.size(), 4u);
  std::map<std::pair<std::size_t, std::string>, std::vector<uint64_t>> seeds;
  for (const TrialSpec& t : enumerate_trials(s)) seeds[{t.condition, t.strategy}].push_back(t.seed);
  ASSERT_EQ(seeds.size(), 4u * 2u);
  for (const auto& [group, list] : seeds) EXPECT_EQ(list, (std::vector<uint64_t>{7, 8, 9}));
}

TEST(ExperimentConfig, FactorIdsStayReadableAndUnique) {
  const ExperimentSpec s = parse_experiment(
      sweep("factors:\n"
            "  controller.max_turn_rate_radps: [1, 1.5]\n"
            "  robot.max_turn_rate_radps: [3]\n"
            "  controller.steps.generator: [cms, mantegna]\n"
            "  controller.pheromone.enabled: [true, false]\n"
            "  controller.potential_field: [{k_rep: 1}, {k_rep: 2, rho0_m: 1}]\n"),
      kDir / "sweep.yaml");
  ASSERT_EQ(s.conditions.size(), 2u * 2u * 2u * 2u);
  EXPECT_EQ(s.x_factor, "controller.max_turn_rate_radps") << "the first factor with more than one value";
  std::set<std::string> ids;
  for (const Condition& c : s.conditions) {
    ids.insert(c.id);
    for (char ch : c.id)
      EXPECT_TRUE(std::isalnum(static_cast<unsigned char>(ch)) || std::string("-_.+").find(ch) != std::string::npos)
          << c.id;
  }
  EXPECT_EQ(ids.size(), s.conditions.size());
  EXPECT_TRUE(ids.count("r10-t8-controller.max_turn_rate_radps1.5-robot.max_turn_rate_radps3-generator_cms-"
                        "enabled_false-potential_field_v2"))
      << *ids.begin();
  // Values keep their type in the records: numbers, true/false, text, objects.
  const Condition& c = s.conditions.back();
  const nlohmann::json f = nlohmann::json::parse(trial_record(s, enumerate_trials(s).back(), "{\"all_found\": true}", 0))["factors"];
  EXPECT_EQ(f["robots"], c.robots);
  EXPECT_TRUE(f["controller.max_turn_rate_radps"].is_number());
  EXPECT_TRUE(f["controller.pheromone.enabled"].is_boolean());
  EXPECT_TRUE(f["controller.steps.generator"].is_string());
  EXPECT_EQ(f["controller.potential_field"], nlohmann::json::parse(R"({"k_rep": 2, "rho0_m": 1})"));
  const config::RunConfig run = config::parse_run_config(condition_scenario_text(s, c), c.id);
  EXPECT_DOUBLE_EQ(run.controller.potential_field.rho0_m, 1.0);
  EXPECT_DOUBLE_EQ(run.controller.max_turn_rate_radps, 1.5);
}

TEST(ExperimentConfig, StrategySettingsGiveOneStrategyAScenarioOfItsOwn) {
  const ExperimentSpec s = parse_experiment(
      sweep("factors:\n  controller.potential_field.k_rep: [0.5, 2]\n"
            "strategy_settings:\n  levy: {controller.steps.length_unit_m: 2, controller.steps.alpha: 1.5}\n"),
      kDir / "sweep.yaml");
  ASSERT_EQ(s.conditions.size(), 2u);
  ASSERT_EQ(s.strategy_settings.count("levy"), 1u);
  const Condition& c = s.conditions[1];
  EXPECT_EQ(scenario_id(s, c, "levy"), c.id + "-levy");
  EXPECT_EQ(scenario_id(s, c, "levy+apf"), c.id);
  const std::string levy = condition_scenario_text(s, c, "levy");
  const std::string lp = condition_scenario_text(s, c, "levy+apf");
  EXPECT_EQ(lp, condition_scenario_text(s, c)) << "a strategy without settings runs the condition's";
  const config::RunConfig rl = config::parse_run_config(levy, "levy.yaml");
  const config::RunConfig rp = config::parse_run_config(lp, "lp.yaml");
  EXPECT_EQ(rl.controller.steps.length_unit_m, 2.0);
  EXPECT_EQ(rl.controller.steps.alpha, 1.5);
  EXPECT_EQ(rp.controller.steps.length_unit_m, 1.0);
  EXPECT_EQ(rl.controller.potential_field.k_rep, 2.0) << "the condition's keys too";
  EXPECT_NE(levy.find("strategy levy"), std::string::npos) << levy.substr(0, 200);
  // Without factors: only the strategy with settings gets a derived scenario.
  const ExperimentSpec one = parse_experiment(sweep("strategy_settings:\n  levy: {controller.steps.alpha: 1.5}\n"),
                                              kDir / "sweep.yaml");
  EXPECT_FALSE(has_derived_scenario(one, one.conditions[0], "levy+apf"));
  EXPECT_TRUE(has_derived_scenario(one, one.conditions[0], "levy"));
}

TEST(ExperimentConfig, TargetsThatRegrowMakeTheMeasureFindsPerHour) {
  EXPECT_FALSE(parse_experiment(sweep(""), kDir / "sweep.yaml").revisitable);
  const ExperimentSpec s =
      parse_experiment(sweep("factors:\n  sensors.targets.regrow_s: [60, 600]\n"), kDir / "sweep.yaml");
  EXPECT_TRUE(s.revisitable);
  EXPECT_TRUE(load_experiment(kDir / "revisit.yaml").revisitable);
}

TEST(ExperimentConfig, ABadFactorIsOneLineAtItsValue) {
  const std::pair<std::string, std::vector<std::string>> cases[] = {
      // line 6 is the first line after sweep()'s five
      {"factors:\n  controller.potential_field.k_rep:\n    - 0.5\n    - -2\n",
       {"sweep.yaml:9: factors.controller.potential_field.k_rep: expected a number >= 0, got -2"}},
      {"factors:\n  controller.potential_field.k_rpe: [1]\n",
       {"sweep.yaml:7: factors.controller.potential_field.k_rpe: unknown key", "k_rep"}},
      {"factors:\n  controller.steps.generator: [cms, gauss]\n",
       {"sweep.yaml:7: factors.controller.steps.generator: ", "mantegna", "gauss"}},
      {"factors:\n  controller.pheromone.enabled: [maybe]\n",
       {"sweep.yaml:7: factors.controller.pheromone.enabled: expected true or false"}},
      {"factors:\n  controller.nowhere.k: [1]\n",
       {"sweep.yaml:7: factors.controller.nowhere.k: controller.nowhere: unknown key"}},
      {"factors:\n  controller.catching.catch_range_m: [0.5, 5]\n",
       {"sweep.yaml:7: factors.controller.catching.catch_range_m:", "sensing_range_m", "(condition r10-t8-catch_range_m5)"}},
      {"factors:\n  robots.x: [1]\n", {"sweep.yaml:7: factors.robots.x: robots holds a value"}},
      {"factors:\n  robots: [1, 2]\n", {"sweep.yaml:7: factors.robots: use the experiment's robots: list"}},
      {"alpha: [1]\nfactors:\n  controller.steps: [{alpha: 1}]\n", {"sweep.yaml:8: factors.controller.steps:", "alpha:"}},
      {"factors:\n  controller.potential_field.k_rep: 2\n", {"sweep.yaml:7: factors.controller.potential_field.k_rep: expected a list"}},
      {"factors:\n  controller.potential_field.k_rep: [2, 2]\n", {"sweep.yaml:7:", "listed twice"}},
      {"factors:\n  controller.potential_field.k_rep: [2]\n  controller.potential_field.k_rep: [3]\n",
       {"sweep.yaml:8: factors.controller.potential_field.k_rep: key given twice in one mapping (first on line 7)"}},
      {"factors:\n  controller.potential_field: [{k_rep: 1}]\n  controller.potential_field.k_rep: [3]\n",
       {"sweep.yaml:8: factors.controller.potential_field.k_rep: overlaps factors.controller.potential_field"}},
      {"factors:\n  controller.potential_field: [{k_rep: 1,\n     k_rep: 2}]\n",
       {"sweep.yaml:8: factors.controller.potential_field[0].k_rep: key given twice"}},
      {"factors:\n  a..b: [1]\n", {"sweep.yaml:7: factors.a..b: expected a dotted key"}},
      {"factors:\n  controller.potential_field.k_rep: [2]\nx: k_rep\n",
       {"sweep.yaml:8: x: expected one of: robots, targets, alpha, controller.potential_field.k_rep"}},
      {"trials: 4\n", {"sweep.yaml:6: trials: key given twice in one mapping (first on line 4)"}},
      {"strategy_settings:\n  crw: {controller.turn.mean_cosine: 0.5}\n", {"sweep.yaml:7: strategy_settings.crw: not in strategies:"}},
      {"strategy_settings:\n  levy: {controller.turn.mean_cosine: 1.5}\n",
       {"sweep.yaml:7: strategy_settings.levy.controller.turn.mean_cosine:", "[0, 1)"}},
      {"strategy_settings:\n  levy: {controller.turn.mean_cosine: 0.5}\n  levy+apf: {controller.turn.mean_cosine: 1.5}\n",
       {"sweep.yaml:8: strategy_settings.levy+apf.controller.turn.mean_cosine:"}},  // the bad one's line
      {"strategy_settings:\n  levy: {seed: 3}\n", {"sweep.yaml:7: strategy_settings.levy.seed:", "first_seed"}},
      {"factors:\n  controller.steps.alpha: [1, 1.5]\nstrategy_settings:\n  levy: {controller.steps: {alpha: 2}}\n",
       {"sweep.yaml:9: strategy_settings.levy.controller.steps: overlaps factors.controller.steps.alpha"}},
      {"strategy_settings:\n  levy: 5\n", {"sweep.yaml:7: strategy_settings.levy: expected a mapping"}},
      // One measure per experiment: targets that regrow in some conditions only, or strategies.
      {"factors:\n  sensors.targets.regrow_s: [0, 60]\n",
       {"sweep.yaml:6: factors: sensors.targets.regrow_s:", "finds per hour", "not both"}},
      {"strategy_settings:\n  levy: {sensors.targets.regrow_s: 60}\n",
       {"sweep.yaml:6: strategy_settings: sensors.targets.regrow_s:", "the measure must be one"}},
      {"factors:\n  sensors.targets.regrow_s: [0.001]\n",
       {"sweep.yaml:7: factors.sensors.targets.regrow_s:", "dt_s"}},
  };
  for (const auto& [lines, parts] : cases) {
    std::string msg;
    try {
      parse_experiment(sweep(lines), kDir / "sweep.yaml");
    } catch (const config::ConfigError& e) {
      msg = e.what();
    }
    ASSERT_FALSE(msg.empty()) << "accepted: " << lines;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_EQ(msg.rfind((kDir / "sweep.yaml").string(), 0), 0u) << msg;
    for (const std::string& part : parts) EXPECT_NE(msg.find(part), std::string::npos) << "'" << part << "' not in: " << msg;
  }
}

}  // namespace
}  // namespace levyswarm::experiment
