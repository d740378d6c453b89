// levyswarm: the front door. Parses flags, dispatches to a subcommand, turns SIGINT/SIGTERM into
// a clean stop, and every error into one clear line and a non-zero exit code.

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "discovery_command.h"
#include "experiment.h"
#include "foxglove_command.h"
#include "observe_command.h"
#include "keys_command.h"
#include "levyswarm/bus/exit_codes.h"
#include "levyswarm/config/loader.h"
#include "levyswarm/process/command_line.h"
#include "levyswarm/process/process_flags.h"
#include "levyswarm/process/run_main.h"
#include "levyswarm/experiment/report.h"
#include "reproduce_command.h"
#include "run_command.h"
#include "sample_steps.h"
#include "survey_command.h"

int main(int argc, char** argv) {
  CLI::App app{"levyswarm: multi-robot search with Levy flight and an artificial potential field"};
  app.require_subcommand(1);
  levyswarm::cli::SampleStepsOptions sample_steps;
  CLI::App* sample_steps_cmd = levyswarm::cli::add_sample_steps(app, sample_steps);
  levyswarm::cli::RunOptions run;
  CLI::App* run_cmd = levyswarm::cli::add_run(app, run);
  levyswarm::experiment::ExperimentOptions experiment;
  CLI::App* experiment_cmd = levyswarm::experiment::add_experiment(app, experiment);
  levyswarm::experiment::ReportOptions report;
  CLI::App* report_cmd = levyswarm::experiment::add_report(app, report);
  levyswarm::experiment::ReproduceOptions reproduce;
  CLI::App* reproduce_cmd = levyswarm::experiment::add_reproduce(app, reproduce);
  levyswarm::cli::DiscoveryServerOptions discovery;
  CLI::App* discovery_cmd = levyswarm::cli::add_discovery_server(app, discovery);
  levyswarm::cli::ViewOptions view;
  CLI::App* view_cmd = levyswarm::cli::add_view(app, view);
  levyswarm::cli::FoxgloveOptions foxglove;
  CLI::App* foxglove_cmd = levyswarm::cli::add_foxglove(app, foxglove);
  levyswarm::cli::ReplayCommandOptions replay;
  CLI::App* replay_cmd = levyswarm::cli::add_replay(app, replay);
  levyswarm::cli::SurveyOptions survey;
  CLI::App* survey_cmd = levyswarm::cli::add_survey(app, survey);
  levyswarm::cli::KeysOptions keys;
  CLI::App* keys_cmd = levyswarm::cli::add_keys(app, keys);
  // A word that names no subcommand is named back in one line, before CLI11 reads the rest
  // (which would print the whole help for `frobnicate --help`, and exit 0).
  if (argc > 1 && argv[1][0] != '-') {
    std::string known;
    bool found = false;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
      found = found || sub->check_name(argv[1]);
      known += (known.empty() ? "" : ", ") + sub->get_name();
    }
    if (!found) {
      std::fprintf(stderr, "levyswarm: unknown subcommand '%s' (one of: %s; see levyswarm --help)\n",
                   argv[1], known.c_str());
      return levyswarm::bus::kExitUsage;
    }
  }
  if (const auto code = levyswarm::process::parse_command_line(app, argc, argv, "levyswarm")) return *code;
  const auto& stop = levyswarm::process::install_stop_signals();
  return levyswarm::process::run_main("levyswarm", [&]() -> int {
    if (*sample_steps_cmd) levyswarm::cli::run_sample_steps(sample_steps, std::cout);
    if (*run_cmd) return levyswarm::cli::run_command(run, stop);
    if (*experiment_cmd) return levyswarm::experiment::run_experiment_command(experiment, stop);
    if (*report_cmd) return levyswarm::experiment::run_report_command(report);
    if (*reproduce_cmd) return levyswarm::experiment::run_reproduce_command(reproduce, stop);
    if (*discovery_cmd) return levyswarm::cli::run_discovery_server(discovery, stop);
    if (*view_cmd) return levyswarm::cli::run_view_command(view, stop);
    if (*foxglove_cmd) return levyswarm::cli::run_foxglove_command(foxglove, stop);
    if (*replay_cmd) return levyswarm::cli::run_replay_command(replay, stop);
    if (*survey_cmd) return levyswarm::cli::run_survey_command(survey, std::cout);
    if (*keys_cmd) return levyswarm::cli::run_keys_command(*keys_cmd, keys);
    return levyswarm::bus::kExitOk;
  });
}
