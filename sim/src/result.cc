#include "levyswarm/sim/result.h"

#include <stdexcept>
#include <utility>

#include "levyswarm/sim/json_text.h"

namespace levyswarm::sim {

namespace {

// The integer counters in the order of the JSON object: written and read from one list.
using Counters = agents::ControllerCounters;
constexpr std::pair<const char*, uint64_t Counters::*> kCounts[] = {
    {"steps_started", &Counters::steps_started},
    {"steps_cut_short", &Counters::steps_cut_short},
    {"steps_cut_by_obstacle", &Counters::steps_cut_by_obstacle},
    {"steps_cut_by_field", &Counters::steps_cut_by_field},
    {"steps_cut_by_pheromone", &Counters::steps_cut_by_pheromone},
    {"steps_cut_by_target", &Counters::steps_cut_by_target},
    {"turns", &Counters::turns},
    {"field_entries", &Counters::field_entries},
    {"pheromone_entries", &Counters::pheromone_entries},
    {"dispersals", &Counters::dispersals},
    {"claims_sent", &Counters::claims_sent},
    {"approaches_abandoned", &Counters::approaches_abandoned},
    {"invalid_readings", &Counters::invalid_readings},
};

}  // namespace

nlohmann::ordered_json counters_json(const agents::ControllerCounters& c, bool times_as_written) {
  nlohmann::ordered_json j;
  for (const auto& [name, field] : kCounts) j[name] = c.*field;
  nlohmann::ordered_json t;
  for (int m = 0; m < agents::kModeCount; ++m)
    t[std::string(agents::to_string(static_cast<agents::Mode>(m)))] =
        times_as_written ? time_as_written(c.time_in_mode_s[m]) : c.time_in_mode_s[m];
  j["time_in_mode_s"] = t;
  return j;
}

agents::ControllerCounters counters_from_json(const nlohmann::ordered_json& j) {
  agents::ControllerCounters c;
  for (const auto& [name, field] : kCounts) {
    if (!j.contains(name) || !j[name].is_number_unsigned())
      throw std::runtime_error(std::string("controller counters: '") + name + "' missing or not a count");
    c.*field = j[name].get<uint64_t>();
  }
  if (!j.contains("time_in_mode_s") || !j["time_in_mode_s"].is_object())
    throw std::runtime_error("controller counters: 'time_in_mode_s' missing");
  const auto& t = j["time_in_mode_s"];
  for (int m = 0; m < agents::kModeCount; ++m) {
    const std::string name(agents::to_string(static_cast<agents::Mode>(m)));
    if (!t.contains(name) || !t[name].is_number())
      throw std::runtime_error("controller counters: time_in_mode_s." + name + " missing");
    c.time_in_mode_s[m] = t[name].get<double>();
  }
  return c;
}

std::string with_controller(const std::string& json_line, const agents::ControllerCounters& c) {
  const auto in = nlohmann::ordered_json::parse(json_line);
  nlohmann::ordered_json out;
  for (auto it = in.begin(); it != in.end(); ++it) {
    if (it.key() == "controller") continue;
    if (it.key() == "wall_time_s") out["controller"] = counters_json(c, true);
    out[it.key()] = it.value();
  }
  if (!out.contains("controller")) out["controller"] = counters_json(c, true);
  return json_text(out);
}

std::string to_json_line(const RunResult& r) {
  nlohmann::ordered_json j;
  j["seed"] = r.seed;
  j["robots"] = r.robots;
  j["targets"] = r.targets;
  j["strategy"] = r.strategy;
  if (!r.brain.empty()) j["brain"] = r.brain;  // only then: the paper's runs keep their line
  j["mode"] = r.mode;
  if (r.actuation_delay_steps != 0) j["actuation_delay_steps"] = r.actuation_delay_steps;
  if (r.interrupted) j["interrupted"] = true;  // only then: a finished run's line is unchanged
  j["all_found"] = r.all_found;
  j["search_time_s"] = time_as_written(r.search_time_s);
  j["sim_time_s"] = time_as_written(r.sim_time_s);
  j["steps"] = r.steps;
  nlohmann::ordered_json found = nlohmann::ordered_json::array();
  for (const auto& t : r.outcome) {
    nlohmann::ordered_json e;
    e["id"] = t.id;
    e["found"] = t.found;
    e["found_by"] = t.found_by;
    e["found_at_s"] = time_as_written(t.found_at_s);
    if (r.revisitable) e["times_found"] = t.finds;  // only there: every other line is unchanged
    found.push_back(e);
  }
  j["finds"] = found;
  if (r.revisitable)
    j["revisit"] = {{"finds", r.finds},
                    {"finds_per_hour", r.sim_time_s > 0 ? static_cast<double>(r.finds) * 3600.0 / r.sim_time_s : 0.0}};
  j["held_commands"] = r.held_commands;
  nlohmann::ordered_json held = nlohmann::ordered_json::array();
  for (const auto& h : r.held_robots)
    held.push_back({{"id", h.id}, {"held_steps", h.held_steps}, {"first_held_s", time_as_written(h.first_held_s)},
                    {"last_held_s", time_as_written(h.last_held_s)}});
  j["held_robots"] = held;
  if (!r.brain_faults.empty()) {
    nlohmann::ordered_json faults = nlohmann::ordered_json::array();
    for (const auto& f : r.brain_faults) faults.push_back({{"id", f.id}, {"step", f.step}, {"error", f.error}});
    j["brain_faults"] = faults;
  }
  j["rejected_commands"] = r.rejected_commands;
  j["claims_accepted"] = r.claims_accepted;
  j["claims_rejected"] = r.claims_rejected;
  j["complete"] = r.complete;
  if (!r.complete) j["incomplete_reason"] = r.incomplete_reason;
  if (r.controller) j["controller"] = counters_json(*r.controller, true);
  j["wall_time_s"] = r.wall_time_s;
  char hash[19];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(r.state_hash));
  j["hash"] = hash;
  return json_text(j);
}

}  // namespace levyswarm::sim
