#include "levyswarm/experiment/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "levyswarm/sim/atomic_file.h"
#include "levyswarm/sim/json_text.h"
#include "levyswarm/experiment/experiment_theory.h"
#include "levyswarm/agents/auto_exponent.h"
#include "levyswarm/process/process_flags.h"
#include "levyswarm/experiment/comparison.h"
#include "levyswarm/experiment/stats.h"

#ifndef LEVYSWARM_SCRIPTS_DIR
#define LEVYSWARM_SCRIPTS_DIR "experiment/scripts"
#endif

namespace levyswarm::experiment {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

std::string factor_text(const Json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v.get<double>());
    return buf;
  }
  if (v.is_object()) {
    std::string out;
    for (const auto& [k, x] : v.items()) out += (out.empty() ? "" : ", ") + k + " " + factor_text(x);
    return out;
  }
  return sim::json_text(v);
}

namespace {

constexpr const char* kCensoringNote =
    "A censored trial (the time limit reached before every target was found) enters the mean, "
    "median, sd and t CI at its time limit, so where censored > 0 these are lower bounds. The "
    "survival statistics and every test treat censoring properly (see the tests note).";

constexpr const char* kSurvivalNote =
    "Survival statistics (event: the search finished; S(t): fraction of trials still searching "
    "at t). Kaplan-Meier estimate; KM median = the first finish time where S < 0.5, 95% CI of "
    "Brookmeyer-Crowley on the cloglog scale (as statsmodels' quantile_ci), null = not reached "
    "(too few trials finished; [null, null]: no interval). RMST = restricted mean search time, "
    "the area under S from 0 to the time limit tau (= the mean of min(T, tau)), with Klein & "
    "Moeschberger's Greenwood-type SE and a normal 95% CI cut at 0 and tau; where no trial "
    "finished, the CI runs from tau x 0.025^(1/n) (the exact binomial bound on S(tau)) to tau. "
    "Log-rank (secondary, uncorrected): two-sided chi-square test with 1 dof of equal "
    "finishing rates; it treats the two strategies' trials as independent samples.";

constexpr const char* kCiCutNote =
    "* The t interval of the mean reached below 0, which a time or an efficiency cannot: its "
    "low end is cut at 0 (the symmetric t interval is a poor fit to these skewed values; the "
    "KM median's interval, on the cloglog scale, and the RMST's are the ones to read).";

constexpr const char* kTestNote =
    "Primary effect: the RMST difference A - B (negative: A is faster). Paired (the same seeds, "
    "hence the same obstacles, targets and starts): a paired bootstrap 95% percentile CI "
    "(pairs resampled, seeded by the experiment file's analysis: seed) and a two-sided "
    "permutation p that swaps the two trials of a pair (the sign flips of the m non-zero pair "
    "differences of min(T, tau): all 2^m where m <= 22, 'exact' in the tables, else as many "
    "seeded random flips as the bootstrap's resamples), censoring-aware because a censored trial's min(T, "
    "tau) is tau; equivalence by TOST (paired t on the same differences) against the declared "
    "margin, a fraction of B's RMST. Unpaired (different layouts, or missing trials): an "
    "unpaired bootstrap CI and Mann-Whitney's p. Each table is a family: Holm over its p, and "
    "over its TOST p. Verdicts: 'X faster (Holm p = ...)' where Holm p < alpha, else "
    "'equivalent within +/- m s' where the Holm-corrected TOST p < alpha, else 'inconclusive'.";

constexpr const char* kRateCensoringNote =
    "None: the targets regrow (sensors.targets.regrow_s), so every trial runs to its time limit "
    "by design and its finds per hour (accepted claims x 3600 / simulated seconds) are observed.";

constexpr const char* kRateTestNote =
    "Primary effect: the difference of mean finds per hour A - B (positive: A finds more). "
    "Paired (the same seeds): a paired bootstrap 95% percentile CI of the mean pair difference "
    "(pairs resampled, seeded by the experiment file's analysis: seed) and a two-sided sign-flip "
    "permutation p (all 2^m flips of the m non-zero pair differences where m <= 22, 'exact' in "
    "the tables); equivalence by TOST (paired t) against the declared margin, a fraction of B's "
    "mean. Unpaired: an unpaired bootstrap CI and Mann-Whitney's p. Each table is a family: Holm "
    "over its p, and over its TOST p. Verdicts: 'X finds more (Holm p = ...)' where Holm p < "
    "alpha, else 'equivalent within +/- m finds/h', else 'inconclusive'.";

constexpr const char* kTheoryTestNote =
    "Two-sided rank tests of eta x lambda (no censoring: a trial stops after a number of finds). "
    "Paired (the same seeds share the target field): Wilcoxon signed-rank, zero differences "
    "dropped, average ranks, exact permutation p (n <= 50). Holm over the neighbouring pairs.";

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
  j["ci95_low_cut"] = s.ci_low_cut;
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

// The x axis: a number per condition, or (a value that is not a number: text, true/false, a
// map) categories, placed at their index in first-seen order.
struct XAxis {
  bool categorical = false;
  std::vector<Json> levels;  // categorical: the distinct values, first seen first
};

XAxis x_axis(const Json& conditions, const std::string& x) {
  XAxis a;
  if (x == "robots" || x == "targets" || x == "alpha" || x == "mu") return a;
  for (const auto& c : conditions)
    if (!c["factors"][x].is_number()) a.categorical = true;
  if (!a.categorical) return a;
  for (const auto& c : conditions)
    if (std::find(a.levels.begin(), a.levels.end(), c["factors"][x]) == a.levels.end())
      a.levels.push_back(c["factors"][x]);
  return a;
}

double x_value(const Json& factors, const std::string& x, const XAxis& axis, double alpha_resolved) {
  if (axis.categorical)
    return static_cast<double>(std::find(axis.levels.begin(), axis.levels.end(), factors[x]) -
                               axis.levels.begin());
  if (x == "alpha") return factors["alpha"].is_string() ? alpha_resolved : factors["alpha"].get<double>();
  return factors[x].get<double>();
}

// The factors whose value differs between conditions, in the manifest's order.
std::vector<std::string> varying_factors(const Json& conditions) {
  std::vector<std::string> out;
  if (conditions.empty()) return out;
  for (const auto& [key, value] : conditions[0]["factors"].items())
    for (const auto& c : conditions)
      if (c["factors"].contains(key) && c["factors"][key] != value) {
        out.push_back(key);
        break;
      }
  return out;
}

// A condition's scenario as its trials ran it (the derived copy in DIR/scenarios, else the
// base); none where neither file is there any more.
std::optional<config::RunConfig> condition_config(const fs::path& dir, const std::string& condition_id,
                                                  const Json& manifest, const Json& factors) {
  fs::path scenario = dir / "scenarios" / (condition_id + ".yaml");
  if (!fs::exists(scenario)) scenario = manifest.value("scenario_file", "");
  if (!fs::exists(scenario)) return std::nullopt;
  config::RunOverrides o;
  o.robots = factors.value("robots", 1);
  o.targets = factors.value("targets", 1);
  return config::resolve_run_config(scenario.string(), o);
}

// The alpha a condition's scenario resolves to (auto: eqs. 3-5 for its targets and arena).
double resolved_alpha(const fs::path& dir, const std::string& condition_id, const Json& manifest,
                      const Json& factors) {
  const auto run = condition_config(dir, condition_id, manifest, factors);
  return run ? config::controller_for(*run).steps.alpha : std::nan("");
}

// Whether two conditions that differ only in x share each seed's layout, and why.
struct Pairing {
  bool paired = false;
  std::string why;
};

Pairing x_pairing(const std::string& x, bool robots_clear_of_targets) {
  if (x == "mu") return {true, "paired by seed: a seed fixes the target field at every mu"};
  if (x == "alpha")
    return {true, "paired by seed: alpha changes the controller only, so a seed gives the same "
                  "obstacles, targets and starts"};
  if (x == "robots" || x == "targets")
    return {false, "unpaired: the number of " + x + " changes the layout a seed produces"};
  if (changes_seed_layout(x, robots_clear_of_targets))
    return {false, "unpaired: " + x + " changes the layout a seed produces (the arena, obstacles, "
                   "targets or starts: keys under robots, targets, target_patches, arena, obstacles, placements, "
                   "robot.radius_m, the underwater depths, and sensors.targets.sensing_range_m "
                   "where robots start clear of targets)"};
  return {true, "paired by seed: " + x + " leaves the layout a seed produces (obstacles, targets, "
                "starts) unchanged"};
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

bool changes_seed_layout(const std::string& key, bool robots_clear_of_targets) {
  // a == b, or b lies under a.
  const auto covers = [](const std::string& a, const std::string& b) {
    return a == b || (b.size() > a.size() && b.compare(0, a.size(), a) == 0 && b[a.size()] == '.');
  };
  // What world::build_scenario reads (the planar layout; add_depths for the 3D one).
  std::vector<std::string> layout = {"robots", "targets", "target_patches", "arena", "obstacles", "placements",
                                     "robot.radius_m", "underwater.enabled", "underwater.depth_m",
                                     "underwater.rocks", "underwater.targets", "underwater.start_depth"};
  if (robots_clear_of_targets) layout.push_back("sensors.targets.sensing_range_m");
  for (const auto& l : layout)
    if (covers(l, key) || covers(key, l)) return true;
  return false;
}

namespace {

// How the comparisons are tested: the experiment file's analysis: section, as the manifest
// records it (an older manifest without one: no equivalence claims).
struct Analysis {
  // The measure: search times (lower is better, censored at the limit), or where targets
  // regrow finds per hour (higher is better, observed in every trial).
  bool rate = false;
  double alpha = 0.05;
  double margin = 0;  // fraction of B's RMST
  bool declared = false;
  stats::ResampleSpec resample;
};

Analysis analysis_of(const Json& manifest) {
  Analysis a;
  a.rate = manifest.value("measure", "") == "finds_per_hour";
  if (!manifest.contains("analysis")) return a;
  const Json& j = manifest["analysis"];
  a.declared = j.value("declared", false);
  a.alpha = j.value("alpha", 0.05);
  a.margin = j.value("equivalence_margin", 0.0);
  a.resample.resamples = j.value("bootstrap_resamples", 10000);
  a.resample.seed = j.value("seed", uint64_t{1});
  return a;
}

// condition id -> strategy -> trials
using Groups = std::map<std::string, std::map<std::string, std::vector<Trial>>>;

struct LoadedTrials {
  Groups groups;
  Json provenance;  // the code that made the trials
  int unknown_conditions = 0;
};

// Every trial file of DIR, grouped, and the fingerprints and commits that made them.
LoadedTrials load_trials(const fs::path& dir, const Json& manifest, bool swarm) {
  LoadedTrials out;
  const bool rate = analysis_of(manifest).rate;
  std::map<std::tuple<std::string, std::string, bool, std::string>, int> makers;
  int without = 0;
  if (fs::exists(dir / "trials"))
    for (const auto& e : fs::directory_iterator(dir / "trials")) {
      if (e.path().extension() != ".json") continue;
      const Json t = read_json(e.path());
      const Json& run = t["run"];
      Trial tr;
      tr.seed = t.value("seed", uint64_t{0});
      tr.censored = t.value("censored", false);
      tr.value = swarm ? run.value("search_time_s", 0.0) : run.value("eta_lambda", 0.0);
      if (rate) {
        if (!run.contains("revisit"))
          throw std::runtime_error(e.path().string() + ": a trial without finds per hour in an experiment "
                                   "whose targets regrow");
        tr.value = run["revisit"].value("finds_per_hour", 0.0);
        tr.censored = false;
      }
      tr.wall_time_s = run.value("wall_time_s", 0.0);
      out.groups[t.value("condition", "")][t.value("strategy", "")].push_back(tr);
      if (t.contains("code") && t["code"].is_object()) {
        const Json& c = t["code"];
        ++makers[{c.value("fingerprint", "unknown"), c.value("commit", "unknown"), c.value("dirty", false),
                  c.value("build", "")}];
      } else {
        ++without;
      }
    }
  // A fixed order of each group's trials: by seed (directory order is the file system's).
  for (auto& [id, by_strategy] : out.groups)
    for (auto& [s, trials] : by_strategy)
      std::sort(trials.begin(), trials.end(), [](const Trial& a, const Trial& b) { return a.seed < b.seed; });
  std::set<std::string> known;
  for (const auto& c : manifest["conditions"]) known.insert(c["id"].get<std::string>());
  for (const auto& [id, g] : out.groups)
    if (!known.count(id)) ++out.unknown_conditions;
  Json code = Json::array();
  for (const auto& [key, n] : makers)
    code.push_back({{"fingerprint", std::get<0>(key)}, {"commit", std::get<1>(key)},
                    {"dirty", std::get<2>(key)}, {"build", std::get<3>(key)}, {"trials", n}});
  out.provenance["code"] = code;
  out.provenance["trials_without_fingerprint"] = without;
  return out;
}

std::vector<double> values_of(const std::vector<Trial>& trials) {
  std::vector<double> v;
  for (const auto& t : trials) v.push_back(t.value);
  return v;
}

stats::Arm arm_of(const std::vector<Trial>& trials) {
  stats::Arm a;
  for (const auto& t : trials) {
    a.time.push_back(t.value);
    a.finished.push_back(!t.censored);
  }
  return a;
}

// Whether two groups hold the same seeds (then, in a paired design, trial i of each pairs).
bool same_seeds(const std::vector<Trial>& a, const std::vector<Trial>& b) {
  if (a.size() != b.size() || a.empty()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].seed != b[i].seed) return false;
  return true;
}

// A comparison with a group that holds no trial: nothing to test.
Json no_comparison() {
  return {{"test", "none"}, {"why", "a group holds no trial"}, {"p", 1.0},
          {"equivalence", {{"tested", false}, {"why_not", "a group holds no trial"}, {"p", 1.0}}}};
}

// A TOST's fields; the margin under margin_key ("margin_s" for seconds, "margin" for finds/h).
Json equivalence_json(const stats::Equivalence& e, const char* margin_key, double margin) {
  Json q = {{margin_key, margin}, {"tested", e.tested}, {"p", e.p}};
  if (e.tested) {
    q["t_lower"] = e.t_lower;
    q["t_upper"] = e.t_upper;
    q["dof"] = e.dof;
  } else {
    q["why_not"] = e.why_not;
  }
  return q;
}

// The RMST comparison of two groups of search times (docs/experiments.md, "Statistics"): paired
// by seed, the paired RMST difference with its bootstrap CI, the sign-flip permutation p and
// TOST against the declared margin; unpaired, the RMST difference with its bootstrap CI and
// Mann-Whitney's p (exact for a common limit: every censored time exceeds every finish).
Json rmst_comparison(const std::vector<Trial>& a, const std::vector<Trial>& b, bool paired_design,
                     double tau, const Analysis& an, const std::string& name) {
  Json j;
  if (a.empty() || b.empty()) return no_comparison();
  const stats::Arm xa = arm_of(a);
  const stats::Arm xb = arm_of(b);
  if (paired_design && same_seeds(a, b)) {
    const stats::PairedRmst r = stats::paired_rmst(xa, xb, tau, an.resample, name);
    j["test"] = "paired-rmst-permutation";
    j["pairs"] = r.pairs;
    j["a_lower_in"] = r.a_faster;
    j["b_lower_in"] = r.b_faster;
    j["rmst_a_s"] = r.rmst_a;
    j["rmst_b_s"] = r.rmst_b;
    j["rmst_difference_s"] = r.difference;
    j["rmst_difference_ci_s"] = Json::array({r.ci_low, r.ci_high});
    j["ci_widened"] = r.ci_widened;
    j["exact"] = r.exact;
    j["p"] = r.p;
    std::vector<double> d = r.pair_differences;
    j["median_difference"] = stats::summarize(d).median;
    const double margin = an.margin * r.rmst_b;
    stats::Equivalence e;
    const bool a_finishes = std::count(xa.finished.begin(), xa.finished.end(), true) > 0;
    const bool b_finishes = std::count(xb.finished.begin(), xb.finished.end(), true) > 0;
    if (!r.censoring_at_horizon) {
      e.why_not = "a trial was censored before the horizon: its min(T, tau) is unknown";
    } else if (!a_finishes || !b_finishes) {
      e.why_not = "no trial of a group finished: its times are the limit, not search times";
    } else {
      e = stats::tost_paired(d, margin);
    }
    j["equivalence"] = equivalence_json(e, "margin_s", margin);
  } else {
    const stats::UnpairedRmst r = stats::unpaired_rmst(xa, xb, tau, an.resample, name);
    const std::vector<double> va = values_of(a);
    const std::vector<double> vb = values_of(b);
    j = test_json(stats::mann_whitney_u(va, vb));
    j["rmst_a_s"] = r.rmst_a;
    j["rmst_b_s"] = r.rmst_b;
    j["rmst_difference_s"] = r.difference;
    j["rmst_difference_ci_s"] = Json::array({r.ci_low, r.ci_high});
    j["ci_widened"] = r.ci_widened;
    j["median_difference"] = stats::summarize(va).median - stats::summarize(vb).median;
    j["equivalence"] = {{"tested", false}, {"why_not", "unpaired: equivalence is tested on pairs"}, {"p", 1.0}};
  }
  return j;
}

// The comparison of two groups of finds per hour, as rmst_comparison's (higher is better; the
// same keys, the difference in finds/h).
Json rate_comparison(const std::vector<Trial>& a, const std::vector<Trial>& b, bool paired_design,
                     const Analysis& an, const std::string& name) {
  Json j;
  if (a.empty() || b.empty()) return no_comparison();
  const std::vector<double> va = values_of(a);
  const std::vector<double> vb = values_of(b);
  if (paired_design && same_seeds(a, b)) {
    const stats::PairedRmst r = stats::paired_mean(va, vb, an.resample, name);
    j["test"] = "paired-mean-permutation";
    j["pairs"] = r.pairs;
    j["a_higher_in"] = r.b_faster;  // pairs where a's value is the larger
    j["b_higher_in"] = r.a_faster;
    j["mean_a"] = r.rmst_a;
    j["mean_b"] = r.rmst_b;
    j["difference"] = r.difference;
    j["difference_ci"] = Json::array({r.ci_low, r.ci_high});
    j["ci_widened"] = r.ci_widened;
    j["exact"] = r.exact;
    j["p"] = r.p;
    const double margin = an.margin * r.rmst_b;
    const stats::Equivalence e = stats::tost_paired(r.pair_differences, margin);
    j["equivalence"] = equivalence_json(e, "margin", margin);
  } else {
    const stats::UnpairedRmst r = stats::unpaired_mean(va, vb, an.resample, name);
    j = test_json(stats::mann_whitney_u(va, vb));
    j["mean_a"] = r.rmst_a;
    j["mean_b"] = r.rmst_b;
    j["difference"] = r.difference;
    j["difference_ci"] = Json::array({r.ci_low, r.ci_high});
    j["ci_widened"] = r.ci_widened;
    j["equivalence"] = {{"tested", false}, {"why_not", "unpaired: equivalence is tested on pairs"}, {"p", 1.0}};
  }
  return j;
}

// Either comparison, by the experiment's measure.
Json measure_comparison(const std::vector<Trial>& a, const std::vector<Trial>& b, bool paired_design, double tau,
                        const Analysis& an, const std::string& name) {
  return an.rate ? rate_comparison(a, b, paired_design, an, name) : rmst_comparison(a, b, paired_design, tau, an, name);
}

// A family of comparisons: Holm over their p, and over their equivalence p (untested ones count
// as p = 1: the family is every comparison of its table), then each one's verdict. names: the
// words for A and B of each comparison.
void decide_family(const std::vector<Json*>& family, const std::vector<std::pair<std::string, std::string>>& names,
                   const Analysis& an) {
  std::vector<double> p;
  std::vector<double> pe;
  for (const Json* t : family) {
    p.push_back((*t)["p"].get<double>());
    pe.push_back((*t)["equivalence"].value("p", 1.0));
  }
  const std::vector<double> holm = stats::holm_adjust(p);
  const std::vector<double> holm_e = stats::holm_adjust(pe);
  for (std::size_t i = 0; i < family.size(); ++i) {
    Json& t = *family[i];
    t["p_holm"] = holm[i];
    t["equivalence"]["p_holm"] = holm_e[i];
    if (an.rate) {
      const std::string& more = t.value("difference", 0.0) > 0 ? names[i].first : names[i].second;
      t["verdict"] = stats::verdict(more, holm[i], t["equivalence"].value("tested", false), holm_e[i],
                                    t["equivalence"].value("margin", 0.0), an.alpha, "finds more", "finds/h");
      continue;
    }
    const double diff = t.value("rmst_difference_s", 0.0);
    const std::string& faster = diff < 0 ? names[i].first : names[i].second;
    t["verdict"] = stats::verdict(faster, holm[i], t["equivalence"].value("tested", false), holm_e[i],
                                  t["equivalence"].value("margin_s", 0.0), an.alpha);
  }
}

Json family_json(const std::string& name, std::size_t members, const std::string& what, const Analysis& an) {
  return {{"name", name}, {"members", members}, {"what", what}, {"correction", "Holm"},
          {"alpha", an.alpha}, {"equivalence_margin", an.margin}, {"analysis_declared", an.declared}};
}

// The summary's head: what the experiment is and how to read its numbers.
Json summary_head(const Json& manifest, bool swarm, const std::string& x, const std::vector<std::string>& strategies) {
  Json out;
  out["experiment"] = manifest["name"];
  out["description"] = manifest.value("description", "");
  out["kind"] = manifest["kind"];
  out["x"] = x;
  const bool rate = analysis_of(manifest).rate;
  out["value"] = rate ? "finds_per_hour" : swarm ? "search_time_s" : "eta_lambda";
  out["value_label"] = rate    ? "finds per hour of simulated time (targets regrow)"
                       : swarm ? "time until all targets are found (s)"
                               : "search efficiency eta x lambda (targets per lambda travelled)";
  if (rate) out["measure"] = "finds_per_hour";
  out["strategies"] = strategies;
  out["trials_per_group"] = manifest["trials"];
  if (swarm) out["max_time_s"] = manifest["max_time_s"];
  if (manifest.contains("strategy_settings")) out["strategy_settings"] = manifest["strategy_settings"];
  if (!swarm) out["theory_params"] = manifest["theory"];
  out["censoring"] = rate ? kRateCensoringNote : kCensoringNote;
  if (swarm && !rate) out["survival_note"] = kSurvivalNote;
  out["tests_note"] = rate ? kRateTestNote : swarm ? kTestNote : kTheoryTestNote;
  return out;
}

// The per-group statistics of one condition, and the totals they add to.
struct Totals {
  double wall_s = 0;
  int trials = 0;
  int censored = 0;
};

Json condition_groups(const Groups& groups, const std::string& id, const std::vector<std::string>& strategies,
                      const Json& manifest, bool swarm, const Analysis& an,
                      Totals& totals) {
  Json jg;
  for (const auto& s : strategies) {
    std::vector<Trial> trials;
    if (groups.count(id) && groups.at(id).count(s)) trials = groups.at(id).at(s);
    std::vector<double> v;
    int censored = 0;
    for (const auto& t : trials) {
      v.push_back(t.value);
      censored += t.censored;
      totals.wall_s += t.wall_time_s;
    }
    totals.trials += static_cast<int>(trials.size());
    totals.censored += censored;
    // Search times and eta x lambda are >= 0: so is the low end of their mean's interval.
    Json g = summary_json(stats::summarize(v, 0.95, 0.0));
    g["censored"] = censored;
    g["expected"] = manifest["trials"];
    if (swarm && !an.rate) add_survival(g, trials, manifest["max_time_s"].get<double>());
    jg[s.empty() ? "theory" : s] = g;
  }
  return jg;
}

// Every pair of strategies in a condition: the RMST comparison (swarm) or the rank test (theory).
Json strategy_tests(Groups& groups, const std::string& experiment, const std::string& id,
                    const std::vector<std::string>& strategies, const Json& manifest, bool swarm,
                    const Analysis& an) {
  Json tests = Json::array();
  for (std::size_t i = 0; i < strategies.size(); ++i)
    for (std::size_t k = i + 1; k < strategies.size(); ++k) {
      const auto& ga = groups[id][strategies[i]];
      const auto& gb = groups[id][strategies[k]];
      Json t = swarm ? measure_comparison(ga, gb, true, manifest["max_time_s"].get<double>(), an,
                                          experiment + " " + id + " " + strategies[i] + " vs " + strategies[k])
                     : compare(ga, gb, true);
      t["a"] = strategies[i];
      t["b"] = strategies[k];
      if (swarm && !an.rate) add_log_rank(t, ga, gb);
      tests.push_back(t);
    }
  return tests;
}

// Along x, for each strategy: within each run of conditions that share every other factor
// (x varies fastest), the neighbours; all pairs where x is categorical (no order). Paired by
// seed unless x changes the layout a seed produces (x_pairing). Sets out["trend_pairing"].
Json trend_tests(const fs::path& dir, Groups& groups, const Json& manifest, const XAxis& axis,
                 const std::vector<std::string>& strategies, bool swarm, const Analysis& an, Json& out) {
  Json trends = Json::array();
  const std::string x = manifest.value("x", "robots");
  const auto& mc = manifest["conditions"];
  // Only the targets' sensing range needs the scenario: does it keep robots clear of targets?
  const bool needs_scenario = changes_seed_layout(x, true) != changes_seed_layout(x, false);
  const auto robots_clear = [&](const Json& c) {
    if (!needs_scenario) return false;
    const auto run = condition_config(dir, c["id"], manifest, c["factors"]);
    return run ? run->scenario.robots_clear_of_targets : true;  // unknown: the cautious choice
  };
  std::set<std::string> pairing_texts;
  for (std::size_t begin = 0; begin < mc.size();) {
    std::size_t end = begin + 1;
    for (; end < mc.size(); ++end) {
      bool same_group = true;  // every factor but x equal
      for (const auto& [key, value] : mc[begin]["factors"].items())
        if (key != x && mc[end]["factors"].contains(key) && mc[end]["factors"][key] != value)
          same_group = false;
      if (!same_group) break;
    }
    for (std::size_t i = begin; i < end; ++i)
      for (std::size_t k = i + 1; k < (axis.categorical ? end : std::min(i + 2, end)); ++k) {
        const Pairing pairing = x_pairing(x, robots_clear(mc[i]) || robots_clear(mc[k]));
        pairing_texts.insert(pairing.why);
        for (const auto& s : strategies) {
          const auto& ga = groups[mc[i]["id"]][s];
          const auto& gb = groups[mc[k]["id"]][s];
          Json t = swarm ? measure_comparison(ga, gb, pairing.paired, manifest["max_time_s"].get<double>(), an,
                                              manifest["name"].get<std::string>() + " " + s + " " +
                                                  mc[i]["id"].get<std::string>() + " vs " + mc[k]["id"].get<std::string>())
                         : compare(ga, gb, pairing.paired);
          t["strategy"] = s.empty() ? "theory" : s;
          t["a"] = mc[i]["id"];
          t["b"] = mc[k]["id"];
          t["paired_design"] = pairing.paired;
          trends.push_back(t);
        }
      }
    begin = end;
  }
  if (!pairing_texts.empty()) {
    std::string note;
    for (const auto& text : pairing_texts) note += (note.empty() ? "" : "; ") + text;
    if (pairing_texts.size() > 1) note = "per trend (paired_design): " + note;
    out["trend_pairing"] = note + ". A paired comparison falls back to an unpaired one where the "
                                  "seeds differ (missing trials).";
  }
  return trends;
}

// Holm and the verdicts of the swarm's two families (strategies within conditions; neighbours
// along x); Holm alone for the theory's trends (eta is no search time: no verdict words).
void decide(Json& out, const Analysis& an, bool swarm) {
  const std::string x = out["x"];
  std::vector<Json*> within;
  std::vector<std::pair<std::string, std::string>> within_names;
  for (auto& c : out["conditions"])
    for (auto& t : c["tests"]) {
      within.push_back(&t);
      within_names.emplace_back(strategy_label(t["a"]), strategy_label(t["b"]));
    }
  std::map<std::string, Json> by_id;
  for (const auto& c : out["conditions"]) by_id[c["id"]] = c;
  std::vector<Json*> along;
  std::vector<std::pair<std::string, std::string>> along_names;
  for (auto& t : out["trends"]) {
    along.push_back(&t);
    const auto name = [&](const Json& id) {
      const Json& f = by_id[id.get<std::string>()]["factors"];
      return x.substr(x.rfind('.') + 1) + " " + (f.contains(x) ? factor_text(f[x]) : id.get<std::string>());
    };
    along_names.emplace_back(name(t["a"]), name(t["b"]));
  }
  Json families = Json::array();
  if (swarm) {
    decide_family(within, within_names, an);
    families.push_back(family_json("strategies", within.size(),
                                   "every pair of strategies in every condition of this experiment (one table)", an));
    decide_family(along, along_names, an);
    families.push_back(family_json("trends", along.size(), "every pair of neighbouring conditions along " + x +
                                   ", per strategy (one table)", an));
  } else {
    std::vector<double> p;
    for (const Json* t : along) p.push_back((*t)["p"].get<double>());
    const std::vector<double> holm = stats::holm_adjust(p);
    for (std::size_t i = 0; i < along.size(); ++i) (*along[i])["p_holm"] = holm[i];
    families.push_back(family_json("trends", along.size(), "every pair of neighbouring mu, per lambda/r_v", an));
  }
  out["families"] = families;
}

// Per lambda/r_v: the simulated optimum against eqs. 4-5.
Json theory_optimum(const Json& conditions, Groups& groups) {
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
    const double mu_opt = agents::unclamped_optimal_mu(ratio);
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
  return theory;
}

}  // namespace

std::string strategy_settings_text(const Json& summary) {
  std::string out;
  const Json settings = summary.value("strategy_settings", Json::object());  // items() needs it alive
  for (const auto& [strategy, keys] : settings.items()) {
    std::string set;
    for (const auto& [key, value] : keys.items())
      set += (set.empty() ? "" : ", ") + key + " = " + (value.is_string() ? value.get<std::string>() : sim::json_text(value));
    out += (out.empty() ? "" : "; ") + strategy_label(strategy) + ": " + set;
  }
  return out;
}

std::string strategy_label(const std::string& strategy) {
  if (strategy == "levy+apf") return "L+P";
  if (strategy == "levy") return "L";
  if (strategy == "fixed") return "FL";
  if (strategy == "brownian") return "BW";
  if (strategy == "crw") return "CRW";
  if (strategy == "ballistic") return "BA";
  return strategy;
}

std::string summarize_dir(const fs::path& dir) {
  const Json manifest = read_json(dir / "experiment.json");
  const bool swarm = manifest.value("kind", "swarm") == "swarm";
  const std::string x = manifest.value("x", "robots");
  const std::vector<std::string> strategies =
      swarm ? manifest["strategies"].get<std::vector<std::string>>() : std::vector<std::string>{""};
  const Analysis an = analysis_of(manifest);
  LoadedTrials loaded = load_trials(dir, manifest, swarm);
  Groups& groups = loaded.groups;

  Json out = summary_head(manifest, swarm, x, strategies);
  out["provenance"] = loaded.provenance;
  if (loaded.unknown_conditions) out["unknown_conditions_ignored"] = loaded.unknown_conditions;
  const XAxis axis = x_axis(manifest["conditions"], x);
  out["varying_factors"] = varying_factors(manifest["conditions"]);
  out["x_categorical"] = axis.categorical;
  if (axis.categorical) {
    Json labels = Json::array();
    for (const auto& v : axis.levels) labels.push_back(factor_text(v));
    out["x_labels"] = labels;  // the tick labels at x_value 0, 1, ...
  }
  Totals totals;
  Json conditions = Json::array();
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
    jc["x_value"] = x_value(factors, x, axis, alpha_res);
    if (axis.categorical) jc["x_label"] = factor_text(factors[x]);
    if (!swarm) {
      const double ratio = factors["lambda_over_rv"];
      jc["mean_field_eta_lambda"] = mean_field_eta(factors["mu"], ratio, 1.0) * ratio;  // r_v = 1
    }
    jc["groups"] = condition_groups(groups, id, strategies, manifest, swarm, an, totals);
    jc["tests"] = strategy_tests(groups, manifest["name"], id, strategies, manifest, swarm, an);
    conditions.push_back(jc);
  }
  out["conditions"] = conditions;
  out["trends"] = trend_tests(dir, groups, manifest, axis, strategies, swarm, an, out);
  decide(out, an, swarm);
  if (!swarm) out["theory"] = theory_optimum(out["conditions"], groups);
  out["totals"] = {{"trials", totals.trials}, {"censored", totals.censored}};
  out["wall_time_s_sum"] = totals.wall_s;  // summed over trials (not elapsed); not in report.md
  return sim::json_text(out, 2) + "\n";
}

