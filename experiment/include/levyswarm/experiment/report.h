#pragma once
// `levyswarm report DIR`: statistics of an experiment's trials (stats.h) into DIR/summary.json
// and DIR/report.md, then the figures (experiment/scripts/plot_experiment.py) into DIR/figures/.

#include <filesystem>
#include <string>

#include <CLI/App.hpp>
#include <nlohmann/json.hpp>

namespace levyswarm::experiment {

struct ReportOptions {
  std::string dir;
  bool figures = true;  ///< run the plot script (needs /usr/bin/python3 with matplotlib)
  bool quiet = false;
};

CLI::App* add_report(CLI::App& app, ReportOptions& options);

/// Whether a scenario key (dotted, as in an experiment's factors:, or robots / targets) can change
/// the layout a seed produces: walls, obstacles, targets, start poses (and underwater depths). A
/// key's ancestor counts (its value may hold one). `robots_clear_of_targets`: the scenario's
/// placements.robots_clear_of_targets, under which the targets' sensing range shapes the starts.
/// Conditions that differ in such a key are compared unpaired; in any other key the same seed
/// gives the same layout, and they are paired by seed.
bool changes_seed_layout(const std::string& key, bool robots_clear_of_targets);

/// A strategy's short name in tables and verdicts: L+P, L, FL, BW, CRW, BA (others as they are).
std::string strategy_label(const std::string& strategy);

/// A factor's value as text: strings as they are, numbers shortest (%g), true/false, a map as
/// "key value, key value" ("width_m 50, height_m 50"), a list as JSON.
std::string factor_text(const nlohmann::ordered_json& v);

/// A summary's `strategy_settings` as text: "FL: controller.steps.fixed_step_m = 5; ..."; "" if none.
std::string strategy_settings_text(const nlohmann::ordered_json& summary);

/// The summary of DIR as JSON text (pure function of the trial files and the manifest).
std::string summarize_dir(const std::filesystem::path& dir);

/// The Markdown report of a summary (the JSON text summarize_dir returns).
std::string markdown_report(const std::string& summary_json);

/// "d [low, high]" of a comparison's RMST difference in the summary (`format` for each number,
/// e.g. "%.0f"), "^" after a widened interval; "-" without one.
std::string rmst_difference_text(const nlohmann::ordered_json& comparison, const char* format);

/// A comparison's equivalence margin (s) in `format`, or "-" where none was declared.
std::string margin_text(const nlohmann::ordered_json& comparison, const char* format);

/// Which code made a summary's trials: "360 made by code F (commit C)", one such part per
/// fingerprint, "; "-separated; "none" without trials.
std::string provenance_text(const nlohmann::ordered_json& summary);

/// Writes DIR/summary.json, DIR/report.md and (if wanted) the figures; returns the exit code.
int run_report_command(const ReportOptions& options);

}  // namespace levyswarm::experiment
