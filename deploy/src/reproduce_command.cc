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

namespace levyswarm::experiment {
namespace fs = std::filesystem;
using Json = nlohmann::json;

const std::vector<ReproduceItem>& reproduce_items() {
  static const std::vector<ReproduceItem> items = {
      {"fig8", "the paper's Fig. 8: search time vs targets, 10 robots", "", "", ""},
      {"fig9", "the paper's Fig. 9: search time vs robots, 8 targets", "", "", ""},
      {"alpha", "the Levy exponent alpha", "", "", ""},
      {"theory", "Viswanathan's idealised search, eta vs mu", "", "", ""},
      {"pheromone", "sensitivity: pheromone model x radius", "", "", ""},
      {"decay", "sensitivity: a fading pheromone's half-life", "", "", ""},
      {"field", "sensitivity: the potential field's k_rep x rho_0", "", "", ""},
      {"fl_step", "sensitivity: the fixed-length baseline's step", "", "", ""},
      {"occlusion", "sensitivity: line of sight on or off", "", "", ""},
      {"underwater", "the 3D underwater search vs AUVs", "underwater-experiment", "plot_underwater.py",
       "underwater.png"},
  };
  return items;
}

CLI::App* add_reproduce(CLI::App& app, ReproduceOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "reproduce",
      "Run the paper's experiments and the sensitivity studies (config/experiments/), report "
      "each, and rewrite docs/images and the generated tables of docs/experiments.md, stamped "
      "with the commit");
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
  sub->add_flag("-q,--quiet", o.quiet, "no progress on stderr");
  return sub;
}

