// Prints the comparisons of comparison.h for data sets in a JSON file, for the check against
// scipy and statsmodels (comparison_scipy_test.py). Input: {"cases": [{"name", "tau", "margin",
// "resamples", "a": {"time", "event"}, "b": {...}}], "holm": [[p, ...], ...]}; output: the
// same with the results.

#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "levyswarm/experiment/comparison.h"
#include "levyswarm/experiment/stats.h"

namespace {

using nlohmann::json;
namespace st = levyswarm::stats;

st::Arm arm(const json& j) {
  st::Arm a;
  a.time = j.at("time").get<std::vector<double>>();
  for (const auto& e : j.at("event")) a.finished.push_back(e.get<int>() != 0);
  return a;
}

json run_case(const json& c) {
  const st::Arm a = arm(c.at("a"));
  const st::Arm b = arm(c.at("b"));
  const double tau = c.at("tau");
  st::ResampleSpec spec;
  spec.resamples = c.value("resamples", 10000);
  const st::PairedRmst r = st::paired_rmst(a, b, tau, spec, c.at("name"));
  const st::Equivalence e = st::tost_paired(r.pair_differences, c.value("margin", 0.0));
  const st::Rmst ra = st::restricted_mean(st::kaplan_meier(a.time, a.finished), tau);
  return {{"name", c.at("name")},         {"difference", r.difference},
          {"ci", {r.ci_low, r.ci_high}},  {"ci_widened", r.ci_widened},
          {"p", r.p},                     {"exact", r.exact},
          {"tost_tested", e.tested},      {"tost_p", e.p},
          {"rmst_a_ci", {ra.ci_low, ra.ci_high}}, {"rmst_a_no_events", ra.no_events}};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: comparison_dump CASES.json\n");
    return 2;
  }
  try {
    std::ifstream in(argv[1]);
    const json input = json::parse(in);
    json out;
    out["cases"] = json::array();
    for (const auto& c : input.at("cases")) out["cases"].push_back(run_case(c));
    out["holm"] = json::array();
    for (const auto& p : input.at("holm")) out["holm"].push_back(st::holm_adjust(p.get<std::vector<double>>()));
    std::cout << out.dump() << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "comparison_dump: %s\n", e.what());
    return 1;
  }
}
