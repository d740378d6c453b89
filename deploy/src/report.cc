#include "report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "atomic_file.h"
#include "experiment_theory.h"
#include "process_flags.h"
#include "stats.h"

#ifndef LEVYSWARM_SCRIPTS_DIR
#define LEVYSWARM_SCRIPTS_DIR "deploy/scripts"
#endif

namespace levyswarm::experiment {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

constexpr const char* kCensoringNote =
    "A censored trial (the time limit reached before every target was found) enters the mean, "
    "median, sd and t CI at its time limit, so where censored > 0 these are lower bounds. Rank "
    "tests see censored trials as ties at the limit, which is exact for a common limit: every "
    "censored time exceeds every observed one. The survival statistics treat censoring properly.";

constexpr const char* kSurvivalNote =
    "Survival statistics (event: the search finished; S(t): fraction of trials still searching "
    "at t). Kaplan-Meier estimate; KM median = the first finish time where S < 0.5, 95% CI of "
    "Brookmeyer-Crowley on the cloglog scale (as statsmodels' quantile_ci), null = not reached "
    "(too few trials finished; [null, null]: no interval). RMST = restricted mean search time, "
    "the area under S from 0 to the time limit tau (= the mean of min(T, tau)), with Klein & "
    "Moeschberger's Greenwood-type SE and a normal 95% CI cut at 0 and tau. Log-rank: two-sided "
    "chi-square test with 1 dof of equal finishing rates; it treats the two strategies' trials "
    "as independent samples (it ignores the pairing by seed).";

constexpr const char* kTestNote =
    "Two-sided tests. Paired (the same seeds, hence the same obstacles, targets and starts): "
    "Wilcoxon signed-rank, zero differences dropped (Wilcoxon's method), average ranks for ties, "
    "p from the exact permutation distribution given the ranks (n <= 50). Unpaired: "
    "Mann-Whitney U, average ranks, exact permutation p (n1 + n2 <= 80), else normal with tie "
    "and continuity correction. Log-rank p: see the survival note. p-values are not corrected "
    "for multiple comparisons.";

struct Trial {
  uint64_t seed = 0;
  double value = 0;
  bool censored = false;
  double wall_time_s = 0;
};

// Times and "finished" flags of a group, as the survival functions take them.
struct CensoredTimes {
  std::vector<double> time_s;
  std::vector<bool> finished;
};

CensoredTimes censored_times(const std::vector<Trial>& trials) {
  CensoredTimes c;
  for (const auto& t : trials) {
    c.time_s.push_back(t.value);
    c.finished.push_back(!t.censored);
  }
  return c;
}

// JSON has no infinity or NaN: both (not reached, undefined) are null.
Json number_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

// The survival fields of one group of search times censored at tau.
void add_survival(Json& g, const std::vector<Trial>& trials, double tau) {
  g["rmst_tau_s"] = tau;
  if (trials.empty()) {
    for (const char* key : {"km_median_s", "rmst_s", "rmst_se_s"}) g[key] = nullptr;
    g["km_median_ci_s"] = Json::array({nullptr, nullptr});
    g["rmst_ci_s"] = Json::array({nullptr, nullptr});
    g["km_curve"] = Json::array();
    g["km_censored"] = Json::array();
    return;
  }
  const CensoredTimes c = censored_times(trials);
  const stats::KaplanMeier km = stats::kaplan_meier(c.time_s, c.finished);
  const stats::KmQuantile median = stats::km_quantile(km, 0.5);
  g["km_median_s"] = number_or_null(median.value);
  g["km_median_ci_s"] = Json::array({number_or_null(median.ci_low), number_or_null(median.ci_high)});
  const stats::Rmst rmst = stats::restricted_mean(km, tau);
  g["rmst_s"] = rmst.mean;
  g["rmst_se_s"] = rmst.se;
  g["rmst_ci_s"] = Json::array({rmst.ci_low, rmst.ci_high});
  // The step function 1 - S: [time (s), fraction finished], from [0, 0], one point per finish
  // time; and the censorings: [time (s), fraction finished there, count].
  Json curve = Json::array({Json::array({0.0, 0.0})});
  Json censored = Json::array();
  for (const auto& step : km.steps) {
    if (step.events > 0) curve.push_back(Json::array({step.time, 1.0 - step.survival}));
    if (step.censored > 0)
      censored.push_back(Json::array({step.time, 1.0 - step.survival, step.censored}));
  }
  g["km_curve"] = curve;
  g["km_censored"] = censored;
}

void add_log_rank(Json& t, const std::vector<Trial>& a, const std::vector<Trial>& b) {
  const CensoredTimes ca = censored_times(a);
  const CensoredTimes cb = censored_times(b);
  const stats::LogRank lr = stats::log_rank(ca.time_s, ca.finished, cb.time_s, cb.finished);
  t["logrank_chi2"] = lr.chi_square;
  t["logrank_p"] = lr.p;
}

Json read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  try {
    return Json::parse(in);
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": not valid JSON: " + e.what());
  }
}

