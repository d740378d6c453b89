#include "reproduce_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "levyswarm/bus/exit_codes.h"
#include "levyswarm/sim/atomic_file.h"
#include "experiment.h"
#include "levyswarm/experiment/report.h"
#include "levyswarm/experiment/source_fingerprint.h"

namespace levyswarm::experiment {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

const std::vector<ReproduceItem>& reproduce_items() {
  static const std::vector<ReproduceItem> items = {
      {"fig8", "the paper's Fig. 8: search time vs targets, 10 robots", "", "", ""},
      {"fig9", "the paper's Fig. 9: search time vs robots, 8 targets", "", "", ""},
      {"fig8-confirm", "Fig. 8 confirmed: 100 trials per cell on fresh seeds", "", "", ""},
      {"fig9-confirm", "Fig. 9 confirmed: 100 trials per cell on fresh seeds", "", "", ""},
      {"alpha", "the Levy exponent alpha", "", "", ""},
      {"theory", "Viswanathan's idealised search, eta vs mu", "", "", ""},
      {"pheromone", "sensitivity: pheromone model x radius", "", "", ""},
      {"decay", "sensitivity: a fading pheromone's half-life", "", "", ""},
      {"field", "sensitivity: the potential field's k_rep x rho_0", "", "", ""},
      {"fl_step", "sensitivity: the fixed-length baseline's step", "", "", ""},
      {"occlusion", "sensitivity: line of sight on or off", "", "", ""},
      {"delay", "sensitivity: the robots' actuation delay d", "", "", ""},
      {"turn_sigma", "departure: the turn rate's spread", "", "", ""},
      {"turn_duration", "departure: the turn's duration", "", "", ""},
      {"turn_model", "departure: a Gaussian turn or a uniform heading", "", "", ""},
      {"step_unit", "departure: the Levy step's unit", "", "", ""},
      {"step_cap", "departure: the Levy step's cap", "", "", ""},
      {"field_neighbours", "departure: the field of all neighbours or the nearest", "", "", ""},
      {"field_after", "departure: a fresh step or the rest of the old one after the field", "", "", ""},
      {"avoid_floor", "departure: the avoidance turn's floor", "", "", ""},
      {"tune_levy", "tuning: the Levy walks' alpha and step unit", "", "", ""},
      {"tune_steps", "tuning: the step of FL and BW", "", "", ""},
      {"tune_crw", "tuning: the correlated random walk's turn and step", "", "", ""},
      {"baselines", "every strategy at its tuned parameter, fresh seeds", "", "tuned_picks.py", "baselines-tuning.png"},
      {"map", "where Levy pays off: arena size x target density", "", "", ""},
      {"patches", "where Levy pays off: clustered targets", "", "", ""},
      {"revisit", "where Levy pays off: revisitable targets (finds per hour), and the map's figure", "",
       "plot_map.py", "map-regimes.png"},
      {"underwater", "the 3D underwater search vs AUVs", "underwater-experiment", "plot_underwater.py",
       "underwater.png"},
      {"underwater-survey", "the 3D search at a survey altitude: trials that end", "", "", ""},
  };
  return items;
}

CLI::App* add_reproduce(CLI::App& app, ReproduceOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "reproduce",
      "Run the paper's experiments and the sensitivity studies (config/experiments/), report "
      "each, and rewrite docs/images and the generated tables of docs/experiments.md, stamped "
      "with the code fingerprint and commit that made the trials");
  sub->add_option("--jobs,-j", o.jobs, "trials at a time")->check(CLI::Range(1, 256))->capture_default_str();
  sub->add_option("--out", o.out_dir, "results folder; one sub-folder per experiment (a rerun "
                                      "skips the trials already there)")
      ->capture_default_str();
  sub->add_option("--source", o.source_dir, "the levyswarm source tree (default: this build's)");
  std::string names;
  for (const auto& i : reproduce_items()) names += (names.empty() ? "" : ", ") + i.name;
  sub->add_option("--only", o.only, "only these experiments (" + names + ")")
      ->delimiter(',')
      ->check(CLI::IsMember([] {
        std::vector<std::string> v;
        for (const auto& i : reproduce_items()) v.push_back(i.name);
        return v;
      }()));
  sub->add_flag("--no-docs", [&o](int64_t) { o.docs = false; }, "leave docs/ as it is");
  sub->add_flag("--check-docs", o.check_docs,
                "leave docs/ as it is and exit 1 if a generated table of docs/experiments.md differs "
                "from this run's (the stamp lines aside)");
  sub->add_flag("--rerun-stale", o.rerun_stale,
                "run again the trials made by other code or from another resolved scenario");
  sub->add_flag("-q,--quiet", o.quiet, "no progress on stderr");
  return sub;
}

