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

}  // namespace
}  // namespace levyswarm::experiment
