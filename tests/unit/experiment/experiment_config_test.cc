#include "experiment_config.h"

#include <set>
#include <string>

#include <gtest/gtest.h>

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
  const cli::RunOverrides o = trial_overrides(s, trials[0]);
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

}  // namespace
}  // namespace levyswarm::experiment