namespace {

std::string read_text(const fs::path& p) {
  std::optional<std::string> text = sim::read_file(p);
  if (!text) throw std::runtime_error("cannot read " + p.string());
  return *text;
}

// A number as format prints it; "n.r." (not reached) where there is none.
std::string number_text(const Json& v, const char* format) {
  if (!v.is_number()) return "n.r.";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v.get<double>());
  return buf;
}

std::string seconds(const Json& v) { return number_text(v, "%.0f"); }

std::string interval(const Json& ci) {
  if (!ci.is_array() || ci.size() != 2 || (ci[0].is_null() && ci[1].is_null())) return "[-]";
  return "[" + seconds(ci[0]) + ", " + seconds(ci[1]) + "]";
}

std::string p_value(const Json& v) {
  if (!v.is_number()) return "-";
  const double p = v.get<double>();
  char buf[32];
  if (p < 0.001) return "<0.001";
  std::snprintf(buf, sizeof buf, p < 0.1 ? "%.3f" : "%.2f", p);
  return buf;
}

// The factors that vary between an experiment's conditions, in the order of the first one's.
std::vector<std::string> varying_factors(const Json& conditions) {
  std::vector<std::string> keys;
  if (conditions.empty()) return keys;
  for (auto it = conditions[0]["factors"].begin(); it != conditions[0]["factors"].end(); ++it) {
    for (const auto& c : conditions)
      if (c["factors"].value(it.key(), Json()) != it.value()) {
        keys.push_back(it.key());
        break;
      }
  }
  return keys;
}

std::string family_line(const Json& s, const std::string& name, const std::string& file) {
  for (const auto& f : s.value("families", Json::array())) {
    if (f["name"] != name) continue;
    const double margin = f["equivalence_margin"].get<double>();
    const bool rate = s.value("measure", "") == "finds_per_hour";
    char buf[512];
    std::snprintf(buf, sizeof buf, "_Family: the %d comparisons of this table, Holm at alpha = %g; %s (`analysis:` of %s)._",
                  f["members"].get<int>(), f["alpha"].get<double>(),
                  margin > 0 ? ("equivalence margin " + seconds(Json(100 * margin)) +
                                (rate ? "% of B's mean, " : "% of B's RMST, ") + "tested on paired comparisons").c_str()
                             : "no equivalence margin",
                  file.c_str());
    return buf;
  }
  return "";
}

// A key's last part, or the whole key where another of `all` ends alike.
std::string short_key(const std::string& key, const std::vector<std::string>& all) {
  const auto last = [](const std::string& k) { return k.substr(k.rfind('.') + 1); };
  for (const auto& other : all)
    if (other != key && last(other) == last(key)) return key;
  return last(key);
}

// The condition's factor values as "robots 10, targets 8".
std::string condition_words(const Json& c, const std::vector<std::string>& keys,
                            const std::vector<std::string>& all) {
  std::string out;
  for (const auto& k : keys)
    out += (out.empty() ? "" : ", ") + short_key(k, all) + " " + factor_text(c["factors"].value(k, Json()));
  return out;
}

