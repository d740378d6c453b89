#include "levyswarm/config/loader.h"

#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>
#include <sstream>

#include "levyswarm/agents/auto_exponent.h"
#include "levyswarm/agents/rng.h"
#include "levyswarm/config/yaml_section.h"

namespace levyswarm::config {

using internal::closed;
using internal::left_open;
using internal::non_negative;
using internal::positive;
using internal::Range;
using internal::Section;

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// A setting's value as a YAML node; throws ConfigError "--set KEY: problem".
YAML::Node setting_value(const KeySetting& s) {
  const std::string flag = "--set " + s.key;
  YAML::Node value;
  try {
    value = YAML::Load(s.value);
  } catch (const YAML::Exception& e) {
    throw ConfigError("", 0, flag, "'" + s.value + "' is not valid YAML: " + e.msg);
  }
  try {
    internal::check_unique_keys(value, flag, "");
  } catch (const ConfigError& e) {
    throw ConfigError("", 0, flag, e.key() + ": " + e.problem());
  }
  return value;
}

void read_degrees(Section& s, std::string_view key, double& out_rad, const Range& deg_range) {
  double deg = out_rad / kDegToRad;
  s.read(key, deg, deg_range);
  out_rad = deg * kDegToRad;
}

template <class Fn>
void for_each_item(Section& parent, std::string_view key, Fn&& fn) {
  YAML::Node list = parent.raw(key);
  if (!list) return;
  if (!list.IsSequence()) parent.fail(key, "expected a list");
  for (std::size_t i = 0; i < list.size(); ++i) {
    Section item(list[i], parent.file(), parent.key_path(key) + "[" + std::to_string(i) + "]");
    fn(item);
    item.finish();
  }
}

void read_placements(Section s, world::ScenarioConfig& sc) {
  s.read("robots_clear_of_targets", sc.robots_clear_of_targets);
  for_each_item(s, "obstacles", [&](Section& o) {
    world::Obstacle ob;
    std::string shape = "box";
    o.read("shape", shape, {"box", "cylinder"});
    ob.kind = shape == "box" ? world::ShapeKind::kBox : world::ShapeKind::kCylinder;
    o.read("x_m", ob.x_m, Range{});
    o.read("y_m", ob.y_m, Range{});
    read_degrees(o, "yaw_deg", ob.yaw_rad, closed(-360, 360));
    o.read("half_x_m", ob.half_x_m, positive());
    o.read("half_y_m", ob.half_y_m, positive());
    o.read("radius_m", ob.radius_m, positive());
    o.read("height_m", ob.height_m, non_negative());  // underwater rocks; 0: drawn
    sc.explicit_obstacles.push_back(ob);
  });
  for_each_item(s, "targets", [&](Section& t) {
    world::Point3 p;
    t.read("x_m", p.x_m, Range{});
    t.read("y_m", p.y_m, Range{});
    t.read("z_m", p.z_m, Range{});
    sc.explicit_targets.push_back(p);
  });
  for_each_item(s, "robots", [&](Section& r) {
    world::Pose2 p;
    r.read("x_m", p.x_m, Range{});
    r.read("y_m", p.y_m, Range{});
    read_degrees(r, "yaw_deg", p.yaw_rad, closed(-360, 360));
    r.read("z_m", p.z_m, Range{});  // underwater start depth; 0: drawn
    sc.explicit_robots.push_back(p);
  });
  s.finish();
}

template <std::size_t N>
void read_array(Section& s, std::string_view key, std::array<double, N>& out, const Range& each) {
  if (!s.has(key)) {
    s.raw(key);
    return;
  }
  std::vector<double> v(out.begin(), out.end());
  s.read(key, v, each);
  if (v.size() != N) s.fail(key, "expected a list of " + std::to_string(N) + " numbers");
  std::copy(v.begin(), v.end(), out.begin());
}

// underwater.vehicle: a preset's name, or a map of a preset and overrides.
void read_vehicle(Section& u, world::VehicleConfig& v) {
  YAML::Node node = u.raw("vehicle");
  if (!node) return;
  if (node.IsScalar()) {
    const std::string name = node.Scalar();
    if (name == "swarm-auv") v = world::swarm_auv();
    else if (name == "bluerov2-heavy") v = world::bluerov2_heavy();
    else u.fail("vehicle", "unknown vehicle '" + name + "' (allowed: swarm-auv, bluerov2-heavy, or a map)");
    return;
  }
  Section s(node, u.file(), u.key_path("vehicle"));
  std::string preset = "swarm-auv";
  s.read("preset", preset, {"swarm-auv", "bluerov2-heavy"});
  v = preset == "bluerov2-heavy" ? world::bluerov2_heavy() : world::swarm_auv();
  std::string hull = v.hull == world::HullShape::kBox      ? "box"
                     : v.hull == world::HullShape::kSphere ? "sphere"
                                                           : "cylinder";
  s.read("hull", hull, {"box", "sphere", "cylinder"});
  v.hull = hull == "box" ? world::HullShape::kBox
           : hull == "sphere" ? world::HullShape::kSphere
                              : world::HullShape::kCylinder;
  v.name = preset;
  s.read("length_m", v.length_m, left_open(0.0, 100.0));
  s.read("width_m", v.width_m, left_open(0.0, 100.0));
  s.read("height_m", v.height_m, left_open(0.0, 100.0));
  s.read("mass_kg", v.mass_kg, positive());
  s.read("volume_m3", v.volume_m3, positive());
  read_array(s, "inertia_kgm2", v.inertia_kgm2, positive());
  read_array(s, "cob_m", v.cob_m, closed(-10.0, 10.0));
  read_array(s, "added_mass", v.added_mass, non_negative());
  read_array(s, "linear_damping", v.linear_damping, non_negative());
  read_array(s, "quadratic_damping", v.quadratic_damping, non_negative());
  Section t = s.child("thrusters");
  t.read("max_surge_n", v.thrusters.max_surge_n, non_negative());
  t.read("max_heave_n", v.thrusters.max_heave_n, non_negative());
  t.read("max_yaw_nm", v.thrusters.max_yaw_nm, non_negative());
  t.read("response_time_s", v.thrusters.response_time_s, non_negative());
  t.read("speed_gain_per_s", v.thrusters.speed_gain_per_s, non_negative());
  t.finish();
  s.finish();
}

void read_underwater(Section u, world::UnderwaterConfig& w, bool present) {
  w.enabled = present;  // the section switches the 3D world on unless it says enabled: false
  u.read("enabled", w.enabled);
  u.read("depth_m", w.depth_m, left_open(0.0, 10000.0));
  read_vehicle(u, w.vehicle);
  Section water = u.child("water");
  water.read("density_kgpm3", w.water.density_kgpm3, left_open(0.0, 100000.0));
  water.read("gravity_mps2", w.water.gravity_mps2, closed(0.0, 100.0));
  water.read("substeps", w.water.substeps, closed(1, 1000));
  Section current = water.child("current");
  read_array(current, "uniform_mps", w.water.current.uniform_mps, closed(-10.0, 10.0));
  current.read("gauss_markov_stddev_mps", w.water.current.gauss_markov_stddev_mps, closed(0.0, 10.0));
  current.read("gauss_markov_time_s", w.water.current.gauss_markov_time_s, positive());
  current.finish();
  water.finish();
  Section r = u.child("ranging");
  r.read("range_m", w.ranging.range_m, non_negative());
  r.read("range_noise_stddev_m", w.ranging.range_noise_stddev_m, non_negative());
  r.read("bearing_noise_stddev_rad", w.ranging.bearing_noise_stddev_rad, non_negative());
  r.read("elevation_noise_stddev_rad", w.ranging.elevation_noise_stddev_rad, non_negative());
  r.read("dropout_probability", w.ranging.dropout_probability, closed(0.0, 1.0));
  r.read("update_period_s", w.ranging.update_period_s, non_negative());
  r.read("line_of_sight", w.ranging.line_of_sight);
  r.finish();
  u.read("target_detection_probability", w.target_detection_probability, closed(0.0, 1.0));
  Section rocks = u.child("rocks");
  rocks.read("min_height_m", w.min_rock_height_m, positive());
  rocks.read("max_height_m", w.max_rock_height_m, positive());
  rocks.finish();
  Section targets = u.child("targets");
  targets.read("min_height_m", w.min_target_height_m, non_negative());
  targets.read("max_height_m", w.max_target_height_m, non_negative());
  targets.finish();
  Section starts = u.child("start_depth");
  starts.read("min_m", w.min_start_depth_m, positive());
  starts.read("max_m", w.max_start_depth_m, positive());
  starts.finish();
  u.finish();
}

void read_scenario(Section& root, world::ScenarioConfig& sc) {
  root.read("robots", sc.robot_count, closed(1, 100000));
  root.read("targets", sc.target_count, closed(0, 100000));
  Section patches = root.child("target_patches");
  patches.read("count", sc.target_patches.count, closed(0, 100000));
  patches.read("radius_m", sc.target_patches.radius_m, left_open(0.0, 10000.0));
  patches.finish();
  root.read("dt_s", sc.dt_s, left_open(0.0, 1.0));
  root.read("max_time_s", sc.max_time_s, positive());

  Section arena = root.child("arena");
  arena.read("width_m", sc.arena.width_m, left_open(0.0, 10000.0));
  arena.read("height_m", sc.arena.height_m, left_open(0.0, 10000.0));
  arena.read("wall_thickness_m", sc.arena.wall_thickness_m, left_open(0.0, 10.0));
  arena.finish();

  Section obstacles = root.child("obstacles");
  obstacles.read("count", sc.obstacles.count, closed(0, 100000));
  obstacles.read("min_size_m", sc.obstacles.min_size_m, positive());
  obstacles.read("max_size_m", sc.obstacles.max_size_m, positive());
  obstacles.read("cylinder_fraction", sc.obstacles.cylinder_fraction, closed(0.0, 1.0));
  obstacles.read("clearance_m", sc.obstacles.clearance_m, non_negative());
  obstacles.read("max_attempts", sc.obstacles.max_attempts, closed(1, 1000000));
  obstacles.finish();

  read_placements(root.child("placements"), sc);
  const bool underwater = root.has("underwater");
  read_underwater(root.child("underwater"), sc.underwater, underwater);

  Section robot = root.child("robot");
  robot.read("radius_m", sc.robot.radius_m, left_open(0.0, 10.0));
  robot.read("max_speed_mps", sc.robot.max_speed_mps, left_open(0.0, 100.0));
  robot.read("max_turn_rate_radps", sc.robot.max_turn_rate_radps, left_open(0.0, 100.0));
  robot.read("wheel_base_m", sc.robot.wheel_base_m, left_open(0.0, 10.0));
  robot.finish();

  Section sensors = root.child("sensors");
  Section ir = sensors.child("ir");
  if (ir.has("angles_deg")) {
    std::vector<double> deg;
    ir.read("angles_deg", deg, closed(-360.0, 360.0));
    if (deg.empty()) ir.fail("angles_deg", "expected at least one sensor angle");
    sc.ir.angles_rad.clear();
    for (double d : deg) sc.ir.angles_rad.push_back(d * kDegToRad);
  } else {
    ir.raw("angles_deg");
  }
  read_degrees(ir, "aperture_deg", sc.ir.aperture_rad, closed(0.0, 360.0));
  ir.read("rays_per_sensor", sc.ir.rays_per_sensor, closed(1, 64));
  ir.read("max_range_m", sc.ir.max_range_m, left_open(0.0, 100.0));
  ir.read("noise_stddev_m", sc.ir.noise_stddev_m, non_negative());
  ir.finish();
  Section nb = sensors.child("neighbours");
  nb.read("range_m", sc.neighbours.range_m, non_negative());
  nb.read("range_noise_stddev_m", sc.neighbours.range_noise_stddev_m, non_negative());
  nb.read("bearing_noise_stddev_rad", sc.neighbours.bearing_noise_stddev_rad, non_negative());
  nb.read("line_of_sight", sc.neighbours.line_of_sight);
  nb.finish();
  Section tg = sensors.child("targets");
  tg.read("sensing_range_m", sc.targets.sensing_range_m, positive());
  tg.read("pheromone_radius_m", sc.targets.pheromone_radius_m, non_negative());
  tg.read("line_of_sight", sc.targets.line_of_sight);
  tg.read("pheromone_half_life_s", sc.targets.pheromone_half_life_s, non_negative());
  tg.read("regrow_s", sc.targets.regrow_s, non_negative());
  tg.finish();
  sensors.finish();
}

void read_controller(Section c, RunConfig& run) {
  agents::ControllerParams& p = run.controller;
  c.read("speed_mps", p.speed_mps, left_open(0.0, 100.0));
  c.read("max_turn_rate_radps", p.max_turn_rate_radps, left_open(0.0, 100.0));
  c.read("max_vertical_mps", p.max_vertical_mps, non_negative());
  c.read("heading_gain_per_s", p.heading_gain_per_s, positive());
  read_degrees(c, "align_tolerance_deg", p.align_tolerance_rad, left_open(0.0, 180.0));
  c.read("depth_margin_m", p.depth_margin_m, non_negative());
  c.read("survey_altitude_m", p.survey_altitude_m, non_negative());
  c.read("altitude_gain_per_s", p.altitude_gain_per_s, positive());

  Section st = c.child("steps");
  std::string generator(agents::to_string(p.steps.generator));
  st.read("generator", generator, {"mantegna", "cms", "power-law"});
  p.steps.generator = agents::step_generator_from_string(generator);
  if (st.has("alpha") && st.raw("alpha").IsScalar() && st.raw("alpha").Scalar() == "auto") {
    run.alpha_auto = true;
  } else {
    st.read("alpha", p.steps.alpha, left_open(0.0, 2.0));
  }
  st.read("mantegna_n", p.steps.mantegna_n, closed(1, 100000));
  st.read("mu", p.steps.mu, left_open(1.0, 10.0));
  st.read("power_law_min", p.steps.power_law_min, positive());
  st.read("power_law_max", p.steps.power_law_max, positive());
  st.read("length_unit_m", p.steps.length_unit_m, positive());
  // "diagonal": the arena's (params_for), so that a sweep over arena sizes keeps the cap's meaning.
  if (st.has("max_step_m") && st.raw("max_step_m").IsScalar() && st.raw("max_step_m").Scalar() == "diagonal")
    run.max_step_diagonal = true;
  else
    st.read("max_step_m", p.steps.max_step_m, positive());
  // Absent or "mean": the mean step of the Levy generator FL is compared with (controller_for).
  if (st.has("fixed_step_m") &&
      !(st.raw("fixed_step_m").IsScalar() && st.raw("fixed_step_m").Scalar() == "mean")) {
    st.read("fixed_step_m", p.steps.fixed_step_m, positive());
    run.fixed_step_given = true;
  }
  st.finish();

  Section turn = c.child("turn");
  std::string turn_model(agents::to_string(p.turn.model));
  turn.read("model", turn_model, {"gaussian", "uniform", "wrapped_cauchy"});
  p.turn.model = agents::turn_model_from_string(turn_model);
  turn.read("turn_rate_stddev_radps", p.turn.turn_rate_stddev_radps, non_negative());
  turn.read("turn_duration_s", p.turn.turn_duration_s, positive());
  turn.read("mean_cosine", p.turn.mean_cosine, internal::Range{0.0, 1.0, false, true});  // [0, 1)
  turn.finish();

  Section av = c.child("avoidance");
  av.read("ir_threshold_m", p.avoidance.ir_threshold_m, non_negative());
  read_degrees(av, "forward_half_angle_deg", p.avoidance.forward_half_angle_rad,
               left_open(0.0, 180.0));
  av.read("min_avoid_turn_rate_radps", p.avoidance.min_avoid_turn_rate_radps, non_negative());
  av.finish();

  Section pf = c.child("potential_field");
  pf.read("k_rep", p.potential_field.k_rep, non_negative());
  pf.read("rho0_m", p.potential_field.rho0_m, positive());
  pf.read("rho_min_m", p.potential_field.rho_min_m, positive());
  pf.read("mobility_mps_per_n", p.potential_field.mobility_mps_per_n, non_negative());
  pf.read("min_speed_mps", p.potential_field.min_speed_mps, non_negative());
  std::string neighbours(agents::to_string(p.potential_field.neighbours));
  pf.read("neighbours", neighbours, {"all", "nearest"});
  p.potential_field.neighbours = agents::field_neighbours_from_string(neighbours);
  std::string after(agents::to_string(p.potential_field.after));
  pf.read("after", after, {"fresh_step", "resume_step"});
  p.potential_field.after = agents::after_field_from_string(after);
  pf.finish();

  Section ph = c.child("pheromone");
  std::string model(agents::to_string(p.pheromone.model));
  ph.read("model", model, {"off", "avoid", "disperse", "decay", "reflect"});
  p.pheromone.model = agents::pheromone_model_from_string(model);
  // enabled: false (older files) is the model off; enabled: true keeps the model.
  bool enabled = true;
  ph.read("enabled", enabled);
  if (!enabled) p.pheromone.model = agents::PheromoneModel::kOff;
  ph.finish();

  Section ca = c.child("catching");
  ca.read("catch_range_m", p.catching.catch_range_m, positive());
  ca.read("approach_timeout_s", p.catching.approach_timeout_s, positive());
  ca.read("ignore_after_timeout_s", p.catching.ignore_after_timeout_s, non_negative());
  ca.finish();
  c.finish();
}

}  // namespace

