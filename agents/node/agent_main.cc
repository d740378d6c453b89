// levyswarm-agent: one robot's brain (or several, with --ids) on the bus.

#include <sys/resource.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>

#include "agent_node.h"
#include "levyswarm/bus/exit_codes.h"
#include "levyswarm/bus/run_status.h"
#include "levyswarm/bus/sim_time.h"
#include "levyswarm/sim/atomic_file.h"
#include "levyswarm/sim/json_text.h"
#include "levyswarm/sim/result.h"
#include "levyswarm/process/command_line.h"
#include "levyswarm/process/process_flags.h"
#include "levyswarm/process/run_main.h"
#include "levyswarm/python/brain_host.h"

int main(int argc, char** argv) {
  using namespace levyswarm;
  CLI::App app{"levyswarm-agent: a robot's controller; subscribes its sensors, publishes its "
               "commands and claims; cannot tell a simulated body from a real one"};
  std::string scenario;
  config::RunOverrides overrides;
  agent_node::AgentNodeOptions options;
  int id = -1;
  std::string ids;
  bool quiet = false;
  app.add_option("scenario", scenario, "scenario YAML (for the controller's parameters)")
      ->required()
      ->check(CLI::ExistingFile);
  auto* id_opt = app.add_option("--id", id, "the robot this process is the brain of")
                     ->check(CLI::NonNegativeNumber);
  app.add_option("--ids", ids, "several robots in this one process, e.g. 0-49 or 0-4,7")
      ->excludes(id_opt);
  process::add_override_flags(app, overrides);
  process::add_bus_flags(app, options.bus);
  app.add_flag("-q,--quiet", quiet, "no log on stderr");
  double step_deadline_s = 5.0;
  app.add_option("--step-deadline", step_deadline_s,
                 "wall seconds a Python brain's step may take before the brain fails (the world's "
                 "deadline for an answer)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  std::string counters_file;
  app.add_option("--counters", counters_file,
                 "at the end, write each hosted robot's controller counters and time in each "
                 "mode to this JSON file (atomically; levyswarm run merges them into its result)");
  int nice = 0;
  app.add_option("--nice", nice,
                 "lower this process's CPU priority by N (0-19) before any of its threads start: "
                 "hundreds of agents then leave the world and the Discovery Server the CPU they "
                 "need to discover them (levyswarm run --agent-nice N)")
      ->check(CLI::Range(0, 19));
  if (const auto code = process::parse_command_line(app, argc, argv, "levyswarm-agent")) return *code;
  // Threads inherit their creator's niceness: set here, before the bus or a brain starts one.
  if (nice > 0 && ::setpriority(PRIO_PROCESS, 0, nice) != 0)
    std::fprintf(stderr, "levyswarm-agent: cannot lower the CPU priority by %d: %s\n", nice, std::strerror(errno));
  const auto& stop = process::install_stop_signals();
  std::string who = id >= 0 ? "robot " + std::to_string(id) : "robots " + ids;
  return process::run_main("levyswarm-agent[" + who + "]", [&]() -> int {
    if (id < 0 && ids.empty()) throw std::invalid_argument("give --id I or --ids LIST");
    options.robot_ids = id >= 0 ? std::vector<int32_t>{id} : process::parse_id_list(ids);
    const config::RunConfig run = config::resolve_run_config(scenario, overrides);
    for (int32_t r : options.robot_ids)
      if (r >= run.scenario.robot_count)
        throw std::invalid_argument("robot " + std::to_string(r) + " does not exist: the run has " +
                                    std::to_string(run.scenario.robot_count) + " robots");
    options.seed = run.seed;
    options.control_period_steps = run.control_period_steps;
    options.actuation_delay_steps = run.actuation_delay_steps;
    options.dt_ns = bus::step_stamp_ns(1, run.scenario.dt_s);
    options.robots_per_topic = run.lockstep.robots_per_topic;
    options.robots = run.scenario.robot_count;
    agent_node::hosted_groups(options);  // a group hosted in part: refused before the bus starts
    // The brains' host outlives them: run_agents destroys them before it returns.
    python::BrainHost host(run.brain, config::controller_for(run),
                           {step_deadline_s, python::package_dir_beside_executable()});
    host.release_interpreter();  // the bus's threads run the brains
    const auto stats = agent_node::run_agents(host.factory(), config::run_hash(run), options, stop);
    if (!quiet)
      std::fprintf(stderr, "levyswarm-agent[%s]: %llu frames answered, %llu claims%s\n", who.c_str(),
                   static_cast<unsigned long long>(stats.frames),
                   static_cast<unsigned long long>(stats.claims),
                   stats.ack_timeouts ? ", some claims never acknowledged" : "");
    if (!counters_file.empty()) {
      nlohmann::ordered_json robots = nlohmann::ordered_json::array();
      for (const auto& [robot, counters] : stats.controller)
        robots.push_back({{"id", robot}, {"counters", sim::counters_json(counters)}});
      nlohmann::ordered_json faults = nlohmann::ordered_json::array();
      for (const auto& f : stats.faults) faults.push_back({{"id", f.id}, {"step", f.step}, {"error", f.error}});
      sim::write_file_atomically(counters_file,
                                 sim::json_text(nlohmann::ordered_json{{"robots", robots}, {"brain_faults", faults}}) + "\n");
    }
    if (stats.other_run)
      std::fprintf(stderr, "levyswarm-agent[%s]: %llu frames and acks of another run on this domain ignored\n",
                   who.c_str(), static_cast<unsigned long long>(stats.other_run));
    if (stats.rejected_frames)
      std::fprintf(stderr, "levyswarm-agent[%s]: %llu malformed sensor frames refused\n", who.c_str(),
                   static_cast<unsigned long long>(stats.rejected_frames));
    if (stats.rejected_groups)
      std::fprintf(stderr, "levyswarm-agent[%s]: %llu malformed group samples refused\n", who.c_str(),
                   static_cast<unsigned long long>(stats.rejected_groups));
    return bus::kExitOk;
  });
}
