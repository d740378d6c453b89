#include "report.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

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
  EXPECT_EQ(test["test"], "wilcoxon-signed-rank");
  EXPECT_EQ(test["a_lower_in"], 4);
  EXPECT_NEAR(test["p"].get<double>(), 2.0 / 16.0, 1e-12);  // 4 of 4 pairs, exact
  const std::string md = markdown_report(summarize_dir(dir));
  EXPECT_NE(md.find("censored (counted at the limit)"), std::string::npos);
  EXPECT_NE(md.find("| r2-t1 | fixed | 4 | 62.5 | 67.5 |"), std::string::npos) << md;
  EXPECT_NE(md.find("lower bounds"), std::string::npos);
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
  EXPECT_NEAR(test["p"].get<double>(), 2.0 / 16.0, 1e-12) << "the Wilcoxon p stays";
  const std::string md = markdown_report(summarize_dir(dir));
  EXPECT_NE(md.find("| 30.0 [10.0, 40.0] | 25.0 ["), std::string::npos) << md;
  EXPECT_NE(md.find("| n.r. [15.0, n.r.] | 62.5 ["), std::string::npos) << md;
  EXPECT_NE(md.find("| 0.1250 | 0.1787 |"), std::string::npos) << md;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace levyswarm::experiment
