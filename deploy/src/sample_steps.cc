#include "sample_steps.h"

#include <charconv>
#include <ostream>
#include <string>

#include <CLI/CLI.hpp>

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
  return sub;
}

void run_sample_steps(const SampleStepsOptions& options, std::ostream& out) {
  SampleStepsOptions o = options;
  o.params.generator = agents::step_generator_from_string(o.generator);
  agents::validate(o.params);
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