// One paragraph under the tables that the prose can quote: how many trials were censored and
// where, and every comparison whose verdict is not "inconclusive".
std::string digest(const Json& s, const std::vector<std::string>& keys, bool censoring) {
  int trials = 0;
  int censored = 0;
  std::string where;
  for (const auto& c : s["conditions"])
    for (const auto& [strategy, g] : c["groups"].items()) {
      trials += g.value("n", 0);
      const int k = g.value("censored", 0);
      censored += k;
      if (k > 0)
        where += (where.empty() ? "" : "; ") + condition_words(c, keys, keys) + " " + strategy_label(strategy) + " " +
                 std::to_string(k) + "/" + std::to_string(g.value("n", 0));
    }
  int comparisons = 0;
  std::string decided;
  for (const auto& c : s["conditions"])
    for (const auto& t : c["tests"]) {
      ++comparisons;
      const std::string v = t.value("verdict", "inconclusive");
      if (v == "inconclusive") continue;
      decided += (decided.empty() ? "" : "; ") + condition_words(c, keys, keys) + ", " + strategy_label(t["a"]) + " vs " +
                 strategy_label(t["b"]) + ": " + v;
    }
  std::string out = censoring ? "**Censored:** " + std::to_string(censored) + " of " + std::to_string(trials) +
                                    " trials" + (where.empty() ? "." : " (" + where + ").")
                              : "**Trials:** " + std::to_string(trials) + ", each run to its limit.";
  if (comparisons > 0)
    out += " **Not inconclusive:** " + (decided.empty() ? std::string("none") : decided) + " (of " +
           std::to_string(comparisons) + " comparisons; every other verdict is inconclusive).";
  return out;
}