ConfigError::ConfigError(const std::string& message) : std::runtime_error(message), problem_(message) {}

ConfigError::ConfigError(std::string_view file, int line, std::string_view key, std::string_view problem)
    : std::runtime_error(internal::located(file, line, key, problem)),
      key_(key),
      problem_(problem) {}

KeySetting parse_key_setting(std::string_view text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string_view::npos)
    throw ConfigError("", 0, "--set " + std::string(text),
                      "expected KEY=VALUE, e.g. controller.potential_field.k_rep=2");
  KeySetting s{internal::trimmed(text.substr(0, eq)), internal::trimmed(text.substr(eq + 1))};
  const std::string flag = "--set " + s.key;
  try {
    internal::split_key_path(s.key);
  } catch (const ConfigError& e) {
    throw ConfigError("", 0, flag, e.problem());
  }
  if (s.value.empty()) throw ConfigError("", 0, flag, "expected a value after '=' (YAML: 2, cms, [1, 2], {a: 1})");
  setting_value(s);
  return s;
}

namespace {

// The whole file after its keys are checked and the settings applied.
RunConfig read_run(const YAML::Node& doc, const std::shared_ptr<const std::string>& file) {
  RunConfig run;
  run.source = *file;
  Section root(doc, file, "");
  root.read("seed", run.seed);
  std::string strategy(agents::to_string(run.strategy));
  root.read("strategy", strategy, agents::strategy_names());
  run.strategy = agents::strategy_from_string(strategy);
  read_scenario(root, run.scenario);
  root.read("control_period_steps", run.control_period_steps, closed(1, 1000));
  Section lock = root.child("lockstep");
  lock.read("discovery_timeout_s", run.lockstep.discovery_timeout_s, left_open(0.0, 86400.0));
  lock.read("step_deadline_s", run.lockstep.step_deadline_s, left_open(0.0, 3600.0));
  lock.read("beacon_timeout_s", run.lockstep.beacon_timeout_s, left_open(0.0, 3600.0));
  lock.read("resend_after_s", run.lockstep.resend_after_s, left_open(0.0, 60.0));
  lock.read("robots_per_topic", run.lockstep.robots_per_topic, closed(1, 100000));
  lock.read("actuation_delay_steps", run.actuation_delay_steps, closed(0, kMaxActuationDelaySteps));
  lock.finish();
  read_controller(root.child("controller"), run);
  root.raw("name");         // free text for people
  root.raw("description");  // free text for people
  root.finish();
  // The body's layout is the truth the brain reads its IR vector against.
  run.controller.ir_angles_rad = run.scenario.ir.angles_rad;
  try {
    validate(run);
  } catch (const ConfigError& e) {
    throw ConfigError(*file, 0, "", e.what());
  }
  return run;
}

}  // namespace

