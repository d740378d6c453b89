// levyswarm-beacon: the target-beacon service. Judges claims and broadcasts the pheromone.

#include <cstdio>
#include <cstdlib>
#include <exception>

#include <CLI/CLI.hpp>

#include "beacon_node.h"
#include "levyswarm/bus/exit_codes.h"
#include "levyswarm/bus/run_status.h"
#include "levyswarm/sim/trial.h"
#include "levyswarm/process/command_line.h"
#include "levyswarm/process/process_flags.h"
#include "levyswarm/process/run_main.h"

int main(int argc, char** argv) {
  using namespace levyswarm;
  CLI::App app{"levyswarm-beacon: the targets of a swarm search as beacons on DDS"};
  std::string scenario;
  config::RunOverrides overrides;
  beacon_node::BeaconNodeOptions options;
  bool quiet = false;
  app.add_option("scenario", scenario, "scenario YAML")->required()->check(CLI::ExistingFile);
  process::add_override_flags(app, overrides);
  process::add_bus_flags(app, options.bus);
  app.add_option("--state", options.state_file,
                 "persist judged claims to this file; a beacon restarted with it mid-run "
                 "restores every target (removed when the run ends)");
  app.add_flag("-q,--quiet", quiet, "no log on stderr");
  if (const auto code = process::parse_command_line(app, argc, argv, "levyswarm-beacon")) return *code;
  const auto& stop = process::install_stop_signals();
  return process::run_main("levyswarm-beacon", [&]() -> int {
    const config::RunConfig run = config::resolve_run_config(scenario, overrides);
    const sim::Trial trial = sim::make_trial(run);
    options.control_period_steps = run.control_period_steps;
    options.actuation_delay_steps = run.actuation_delay_steps;
    const auto stats = beacon_node::run_beacon(trial.scenario, config::run_hash(run), options, stop);
    if (stats.restored)
      std::fprintf(stderr, "levyswarm-beacon: restored %d found target(s) from %s\n",
                   stats.restored_found, options.state_file.c_str());
    if (stats.other_run)
      std::fprintf(stderr, "levyswarm-beacon: %llu claims, truths and clocks of another run on this domain ignored\n",
                   static_cast<unsigned long long>(stats.other_run));
    if (!quiet)
      std::fprintf(stderr, "levyswarm-beacon: %llu claims, %llu accepted, %llu rejected (%llu late)\n",
                   static_cast<unsigned long long>(stats.claims),
                   static_cast<unsigned long long>(stats.accepted),
                   static_cast<unsigned long long>(stats.rejected),
                   static_cast<unsigned long long>(stats.late));
    return bus::kExitOk;
  });
}
