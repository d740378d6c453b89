#pragma once
// `levyswarm report DIR`: statistics of an experiment's trials (stats.h) into DIR/summary.json
// and DIR/report.md, then the figures (deploy/scripts/plot_experiment.py) into DIR/figures/.

#include <filesystem>
#include <string>

#include <CLI/App.hpp>

namespace levyswarm::experiment {

struct ReportOptions {
  std::string dir;
  bool figures = true;  ///< run the plot script (needs /usr/bin/python3 with matplotlib)
  bool quiet = false;
};

CLI::App* add_report(CLI::App& app, ReportOptions& options);

/// The summary of DIR as JSON text (pure function of the trial files and the manifest).
std::string summarize_dir(const std::filesystem::path& dir);

/// The Markdown report of a summary (the JSON text summarize_dir returns).
std::string markdown_report(const std::string& summary_json);

/// Writes DIR/summary.json, DIR/report.md and (if wanted) the figures; returns the exit code.
int run_report_command(const ReportOptions& options);

}  // namespace levyswarm::experiment