RunConfig parse_run_config(std::string_view yaml, std::string_view source_name,
                           const std::vector<KeySetting>& settings) {
  auto file = std::make_shared<const std::string>(source_name);
  YAML::Node doc = internal::load_document(yaml, *file);
  // Before the settings: a key the file gives twice is the file's error, not the setting's.
  internal::check_unique_keys(doc, *file, "");
  std::vector<std::string> keys;
  for (const KeySetting& s : settings) {
    keys.push_back(s.key);
    try {
      internal::set_key_path(doc, s.key, setting_value(s));
    } catch (const ConfigError& e) {
      throw ConfigError("", 0, "--set " + s.key, e.problem());
    }
  }
  try {
    RunConfig run = read_run(doc, file);
    run.source_hash = hash_name(yaml);
    run.settings = settings;
    return run;
  } catch (const ConfigError& e) {
    const int i = error_key_index(e, keys);
    if (i < 0) throw;
    const std::string& key = keys[static_cast<std::size_t>(i)];
    throw ConfigError("", 0, "--set " + key,
                      (e.key().empty() || e.key() == key ? "" : e.key() + ": ") + e.problem());
  }
}

RunConfig load_run_config(const std::filesystem::path& path, const std::vector<KeySetting>& settings) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path.string() + ": cannot open the scenario file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_run_config(text.str(), path.string(), settings);
}