namespace {

// The table columns of the varying factors: each key's last part, the whole key where two
// would read alike.
std::vector<std::string> factor_headers(const std::vector<std::string>& keys) {
  const auto last = [](const std::string& k) { return k.substr(k.rfind('.') + 1); };
  std::vector<std::string> out;
  for (const auto& k : keys) {
    const bool clash = std::count_if(keys.begin(), keys.end(),
                                     [&](const std::string& o) { return last(o) == last(k); }) > 1;
    out.push_back(clash ? k : last(k));
  }
  return out;
}

std::string header_cells(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += "| " + n + " ";
  return out;
}

// A condition's value of a factor for a table cell; alpha auto with the value it resolved to.
std::string factor_value(const Json& c, const std::string& key) {
  const Json& f = c["factors"];
  std::string v = f.contains(key) ? factor_text(f[key]) : "-";
  if (key == "alpha" && f.contains(key) && f[key].is_string() && c.contains("alpha_resolved"))
    v += " (" + fmt("%.3f", c["alpha_resolved"]) + ")";
  std::string cell;
  for (char ch : v) cell += ch == '|' ? std::string("\\|") : std::string(1, ch);  // a table's bar
  return cell;
}

std::string factor_cells(const Json& c, const std::vector<std::string>& keys) {
  std::string out;
  for (const auto& k : keys) out += "| " + factor_value(c, k) + " ";
  return out;
}

// A table row of these cells, and a header's rule of n columns.
std::string table_row(const std::vector<std::string>& cells) {
  std::string out;
  for (const auto& c : cells) out += "| " + c + " ";
  return out + "|\n";
}

std::string table_rule(std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) out += "|---";
  return out + "|\n";
}

