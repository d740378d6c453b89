// The experiment runner's bookkeeping on a (re)start: which trials have a result, which are
// censored, and that an interrupted run is never a result (issue 19 items 4 and 11).

#include "experiment.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>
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
  EXPECT_NO_THROW(trial_record(s, t, R"({"all_found": false, "search_time_s": 3.5})"));
  EXPECT_NO_THROW(trial_record(s, t, R"({"all_found": true, "interrupted": false})"));
  EXPECT_THROW(trial_record(s, t, R"({"all_found": false, "interrupted": true})"), std::runtime_error);
}

TEST(ExperimentRunner, AnIncompleteRunIsNeverARecord) {
  const ExperimentSpec s = load_experiment(kDir / "fig8.yaml");
  const TrialSpec t = enumerate_trials(s).front();
  EXPECT_NO_THROW(trial_record(s, t, R"({"all_found": true, "complete": true})"));
  try {
    trial_record(s, t, R"({"all_found": true, "complete": false, "incomplete_reason": "3 commands missing"})");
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
  write(trials / (all[0].key + ".json"), trial_record(s, all[0], R"({"all_found": false})"));
  write(trials / (all[1].key + ".json"), trial_record(s, all[1], R"({"all_found": true})"));
  write(trials / (all[2].key + ".json"), trial_record(s, all[2], R"({"all_found": false})"));
  // An interrupted run stored by an older version, a file cut short, and no file: to run.
  write(trials / (all[3].key + ".json"),
        R"({"censored": true, "run": {"all_found": false, "interrupted": true}})");
  write(trials / (all[4].key + ".json"), R"({"censored": true, "run": {"all_f)");
  const FinishedTrials f = scan_trials(all, dir.path);
  EXPECT_EQ(f.finished, 3u);
  EXPECT_EQ(f.censored, 2u);
  ASSERT_EQ(f.pending.size(), all.size() - 3);
  EXPECT_EQ(f.pending[0].key, all[3].key);
  EXPECT_EQ(f.pending[1].key, all[4].key);
  EXPECT_EQ(f.pending[2].key, all[5].key);
}

}  // namespace
}  // namespace levyswarm::experiment
