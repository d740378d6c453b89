#include "levyswarm/sim/trial.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "levyswarm/agents/rng.h"

namespace levyswarm::sim {

Trial make_trial(const config::RunConfig& run) {
  Trial t;
  t.scenario = world::build_scenario(run.scenario, run.seed);
  t.controller = config::controller_for(run);
  t.strategy = std::string(agents::to_string(run.strategy));
  t.control_period_steps = run.control_period_steps;
  t.actuation_delay_steps = run.actuation_delay_steps;
  t.brain = run.brain;
  return t;
}


uint64_t final_hash(const world::WorldState& state, const world::BeaconSet& beacons) {
  return mix64(world::state_hash(state) ^ mix64(world::beacon_hash(beacons)));
}

void fill_outcome(const world::BeaconSet& beacons, RunResult& r) {
  r.outcome.clear();
  r.all_found = beacons.all_found();
  double last = 0.0;
  for (const auto& t : beacons.targets()) {
    r.outcome.push_back({t.id, t.found, t.found_by, t.found_at_s, t.found_at_step});
    if (t.found) last = std::max(last, t.found_at_s);
  }
  r.search_time_s = r.all_found ? last : r.sim_time_s;
  r.claims_accepted = beacons.counters().accepted;
  r.claims_rejected = beacons.counters().too_far + beacons.counters().unknown_target;
}

}  // namespace levyswarm::sim