// The leading cells that name a condition: a column per varying factor, else its id.
struct ConditionColumns {
  std::vector<std::string> keys;

  std::string header() const { return keys.empty() ? "| condition " : header_cells(factor_headers(keys)); }
  std::string rule() const {
    std::string out;
    for (std::size_t i = 0; i < std::max<std::size_t>(keys.size(), 1); ++i) out += "|---";
    return out;
  }
  std::string cells(const Json& c) const {
    if (!keys.empty()) return factor_cells(c, keys);
    std::string out = "| " + c["id"].get<std::string>();
    if (c.contains("alpha_resolved") && c["factors"]["alpha"].is_string())
      out += " (alpha " + fmt("%.3f", c["alpha_resolved"]) + ")";
    return out + " ";
  }
};

std::string test_name(const Json& t) {
  const std::string name = t.value("test", "");
  if (name == "paired-rmst-permutation") return t.value("exact", false) ? "paired RMST, exact" : "paired RMST";
  if (name == "paired-mean-permutation") return t.value("exact", false) ? "paired mean, exact" : "paired mean";
  if (name == "wilcoxon-signed-rank") return "Wilcoxon";
  if (name == "mann-whitney-u") return "Mann-Whitney";
  return name;
}

}  // namespace

std::string rmst_difference_text(const Json& t, const char* format) {
  // A rate comparison's difference (finds/h) has keys of its own.
  const bool rate = t.contains("difference");
  const char* key = rate ? "difference" : "rmst_difference_s";
  if (!t.contains(key)) return "-";
  // A value that rounds to zero prints as 0, never as -0.
  const auto number = [format](const Json& v) {
    std::string text = fmt(format, v.get<double>());
    if (text[0] == '-' && text.find_first_not_of("-0.") == std::string::npos) text.erase(0, 1);
    return text;
  };
  const Json& ci = t[rate ? "difference_ci" : "rmst_difference_ci_s"];
  return number(t[key]) + " [" + number(ci[0]) + ", " + number(ci[1]) + "]" +
         (t.value("ci_widened", false) ? "^" : "");
}

