// The experiment runner's bookkeeping on a (re)start: which trials have a result, which are
// censored, and that an interrupted run is never a result (issue 19 items 4 and 11).

#include "experiment.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>
#include <unistd.h>

#include <gtest/gtest.h>

#include "levyswarm/experiment/source_fingerprint.h"
#include <nlohmann/json.hpp>

namespace levyswarm::experiment {
namespace {

namespace fs = std::filesystem;

const fs::path kDir = fs::path(LEVYSWARM_CONFIG_DIR) / "experiments";

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("levyswarm-runner-test-" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path / "trials"); }
  ~TempDir() { fs::remove_all(path); }
};

void write(const fs::path& file, const std::string& text) {
  std::ofstream(file) << text;
}

TEST(ExperimentRunner, AnInterruptedRunIsNeverARecord) {
  const ExperimentSpec s = load_experiment(kDir / "fig8.yaml");
  const TrialSpec t = enumerate_trials(s).front();
  EXPECT_NO_THROW(trial_record(s, t, R"({"all_found": false, "search_time_s": 3.5})", 1));
  EXPECT_NO_THROW(trial_record(s, t, R"({"all_found": true, "interrupted": false})", 1));
  EXPECT_THROW(trial_record(s, t, R"({"all_found": false, "interrupted": true})", 1), std::runtime_error);
}

TEST(ExperimentRunner, AnIncompleteRunIsNeverARecord) {
  const ExperimentSpec s = load_experiment(kDir / "fig8.yaml");
  const TrialSpec t = enumerate_trials(s).front();
  EXPECT_NO_THROW(trial_record(s, t, R"({"all_found": true, "complete": true})", 1));
  try {
    trial_record(s, t, R"({"all_found": true, "complete": false, "incomplete_reason": "3 commands missing"})", 1);
    ADD_FAILURE() << "an incomplete run became a record";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("incomplete (3 commands missing)"), std::string::npos) << e.what();
  }
}

TEST(ExperimentRunner, AResumeCountsEveryFinishedTrialAndRerunsTheRest) {
  const ExperimentSpec s = load_experiment(kDir / "fig8.yaml");
  const std::vector<TrialSpec> all = enumerate_trials(s);
  ASSERT_GE(all.size(), 6u);
  TempDir dir;
  const fs::path trials = trials_dir(dir.path);
  // Written as the runner writes them: two censored, one not.
  write(trials / (all[0].key + ".json"), trial_record(s, all[0], R"({"all_found": false})", 7));
  write(trials / (all[1].key + ".json"), trial_record(s, all[1], R"({"all_found": true})", 7));
  write(trials / (all[2].key + ".json"), trial_record(s, all[2], R"({"all_found": false})", 7));
  // An interrupted run stored by an older version, a file cut short, and no file: to run.
  write(trials / (all[3].key + ".json"),
        R"({"censored": true, "run": {"all_found": false, "interrupted": true}})");
  write(trials / (all[4].key + ".json"), R"({"censored": true, "run": {"all_f)");
  const FinishedTrials f = scan_trials(all, dir.path, std::vector<uint64_t>(all.size(), 7));
  EXPECT_EQ(f.finished, 3u);
  EXPECT_EQ(f.censored, 2u);
  ASSERT_EQ(f.pending.size(), all.size() - 3);
  EXPECT_EQ(f.pending[0].key, all[3].key);
  EXPECT_EQ(f.pending[1].key, all[4].key);
  EXPECT_EQ(f.pending[2].key, all[5].key);
}

TEST(ExperimentRunner, ARecordCarriesTheCodeAndTheResolvedScenario) {
  const ExperimentSpec s = load_experiment(kDir / "fig8.yaml");
  const TrialSpec t = enumerate_trials(s).front();
  const auto j = nlohmann::json::parse(trial_record(s, t, R"({"all_found": true})", 0xabcdef));
  EXPECT_EQ(j["code"]["fingerprint"], code_fingerprint().fingerprint);
  EXPECT_EQ(j["code"]["commit"], code_fingerprint().commit);
  EXPECT_EQ(j["code"]["dirty"], code_fingerprint().dirty);
  EXPECT_EQ(j["scenario_hash"], "0000000000abcdef");
  const std::string& f = code_fingerprint().fingerprint;
  EXPECT_TRUE(f == "unknown" || f.size() == 12 || (f.size() == 18 && f.substr(12) == "+dirty")) << f;
}

TEST(ExperimentRunner, TrialsOfOtherCodeOrAnotherScenarioAreStale) {
  const ExperimentSpec s = load_experiment(kDir / "fig8.yaml");
  const std::vector<TrialSpec> all = enumerate_trials(s);
  TempDir dir;
  const fs::path trials = trials_dir(dir.path);
  const std::vector<uint64_t> hashes(all.size(), 7);
  write(trials / (all[0].key + ".json"), trial_record(s, all[0], R"({"all_found": true})", 7));
  auto other = nlohmann::json::parse(trial_record(s, all[1], R"({"all_found": true})", 7));
  other["code"]["fingerprint"] = "0123456789ab";
  other["code"]["commit"] = "feedfacecafe";
  write(trials / (all[1].key + ".json"), other.dump());
  write(trials / (all[2].key + ".json"), trial_record(s, all[2], R"({"all_found": true})", 8));
  write(trials / (all[3].key + ".json"), R"({"censored": false, "run": {"all_found": true}})");
  const FinishedTrials f = scan_trials(all, dir.path, hashes);
  EXPECT_EQ(f.finished, 1u);
  ASSERT_EQ(f.stale.size(), 3u);
  EXPECT_EQ(f.stale[0].fingerprint, "0123456789ab");
  EXPECT_TRUE(f.stale[0].same_scenario);
  EXPECT_FALSE(f.stale[1].same_scenario) << "the same code, another resolved scenario";
  EXPECT_EQ(f.stale[2].fingerprint, "") << "a record from before fingerprints";
  const std::string line = stale_message(dir.path, f);
  EXPECT_EQ(line.find('\n'), std::string::npos) << "one line";
  EXPECT_NE(line.find("0123456789ab (commit feedfacecafe)"), std::string::npos) << line;
  EXPECT_NE(line.find("this binary is " + code_fingerprint().fingerprint), std::string::npos) << line;
  EXPECT_NE(line.find("--rerun-stale"), std::string::npos) << line;
  EXPECT_EQ(f.pending.size(), all.size() - 4) << "stale trials are not pending unless --rerun-stale";
}

TEST(ExperimentRunner, TheResolvedHashIsPureAndTellsConditionsApart) {
  const ExperimentSpec s = load_experiment(kDir / "fl_step.yaml");
  const std::vector<TrialSpec> all = enumerate_trials(s);
  TempDir dir;
  ASSERT_GE(s.conditions.size(), 2u);
  std::vector<uint64_t> seen;
  for (std::size_t c = 0; c < 2; ++c) {
    const fs::path scenario = dir.path / ("c" + std::to_string(c) + ".yaml");
    write(scenario, condition_scenario_text(s, s.conditions[c]));
    TrialSpec t = all.front();
    t.condition = c;
    seen.push_back(resolved_hash(s, t, scenario));
    EXPECT_EQ(seen.back(), resolved_hash(s, t, scenario)) << "a pure function";
  }
  EXPECT_NE(seen[0], seen[1]);
}

}  // namespace
}  // namespace levyswarm::experiment
