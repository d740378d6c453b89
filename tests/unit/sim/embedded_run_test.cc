#include "levyswarm/sim/embedded_run.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "levyswarm/sim/atomic_file.h"

namespace levyswarm::sim {
namespace {

config::RunConfig small_run(uint64_t seed) {
  config::RunConfig run = config::parse_run_config(
      "robots: 4\ntargets: 3\nmax_time_s: 300\nobstacles: {count: 6}\n", "small.yaml");
  run.seed = seed;
  return run;
}

TEST(EmbeddedRun, OneRobotInAnEmptyArenaFindsOneTarget) {
  config::RunConfig run = config::parse_run_config(R"(
robots: 1
targets: 1
max_time_s: 3600
obstacles: {count: 0}
placements:
  robots: [{x_m: 3, y_m: 3, yaw_deg: 0}]
  targets: [{x_m: 15, y_m: 14}]
)",
                                                   "one.yaml");
  const RunResult r = run_embedded(make_trial(run));
  EXPECT_TRUE(r.all_found);
  ASSERT_EQ(r.outcome.size(), 1u);
  EXPECT_EQ(r.outcome[0].found_by, 0);
  EXPECT_GT(r.search_time_s, 10.0) << "the target is 16 m away: it cannot be found at once";
  EXPECT_LT(r.search_time_s, 3600.0);
  EXPECT_EQ(r.claims_accepted, 1u);
  EXPECT_EQ(r.claims_rejected, 0u);
}

TEST(EmbeddedRun, SameTrialSameResultOtherSeedOtherResult) {
  const RunResult a = run_embedded(make_trial(small_run(3)));
  const RunResult b = run_embedded(make_trial(small_run(3)));
  const RunResult c = run_embedded(make_trial(small_run(4)));
  EXPECT_EQ(a.state_hash, b.state_hash);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.search_time_s, b.search_time_s);
  EXPECT_NE(a.state_hash, c.state_hash);
}

TEST(EmbeddedRun, StrategiesDiffer) {
  config::RunConfig run = small_run(3);
  run.strategy = agents::Strategy::kLevyApf;
  const RunResult apf = run_embedded(make_trial(run));
  run.strategy = agents::Strategy::kFixed;
  const RunResult fl = run_embedded(make_trial(run));
  EXPECT_NE(apf.state_hash, fl.state_hash);
  EXPECT_EQ(fl.strategy, "fixed");
}

TEST(EmbeddedRun, TimeLimitIsRespectedAndReported) {
  config::RunConfig run = small_run(3);
  run.scenario.max_time_s = 2.0;
  const RunResult r = run_embedded(make_trial(run));
  EXPECT_FALSE(r.all_found);
  EXPECT_EQ(r.steps, 63u) << "ceil(2 / 0.032)";
  EXPECT_DOUBLE_EQ(r.search_time_s, r.sim_time_s) << "censored at the time limit";
}

TEST(EmbeddedRun, ObserverSeesEveryStep) {
  config::RunConfig run = small_run(3);
  run.scenario.max_time_s = 1.0;
  uint64_t calls = 0, last = 0;
  EmbeddedRunOptions o;
  o.on_step = [&](const world::WorldState& s, const std::vector<agents::Mode>& modes) {
    ++calls;
    last = s.step;
    EXPECT_EQ(modes.size(), 4u);
  };
  const RunResult r = run_embedded(make_trial(run), o);
  EXPECT_EQ(calls, r.steps);
  EXPECT_EQ(last, r.steps);
}

TEST(EmbeddedRun, JsonLineHasEveryField) {
  const RunResult r = run_embedded(make_trial(small_run(3)));
  const std::string line = to_json_line(r);
  EXPECT_EQ(line.find('\n'), std::string::npos);
  const auto j = nlohmann::json::parse(line);
  for (const char* k : {"seed", "robots", "targets", "strategy", "all_found", "search_time_s",
                        "finds", "steps", "wall_time_s", "hash", "held_commands"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["finds"].size(), 3u);
  EXPECT_EQ(j["hash"].get<std::string>().size(), 16u);
  // An embedded run loses nothing: complete, and no reason given.
  EXPECT_EQ(j["complete"], true);
  EXPECT_FALSE(j.contains("incomplete_reason"));
}

TEST(EmbeddedRun, AnIncompleteResultSaysWhyInItsJson) {
  RunResult r;
  r.complete = false;
  r.incomplete_reason = "2 commands missing";
  const auto j = nlohmann::json::parse(to_json_line(r));
  EXPECT_EQ(j["complete"], false);
  EXPECT_EQ(j["incomplete_reason"], "2 commands missing");
}

TEST(AtomicFile, CommitReplacesAndAbandonLeavesNothing) {
  const auto dir = std::filesystem::temp_directory_path() / "levyswarm-atomic-test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto path = dir / "out.txt";
  write_file_atomically(path, "old");
  {
    AtomicFile f(path);
    f.write("new but abandoned");
  }
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_EQ(s.str(), "old");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1) << "no temp file left";
  write_file_atomically(path, "new");
  std::ifstream in2(path);
  std::stringstream s2;
  s2 << in2.rdbuf();
  EXPECT_EQ(s2.str(), "new");
  std::filesystem::remove_all(dir);
}

TEST(EmbeddedRun, ReportsTheSwarmsCountersAndTimeInEachMode) {
  const RunResult r = run_embedded(make_trial(small_run(4)));
  ASSERT_TRUE(r.controller.has_value());
  double total = 0;
  for (double t : r.controller->time_in_mode_s) total += t;
  // Every robot's controller runs every control step: robots x steps x dt in all.
  EXPECT_NEAR(total, r.robots * r.sim_time_s, 1e-6);
  EXPECT_GT(r.controller->steps_started, 0u);
  EXPECT_EQ(r.controller->claims_sent > 0, r.claims_accepted > 0);
  const auto j = nlohmann::json::parse(to_json_line(r));
  EXPECT_EQ(j["controller"]["steps_started"].get<uint64_t>(), r.controller->steps_started);
}

TEST(EmbeddedRun, CountersRoundTripAndLandBeforeTheWallTime) {
  agents::ControllerCounters c;
  c.steps_started = 7;
  c.dispersals = 2;
  c.invalid_readings = 1;
  c.time_in_mode_s[1] = 0.1 + 0.2;  // not a short decimal: must come back bit for bit
  const agents::ControllerCounters back = counters_from_json(nlohmann::ordered_json::parse(counters_json(c).dump()));
  EXPECT_EQ(back.steps_started, 7u);
  EXPECT_EQ(back.dispersals, 2u);
  EXPECT_EQ(back.invalid_readings, 1u);
  EXPECT_EQ(back.time_in_mode_s[1], c.time_in_mode_s[1]);
  EXPECT_THROW(counters_from_json(nlohmann::ordered_json::parse(R"({"steps_started": 1})")), std::runtime_error);

  RunResult r;
  r.search_time_s = 52.352000000000004;
  const std::string line = to_json_line(r);
  const std::string merged = with_controller(line, c);
  EXPECT_LT(merged.find("\"controller\""), merged.find("\"wall_time_s\""));
  EXPECT_LT(merged.find("\"claims_rejected\""), merged.find("\"controller\""));
  // Every other field is the world's, to the letter.
  auto without = nlohmann::ordered_json::parse(merged);
  without.erase("controller");
  EXPECT_EQ(without.dump(), line);
  EXPECT_EQ(with_controller(merged, c), merged) << "merging twice changes nothing";
}

}  // namespace
}  // namespace levyswarm::sim