// The docs' tables of a swarm experiment, every number from its summary.json: per condition
// and strategy; the strategies within each condition; the neighbours along x.
std::string swarm_block(const Json& s) {
  const Json& conditions = s["conditions"];
  // Targets that regrow: the measure is finds per hour (higher is better), never censored.
  const bool rate = s.value("measure", "") == "finds_per_hour";
  const std::string diff_head = rate ? "mean A - B [95% CI] finds/h" : "RMST A - B [95% CI] s";
  const char* diff_format = rate ? "%.1f" : "%.0f";  // finds/h to a tenth, seconds whole
  std::vector<std::string> keys = varying_factors(conditions);
  if (keys.empty()) keys.push_back(s.value("x", std::string("condition")));
  const std::string x = s.value("x", std::string());
  std::vector<std::string> strategies = s["strategies"].get<std::vector<std::string>>();
  const std::string file = "config/experiments/" + s["experiment"].get<std::string>() + ".yaml";
  std::map<std::string, Json> by_id;
  for (const auto& c : conditions) by_id[c["id"]] = c;

  std::ostringstream o;
  auto head = [&](const std::vector<std::string>& lead, const std::vector<std::string>& cols) {
    o << "|";
    for (const auto& k : lead) o << " " << k << " |";
    for (const auto& c : cols) o << " " << c << " |";
    o << "\n|";
    for (std::size_t i = 0; i < lead.size() + cols.size(); ++i) o << "---|";
    o << "\n";
  };
  auto row_start = [&](const Json& c) {
    o << "|";
    for (const auto& k : keys) o << " " << factor_text(c["factors"].value(k, Json())) << " |";
  };
  if (s.contains("strategy_settings"))
    o << "_Each strategy's own settings (`strategy_settings:` of " << file << "): " << strategy_settings_text(s)
      << "._\n\n";
  if (rate) {
    head(keys, {"strategy", "trials", "mean finds/h [95% CI]", "median finds/h", "sd"});
  } else {
    head(keys, {"strategy", "finished", "KM median [95% CI] s", "RMST [95% CI] s", "mean s"});
  }
  for (const auto& c : conditions)
    for (const auto& st : strategies) {
      const Json& g = c["groups"].value(st, Json::object());
      if (g.empty()) continue;
      if (rate) {
        row_start(c);
        const auto tenth = [&g](const char* key) { return number_text(g.value(key, Json()), "%.1f"); };
        o << " " << strategy_label(st) << " | " << g.value("n", 0) << " | " << tenth("mean") << " [" << tenth("ci95_low")
          << ", " << tenth("ci95_high") << "] | " << tenth("median") << " | " << tenth("sd") << " |\n";
        continue;
      }
      const int n = g.value("n", 0);
      const int censored = g.value("censored", 0);
      row_start(c);
      o << " " << strategy_label(st) << " | " << n - censored << "/" << n << " | "
        << seconds(g.value("km_median_s", Json())) << " " << interval(g.value("km_median_ci_s", Json()))
        << " | " << seconds(g.value("rmst_s", Json())) << " " << interval(g.value("rmst_ci_s", Json()))
        << " | " << seconds(g.value("mean", Json())) << " |\n";
    }
  bool any_pair = false;
  for (const auto& c : conditions) any_pair = any_pair || !c["tests"].empty();
  if (any_pair) {
    o << "\n" << family_line(s, "strategies", file) << "\n\n";
    head(keys, {"comparison", rate ? "first finds more in" : "first faster in", diff_head, "p", "Holm p",
                rate ? "margin finds/h" : "margin s", "TOST Holm p", "verdict"});
    const char* better_in = rate ? "a_higher_in" : "a_lower_in";
    for (const auto& c : conditions)
      for (const auto& t : c["tests"]) {
        row_start(c);
        o << " " << strategy_label(t["a"]) << " vs " << strategy_label(t["b"]) << " | ";
        if (t.contains(better_in)) o << t[better_in].get<int>() << "/" << t.value("pairs", 0);
        else o << "-";
        const Json& e = t["equivalence"];
        o << " | " << rmst_difference_text(t, diff_format) << " | " << p_value(t.value("p", Json())) << " | "
          << p_value(t.value("p_holm", Json())) << " | " << margin_text(t, diff_format) << " | "
          << (e.value("tested", false) ? p_value(e.value("p_holm", Json())) : std::string("-")) << " | "
          << t["verdict"].get<std::string>() << " |\n";
      }
  }
  // Nothing is censored where targets regrow: the digest's count would say nothing.
  o << "\n" << digest(s, keys, !rate) << "\n";
  const Json& trends = s.value("trends", Json::array());
  if (trends.empty()) return o.str();
  std::vector<std::string> others;
  for (const auto& k : keys)
    if (k != x) others.push_back(k);
  o << "\n" << family_line(s, "trends", file) << "\n\n";
  std::vector<std::string> lead = {"strategy"};
  lead.insert(lead.end(), others.begin(), others.end());
  head(lead, {"A: " + x, "B: " + x, "test", diff_head, "p", "Holm p", "verdict"});
  for (const auto& t : trends) {
    const Json& fa = by_id[t["a"]]["factors"];
    const Json& fb = by_id[t["b"]]["factors"];
    o << "| " << strategy_label(t["strategy"]) << " |";
    for (const auto& k : others) o << " " << factor_text(fa.value(k, Json())) << " |";
    o << " " << factor_text(fa.value(x, Json())) << " | " << factor_text(fb.value(x, Json())) << " | "
      << (t.value("test", "") == "mann-whitney-u" ? "unpaired" : "paired") << " | "
      << rmst_difference_text(t, diff_format) << " | " << p_value(t.value("p", Json())) << " | "
      << p_value(t.value("p_holm", Json())) << " | " << t["verdict"].get<std::string>() << " |\n";
  }
  std::string decided;
  for (const auto& t : trends) {
    const std::string v = t.value("verdict", "inconclusive");
    if (v == "inconclusive") continue;
    const std::string shared = condition_words(by_id[t["a"]], others, keys);
    decided += (decided.empty() ? "" : "; ") + strategy_label(t["strategy"]) + (shared.empty() ? "" : " (" + shared + ")") +
               " " + factor_text(by_id[t["a"]]["factors"].value(x, Json())) + " vs " +
               factor_text(by_id[t["b"]]["factors"].value(x, Json())) + ": " + v;
  }
  o << "\n**Along " << x << ", not inconclusive:** " << (decided.empty() ? std::string("none") : decided)
    << " (of " << trends.size() << " comparisons).\n";
  bool widened = false;
  for (const auto& t : trends) widened = widened || t.value("ci_widened", false);
  for (const auto& c : conditions)
    for (const auto& t : c["tests"]) widened = widened || t.value("ci_widened", false);
  if (widened)
    o << "\n(^: every resample gave the same difference; the interval is the arms' RMST intervals' "
         "difference instead.)\n";
  return o.str();
}

