#include "sample_steps.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "levyswarm/config/loader.h"
#include "levyswarm/sim/json_text.h"

namespace levyswarm::cli {

CLI::App* add_sample_steps(CLI::App& app, SampleStepsOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "sample-steps",
      "Print raw step-length generator values z, one per line (signed for mantegna and cms, "
      "positive for power-law, 1 for fixed; before |z| x length unit and the cap)");
  sub->add_option("--generator", o.generator, "mantegna | cms | power-law | fixed")
      ->check(CLI::IsMember({"mantegna", "cms", "power-law", "fixed"}))
      ->capture_default_str();
  sub->add_option("--alpha", o.params.alpha, "stability index of mantegna and cms, in (0, 2]")
      ->capture_default_str();
  sub->add_option("--mu", o.params.mu, "exponent of the power law P(l) ~ l^-mu, mu > 1")
      ->capture_default_str();
  sub->add_option("--l-min", o.params.power_law_min, "smallest power-law value")
      ->capture_default_str();
  sub->add_option("--l-max", o.params.power_law_max, "largest power-law value (inf allowed)")
      ->capture_default_str();
  sub->add_option("--n", o.params.mantegna_n, "terms summed in Mantegna's eq. 11")
      ->capture_default_str();
  sub->add_option("--count", o.count, "number of values")->capture_default_str();
  sub->add_option("--seed", o.seed, "trial seed")->capture_default_str();
  sub->add_option("--robot", o.robot_id, "robot id of the stream (seed, robot)")
      ->capture_default_str();
  sub->add_option("--length-unit", o.params.length_unit_m, "metres per unit of |z| (--summary)")
      ->capture_default_str();
  sub->add_option("--max-step", o.params.max_step_m, "cap on one step, in metres (--summary)")
      ->capture_default_str();
  sub->add_flag("--summary", o.summary,
                "print one JSON object: step lengths in metres (mean, quantiles, capped "
                "fraction) and the fixed-length baseline's default step (their exact mean)");
  sub->add_option("--scenario", o.scenario,
                  "take the generator and its parameters from this scenario's Levy walk")
      ->check(CLI::ExistingFile);
  return sub;
}

namespace {

// Shortest text that reads back to the same double.
void write_summary(const agents::StepLengthParams& p, const SampleStepsOptions& o,
                   std::ostream& out) {
  Rng rng = Rng::for_robot(o.seed, o.robot_id);
  std::vector<double> steps(o.count);
  for (double& step : steps) step = agents::sample_step_m(p, rng);
  std::sort(steps.begin(), steps.end());
  auto quantile = [&](double q) {
    if (steps.empty()) return 0.0;
    return steps[std::min(steps.size() - 1, static_cast<size_t>(q * static_cast<double>(steps.size())))];
  };
  double sum = 0.0;
  uint64_t capped = 0;
  for (double step : steps) {
    sum += step;
    capped += step >= p.max_step_m ? 1 : 0;
  }
  nlohmann::ordered_json j;
  j["generator"] = std::string(agents::to_string(p.generator));
  j["alpha"] = p.alpha;
  j["mantegna_n"] = p.mantegna_n;
  j["mu"] = p.mu;
  j["length_unit_m"] = p.length_unit_m;
  j["max_step_m"] = p.max_step_m;
  j["count"] = o.count;
  j["mean_m"] = steps.empty() ? 0.0 : sum / static_cast<double>(steps.size());
  j["median_m"] = quantile(0.5);
  j["p90_m"] = quantile(0.9);
  j["p99_m"] = quantile(0.99);
  j["capped_fraction"] = steps.empty() ? 0.0 : static_cast<double>(capped) / static_cast<double>(steps.size());
  // What `fixed_step_m: mean` gives FL: the estimate every process computes (its own stream).
  j["fixed_step_m"] = agents::mean_step_m(p);
  j["fixed_step_samples"] = p.generator == agents::StepGenerator::kFixed ? 0 : agents::kMeanStepSamples;
  out << sim::json_text(j) << '\n';
}

}  // namespace

void run_sample_steps(const SampleStepsOptions& options, std::ostream& out) {
  SampleStepsOptions o = options;
  if (!o.scenario.empty()) {
    o.params = config::levy_controller_for(config::load_run_config(o.scenario)).steps;
  } else {
    o.params.generator = agents::step_generator_from_string(o.generator);
  }
  agents::validate(o.params);
  if (o.summary) return write_summary(o.params, o, out);
  Rng rng = Rng::for_robot(o.seed, o.robot_id);
  // Shortest text that reads back to the same double.
  char buf[64];
  for (uint64_t i = 0; i < o.count; ++i) {
    const double z = agents::sample_raw(o.params, rng);
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf - 1, z);
    *end++ = '\n';
    out.write(buf, end - buf);
  }
  out.flush();
}

}  // namespace levyswarm::cli
