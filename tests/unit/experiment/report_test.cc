#include "levyswarm/experiment/report.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace levyswarm::experiment {
namespace {

namespace fs = std::filesystem;

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

// A results folder by hand: one condition, two strategies, 4 seeds; levy+apf always faster,
// fixed censored (at the 100 s limit) in two trials.
fs::path make_dir() {
  const fs::path dir = fs::temp_directory_path() / ("report_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "trials");
  write(dir / "experiment.json", R"({"name":"t","description":"d","kind":"swarm","trials":4,
    "first_seed":1,"x":"targets","strategies":["levy+apf","fixed"],"max_time_s":100,
    "conditions":[{"id":"r2-t1","factors":{"robots":2,"targets":1}}]})");
  const double lp[] = {10, 20, 30, 40};
  const double fl[] = {15, 100, 35, 100};
  for (int i = 0; i < 4; ++i) {
    for (const char* s : {"levy+apf", "fixed"}) {
      const double v = std::string(s) == "fixed" ? fl[i] : lp[i];
      const bool censored = v >= 100;
      nlohmann::json j = {{"experiment", "t"}, {"condition", "r2-t1"}, {"strategy", s},
                          {"seed", i + 1}, {"censored", censored},
                          {"run", {{"all_found", !censored}, {"search_time_s", v}}}};
      write(dir / "trials" / ("r2-t1-" + std::string(s) + "-s" + std::to_string(i + 1) + ".json"), j.dump());
    }
  }
  return dir;
}

TEST(Report, CensoredTrialsAreCountedAtTheirLimitAndShown) {
  const fs::path dir = make_dir();
  const auto s = nlohmann::json::parse(summarize_dir(dir));
  const auto& fixed = s["conditions"][0]["groups"]["fixed"];
  EXPECT_EQ(fixed["n"], 4) << "censored trials are never dropped";
  EXPECT_EQ(fixed["censored"], 2);
  EXPECT_DOUBLE_EQ(fixed["mean"].get<double>(), (15 + 100 + 35 + 100) / 4.0);
  EXPECT_EQ(s["conditions"][0]["groups"]["levy+apf"]["censored"], 0);
  EXPECT_EQ(s["totals"]["censored"], 2);
  const auto& test = s["conditions"][0]["tests"][0];
  EXPECT_EQ(test["test"], "paired-rmst-permutation");
  EXPECT_EQ(test["a_lower_in"], 4);
  EXPECT_NEAR(test["p"].get<double>(), 2.0 / 16.0, 1e-12);  // 2 of the 16 sign flips reach |sum| 150
  const std::string md = markdown_report(summarize_dir(dir));
  EXPECT_NE(md.find("censored (counted at the limit)"), std::string::npos);
  EXPECT_NE(md.find("| r2-t1 | fixed | 4 | 62.5 | 67.5 |"), std::string::npos) << md;
  EXPECT_NE(md.find("lower bounds"), std::string::npos);
  fs::remove_all(dir);
}

// Targets that regrow (measure finds_per_hour): levy+apf finds more than fixed in every one of
// 6 seeds; every trial "censored" by all_found false, which a rate must ignore.
TEST(Report, FindsPerHourAreComparedHigherIsBetterAndNeverCensored) {
  const fs::path dir = fs::temp_directory_path() / ("report_rate_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "trials");
  write(dir / "experiment.json", R"({"name":"r","description":"d","kind":"swarm","trials":6,
    "first_seed":1,"x":"targets","strategies":["levy+apf","fixed"],"max_time_s":1800,
    "measure":"finds_per_hour","analysis":{"declared":true,"alpha":0.05,"equivalence_margin":0.15},
    "conditions":[{"id":"r2-t1","factors":{"robots":2,"targets":1}}]})");
  const double lp[] = {60, 62, 70, 58, 66, 64};
  const double fl[] = {40, 44, 50, 30, 46, 42};
  for (int i = 0; i < 6; ++i)
    for (const char* s : {"levy+apf", "fixed"}) {
      const double v = std::string(s) == "fixed" ? fl[i] : lp[i];
      nlohmann::json j = {{"experiment", "r"}, {"condition", "r2-t1"}, {"strategy", s}, {"seed", i + 1},
                          {"censored", false},
                          {"run", {{"all_found", false}, {"search_time_s", 1800}, {"revisit", {{"finds", v / 2},
                                                                                            {"finds_per_hour", v}}}}}};
      write(dir / "trials" / ("r2-t1-" + std::string(s) + "-s" + std::to_string(i + 1) + ".json"), j.dump());
    }
  const auto s = nlohmann::json::parse(summarize_dir(dir));
  EXPECT_EQ(s["value"], "finds_per_hour");
  const auto& g = s["conditions"][0]["groups"]["fixed"];
  EXPECT_DOUBLE_EQ(g["mean"].get<double>(), 42.0);
  EXPECT_EQ(g["censored"], 0);
  EXPECT_FALSE(g.contains("rmst_s")) << "no survival statistics of a rate";
  const auto& t = s["conditions"][0]["tests"][0];
  EXPECT_EQ(t["test"], "paired-mean-permutation");
  EXPECT_DOUBLE_EQ(t["difference"].get<double>(), 63.333333333333336 - 42.0);
  EXPECT_EQ(t["a_higher_in"], 6);
  EXPECT_NEAR(t["p"].get<double>(), 2.0 / 64.0, 1e-12);  // only all + and all - reach the sum
  EXPECT_GT(t["difference_ci"][0].get<double>(), 0.0);
  EXPECT_NEAR(t["equivalence"]["margin"].get<double>(), 0.15 * 42.0, 1e-9);
  EXPECT_EQ(t["verdict"], "L+P finds more (Holm p = 0.031)");
  EXPECT_FALSE(t.contains("logrank_p"));
  const std::string md = markdown_report(summarize_dir(dir));
  EXPECT_NE(md.find("mean A - B [95% CI] (finds/h)"), std::string::npos) << md;
  EXPECT_NE(md.find("| r2-t1 | levy+apf | fixed | paired mean, exact | 6 | 6/6 | 21.3 ["), std::string::npos) << md;
  EXPECT_EQ(md.find("KM median"), std::string::npos) << md;
  EXPECT_NE(md.find("% of B's mean"), std::string::npos) << md;
  fs::remove_all(dir);
}

TEST(Report, TheMeansIntervalIsCutAtZeroAndSaysSo) {
  const fs::path dir = make_dir();
  const auto s = nlohmann::json::parse(summarize_dir(dir));
  // fixed: 15, 100, 35, 100: mean 62.5 -+ 3.182 x 43.3 / 2, whose low end is below 0.
  const auto& fixed = s["conditions"][0]["groups"]["fixed"];
  EXPECT_EQ(fixed["ci95_low"].get<double>(), 0.0);
  EXPECT_TRUE(fixed["ci95_low_cut"].get<bool>());
  EXPECT_GT(fixed["ci95_high"].get<double>(), 125.0) << "the high end stays the t interval's";
  // levy+apf: 10, 20, 30, 40: 25 -+ 20.5, inside [0, inf): as it is.
  const auto& lp = s["conditions"][0]["groups"]["levy+apf"];
  EXPECT_NEAR(lp["ci95_low"].get<double>(), 25 - 3.182446305284263 * 12.909944487358056 / 2, 1e-9);
  EXPECT_FALSE(lp["ci95_low_cut"].get<bool>());
  const std::string md = markdown_report(summarize_dir(dir));
  EXPECT_NE(md.find("| [0.0*, "), std::string::npos) << md;
  EXPECT_NE(md.find("its low end is cut at 0"), std::string::npos) << md;
  EXPECT_NE(md.find("| [4.5, 45.5] |"), std::string::npos) << "levy+apf's, unmarked: " << md;
  const std::string per_condition = md.substr(0, md.find("## Strategies compared"));
  EXPECT_EQ(per_condition.find("[-"), std::string::npos) << "no negative bound of a time: " << md;
  fs::remove_all(dir);
}

TEST(Report, NoCutNoNote) {
  const fs::path dir = make_dir();
  for (int i = 1; i <= 4; ++i) {  // fixed as levy+apf: 10, 20, 30, 40, nothing cut
    nlohmann::json j = {{"experiment", "t"}, {"condition", "r2-t1"}, {"strategy", "fixed"},
                        {"seed", i}, {"censored", false},
                        {"run", {{"all_found", true}, {"search_time_s", 10.0 * i}}}};
    write(dir / "trials" / ("r2-t1-fixed-s" + std::to_string(i) + ".json"), j.dump());
  }
  const std::string md = markdown_report(summarize_dir(dir));
  EXPECT_EQ(md.find("*, "), std::string::npos) << md;
  EXPECT_EQ(md.find("its low end is cut at 0"), std::string::npos) << md;
  fs::remove_all(dir);
}

TEST(Report, MissingTrialsShowAsIncomplete) {
  const fs::path dir = make_dir();
  fs::remove(dir / "trials" / "r2-t1-fixed-s4.json");
  const std::string md = markdown_report(summarize_dir(dir));
  EXPECT_NE(md.find("| r2-t1 | fixed | 3 of 4 |"), std::string::npos) << md;
  const auto s = nlohmann::json::parse(summarize_dir(dir));
  EXPECT_EQ(s["conditions"][0]["tests"][0]["test"], "mann-whitney-u") << "seeds differ: unpaired";
  fs::remove_all(dir);
}

TEST(Report, SurvivalStatisticsPerGroupAndLogRankPerPair) {
  const fs::path dir = make_dir();
  const auto s = nlohmann::json::parse(summarize_dir(dir));
  const auto& lp = s["conditions"][0]["groups"]["levy+apf"];
  const auto& fixed = s["conditions"][0]["groups"]["fixed"];
  // levy+apf finishes at 10, 20, 30, 40: S = 0.5 after 20, below it from 30 on; the RMST of
  // uncensored times is their mean. statsmodels' quantile_ci gives [10, 40].
  EXPECT_EQ(lp["km_median_s"], 30.0);
  EXPECT_EQ(lp["km_median_ci_s"], nlohmann::json::parse("[10.0, 40.0]"));
  EXPECT_DOUBLE_EQ(lp["rmst_s"].get<double>(), 25.0);
  EXPECT_EQ(lp["rmst_tau_s"], 100.0);
  EXPECT_EQ(lp["km_curve"], nlohmann::json::parse("[[0,0],[10,0.25],[20,0.5],[30,0.75],[40,1]]"));
  EXPECT_TRUE(lp["km_censored"].empty());
  // fixed: 15 and 35 finish, two censored at 100: S stays 0.5, the median is not reached, and
  // so is the upper limit (statsmodels: [15, inf]). Censored at the limit, the RMST is the
  // mean of the capped times, 62.5.
  EXPECT_TRUE(fixed["km_median_s"].is_null());
  EXPECT_EQ(fixed["km_median_ci_s"][0], 15.0);
  EXPECT_TRUE(fixed["km_median_ci_s"][1].is_null());
  EXPECT_DOUBLE_EQ(fixed["rmst_s"].get<double>(), 62.5);
  EXPECT_LE(fixed["rmst_ci_s"][1].get<double>(), 100.0) << "cut at tau";
  EXPECT_EQ(fixed["km_censored"], nlohmann::json::parse("[[100, 0.5, 2]]"));
  // statsmodels.duration.survfunc.survdiff: chi2 = 1.8084110060119254, p = 0.17869896226004.
  const auto& test = s["conditions"][0]["tests"][0];
  EXPECT_NEAR(test["logrank_p"].get<double>(), 0.17869896226004, 1e-12);
  EXPECT_NEAR(test["logrank_chi2"].get<double>(), 1.8084110060119254, 1e-12);
  EXPECT_NEAR(test["p"].get<double>(), 2.0 / 16.0, 1e-12) << "the paired permutation p";
  const std::string md = markdown_report(summarize_dir(dir));
  EXPECT_NE(md.find("| 30.0 [10.0, 40.0] | 25.0 ["), std::string::npos) << md;
  EXPECT_NE(md.find("| n.r. [15.0, n.r.] | 62.5 ["), std::string::npos) << md;
  EXPECT_NE(md.find("| 0.1250 | 0.1250 | - | - | inconclusive | 0.1787 |"), std::string::npos) << md;
  fs::remove_all(dir);
}

TEST(Report, EachTableIsAFamilyWithHolmAndVerdicts) {
  const fs::path dir = make_dir();
  // The analysis: section as the runner records it: a 15% margin.
  write(dir / "experiment.json", R"({"name":"t","description":"d","kind":"swarm","trials":4,
    "first_seed":1,"x":"targets","strategies":["levy+apf","fixed"],"max_time_s":100,
    "analysis":{"declared":true,"alpha":0.05,"equivalence_margin":0.15,"bootstrap_resamples":2000,"seed":3},
    "conditions":[{"id":"r2-t1","factors":{"robots":2,"targets":1}},
                  {"id":"r2-t2","factors":{"robots":2,"targets":2}}]})");
  const auto s = nlohmann::json::parse(summarize_dir(dir));
  ASSERT_EQ(s["families"].size(), 2u);
  EXPECT_EQ(s["families"][0]["name"], "strategies");
  EXPECT_EQ(s["families"][0]["members"], 2) << "one pair in each of two conditions";
  EXPECT_EQ(s["families"][1]["name"], "trends");
  const auto& t = s["conditions"][0]["tests"][0];
  EXPECT_NEAR(t["p_holm"].get<double>(), 2 * 0.125, 1e-12) << "r2-t2 has no trials: its p of 1 counts";
  EXPECT_NEAR(t["equivalence"]["margin_s"].get<double>(), 0.15 * 62.5, 1e-9) << "15% of B's RMST";
  EXPECT_TRUE(t["equivalence"]["tested"].get<bool>());
  EXPECT_EQ(t["verdict"], "inconclusive");
  EXPECT_NEAR(t["rmst_difference_s"].get<double>(), 25 - 62.5, 1e-12);
  EXPECT_EQ(s["conditions"][1]["tests"][0]["test"], "none");
  EXPECT_EQ(s["provenance"]["trials_without_fingerprint"], 8);
  const std::string md = markdown_report(summarize_dir(dir));
  EXPECT_NE(md.find("**Family 'strategies'** (2 comparisons)"), std::string::npos) << md;
  EXPECT_NE(md.find("8 by code that recorded no fingerprint"), std::string::npos) << md;
  fs::remove_all(dir);
}