std::string theory_block(const Json& s) {
  std::ostringstream o;
  o << "| lambda/r_v | predicted mu_opt (eqs. 4-5) | best mu on the grid | fitted optimum | eta x lambda at the best | best vs nearest-to-prediction p |\n"
    << "|---|---|---|---|---|---|\n";
  char buf[64];
  for (const auto& t : s.value("theory", Json::array())) {
    auto num = [&](const char* key, const char* fmt) {
      if (!t.contains(key) || !t[key].is_number()) return std::string("-");
      std::snprintf(buf, sizeof buf, fmt, t[key].get<double>());
      return std::string(buf);
    };
    o << "| " << num("lambda_over_rv", "%.0f") << " | " << num("predicted_mu_opt", "%.3f") << " | "
      << num("best_mu_on_grid", "%.2f") << " | " << num("fitted_mu_opt", "%.2f") << " | "
      << num("best_eta_lambda", "%.3f") << " | "
      << (t.contains("best_vs_predicted") ? p_value(t["best_vs_predicted"].value("p", Json())) : "-")
      << " |\n";
  }
  return o.str();
}

// Finished trials in DIR (swarm or theory).
std::size_t count_trials(const fs::path& dir) {
  const fs::path trials = trials_dir(dir);
  if (!fs::exists(trials)) return 0;
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(trials)) n += e.path().extension() == ".json" ? 1 : 0;
  return n;
}

void copy_atomically(const fs::path& from, const fs::path& to) {
  sim::write_file_atomically(to, read_text(from));
}

}  // namespace

std::string generated_block(const Json& summary, const std::string& stamp) {
  std::string body = "\n" + stamp + "\n\n";
  body += summary.value("kind", std::string()) == "theory" ? theory_block(summary) : swarm_block(summary);
  return body;
}

namespace {

// The lines of a generated block but its stamp (which names the date and the run's timing).
std::vector<std::string> unstamped_lines(const std::string& body) {
  std::vector<std::string> out;
  std::istringstream in(body);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("_Generated by", 0) != 0) out.push_back(line);
  return out;
}

}  // namespace

std::string block_difference(const std::string& text, const std::string& name, const std::string& body) {
  const std::string open = "<!-- reproduce:" + name + " -->";
  const std::string close = "<!-- /reproduce:" + name + " -->";
  const auto a = text.find(open);
  const auto b = text.find(close);
  if (a == std::string::npos || b == std::string::npos || b < a) return "no block " + open + " ... " + close;
  const std::vector<std::string> doc = unstamped_lines(text.substr(a + open.size(), b - a - open.size()));
  const std::vector<std::string> fresh = unstamped_lines(body);
  for (std::size_t i = 0; i < std::max(doc.size(), fresh.size()); ++i) {
    const std::string d = i < doc.size() ? doc[i] : "(nothing)";
    const std::string f = i < fresh.size() ? fresh[i] : "(nothing)";
    if (d != f) return "the " + name + " block differs from a fresh run at its line " + std::to_string(i + 1) +
                       ": docs '" + d + "', fresh '" + f + "'";
  }
  return "";
}

