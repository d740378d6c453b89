// levyswarm: the front door. Parses flags, dispatches to a subcommand, turns SIGINT/SIGTERM into
// a clean stop, and every error into one clear line and a non-zero exit code.

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "process_flags.h"
#include "run_command.h"
#include "sample_steps.h"

int main(int argc, char** argv) {
  CLI::App app{"levyswarm: multi-robot search with Levy flight and an artificial potential field"};
  app.require_subcommand(1);
  levyswarm::cli::SampleStepsOptions sample_steps;
  CLI::App* sample_steps_cmd = levyswarm::cli::add_sample_steps(app, sample_steps);
  levyswarm::cli::RunOptions run;
  CLI::App* run_cmd = levyswarm::cli::add_run(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  const auto& stop = levyswarm::cli::install_stop_signals();
  try {
    if (*sample_steps_cmd) levyswarm::cli::run_sample_steps(sample_steps, std::cout);
    if (*run_cmd) return levyswarm::cli::run_command(run, stop);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "levyswarm: %s\n", e.what());
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}
