#pragma once
// `levyswarm reproduce [--jobs J]`: runs the paper's experiments (Figs. 8 and 9, the exponent
// sweep, the theory) and the sensitivity studies from config/experiments/, reports each, and
// rewrites the figures in docs/images/ and the generated tables of docs/experiments.md, stamped
// with the commit they came from.

#include <atomic>
#include <string>
#include <vector>

#include <CLI/App.hpp>
#include <nlohmann/json.hpp>

namespace levyswarm::experiment {

struct ReproduceOptions {
  int jobs = 2;                           ///< trials at a time
  std::string out_dir = "results/reproduce";  ///< one results folder per experiment under it
  std::string source_dir;                 ///< the source tree (config/, docs/); default: this build's
  std::vector<std::string> only;          ///< run only these experiments (by name)
  bool docs = true;                       ///< rewrite docs/images and docs/experiments.md
  bool quiet = false;
};

/// One experiment of the reproduction.
struct ReproduceItem {
  std::string name;   ///< the experiment's name = its file's stem in config/experiments/
  std::string what;   ///< one line for people
  /// Its figures go to docs/images/ under this prefix instead of the name (a figure of that
  /// name that reproduce does not make is there already); empty: the name.
  std::string image_prefix;
  /// A script of experiment/scripts run as `/usr/bin/python3 SCRIPT DIR OUT.png` after the report:
  /// its stdout (Markdown) follows the generated tables, OUT.png goes to docs/images/extra_image.
  std::string extra_script;
  std::string extra_image;
};

/// The experiments `reproduce` runs, in order.
const std::vector<ReproduceItem>& reproduce_items();

CLI::App* add_reproduce(CLI::App& app, ReproduceOptions& options);

/// Runs everything; returns the exit code (0 done, 130 stopped, 1 a step failed).
int run_reproduce_command(const ReproduceOptions& options, const std::atomic<bool>& stop);

/// The Markdown that replaces an experiment's generated block in docs/experiments.md, from its
/// summary.json, its trial times by (condition, strategy, seed) and a stamp line.
std::string generated_block(const nlohmann::json& summary, const nlohmann::json& trials,
                            const std::string& stamp);

/// text with the block between "<!-- reproduce:NAME -->" and "<!-- /reproduce:NAME -->" replaced
/// by body (the markers kept); throws std::runtime_error if the markers are missing.
std::string replace_block(const std::string& text, const std::string& name, const std::string& body);

}  // namespace levyswarm::experiment