std::string replace_block(const std::string& text, const std::string& name, const std::string& body) {
  const std::string open = "<!-- reproduce:" + name + " -->";
  const std::string close = "<!-- /reproduce:" + name + " -->";
  const auto a = text.find(open);
  const auto b = text.find(close);
  if (a == std::string::npos || b == std::string::npos || b < a)
    throw std::runtime_error("docs/experiments.md has no block " + open + " ... " + close);
  return text.substr(0, a + open.size()) + body + text.substr(b);
}

namespace {

using Clock = std::chrono::steady_clock;

// One experiment of the reproduction, run and reported.
struct Done {
  std::string name;
  double wall_s = 0;
  std::size_t trials = 0;
  std::size_t ran = 0;    // trials run now (the others were in the results folder already)
  std::string extra;      // the extra script's Markdown
};

// Runs an experiment (resuming), reports it and runs its extra script; exit code in `code`.
int run_item(const ReproduceItem& item, const fs::path& source, const ReproduceOptions& options,
             const std::atomic<bool>& stop, Done& done) {
  const fs::path dir = fs::path(options.out_dir) / item.name;
  ExperimentOptions eo;
  eo.file = (source / "config" / "experiments" / (item.name + ".yaml")).string();
  eo.out_dir = dir.string();
  eo.jobs = options.jobs;
  eo.quiet = options.quiet;
  eo.rerun_stale = options.rerun_stale;
  const auto t0 = Clock::now();
  const std::size_t before = count_trials(dir);
  const int code = run_experiment_command(eo, stop);
  if (code == bus::kExitInterrupted || stop) return bus::kExitInterrupted;
  if (code != 0) {
    std::fprintf(stderr, "reproduce: %s failed (exit %d); its finished trials are kept in %s\n",
                 item.name.c_str(), code, dir.c_str());
    return bus::kExitFailure;
  }
  ReportOptions ro;
  ro.dir = dir.string();
  ro.quiet = true;  // the report's tables go to its files and docs/, not the terminal
  if (const int rc = run_report_command(ro); rc != 0) {
    std::fprintf(stderr, "reproduce: the report of %s failed (exit %d)\n", item.name.c_str(), rc);
    return bus::kExitFailure;
  }
  if (!item.extra_script.empty()) {
    const fs::path out = dir / "figures" / ("extra-" + item.extra_image);
    const std::string cmd = "/usr/bin/python3 '" + (source / "experiment" / "scripts" / item.extra_script).string() +
                            "' '" + dir.string() + "' '" + out.string() + "'";
    FILE* p = ::popen(cmd.c_str(), "r");
    if (!p) throw std::runtime_error("cannot run " + item.extra_script);
    char buf[4096];
    while (std::fgets(buf, sizeof buf, p)) done.extra += buf;
    if (::pclose(p) != 0) {
      std::fprintf(stderr, "reproduce: %s of %s failed\n", item.extra_script.c_str(), item.name.c_str());
      return bus::kExitFailure;
    }
  }
  done.name = item.name;
  done.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  done.trials = count_trials(dir);
  done.ran = done.trials - std::min(before, done.trials);
  return bus::kExitOk;
}

const ReproduceItem& item_named(const std::string& name) {
  return *std::find_if(reproduce_items().begin(), reproduce_items().end(),
                       [&](const auto& i) { return i.name == name; });
}

// The generated block of a finished experiment, under a stamp naming the code that made its
// trials (the summary's provenance), not the binary that prints them.
std::string block_of(const Done& d, const ReproduceOptions& options) {
  const fs::path dir = fs::path(options.out_dir) / d.name;
  const Json summary = Json::parse(read_text(dir / "summary.json"));
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
  char timing[256];
  if (d.ran == d.trials)
    std::snprintf(timing, sizeof timing, "all run now, in %.0f s", d.wall_s);
  else
    std::snprintf(timing, sizeof timing, "%zu of them run now (the others were in %s already)", d.ran, dir.c_str());
  const std::string stamp = "_Generated by `levyswarm reproduce --jobs " + std::to_string(options.jobs) + "` on " +
                            date + " from " + std::to_string(d.trials) + " trials: " + provenance_text(summary) +
                            "; " + timing + "._";
  std::string body = generated_block(summary, stamp);
  if (!d.extra.empty()) body += "\n" + d.extra;
  return body;
}

// Copies an experiment's figures to docs/images/.
void copy_figures(const Done& d, const fs::path& source, const ReproduceOptions& options) {
  const fs::path dir = fs::path(options.out_dir) / d.name;
  const ReproduceItem& item = item_named(d.name);
  for (const auto& e : fs::directory_iterator(dir / "figures")) {
    if (e.path().extension() != ".png") continue;
    std::string name = e.path().filename().string();
    if (name.rfind("extra-", 0) == 0) {
      copy_atomically(e.path(), source / "docs" / "images" / name.substr(6));
      continue;
    }
    if (!item.image_prefix.empty() && name.rfind(d.name, 0) == 0)
      name = item.image_prefix + name.substr(d.name.size());
    copy_atomically(e.path(), source / "docs" / "images" / name);
  }
}

}  // namespace

