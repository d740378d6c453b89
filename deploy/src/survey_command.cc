#include "survey_command.h"

#include <cmath>
#include <cstdio>
#include <ostream>
#include <stdexcept>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "levyswarm/process/process_flags.h"
#include "levyswarm/world/scenario.h"
#include "levyswarm/world/survey.h"

namespace levyswarm::cli {

CLI::App* add_survey(CLI::App& app, SurveyOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "survey",
      "Fly a lawnmower survey over an underwater scenario (one sensor on lanes --spacing apart, "
      "at --altitude over the seabed or rock below, reading the search's own target sensor) "
      "and tell, per seed, which targets it detects; exit 1 if any target is never detected");
  sub->add_option("scenario", o.scenario_file, "underwater scenario YAML, e.g. config/underwater.yaml")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--seeds", o.seeds, "trial seeds: 3, 1-20 or 1-4,7")->capture_default_str();
  sub->add_option("--altitude", o.altitudes_m,
                  "hull clearance over the seabed or rock, in metres; repeatable (default: the "
                  "scenario's controller.survey_altitude_m)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--spacing", o.spacing_m, "between lanes and between points, in metres (>= 0.01)")
      ->check(CLI::Range(0.01, 1000.0))
      ->capture_default_str();
  sub->add_option("--targets", o.overrides.targets, "number of targets")->check(CLI::Range(0, 100000));
  sub->add_option("--set", o.overrides.sets, "KEY=VALUE: set a scenario key, as for `run`; repeatable")
      ->allow_extra_args(false)
      ->take_all();
  sub->add_flag("--json", o.json, "one JSON object instead of the table");
  return sub;
}

int run_survey_command(const SurveyOptions& o, std::ostream& out) {
  const config::RunConfig run = config::resolve_run_config(o.scenario_file, o.overrides);
  if (!run.scenario.underwater.enabled)
    throw std::invalid_argument(o.scenario_file + ": a survey needs an underwater scenario");
  std::vector<double> altitudes = o.altitudes_m;
  if (altitudes.empty()) {
    if (!(run.controller.survey_altitude_m > 0.0))
      throw std::invalid_argument(
          "no --altitude given and the scenario sets no controller.survey_altitude_m");
    altitudes.push_back(run.controller.survey_altitude_m);
  }
  std::vector<int32_t> seeds;
  try {
    seeds = process::parse_id_list(o.seeds);
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument("--seeds '" + o.seeds + "': expected e.g. 3, 1-20 or 1-4,7");
  }
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  int missed_total = 0;
  if (!o.json)
    out << "| seed | altitude m | targets seen | fewest sightings | points flown (skipped) | never seen |\n"
           "|---|---|---|---|---|---|\n";
  for (int32_t seed : seeds) {
    const world::Scenario sc = world::build_scenario(run.scenario, static_cast<uint64_t>(seed));
    for (double a : altitudes) {
      const world::SurveyResult r = world::lawnmower_survey(sc, {.altitude_m = a, .spacing_m = o.spacing_m});
      int seen = 0, fewest = -1;
      std::string missed;
      nlohmann::ordered_json tj = nlohmann::ordered_json::array();
      for (const world::TargetSighting& t : r.targets) {
        const world::Point3& p = sc.targets[t.target_id];
        if (t.sightings > 0) ++seen;
        if (fewest < 0 || t.sightings < fewest) fewest = t.sightings;
        if (t.sightings == 0) {
          char text[96];
          std::snprintf(text, sizeof text, "%s%d at (%.2f, %.2f, %.2f)", missed.empty() ? "" : "; ",
                        t.target_id, p.x_m, p.y_m, p.z_m);
          missed += text;
        }
        tj.push_back({{"id", t.target_id},
                      {"sightings", t.sightings},
                      {"nearest_m", std::isfinite(t.nearest_m) ? nlohmann::ordered_json(t.nearest_m)
                                                               : nlohmann::ordered_json(nullptr)}});
      }
      missed_total += static_cast<int>(r.targets.size()) - seen;
      if (o.json) {
        j.push_back({{"seed", seed}, {"altitude_m", a}, {"points", r.points},
                     {"points_skipped", r.points_skipped}, {"targets", tj}});
      } else {
        char row[160];
        std::snprintf(row, sizeof row, "| %d | %g | %d of %zu | %d | %lld (%lld) | ", seed, a, seen,
                      r.targets.size(), std::max(fewest, 0), static_cast<long long>(r.points),
                      static_cast<long long>(r.points_skipped));
        out << row << (missed.empty() ? "-" : missed) << " |\n";
      }
    }
  }
  if (o.json) out << j.dump() << "\n";
  else
    out << (missed_total == 0 ? "every target was detected"
                              : std::to_string(missed_total) + " target(s) never detected")
        << " (spacing " << o.spacing_m << " m)\n";
  return missed_total == 0 ? 0 : 1;
}

}  // namespace levyswarm::cli
