// Prints the survival statistics of stats.h for data sets in a JSON file, for the comparison
// with statsmodels (survival_statsmodels_test.py). Input: {"cases": [{"name", "tau",
// "a": {"time": [...], "event": [...]}, "b": {...}}]}; output: the same cases with the results.
// NaN and infinity are written as the strings "nan", "inf" (JSON has neither).

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "levyswarm/experiment/stats.h"

namespace {

using nlohmann::json;

json number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

struct Sample {
  std::vector<double> time;
  std::vector<bool> event;
};

Sample sample(const json& j) {
  Sample s;
  s.time = j.at("time").get<std::vector<double>>();
  for (const auto& e : j.at("event")) s.event.push_back(e.get<int>() != 0);
  return s;
}

json describe(const Sample& s, double tau) {
  namespace st = levyswarm::stats;
  const st::KaplanMeier km = st::kaplan_meier(s.time, s.event);
  json out;
  json steps = json::array();
  for (const auto& step : km.steps)
    steps.push_back({{"time", step.time}, {"at_risk", step.at_risk}, {"events", step.events},
                     {"censored", step.censored}, {"survival", number(step.survival)},
                     {"se", number(step.se)}});
  out["steps"] = steps;
  const st::KmQuantile q = st::km_quantile(km);
  out["median"] = number(q.value);
  out["median_ci"] = {number(q.ci_low), number(q.ci_high)};
  const st::Rmst r = st::restricted_mean(km, tau);
  out["rmst"] = number(r.mean);
  out["rmst_se"] = number(r.se);
  out["rmst_ci"] = {number(r.ci_low), number(r.ci_high)};
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: survival_dump CASES.json\n");
    return EXIT_FAILURE;
  }
  try {
    std::ifstream in(argv[1]);
    if (!in) throw std::runtime_error(std::string(argv[1]) + ": cannot open");
    const json cases = json::parse(in);
    json results = json::array();
    for (const auto& c : cases.at("cases")) {
      const double tau = c.at("tau");
      const Sample a = sample(c.at("a"));
      const Sample b = sample(c.at("b"));
      json r;
      r["name"] = c.at("name");
      r["a"] = describe(a, tau);
      r["b"] = describe(b, tau);
      const auto lr = levyswarm::stats::log_rank(a.time, a.event, b.time, b.event);
      r["logrank_chi2"] = number(lr.chi_square);
      r["logrank_p"] = number(lr.p);
      results.push_back(r);
    }
    std::cout << json{{"results", results}}.dump() << "\n";
  } catch (const std::exception& e) {
    std::fprintf(stderr, "survival_dump: %s\n", e.what());
    return EXIT_FAILURE;
  }
  return 0;
}