int run_reproduce_command(const ReproduceOptions& options, const std::atomic<bool>& stop) {
  const fs::path source = options.source_dir.empty() ? fs::path(LEVYSWARM_SOURCE_DIR) : fs::path(options.source_dir);
  if (!fs::exists(source / "config" / "experiments"))
    throw std::runtime_error(source.string() + " is not a levyswarm source tree (no config/experiments)");
  std::vector<ReproduceItem> items;
  for (const auto& i : reproduce_items())
    if (options.only.empty() || std::count(options.only.begin(), options.only.end(), i.name)) items.push_back(i);
  const auto start = Clock::now();
  std::vector<Done> done;
  for (std::size_t k = 0; k < items.size(); ++k) {
    if (!options.quiet)
      std::fprintf(stderr, "reproduce: [%zu/%zu] %s: %s\n", k + 1, items.size(), items[k].name.c_str(),
                   items[k].what.c_str());
    Done d;
    if (const int code = run_item(items[k], source, options, stop, d); code != bus::kExitOk) return code;
    done.push_back(d);
  }
  const double total_s = std::chrono::duration<double>(Clock::now() - start).count();

  const fs::path doc = source / "docs" / "experiments.md";
  std::string text = read_text(doc);
  int differing = 0;
  for (const auto& d : done) {
    const std::string body = block_of(d, options);
    if (options.check_docs) {
      if (const std::string diff = block_difference(text, d.name, body); !diff.empty()) {
        std::fprintf(stderr, "reproduce: %s: %s\n", doc.c_str(), diff.c_str());
        ++differing;
      }
    } else if (options.docs) {
      copy_figures(d, source, options);
      text = replace_block(text, d.name, body);
    }
  }
  if (options.docs && !options.check_docs) sim::write_file_atomically(doc, text);
  if (!options.quiet) {
    std::fprintf(stderr, "reproduce: %zu experiments in %.0f s (code %s, commit %s):", done.size(), total_s,
                 code_fingerprint().fingerprint.c_str(), code_fingerprint().commit.c_str());
    for (const auto& d : done) std::fprintf(stderr, " %s %.0f s;", d.name.c_str(), d.wall_s);
    std::fprintf(stderr, "%s\n", options.check_docs ? (differing ? " docs/ differ" : " docs/ match")
                                 : options.docs     ? " docs/ rewritten"
                                                    : "");
  }
  return differing ? bus::kExitFailure : bus::kExitOk;
}

}  // namespace levyswarm::experiment