Json summary_json(const stats::Summary& s) {
  Json j;
  j["n"] = s.n;
  j["mean"] = s.mean;
  j["median"] = s.median;
  j["sd"] = s.sd;
  j["ci95_low"] = s.ci_low;
  j["ci95_high"] = s.ci_high;
  j["min"] = s.min;
  j["max"] = s.max;
  return j;
}

Json test_json(const stats::RankTest& t) {
  Json j;
  j["test"] = t.test;
  j["n"] = t.n;
  if (t.test == "wilcoxon-signed-rank") j["zeros_dropped"] = t.zeros;
  j["statistic"] = t.statistic;
  j["z"] = t.z;
  j["exact"] = t.exact;
  j["ties"] = t.ties;
  j["p"] = t.p;
  return j;
}

// Compares two groups: paired by seed when both hold the same seeds and `paired_design`.
Json compare(const std::vector<Trial>& a, const std::vector<Trial>& b, bool paired_design) {
  std::map<uint64_t, double> va;
  std::map<uint64_t, double> vb;
  for (const auto& t : a) va[t.seed] = t.value;
  for (const auto& t : b) vb[t.seed] = t.value;
  bool same_seeds = va.size() == vb.size();
  for (const auto& [seed, v] : va)
    if (!vb.count(seed)) same_seeds = false;
  Json j;
  if (paired_design && same_seeds) {
    std::vector<double> xa;
    std::vector<double> xb;
    std::vector<double> diff;
    int a_lower = 0;
    for (const auto& [seed, v] : va) {
      xa.push_back(v);
      xb.push_back(vb[seed]);
      diff.push_back(v - vb[seed]);
      if (v < vb[seed]) ++a_lower;
    }
    j = test_json(stats::wilcoxon_signed_rank(xa, xb));
    j["pairs"] = static_cast<int>(xa.size());
    j["a_lower_in"] = a_lower;
    j["median_difference"] = stats::summarize(diff).median;
  } else {
    std::vector<double> xa;
    std::vector<double> xb;
    for (const auto& [seed, v] : va) xa.push_back(v);
    for (const auto& [seed, v] : vb) xb.push_back(v);
    j = test_json(stats::mann_whitney_u(xa, xb));
    j["median_difference"] = stats::summarize(xa).median - stats::summarize(xb).median;
  }
  return j;
}

double x_value(const Json& factors, const std::string& x, double alpha_resolved) {
  if (x == "alpha") return factors["alpha"].is_string() ? alpha_resolved : factors["alpha"].get<double>();
  return factors[x].get<double>();
}

// The alpha a condition's scenario resolves to (auto: eqs. 3-5 for its targets and arena).
double resolved_alpha(const fs::path& dir, const std::string& condition_id, const Json& manifest,
                      const Json& factors) {
  fs::path scenario = dir / "scenarios" / (condition_id + ".yaml");
  if (!fs::exists(scenario)) scenario = manifest.value("scenario_file", "");
  if (!fs::exists(scenario)) return std::nan("");
  cli::RunOverrides o;
  o.robots = factors.value("robots", 1);
  o.targets = factors.value("targets", 1);
  const config::RunConfig run = cli::resolve_run_config(scenario.string(), o);
  return config::controller_for(run).steps.alpha;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string p_text(double p) {
  if (p < 1e-4) return fmt("%.1e", p);
  return fmt("%.4f", p);
}

// A time in seconds, or "n.r." (not reached) where the summary holds null.
std::string time_text(const Json& v) { return v.is_null() ? "n.r." : fmt("%.1f", v.get<double>()); }

// "estimate [low, high]"; an interval of two nulls is undefined and shown as "[-]".
std::string with_ci(const Json& estimate, const Json& ci) {
  if (ci[0].is_null() && ci[1].is_null()) return time_text(estimate) + " [-]";
  return time_text(estimate) + " [" + time_text(ci[0]) + ", " + time_text(ci[1]) + "]";
}

}  // namespace