int error_key_index(const ConfigError& error, const std::vector<std::string>& keys) {
  const std::string& ek = error.key();
  auto starts = [](const std::string& s, const std::string& prefix) {
    return s.size() > prefix.size() && s.compare(0, prefix.size(), prefix) == 0 &&
           (s[prefix.size()] == '.' || s[prefix.size()] == '[');
  };
  if (!ek.empty()) {
    for (std::size_t i = 0; i < keys.size(); ++i)
      if (ek == keys[i] || starts(ek, keys[i]) || starts(keys[i], ek)) return static_cast<int>(i);
    return -1;
  }
  // A constraint between keys names them in its text, the agents' checks without the first
  // component ("potential_field.rho_min_m"): try each key, then its shorter dotted tails.
  // A one-word tail counts only as the head of a longer path ("potential_field.rho_min_m").
  const std::string& text = error.problem();
  auto names = [&text](const std::string& k, bool path_only) {
    auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
    for (std::size_t p = text.find(k); p != std::string::npos; p = text.find(k, p + 1)) {
      const std::size_t end = p + k.size();
      const bool left = p == 0 || (!word(text[p - 1]) && text[p - 1] != '.');
      const bool right = end == text.size() || !word(text[end]);
      const bool path = end + 1 < text.size() && text[end] == '.' && word(text[end + 1]);
      if (left && right && (!path_only || path)) return true;
    }
    return false;
  };
  for (std::size_t i = 0; i < keys.size(); ++i)
    if (names(keys[i], false)) return static_cast<int>(i);
  for (std::size_t i = 0; i < keys.size(); ++i)
    for (std::size_t dot = keys[i].find('.'); dot != std::string::npos; dot = keys[i].find('.', dot + 1)) {
      const std::string tail = keys[i].substr(dot + 1);
      if (names(tail, tail.find('.') == std::string::npos)) return static_cast<int>(i);
    }
  return -1;
}