namespace {

std::string read_text(const fs::path& p) {
  std::optional<std::string> text = sim::read_file(p);
  if (!text) throw std::runtime_error("cannot read " + p.string());
  return *text;
}

// "abc123def456" or "abc123def456+changes" (uncommitted changes to tracked files), or "unknown".
std::string commit_of(const fs::path& source) {
  auto run = [](const std::string& cmd) {
    std::string out;
    if (FILE* p = ::popen(cmd.c_str(), "r")) {
      char buf[256];
      while (std::fgets(buf, sizeof buf, p)) out += buf;
      if (::pclose(p) != 0) return std::string();
    }
    return out;
  };
  const std::string dir = "'" + source.string() + "'";
  std::string head = run("git -C " + dir + " rev-parse --short=12 HEAD 2>/dev/null");
  if (head.empty()) return "unknown";
  head.erase(head.find_last_not_of("\n") + 1);
  const std::string changes = run("git -C " + dir + " status --porcelain --untracked-files=no 2>/dev/null");
  return changes.empty() ? head : head + "+changes";
}

std::string label(const std::string& strategy) {
  if (strategy == "levy+apf") return "L+P";
  if (strategy == "levy") return "L";
  if (strategy == "fixed") return "FL";
  return strategy;
}

std::string seconds(const Json& v) {
  if (!v.is_number()) return "n.r.";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f", v.get<double>());
  return buf;
}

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

std::string factor_text(const Json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number()) {
    std::ostringstream s;
    s << v.get<double>();
    return s.str();
  }
  return v.dump();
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

// The smallest paired difference a two-sided test at 5% finds with 80% power, in seconds: the
// t-test's (z_0.975 + z_0.8) sd(d) / sqrt(n), widened by the Wilcoxon test's efficiency of
// 3 / pi against it for normal data. Censored times enter at the limit, so it is a lower bound.
double detectable_difference_s(const std::vector<double>& d) {
  const auto n = static_cast<double>(d.size());
  if (d.size() < 2) return std::nan("");
  double mean = 0;
  for (double x : d) mean += x / n;
  double ss = 0;
  for (double x : d) ss += (x - mean) * (x - mean);
  const double sd = std::sqrt(ss / (n - 1));
  if (!(sd > 0.0)) return std::nan("");  // all pairs equal (e.g. both censored): no estimate
  return (1.959964 + 0.841621) * sd / std::sqrt(n) * std::sqrt(std::numbers::pi / 3.0);
}

std::string swarm_block(const Json& s, const Json& trials) {
  const Json& conditions = s["conditions"];
  std::vector<std::string> keys = varying_factors(conditions);
  if (keys.empty()) keys.push_back(s.value("x", std::string("condition")));
  std::vector<std::string> strategies = s["strategies"].get<std::vector<std::string>>();
  // (condition, strategy) -> seed -> time
  std::map<std::pair<std::string, std::string>, std::map<uint64_t, double>> times;
  for (const auto& t : trials)
    times[{t["condition"].get<std::string>(), t["strategy"].get<std::string>()}][t["seed"].get<uint64_t>()] =
        t["value"].get<double>();

  std::ostringstream o;
  auto head = [&](const std::vector<std::string>& cols) {
    o << "|";
    for (const auto& k : keys) o << " " << k << " |";
    for (const auto& c : cols) o << " " << c << " |";
    o << "\n|";
    for (std::size_t i = 0; i < keys.size() + cols.size(); ++i) o << "---|";
    o << "\n";
  };
  auto row_start = [&](const Json& c) {
    o << "|";
    for (const auto& k : keys) o << " " << factor_text(c["factors"].value(k, Json())) << " |";
  };
  head({"strategy", "finished", "KM median [95% CI] s", "RMST [95% CI] s", "mean s"});
  for (const auto& c : conditions)
    for (const auto& st : strategies) {
      const Json& g = c["groups"].value(st, Json::object());
      if (g.empty()) continue;
      const int n = g.value("n", 0);
      const int censored = g.value("censored", 0);
      row_start(c);
      o << " " << label(st) << " | " << n - censored << "/" << n << " | "
        << seconds(g.value("km_median_s", Json())) << " " << interval(g.value("km_median_ci_s", Json()))
        << " | " << seconds(g.value("rmst_s", Json())) << " " << interval(g.value("rmst_ci_s", Json()))
        << " | " << seconds(g.value("mean", Json())) << " |\n";
    }
  bool any_pair = false;
  for (const auto& c : conditions) any_pair = any_pair || !c["tests"].empty();
  if (!any_pair) return o.str();
  o << "\n";
  head({"comparison", "first faster in", "median difference s", "Wilcoxon p", "log-rank p",
        "detectable at 80% power s"});
  for (const auto& c : conditions)
    for (const auto& t : c["tests"]) {
      const std::string a = t["a"], b = t["b"], id = c["id"];
      std::vector<double> d;
      const auto& ta = times[{id, a}];
      const auto& tb = times[{id, b}];
      for (const auto& [seed, v] : ta)
        if (auto it = tb.find(seed); it != tb.end()) d.push_back(v - it->second);
      const double mdd = detectable_difference_s(d);
      row_start(c);
      o << " " << label(a) << " vs " << label(b) << " | ";
      if (t.contains("a_lower_in")) o << t["a_lower_in"].get<int>() << "/" << t.value("pairs", 0);
      else o << "-";
      o << " | " << seconds(t.value("median_difference", Json())) << " | " << p_value(t.value("p", Json()))
        << " | " << p_value(t.value("logrank_p", Json())) << " | "
        << (std::isfinite(mdd) ? seconds(mdd) : "-") << " |\n";
    }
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

// Every trial of DIR as {condition, strategy, seed, value}: the search time (the limit if
// censored) or the theory's eta x lambda.
Json load_trials(const fs::path& dir) {
  Json out = Json::array();
  const fs::path trials = trials_dir(dir);
  if (!fs::exists(trials)) return out;
  for (const auto& e : fs::directory_iterator(trials)) {
    if (e.path().extension() != ".json") continue;
    const Json j = Json::parse(read_text(e.path()));
    if (!j.contains("strategy") || !j.contains("run")) continue;
    out.push_back({{"condition", j["condition"]},
                   {"strategy", j["strategy"]},
                   {"seed", j["seed"]},
                   {"value", j["run"].value("search_time_s", 0.0)}});
  }
  return out;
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

std::string generated_block(const Json& summary, const Json& trials, const std::string& stamp) {
  std::string body = "\n" + stamp + "\n\n";
  body += summary.value("kind", std::string()) == "theory" ? theory_block(summary)
                                                           : swarm_block(summary, trials);
  return body;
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

int run_reproduce_command(const ReproduceOptions& options, const std::atomic<bool>& stop) {
  using Clock = std::chrono::steady_clock;
  const fs::path source = options.source_dir.empty() ? fs::path(LEVYSWARM_SOURCE_DIR) : fs::path(options.source_dir);
  if (!fs::exists(source / "config" / "experiments"))
    throw std::runtime_error(source.string() + " is not a levyswarm source tree (no config/experiments)");
  std::vector<ReproduceItem> items;
  for (const auto& i : reproduce_items())
    if (options.only.empty() || std::count(options.only.begin(), options.only.end(), i.name)) items.push_back(i);
  const std::string commit = commit_of(source);
  const auto start = Clock::now();
  struct Done {
    std::string name;
    double wall_s;
    std::size_t trials;
    std::size_t ran;    ///< trials run now (the others were in the results folder already)
    std::string extra;  ///< the extra script's Markdown
  };
  std::vector<Done> done;
  for (std::size_t k = 0; k < items.size(); ++k) {
    const ReproduceItem& item = items[k];
    if (!options.quiet)
      std::fprintf(stderr, "reproduce: [%zu/%zu] %s: %s\n", k + 1, items.size(), item.name.c_str(),
                   item.what.c_str());
    const fs::path dir = fs::path(options.out_dir) / item.name;
    ExperimentOptions eo;
    eo.file = (source / "config" / "experiments" / (item.name + ".yaml")).string();
    eo.out_dir = dir.string();
    eo.jobs = options.jobs;
    eo.quiet = options.quiet;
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
    std::string extra;
    if (!item.extra_script.empty()) {
      const fs::path out = dir / "figures" / ("extra-" + item.extra_image);
      const std::string cmd = "/usr/bin/python3 '" + (source / "experiment" / "scripts" / item.extra_script).string() +
                              "' '" + dir.string() + "' '" + out.string() + "'";
      FILE* p = ::popen(cmd.c_str(), "r");
      if (!p) throw std::runtime_error("cannot run " + item.extra_script);
      char buf[4096];
      while (std::fgets(buf, sizeof buf, p)) extra += buf;
      if (::pclose(p) != 0) {
        std::fprintf(stderr, "reproduce: %s of %s failed\n", item.extra_script.c_str(), item.name.c_str());
        return bus::kExitFailure;
      }
    }
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    const std::size_t after = count_trials(dir);
    done.push_back({item.name, wall, after, after - std::min(before, after), extra});
  }
  const double total_s = std::chrono::duration<double>(Clock::now() - start).count();

  if (options.docs) {
    const fs::path doc = source / "docs" / "experiments.md";
    std::string text = read_text(doc);
    char date[32];
    const std::time_t now = std::time(nullptr);
    std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
    for (const auto& d : done) {
      const fs::path dir = fs::path(options.out_dir) / d.name;
      const ReproduceItem& item = *std::find_if(reproduce_items().begin(), reproduce_items().end(),
                                                [&](const auto& i) { return i.name == d.name; });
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
      char stamp[512];
      if (d.ran == d.trials)
        std::snprintf(stamp, sizeof stamp,
                      "_Generated by `levyswarm reproduce --jobs %d` from commit %s on %s: %zu "
                      "trials in %.0f s._",
                      options.jobs, commit.c_str(), date, d.trials, d.wall_s);
      else
        std::snprintf(stamp, sizeof stamp,
                      "_Generated by `levyswarm reproduce --jobs %d` from commit %s on %s: %zu "
                      "trials, %zu of them run now (the others were in %s already)._",
                      options.jobs, commit.c_str(), date, d.trials, d.ran, dir.c_str());
      const Json summary = Json::parse(read_text(dir / "summary.json"));
      std::string body = generated_block(summary, load_trials(dir), stamp);
      if (!d.extra.empty()) body += "\n" + d.extra;
      text = replace_block(text, d.name, body);
    }
    sim::write_file_atomically(doc, text);
  }
  if (!options.quiet) {
    std::fprintf(stderr, "reproduce: %zu experiments in %.0f s (commit %s):", done.size(), total_s,
                 commit.c_str());
    for (const auto& d : done) std::fprintf(stderr, " %s %.0f s;", d.name.c_str(), d.wall_s);
    std::fprintf(stderr, "%s\n", options.docs ? " docs/ rewritten" : "");
  }
  return bus::kExitOk;
}

}  // namespace levyswarm::experiment