std::string summarize_dir(const fs::path& dir) {
  const Json manifest = read_json(dir / "experiment.json");
  const bool swarm = manifest.value("kind", "swarm") == "swarm";
  const std::string x = manifest.value("x", "robots");
  std::vector<std::string> strategies;
  if (swarm) {
    strategies = manifest["strategies"].get<std::vector<std::string>>();
  } else {
    strategies = {""};
  }

  // condition id -> strategy -> trials
  std::map<std::string, std::map<std::string, std::vector<Trial>>> groups;
  int unknown = 0;
  if (fs::exists(dir / "trials"))
    for (const auto& e : fs::directory_iterator(dir / "trials")) {
      if (e.path().extension() != ".json") continue;
      const Json t = read_json(e.path());
      const Json& run = t["run"];
      Trial tr;
      tr.seed = t.value("seed", uint64_t{0});
      tr.censored = t.value("censored", false);
      tr.value = swarm ? run.value("search_time_s", 0.0) : run.value("eta_lambda", 0.0);
      tr.wall_time_s = run.value("wall_time_s", 0.0);
      groups[t.value("condition", "")][t.value("strategy", "")].push_back(tr);
    }
  std::set<std::string> known;
  for (const auto& c : manifest["conditions"]) known.insert(c["id"].get<std::string>());
  for (const auto& [id, g] : groups)
    if (!known.count(id)) ++unknown;

  Json out;
  out["experiment"] = manifest["name"];
  out["description"] = manifest.value("description", "");
  out["kind"] = manifest["kind"];
  out["x"] = x;
  out["value"] = swarm ? "search_time_s" : "eta_lambda";
  out["value_label"] = swarm ? "time until all targets are found (s)"
                             : "search efficiency eta x lambda (targets per lambda travelled)";
  out["strategies"] = strategies;
  out["trials_per_group"] = manifest["trials"];
  if (swarm) out["max_time_s"] = manifest["max_time_s"];
  if (!swarm) out["theory_params"] = manifest["theory"];
  out["censoring"] = kCensoringNote;
  if (swarm) out["survival_note"] = kSurvivalNote;
  out["tests_note"] = kTestNote;
  if (unknown) out["unknown_conditions_ignored"] = unknown;

  double wall_total = 0;
  int trials_total = 0;
  int censored_total = 0;
  Json conditions = Json::array();
  std::vector<double> xs;
  for (const auto& c : manifest["conditions"]) {
    const std::string id = c["id"];
    const Json& factors = c["factors"];
    Json jc;
    jc["id"] = id;
    jc["factors"] = factors;
    double alpha_res = std::nan("");
    if (swarm && factors.contains("alpha")) {
      alpha_res = resolved_alpha(dir, id, manifest, factors);
      jc["alpha_resolved"] = alpha_res;
    }
    jc["x_value"] = x_value(factors, x, alpha_res);
    if (!swarm) {
      const double ratio = factors["lambda_over_rv"];
      jc["mean_field_eta_lambda"] =
          mean_field_eta(factors["mu"], ratio, 1.0) * ratio;  // eta x lambda with r_v = 1
    }
    Json jg;
    for (const auto& s : strategies) {
      const auto& trials = groups[id][s];
      std::vector<double> v;
      int censored = 0;
      for (const auto& t : trials) {
        v.push_back(t.value);
        censored += t.censored;
        wall_total += t.wall_time_s;
      }
      trials_total += static_cast<int>(trials.size());
      censored_total += censored;
      Json g = summary_json(stats::summarize(v));
      g["censored"] = censored;
      g["expected"] = manifest["trials"];
      if (swarm) add_survival(g, trials, manifest["max_time_s"].get<double>());
      jg[s.empty() ? "theory" : s] = g;
    }
    jc["groups"] = jg;
    Json tests = Json::array();
    for (std::size_t i = 0; i < strategies.size(); ++i)
      for (std::size_t k = i + 1; k < strategies.size(); ++k) {
        Json t = compare(groups[id][strategies[i]], groups[id][strategies[k]], true);
        t["a"] = strategies[i];
        t["b"] = strategies[k];
        if (swarm) add_log_rank(t, groups[id][strategies[i]], groups[id][strategies[k]]);
        tests.push_back(t);
      }
    jc["tests"] = tests;
    conditions.push_back(jc);
  }

  // Along x, for each strategy: neighbouring conditions. Paired only when the placements are
  // the same (alpha or mu changes, robots and targets or lambda/r_v do not).
  Json trends = Json::array();
  const auto& mc = manifest["conditions"];
  for (std::size_t i = 0; i + 1 < mc.size(); ++i) {
    const Json& f0 = mc[i]["factors"];
    const Json& f1 = mc[i + 1]["factors"];
    bool same_group = true;  // every factor but x equal
    for (const auto& [key, value] : f0.items())
      if (key != x && f1.contains(key) && f1[key] != value) same_group = false;
    if (!same_group) continue;
    const bool paired = x == "alpha" || x == "mu";
    for (const auto& s : strategies) {
      Json t = compare(groups[mc[i]["id"]][s], groups[mc[i + 1]["id"]][s], paired);
      t["strategy"] = s.empty() ? "theory" : s;
      t["a"] = mc[i]["id"];
      t["b"] = mc[i + 1]["id"];
      trends.push_back(t);
    }
  }
  out["conditions"] = conditions;
  out["trends"] = trends;

  if (!swarm) {
    // Per lambda/r_v: the simulated optimum against eqs. 4-5.
    Json theory = Json::array();
    std::map<double, std::vector<std::size_t>> by_ratio;
    for (std::size_t i = 0; i < conditions.size(); ++i)
      by_ratio[conditions[i]["factors"]["lambda_over_rv"].get<double>()].push_back(i);
    for (const auto& [ratio, idx] : by_ratio) {
      std::size_t best = idx.front();
      double best_eta = -1;
      for (std::size_t i : idx) {
        const double e = conditions[i]["groups"]["theory"]["mean"];
        if (conditions[i]["groups"]["theory"]["n"].get<int>() > 0 && e > best_eta) {
          best_eta = e;
          best = i;
        }
      }
      const double mu_opt = predicted_optimal_mu(ratio);
      Json jt;
      jt["lambda_over_rv"] = ratio;
      jt["predicted_mu_opt"] = mu_opt;
      jt["best_mu_on_grid"] = conditions[best]["factors"]["mu"];
      jt["best_eta_lambda"] = best_eta;
      // Vertex of the parabola through log(eta) at the best grid point and its neighbours.
      const auto pos = std::find(idx.begin(), idx.end(), best) - idx.begin();
      if (pos > 0 && pos + 1 < static_cast<long>(idx.size())) {
        const double x0 = conditions[idx[pos - 1]]["factors"]["mu"];
        const double x1 = conditions[best]["factors"]["mu"];
        const double x2 = conditions[idx[pos + 1]]["factors"]["mu"];
        const double y0 = std::log(conditions[idx[pos - 1]]["groups"]["theory"]["mean"].get<double>());
        const double y1 = std::log(best_eta);
        const double y2 = std::log(conditions[idx[pos + 1]]["groups"]["theory"]["mean"].get<double>());
        const double den = (x0 - x1) * (x0 - x2) * (x1 - x2);
        const double a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / den;
        const double b = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / den;
        if (a < 0) jt["fitted_mu_opt"] = -b / (2 * a);
      }
      // The grid point nearest the prediction, tested against the best one (paired: same seeds
      // share the target field).
      std::size_t near = idx.front();
      for (std::size_t i : idx)
        if (std::fabs(conditions[i]["factors"]["mu"].get<double>() - mu_opt) <
            std::fabs(conditions[near]["factors"]["mu"].get<double>() - mu_opt))
          near = i;
      jt["grid_mu_nearest_prediction"] = conditions[near]["factors"]["mu"];
      if (near != best) {
        Json t = compare(groups[conditions[best]["id"]][""], groups[conditions[near]["id"]][""], true);
        t["a"] = conditions[best]["id"];
        t["b"] = conditions[near]["id"];
        jt["best_vs_predicted"] = t;
      }
      theory.push_back(jt);
    }
    out["theory"] = theory;
  }
  Json totals;
  totals["trials"] = trials_total;
  totals["censored"] = censored_total;
  out["totals"] = totals;
  out["wall_time_s_sum"] = wall_total;  // summed over trials (not elapsed); not in report.md
  return out.dump(2) + "\n";
}

