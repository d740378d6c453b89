#pragma once
// `levyswarm survey`: a lawnmower survey of an underwater scenario's targets (world/survey.h),
// seed by seed and altitude by altitude: which targets a vehicle at that altitude can detect at
// all. The check to run before an underwater experiment blames a strategy for a missed target.

#include <iosfwd>
#include <string>
#include <vector>

#include <CLI/App.hpp>

#include "levyswarm/config/overrides.h"

namespace levyswarm::cli {

struct SurveyOptions {
  std::string scenario_file;
  config::RunOverrides overrides;  ///< --set, --targets, ... as for `run`
  std::string seeds = "1";         ///< "3", "1-20" or "1-4,7"
  /// Hull clearances over the seabed or rock, in metres; empty: the scenario's
  /// controller.survey_altitude_m.
  std::vector<double> altitudes_m;
  double spacing_m = 0.25;  ///< between lanes and points, in metres
  bool json = false;        ///< one JSON object instead of the table
};

/// Adds the subcommand and its flags to app; the returned options are filled on parse.
CLI::App* add_survey(CLI::App& app, SurveyOptions& options);

/// Prints the table (or JSON) to out; returns 0 when every target of every seed was seen at
/// every altitude, 1 otherwise. Throws config::ConfigError or std::invalid_argument for bad input.
int run_survey_command(const SurveyOptions& options, std::ostream& out);

}  // namespace levyswarm::cli
