// levyswarm-world: the world process. Hosts the physics and sensors of every simulated robot and
// runs the lockstep; prints the run's JSON line on stdout when it ends.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>

#include "levyswarm/sim/trial.h"
#include "levyswarm/bus/run_status.h"
#include "levyswarm/process/command_line.h"
#include "levyswarm/process/process_flags.h"
#include "levyswarm/process/run_main.h"
#include "levyswarm/sim/recording.h"
#include "world_node.h"

int main(int argc, char** argv) {
  using namespace levyswarm;
  CLI::App app{"levyswarm-world: the Bullet world of a distributed swarm search (lockstep on DDS)"};
  std::string scenario;
  config::RunOverrides overrides;
  world_node::WorldNodeOptions options;
  bool quiet = false;
  app.add_option("scenario", scenario, "scenario YAML")->required()->check(CLI::ExistingFile);
  process::add_override_flags(app, overrides);
  process::add_bus_flags(app, options.bus);
  std::optional<double> discovery_timeout, step_deadline;
  app.add_option("--discovery-timeout", discovery_timeout,
                 "seconds the discovery barrier waits without any robot or the beacon newly matched (default: lockstep in the file)")
      ->check(CLI::PositiveNumber);
  app.add_option("--step-deadline", step_deadline,
                 "seconds a robot may take to answer a step before it is held still")
      ->check(CLI::PositiveNumber);
  app.add_option("--pace", options.pace,
                 "at most this many simulated seconds per wall-clock second: 1 = real time (real "
                 "robots in the swarm, or to watch a run); 0 = as fast as it goes")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--observers", options.observers,
                 "recorders and viewers (readers of rt/swarm/arena) to wait for before the first step")
      ->check(CLI::Range(0, 1000));
  std::string trajectory_file, scene_file;
  app.add_option("--trajectory", trajectory_file, "write every body's pose per step to this CSV");
  app.add_option("--scene", scene_file,
                 "write the run's picture scene (arena, targets, every path) to this JSON file, for "
                 "`levyswarm run --picture` to draw")
      ->check(process::file_extension({".json"}));
  std::string simulate;
  app.add_option("--simulate", simulate,
                 "mixed swarms: the robot ids this world simulates, e.g. 0-7 (default: all); the "
                 "others are real robots on levyswarm-bridge");
  app.add_flag("-q,--quiet", quiet, "no progress on stderr");
  if (const auto code = process::parse_command_line(app, argc, argv, "levyswarm-world")) return *code;
  const auto& stop = process::install_stop_signals();
  return process::run_main("levyswarm-world", [&]() -> int {
    const config::RunConfig run = config::resolve_run_config(scenario, overrides);
    const sim::Trial trial = sim::make_trial(run);
    if (!simulate.empty()) options.simulated_ids = process::parse_id_list(simulate);
    options.discovery_timeout_s = discovery_timeout.value_or(run.lockstep.discovery_timeout_s);
    options.step_deadline_s = step_deadline.value_or(run.lockstep.step_deadline_s);
    options.beacon_timeout_s = run.lockstep.beacon_timeout_s;
    options.resend_after_s = run.lockstep.resend_after_s;
    options.robots_per_topic = run.lockstep.robots_per_topic;
    world_node::simulated_units(options.simulated_ids, run.scenario.robot_count, options.robots_per_topic);
    if (!quiet) {
      std::fprintf(stderr, "levyswarm-world: %d robots, %d targets, domain %d; waiting for discovery\n",
                   run.scenario.robot_count, run.scenario.target_count, options.bus.domain);
      options.on_progress = [](const sim::Progress& p) {
        static int last_found = -1;
        static double last_report = -1e9;
        if (p.found == last_found && p.sim_time_s - last_report < 60.0) return;
        last_found = p.found;
        last_report = p.sim_time_s;
        std::fprintf(stderr, "levyswarm-world: t = %.1f / %.0f s, %d/%d targets found\n",
                     p.sim_time_s, p.max_time_s, p.found, p.targets);
      };
      // One line for people and for bench/distributed_bench.sh, which parses it.
      options.on_timing = [](const world_node::StepTiming& t) {
        std::fprintf(stderr,
                     "levyswarm-world: timing: discovery %.3f s, first step %.3f s (unix %.3f), "
                     "%llu steps in %.3f s, %.3f ms per step (median %.3f, p99 %.3f), %llu resends, "
                     "answers in %.2f ms (median robot)\n",
                     t.discovery_s, t.first_step_s, t.first_step_unix_s,
                     static_cast<unsigned long long>(t.steps), t.loop_s,
                     t.steps ? 1e3 * t.loop_s / static_cast<double>(t.steps) : 0.0, t.step_ms_median, t.step_ms_p99,
                     static_cast<unsigned long long>(t.resends), t.round_trip_ms_median);
      };
    }
    // Refused commands go to the log (the JSON has their total, rejected_commands).
    options.on_commands = [quiet](const world_node::CommandCounts& c) {
      if (quiet && c.bad_stamp + c.non_finite + c.out_of_range + c.stale + c.bad_group == 0) return;
      std::fprintf(stderr,
                   "levyswarm-world: commands refused: %llu bad stamp, %llu non-finite, %llu out of "
                   "range, %llu stale or duplicate, %llu malformed group samples\n",
                   static_cast<unsigned long long>(c.bad_stamp),
                   static_cast<unsigned long long>(c.non_finite),
                   static_cast<unsigned long long>(c.out_of_range),
                   static_cast<unsigned long long>(c.stale), static_cast<unsigned long long>(c.bad_group));
    };
    // Not silenced by --quiet: a peer that never delivers is what a user must hear of.
    options.on_notice = [](const std::string& line) {
      std::fprintf(stderr, "levyswarm-world: %s\n", line.c_str());
    };
    sim::RunTrace recorder(trajectory_file, scene_file, world::init_state(trial.scenario));
    if (recorder.wanted())
      options.on_step = [&recorder](const world::WorldState& s) { recorder.add(s, {}); };
    sim::RunResult r = world_node::run_world(trial, config::run_hash(run), options, stop);
    r.interrupted = stop;
    recorder.finish(trial, r);
    std::cout << sim::to_json_line(r) << std::endl;
    if (stop) return bus::kExitInterrupted;
    if (!r.complete) {
      std::fprintf(stderr, "levyswarm-world: the run is incomplete: %s\n", r.incomplete_reason.c_str());
      return bus::kExitIncomplete;
    }
    return bus::kExitOk;
  });
}