std::string markdown_report(const std::string& summary_text) {
  const Json s = Json::parse(summary_text);
  const bool swarm = s["kind"] == "swarm";
  std::ostringstream md;
  md << "# Experiment " << s["experiment"].get<std::string>() << "\n\n";
  if (!s["description"].get<std::string>().empty()) md << s["description"].get<std::string>() << "\n\n";
  md << "Value: " << s["value_label"].get<std::string>() << ". " << s["trials_per_group"]
     << " trials per group";
  if (swarm) md << ", time limit " << s["max_time_s"] << " s";
  md << ". Trials: " << s["totals"]["trials"] << ", censored: " << s["totals"]["censored"] << ".\n\n";
  if (swarm) md << "**Censoring.** " << s["censoring"].get<std::string>() << "\n\n";
  if (swarm) md << "**Survival.** " << s["survival_note"].get<std::string>() << "\n\n";
  md << "**Tests.** " << s["tests_note"].get<std::string>() << "\n\n";

  const std::string unit = swarm ? " (s)" : "";
  md << "## Per condition\n\n";
  md << "| condition | " << (swarm ? "strategy | " : "") << "n | mean" << unit << " | median" << unit
     << " | sd | 95% CI of the mean (t) | censored" << (swarm ? " (counted at the limit)" : "")
     << (swarm ? " | KM median [95% CI] (s) | RMST to the limit [95% CI] (s)" : "") << " |\n";
  md << "|---|" << (swarm ? "---|" : "") << "---|---|---|---|---|---|" << (swarm ? "---|---|" : "")
     << "\n";
  const char* f = swarm ? "%.1f" : "%.4f";
  for (const auto& c : s["conditions"]) {
    for (const auto& [strategy, g] : c["groups"].items()) {
      md << "| " << c["id"].get<std::string>();
      if (c.contains("alpha_resolved") && c["factors"]["alpha"].is_string())
        md << " (alpha " << fmt("%.3f", c["alpha_resolved"]) << ")";
      md << " | ";
      if (swarm) md << strategy << " | ";
      md << g["n"].get<int>();
      if (g["n"] != g["expected"]) md << " of " << g["expected"];
      md << " | " << fmt(f, g["mean"]) << " | " << fmt(f, g["median"]) << " | " << fmt(f, g["sd"])
         << " | [" << fmt(f, g["ci95_low"]) << ", " << fmt(f, g["ci95_high"]) << "] | "
         << g["censored"].get<int>() << " |";
      if (swarm)
        md << " " << with_ci(g["km_median_s"], g["km_median_ci_s"]) << " | "
           << (g["rmst_s"].is_null() ? std::string("-")
                                     : fmt("%.1f", g["rmst_s"]) + " [" + fmt("%.1f", g["rmst_ci_s"][0]) +
                                           ", " + fmt("%.1f", g["rmst_ci_s"][1]) + "]")
           << " |";
      md << "\n";
    }
  }
  if (swarm) {
    md << "\n## Strategies compared within each condition\n\n";
    md << "| condition | A | B | test | n | statistic | A lower in | median A - B (s) | p | log-rank p |\n";
    md << "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& c : s["conditions"])
      for (const auto& t : c["tests"]) {
        md << "| " << c["id"].get<std::string>() << " | " << t["a"].get<std::string>() << " | "
           << t["b"].get<std::string>() << " | "
           << (t["test"] == "wilcoxon-signed-rank" ? "Wilcoxon" : "Mann-Whitney") << " | "
           << t["n"].get<int>() << " | " << fmt("%.1f", t["statistic"]) << " | ";
        if (t.contains("a_lower_in")) {
          md << t["a_lower_in"].get<int>() << "/" << t["pairs"].get<int>();
        } else {
          md << "-";
        }
        md << " | " << fmt("%.1f", t["median_difference"]) << " | " << p_text(t["p"]) << " | "
           << p_text(t["logrank_p"]) << " |\n";
      }
  }
  md << "\n## Neighbouring conditions along " << s["x"].get<std::string>() << "\n\n";
  md << "| " << (swarm ? "strategy | " : "") << "A | B | test | n | median A - B | p |\n";
  md << "|---|---|---|" << (swarm ? "---|" : "") << "---|---|---|\n";
  for (const auto& t : s["trends"]) {
    md << "| ";
    if (swarm) md << t["strategy"].get<std::string>() << " | ";
    md << t["a"].get<std::string>() << " | " << t["b"].get<std::string>() << " | "
       << (t["test"] == "wilcoxon-signed-rank" ? "Wilcoxon" : "Mann-Whitney") << " | "
       << t["n"].get<int>() << " | " << fmt(f, t["median_difference"]) << " | " << p_text(t["p"])
       << " |\n";
  }
  if (!swarm) {
    md << "\n## Optimal exponent\n\n";
    md << "| lambda/r_v | predicted mu_opt (eqs. 4-5) | best mu on the grid | parabola fit | eta x lambda at best | best vs grid point nearest the prediction: p |\n";
    md << "|---|---|---|---|---|---|\n";
    for (const auto& t : s["theory"]) {
      md << "| " << fmt("%g", t["lambda_over_rv"]) << " | " << fmt("%.3f", t["predicted_mu_opt"])
         << " | " << fmt("%.2f", t["best_mu_on_grid"]) << " | "
         << (t.contains("fitted_mu_opt") ? fmt("%.3f", t["fitted_mu_opt"]) : std::string("-"))
         << " | " << fmt("%.4f", t["best_eta_lambda"]) << " | ";
      if (t.contains("best_vs_predicted")) {
        md << "mu " << fmt("%.2f", t["best_mu_on_grid"]) << " vs " << fmt("%.2f", t["grid_mu_nearest_prediction"])
           << ": " << p_text(t["best_vs_predicted"]["p"]);
      } else {
        md << "the same point";
      }
      md << " |\n";
    }
  }
  return md.str();
}