void validate(const RunConfig& run) {
  try {
    run.scenario.validate();
    agents::validate(controller_for(run));
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  const auto& c = run.controller;
  const auto& sc = run.scenario;
  if (c.catching.catch_range_m > sc.targets.sensing_range_m)
    throw ConfigError("controller.catching.catch_range_m (" + std::to_string(c.catching.catch_range_m) +
                      ") must not exceed sensors.targets.sensing_range_m (" +
                      std::to_string(sc.targets.sensing_range_m) + ")");
  if (sc.underwater.enabled && c.potential_field.rho0_m > sc.underwater.ranging.range_m)
    throw ConfigError("controller.potential_field.rho0_m must not exceed underwater.ranging.range_m: "
                      "a neighbour beyond the sensor's range cannot be felt");
  if (!sc.underwater.enabled && c.potential_field.rho0_m > sc.neighbours.range_m)
    throw ConfigError("controller.potential_field.rho0_m must not exceed sensors.neighbours.range_m: "
                      "a neighbour beyond the sensor's range cannot be felt");
  if (c.pheromone.model == agents::PheromoneModel::kDecay && !(sc.targets.pheromone_half_life_s > 0.0))
    throw ConfigError("controller.pheromone.model: decay needs sensors.targets.pheromone_half_life_s > 0 "
                      "(the signal's half-life, in seconds)");
  if (sc.underwater.enabled && c.survey_altitude_m > 0.0 &&
      c.survey_altitude_m + c.depth_margin_m >= sc.underwater.depth_m)
    throw ConfigError("controller.survey_altitude_m plus controller.depth_margin_m must be less than "
                      "underwater.depth_m: the AUVs would hold an altitude inside the surface's margin");
  if (c.speed_mps > sc.robot.max_speed_mps)
    throw ConfigError("controller.speed_mps must not exceed robot.max_speed_mps");
  if (c.avoidance.ir_threshold_m > sc.ir.max_range_m)
    throw ConfigError("controller.avoidance.ir_threshold_m must not exceed sensors.ir.max_range_m");
}

uint64_t run_hash(const RunConfig& run) {
  const auto& sc = run.scenario;
  uint64_t h = mix64(run.source_hash);
  auto add = [&h](uint64_t v) { h = mix64(h ^ v); };
  auto add_double = [&add](double v) {
    uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    add(bits);
  };
  add(run.seed);
  add(static_cast<uint64_t>(run.strategy));
  add(static_cast<uint64_t>(sc.robot_count));
  add(static_cast<uint64_t>(sc.target_count));
  add_double(sc.max_time_s);
  add_double(sc.dt_s);
  add(static_cast<uint64_t>(run.control_period_steps));
  // Only when set: every run without a delay keeps its hash.
  if (run.actuation_delay_steps != 0) add(0xde1a7000u + static_cast<uint64_t>(run.actuation_delay_steps));
  for (const KeySetting& s : run.settings) {
    add(hash_name(s.key));
    add(hash_name(s.value));
  }
  // Only with a brain given: every run without one keeps its hash.
  // The file's text and the class, not the path: a bridged robot's copy elsewhere is the same.
  if (!run.brain.empty()) {
    add(hash_name(run.brain.substr(run.brain.rfind(':') + 1)));
    add(run.brain_file_hash);
  }
  return h;
}

namespace {

// An auto alpha resolved from target density (targets per arena area or volume) and r_v.
void resolve_auto_alpha(const RunConfig& run, agents::ControllerParams& p) {
  if (!run.alpha_auto || !agents::is_levy(p.steps.generator)) return;
  const auto& sc = run.scenario;
  const double area = sc.arena.width_m * sc.arena.height_m;
  const double r_v = sc.targets.sensing_range_m;
  const double lambda =
      p.three_d ? agents::mean_free_path_3d(std::max(sc.target_count, 1) / (area * sc.underwater.depth_m), r_v)
                : agents::mean_free_path_2d(std::max(sc.target_count, 1) / area, r_v);
  const agents::ExponentChoice choice = agents::optimal_exponent(lambda, r_v);
  p.steps.alpha = choice.alpha;
  p.steps.mu = choice.mu;
}

// The run's params for strategy s: the walk's geometry from the scenario (the one place three_d
// is derived) and an auto alpha resolved for it.
agents::ControllerParams params_for(const RunConfig& run, agents::Strategy s) {
  agents::ControllerParams p = agents::apply_strategy(run.controller, s);
  p.three_d = run.scenario.underwater.enabled;
  if (run.max_step_diagonal) {
    const auto& a = run.scenario.arena;
    const double depth = p.three_d ? run.scenario.underwater.depth_m : 0.0;
    p.steps.max_step_m = std::sqrt(a.width_m * a.width_m + a.height_m * a.height_m + depth * depth);
  }
  resolve_auto_alpha(run, p);
  return p;
}

}  // namespace

agents::ControllerParams levy_controller_for(const RunConfig& run) {
  return params_for(run, agents::Strategy::kLevy);
}

agents::ControllerParams controller_for(const RunConfig& run) {
  agents::ControllerParams p = params_for(run, run.strategy);
  // A fair baseline: FL, CRW and BW walk the mean step of the Levy walk they are compared with
  // (PAPER-NOTES), unless fixed_step_m is given.
  if ((p.steps.generator == agents::StepGenerator::kFixed ||
       p.steps.generator == agents::StepGenerator::kExponential) &&
      !run.fixed_step_given)
    p.steps.fixed_step_m = agents::mean_step_m(levy_controller_for(run).steps);
  return p;
}

}  // namespace levyswarm::config