std::string margin_text(const Json& t, const char* format) {
  const Json& e = t.value("equivalence", Json::object());
  const char* key = e.contains("margin") ? "margin" : "margin_s";  // finds/h, or s
  if (!e.contains(key) || !(e[key].get<double>() > 0)) return "-";
  return fmt(format, e[key].get<double>());
}

std::string provenance_text(const Json& summary) {
  const Json& p = summary.value("provenance", Json::object());
  std::string out;
  for (const auto& c : p.value("code", Json::array())) {
    out += (out.empty() ? "" : "; ") + std::to_string(c["trials"].get<int>()) + " made by code " +
           c["fingerprint"].get<std::string>() + " (commit " + c["commit"].get<std::string>() + ")";
  }
  const int without = p.value("trials_without_fingerprint", 0);
  if (without > 0)
    out += (out.empty() ? "" : "; ") + std::to_string(without) + " by code that recorded no fingerprint";
  return out.empty() ? "none" : out;
}

std::string markdown_report(const std::string& summary_text) {
  const Json s = Json::parse(summary_text);
  const bool swarm = s["kind"] == "swarm";
  const bool rate = s.value("measure", "") == "finds_per_hour";  // a swarm whose targets regrow
  const std::string x = s["x"];
  const ConditionColumns columns{s.value("varying_factors", std::vector<std::string>{})};
  std::ostringstream md;
  md << "# Experiment " << s["experiment"].get<std::string>() << "\n\n";
  if (!s["description"].get<std::string>().empty()) md << s["description"].get<std::string>() << "\n\n";
  md << "Value: " << s["value_label"].get<std::string>() << ". " << s["trials_per_group"]
     << " trials per group";
  if (swarm) md << ", time limit " << s["max_time_s"] << " s";
  md << ". Trials: " << s["totals"]["trials"] << ", censored: " << s["totals"]["censored"] << ".\n\n";
  if (s.contains("strategy_settings")) md << "**Strategy settings.** " << strategy_settings_text(s) << ".\n\n";
  if (swarm) md << "**Censoring.** " << s["censoring"].get<std::string>() << "\n\n";
  if (s.contains("survival_note")) md << "**Survival.** " << s["survival_note"].get<std::string>() << "\n\n";
  md << "**Tests.** " << s["tests_note"].get<std::string>() << "\n\n";
  md << "**Provenance.** Trials " << provenance_text(s) << ".\n\n";
  for (const auto& fam : s.value("families", Json::array()))
    md << "**Family '" << fam["name"].get<std::string>() << "'** (" << fam["members"] << " comparisons): "
       << fam["what"].get<std::string>() << "; Holm at alpha " << fam["alpha"] << "; equivalence margin "
       << (fam["equivalence_margin"].get<double>() > 0 ? fmt("%g", 100 * fam["equivalence_margin"].get<double>()) +
                                                             (rate ? "% of B's mean" : "% of B's RMST")
                                                       : std::string("none declared"))
       << (fam["analysis_declared"].get<bool>() ? "" : " (no analysis: section in the experiment file)") << ".\n\n";

  const bool survival = swarm && !rate;
  const std::string unit = rate ? " (finds/h)" : swarm ? " (s)" : "";
  md << "## Per condition\n\n";
  md << columns.header() << "| " << (swarm ? "strategy | " : "") << "n | mean" << unit << " | median" << unit
     << " | sd | 95% CI of the mean (t) | censored" << (survival ? " (counted at the limit)" : "")
     << (survival ? " | KM median [95% CI] (s) | RMST to the limit [95% CI] (s)" : "") << " |\n";
  md << columns.rule() << "|" << (swarm ? "---|" : "") << "---|---|---|---|---|---|" << (survival ? "---|---|" : "")
     << "\n";
  const char* f = swarm ? "%.1f" : "%.4f";
  bool any_cut = false;
  for (const auto& c : s["conditions"]) {
    for (const auto& [strategy, g] : c["groups"].items()) {
      md << columns.cells(c) << "| ";
      if (swarm) md << strategy << " | ";
      md << g["n"].get<int>();
      if (g["n"] != g["expected"]) md << " of " << g["expected"];
      md << " | " << fmt(f, g["mean"]) << " | " << fmt(f, g["median"]) << " | " << fmt(f, g["sd"])
         << " | [" << fmt(f, g["ci95_low"]) << (g.value("ci95_low_cut", false) ? "*" : "") << ", "
         << fmt(f, g["ci95_high"]) << "] | "
         << g["censored"].get<int>() << " |";
      if (survival)
        md << " " << with_ci(g["km_median_s"], g["km_median_ci_s"]) << " | "
           << (g["rmst_s"].is_null() ? std::string("-")
                                     : fmt("%.1f", g["rmst_s"]) + " [" + fmt("%.1f", g["rmst_ci_s"][0]) +
                                           ", " + fmt("%.1f", g["rmst_ci_s"][1]) + "]")
           << " |";
      md << "\n";
      any_cut = any_cut || g.value("ci95_low_cut", false);
    }
  }
  if (any_cut) md << "\n" << kCiCutNote << "\n";
  if (swarm) {
    md << "\n## Strategies compared within each condition\n\n";
    md << columns.header()
       << (rate ? "| A | B | test | n | A finds more in | mean A - B [95% CI] (finds/h) | p | Holm p | margin (finds/h) "
                  "| TOST Holm p | verdict |\n"
                : "| A | B | test | n | A faster in | RMST A - B [95% CI] (s) | p | Holm p | margin (s) | TOST Holm p "
                  "| verdict | log-rank p (secondary) |\n");
    md << columns.rule() << "|---|---|---|---|---|---|---|---|---|---|---|" << (rate ? "" : "---|") << "\n";
    const char* better_in = rate ? "a_higher_in" : "a_lower_in";
    for (const auto& c : s["conditions"])
      for (const auto& t : c["tests"]) {
        md << columns.cells(c) << "| " << t["a"].get<std::string>() << " | " << t["b"].get<std::string>()
           << " | " << test_name(t) << " | " << t.value("pairs", t.value("n", 0)) << " | "
           << (t.contains(better_in) ? std::to_string(t[better_in].get<int>()) + "/" +
                                           std::to_string(t["pairs"].get<int>())
                                     : std::string("-"))
           << " | " << rmst_difference_text(t, "%.1f") << " | " << p_text(t["p"]) << " | "
           << p_text(t["p_holm"]) << " | " << margin_text(t, "%.1f") << " | "
           << (t["equivalence"].value("tested", false) ? p_text(t["equivalence"]["p_holm"]) : std::string("-"))
           << " | " << t["verdict"].get<std::string>() << " |"
           << (rate ? std::string() : " " + p_text(t["logrank_p"]) + " |") << "\n";
      }
  }
  // A trend's conditions share every factor but x: those columns once, then x of A and of B.
  std::map<std::string, Json> by_id;
  for (const auto& c : s["conditions"]) by_id[c["id"]] = c;
  const auto x_at = std::find(columns.keys.begin(), columns.keys.end(), x);
  const bool by_factors = x_at != columns.keys.end();
  std::vector<std::string> others;
  for (const auto& k : columns.keys)
    if (k != x) others.push_back(k);
  md << "\n## " << (s.value("x_categorical", false) ? "Pairs of conditions along " : "Neighbouring conditions along ")
     << x << "\n\n";
  if (s.contains("trend_pairing")) md << "**Pairing.** " << s["trend_pairing"].get<std::string>() << "\n\n";
  std::vector<std::string> head;
  if (swarm) head.push_back("strategy");
  if (by_factors) {
    const std::vector<std::string> names = factor_headers(columns.keys);
    for (std::size_t i = 0; i < columns.keys.size(); ++i)
      if (columns.keys[i] != x) head.push_back(names[i]);
    const std::string x_name = names[static_cast<std::size_t>(x_at - columns.keys.begin())];
    head.push_back("A: " + x_name);
    head.push_back("B: " + x_name);
  } else {
    head.insert(head.end(), {"A", "B"});
  }
  if (swarm) {
    head.insert(head.end(), {"test", "n", rate ? "mean A - B [95% CI] (finds/h)" : "RMST A - B [95% CI] (s)", "p",
                             "Holm p", "verdict"});
  } else {
    head.insert(head.end(), {"test", "n", "median A - B", "p", "Holm p"});
  }
  md << table_row(head) << table_rule(head.size());
  for (const auto& t : s["trends"]) {
    std::vector<std::string> row;
    if (swarm) row.push_back(t["strategy"]);
    if (by_factors) {
      for (const auto& k : others) row.push_back(factor_value(by_id[t["a"]], k));
      row.push_back(factor_value(by_id[t["a"]], x));
      row.push_back(factor_value(by_id[t["b"]], x));
    } else {
      row.insert(row.end(), {t["a"].get<std::string>(), t["b"].get<std::string>()});
    }
    if (swarm) {
      row.insert(row.end(), {test_name(t), std::to_string(t.value("pairs", t.value("n", 0))),
                             rmst_difference_text(t, "%.1f"), p_text(t["p"]), p_text(t["p_holm"]),
                             t["verdict"].get<std::string>()});
    } else {
      row.insert(row.end(), {test_name(t), std::to_string(t["n"].get<int>()), fmt(f, t["median_difference"]),
                             p_text(t["p"]), p_text(t["p_holm"])});
    }
    md << table_row(row);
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
      "median and restricted mean with their CIs; per comparison the paired RMST difference "
      "with a paired bootstrap CI, a permutation test, TOST against the declared margin, Holm's "
      "correction per table and the verdict) and figures (PNG and SVG) in DIR/figures/.");
  sub->add_option("dir", o.dir, "results folder of `levyswarm experiment`")->required()->check(CLI::ExistingDirectory);
  sub->add_flag("--no-figures", [&o](std::int64_t) { o.figures = false; }, "skip the figures (no python)");
  sub->add_flag("-q,--quiet", o.quiet, "print nothing but errors");
  return sub;
}

int run_report_command(const ReportOptions& o) {
  const fs::path dir = o.dir;
  const std::string summary = summarize_dir(dir);
  sim::write_file_atomically(dir / "summary.json", summary);
  const std::string md = markdown_report(summary);
  sim::write_file_atomically(dir / "report.md", md);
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