CLI::App* add_report(CLI::App& app, ReportOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "report",
      "Statistics of an experiment's results folder: DIR/summary.json, DIR/report.md (a table "
      "per condition and strategy with n, mean, median, sd, 95% CI and censored count, Kaplan-Meier "
      "median and restricted mean with their CIs; paired Wilcoxon or Mann-Whitney and log-rank "
      "tests) and figures (PNG and SVG) in DIR/figures/.");
  sub->add_option("dir", o.dir, "results folder of `levyswarm experiment`")->required()->check(CLI::ExistingDirectory);
  sub->add_flag("--no-figures", [&o](std::int64_t) { o.figures = false; }, "skip the figures (no python)");
  sub->add_flag("-q,--quiet", o.quiet, "print nothing but errors");
  return sub;
}

int run_report_command(const ReportOptions& o) {
  const fs::path dir = o.dir;
  const std::string summary = summarize_dir(dir);
  cli::write_file_atomically(dir / "summary.json", summary);
  const std::string md = markdown_report(summary);
  cli::write_file_atomically(dir / "report.md", md);
  if (!o.quiet) std::printf("%s", md.c_str());
  if (!o.figures) return 0;
  const std::string script = std::string(LEVYSWARM_SCRIPTS_DIR) + "/plot_experiment.py";
  const std::string cmd = "/usr/bin/python3 '" + script + "' '" + (dir / "summary.json").string() +
                          "' '" + (dir / "figures").string() + "'";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::fprintf(stderr, "levyswarm: report: the figures failed (%s exited with %d); the tables are written\n",
                 script.c_str(), rc);
    return 1;
  }
  if (!o.quiet) std::fprintf(stderr, "figures in %s\n", (dir / "figures").string().c_str());
  return 0;
}

}  // namespace levyswarm::experiment