// A swarm results folder of these conditions (id, factors), x, strategies and 4 seeds; every
// (condition, seed) gets its own time, no trial censored. `scenario`: the manifest's
// scenario_file (text written there; none: no file).
struct HandCondition {
  std::string id;
  nlohmann::json factors;
};

fs::path make_factor_dir(const std::string& name, const std::string& x, const std::vector<HandCondition>& conditions,
                         const std::string& scenario = "") {
  const fs::path dir = fs::temp_directory_path() / ("report_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir / "trials");
  nlohmann::ordered_json m = {{"name", name}, {"description", "d"}, {"kind", "swarm"}, {"trials", 4},
                              {"first_seed", 1}, {"x", x}, {"strategies", {"levy+apf", "fixed"}},
                              {"max_time_s", 1000}};
  if (!scenario.empty()) {
    write(dir / "base.yaml", scenario);
    m["scenario_file"] = (dir / "base.yaml").string();
  }
  m["conditions"] = nlohmann::ordered_json::array();
  for (const auto& c : conditions) m["conditions"].push_back({{"id", c.id}, {"factors", c.factors}});
  write(dir / "experiment.json", m.dump());
  for (std::size_t i = 0; i < conditions.size(); ++i)
    for (const char* strategy : {"levy+apf", "fixed"})
      for (int seed = 1; seed <= 4; ++seed) {
        const double v = 10 + 7.0 * static_cast<double>(i) + 3.0 * seed + (std::string(strategy) == "fixed" ? 1 : 0);
        const nlohmann::json j = {{"experiment", name}, {"condition", conditions[i].id}, {"strategy", strategy},
                                  {"seed", seed}, {"censored", false},
                                  {"run", {{"all_found", true}, {"search_time_s", v}}}};
        write(dir / "trials" / (conditions[i].id + "-" + strategy + "-s" + std::to_string(seed) + ".json"), j.dump());
      }
  return dir;
}

nlohmann::ordered_json factors(const std::string& key, const nlohmann::json& value, const std::string& key2 = "",
                               const nlohmann::json& value2 = nullptr) {
  nlohmann::ordered_json f = {{"robots", 10}, {"targets", 4}, {key, value}};
  if (!key2.empty()) f[key2] = value2;
  return f;
}

// The pheromone model (text) along x, a second factor beside it: conditions in the order
// the experiment writes them (x fastest).
std::vector<HandCondition> model_by_radius() {
  std::vector<HandCondition> out;
  for (double r : {1.5, 3.0})
    for (const char* model : {"disperse", "avoid", "off"})
      out.push_back({std::string("m_") + model + "-r" + (r < 2 ? "1.5" : "3"),
                     factors("controller.pheromone.model", model, "sensors.targets.pheromone_radius_m", r)});
  return out;
}

TEST(Report, CategoricalXIsPlacedAtItsIndexWithItsLabels) {
  const fs::path dir = make_factor_dir("cat", "controller.pheromone.model", model_by_radius());
  const auto s = nlohmann::json::parse(summarize_dir(dir));
  EXPECT_TRUE(s["x_categorical"].get<bool>());
  EXPECT_EQ(s["x_labels"], nlohmann::json::parse(R"(["disperse", "avoid", "off"])"));
  EXPECT_EQ(s["varying_factors"],
            nlohmann::json::parse(R"(["controller.pheromone.model", "sensors.targets.pheromone_radius_m"])"));
  ASSERT_EQ(s["conditions"].size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(s["conditions"][i]["x_value"], static_cast<double>(i % 3)) << i;
    EXPECT_EQ(s["conditions"][i]["x_label"], s["x_labels"][i % 3]) << i;
  }
  // No order among categories: every pair within each radius, per strategy (3 x 2 x 2).
  ASSERT_EQ(s["trends"].size(), 12u);
  std::set<std::pair<std::string, std::string>> pairs;
  for (const auto& t : s["trends"]) pairs.insert({t["a"].get<std::string>(), t["b"].get<std::string>()});
  EXPECT_TRUE(pairs.count({"m_disperse-r1.5", "m_off-r1.5"}));
  EXPECT_FALSE(pairs.count({"m_off-r1.5", "m_disperse-r3"})) << "the radius differs";
  fs::remove_all(dir);

  // true/false and maps are categories too; a number stays a number.
  const fs::path flags = make_factor_dir("bool", "controller.pheromone.enabled",
                                         {{"on", factors("controller.pheromone.enabled", true)},
                                          {"off", factors("controller.pheromone.enabled", false)}});
  const auto b = nlohmann::json::parse(summarize_dir(flags));
  EXPECT_EQ(b["x_labels"], nlohmann::json::parse(R"(["true", "false"])"));
  EXPECT_EQ(b["conditions"][1]["x_value"], 1.0);
  fs::remove_all(flags);
  const fs::path numbers = make_factor_dir("num", "controller.potential_field.k_rep",
                                           {{"k8", factors("controller.potential_field.k_rep", 8)},
                                            {"k0.5", factors("controller.potential_field.k_rep", 0.5)}});
  const auto n = nlohmann::json::parse(summarize_dir(numbers));
  EXPECT_FALSE(n["x_categorical"].get<bool>());
  EXPECT_FALSE(n.contains("x_labels"));
  EXPECT_EQ(n["conditions"][0]["x_value"], 8.0);
  EXPECT_EQ(n["conditions"][1]["x_value"], 0.5);
  fs::remove_all(numbers);
}

TEST(Report, KeysThatShapeASeedsLayoutAreTheOnesNotPaired) {
  for (const char* key : {"robots", "targets", "target_patches", "target_patches.count", "arena.width_m",
                          "obstacles.count", "obstacles",
                          "placements.robots_clear_of_targets", "placements.targets", "robot.radius_m",
                          "robot", "underwater", "underwater.depth_m", "underwater.rocks.max_height_m",
                          "underwater.start_depth.min_m"})
    EXPECT_TRUE(changes_seed_layout(key, false)) << key;
  for (const char* key : {"controller.pheromone.model", "controller.potential_field.k_rep", "controller",
                          "robot.max_speed_mps", "sensors.targets.pheromone_radius_m", "sensors.ir.max_range_m",
                          "underwater.vehicle", "underwater.ranging.range_m", "arenas", "dt_s"})
    EXPECT_FALSE(changes_seed_layout(key, true)) << key;
  // The targets' sensing range keeps drawn robots away from targets only if asked to.
  for (const char* key : {"sensors.targets.sensing_range_m", "sensors.targets", "sensors"}) {
    EXPECT_TRUE(changes_seed_layout(key, true)) << key;
    EXPECT_FALSE(changes_seed_layout(key, false)) << key;
  }
}

// The trends' tests and pairing of a two-condition folder with x = key at values a and b.
std::set<std::string> trend_tests(const std::string& key, const nlohmann::json& a, const nlohmann::json& b,
                                  const std::string& scenario, bool paired_design) {
  const fs::path dir = make_factor_dir("pair", key, {{"a", factors(key, a)}, {"b", factors(key, b)}}, scenario);
  const auto s = nlohmann::json::parse(summarize_dir(dir));
  std::set<std::string> tests;
  EXPECT_EQ(s["trends"].size(), 2u) << key;
  for (const auto& t : s["trends"]) {
    tests.insert(t["test"]);
    EXPECT_EQ(t["paired_design"], paired_design) << key;
  }
  EXPECT_NE(s["trend_pairing"].get<std::string>().find(paired_design ? "paired by seed" : "unpaired"), std::string::npos)
      << s["trend_pairing"];
  const std::string md = markdown_report(summarize_dir(dir));
  EXPECT_NE(md.find("**Pairing.** " + s["trend_pairing"].get<std::string>()), std::string::npos) << md;
  fs::remove_all(dir);
  return tests;
}

TEST(Report, TrendsArePairedBySeedUnlessXChangesTheLayout) {
  const std::set<std::string> wilcoxon = {"paired-rmst-permutation"};
  const std::set<std::string> mann_whitney = {"mann-whitney-u"};
  EXPECT_EQ(trend_tests("controller.potential_field.k_rep", 0.5, 2, "", true), wilcoxon);
  EXPECT_EQ(trend_tests("controller.pheromone.model", "avoid", "off", "", true), wilcoxon);
  EXPECT_EQ(trend_tests("arena.width_m", 20, 30, "", false), mann_whitney);
  EXPECT_EQ(trend_tests("obstacles.count", 0, 20, "", false), mann_whitney);
  // The sensing range: it depends on the scenario's placements (unknown: unpaired).
  const std::string range = "sensors.targets.sensing_range_m";
  EXPECT_EQ(trend_tests(range, 0.5, 1, "placements: {robots_clear_of_targets: false}\n", true), wilcoxon);
  EXPECT_EQ(trend_tests(range, 0.5, 1, "placements: {robots_clear_of_targets: true}\n", false), mann_whitney);
  EXPECT_EQ(trend_tests(range, 0.5, 1, "", false), mann_whitney);
}

TEST(Report, TablesHaveAColumnPerVaryingFactor) {
  const fs::path dir = make_factor_dir("cols", "controller.pheromone.model", model_by_radius());
  const std::string md = markdown_report(summarize_dir(dir));
  EXPECT_NE(md.find("| model | pheromone_radius_m | strategy | n | mean (s) |"), std::string::npos) << md;
  // Condition 4 (avoid, 3 m): levy+apf takes 10 + 7 x 4 + 3 x seed, seeds 1-4: mean 45.5.
  EXPECT_NE(md.find("| avoid | 3 | levy+apf | 4 | 45.5 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| model | pheromone_radius_m | A | B | test |"), std::string::npos) << md;
  EXPECT_NE(md.find("| disperse | 1.5 | levy+apf | fixed | paired RMST, exact |"), std::string::npos) << md;
  // Trends: the shared factors once, then x of A and of B; each pair 7 s apart per step.
  EXPECT_NE(md.find("| strategy | pheromone_radius_m | A: model | B: model | test |"), std::string::npos) << md;
  EXPECT_NE(md.find("| fixed | 3 | disperse | off | paired RMST, exact | 4 | -14.0 ["), std::string::npos) << md;
  EXPECT_EQ(md.find("m_avoid-r3"), std::string::npos) << "factor columns instead of ids";
  fs::remove_all(dir);

  // Two keys that end alike are shown whole; a key that does not vary gets no column.
  const fs::path turn = make_factor_dir("turn", "controller.max_turn_rate_radps",
                                        {{"a", factors("controller.max_turn_rate_radps", 1, "robot.max_turn_rate_radps", 3)},
                                         {"b", factors("controller.max_turn_rate_radps", 2, "robot.max_turn_rate_radps", 4)}});
  const std::string md2 = markdown_report(summarize_dir(turn));
  EXPECT_NE(md2.find("| controller.max_turn_rate_radps | robot.max_turn_rate_radps | strategy |"), std::string::npos)
      << md2;
  EXPECT_EQ(md2.find("| robots |"), std::string::npos) << md2;
  fs::remove_all(turn);
}

}  // namespace
}  // namespace levyswarm::experiment
