#include "levyswarm/config/loader.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

namespace levyswarm::config {
namespace {

// The message of the ConfigError that parsing text gives, or "" if it parses.
std::string error_of(const std::string& yaml) {
  try {
    parse_run_config(yaml, "bad.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Loader, PaperScenarioLoadsWithThePapersValues) {
  const RunConfig run = load_run_config(LEVYSWARM_CONFIG_DIR "/paper.yaml");
  EXPECT_EQ(run.scenario.robot_count, 10);
  EXPECT_EQ(run.scenario.target_count, 8);
  EXPECT_EQ(run.strategy, agents::Strategy::kLevyApf);
  EXPECT_DOUBLE_EQ(run.scenario.arena.width_m, 20.0);
  EXPECT_DOUBLE_EQ(run.scenario.arena.height_m, 20.0);
  EXPECT_DOUBLE_EQ(run.controller.speed_mps, 0.6);
  EXPECT_EQ(run.controller.steps.mantegna_n, 100);
  ASSERT_EQ(run.scenario.ir.angles_rad.size(), 6u);
  EXPECT_NEAR(run.scenario.ir.angles_rad[1], M_PI / 3, 1e-12);
  EXPECT_EQ(run.controller.ir_angles_rad, run.scenario.ir.angles_rad);
  EXPECT_TRUE(controller_for(run).potential_field.enabled);
}

TEST(Loader, EmptyFileGivesDefaults) {
  const RunConfig run = parse_run_config("{}", "empty.yaml");
  EXPECT_EQ(run.scenario.robot_count, world::ScenarioConfig{}.robot_count);
  EXPECT_EQ(run.seed, 1u);
}

TEST(Loader, LockstepLimitsAreRead) {
  const RunConfig run = parse_run_config(
      "lockstep: {resend_after_s: 0.2, step_deadline_s: 3}\n", "lockstep.yaml");
  EXPECT_DOUBLE_EQ(run.lockstep.resend_after_s, 0.2);
  EXPECT_DOUBLE_EQ(run.lockstep.step_deadline_s, 3.0);
  EXPECT_DOUBLE_EQ(parse_run_config("{}", "empty.yaml").lockstep.resend_after_s, 0.05);
}

TEST(Loader, RobotsPerTopicIsReadAndChangesTheRunHash) {
  const RunConfig one = parse_run_config("{}", "a.yaml");
  EXPECT_EQ(one.lockstep.robots_per_topic, 1);
  const RunConfig thirty = parse_run_config("{}", "a.yaml", {parse_key_setting("lockstep.robots_per_topic=30")});
  EXPECT_EQ(thirty.lockstep.robots_per_topic, 30);
  // Processes of one run must agree on it: their topics differ.
  EXPECT_NE(run_hash(thirty), run_hash(one));
}

TEST(Loader, TheActuationDelayIsReadCheckedAndInTheRunHashOnlyWhenSet) {
  const RunConfig none = parse_run_config("{}", "a.yaml");
  EXPECT_EQ(none.actuation_delay_steps, 0);
  const RunConfig zero = parse_run_config("{}", "a.yaml", {parse_key_setting("lockstep.actuation_delay_steps=0")});
  const RunConfig two = parse_run_config("{}", "a.yaml", {parse_key_setting("lockstep.actuation_delay_steps=2")});
  EXPECT_EQ(two.actuation_delay_steps, 2);
  EXPECT_NE(run_hash(two), run_hash(zero));
  RunConfig by_hand = none;
  by_hand.actuation_delay_steps = 2;
  EXPECT_NE(run_hash(by_hand), run_hash(none)) << "a delay set in code is in the hash too";
  for (const char* bad : {"-1", "33", "1.5", "x"})
    EXPECT_THROW(parse_run_config(std::string("lockstep: {actuation_delay_steps: ") + bad + "}\n", "b.yaml"),
                 ConfigError)
        << bad;
}

TEST(Loader, StrategyDecidesGeneratorAndField) {
  RunConfig run = parse_run_config("strategy: fixed\ncontroller: {steps: {generator: cms}}", "a");
  EXPECT_EQ(controller_for(run).steps.generator, agents::StepGenerator::kFixed);
  EXPECT_FALSE(controller_for(run).potential_field.enabled);
  run.strategy = agents::Strategy::kLevy;
  EXPECT_EQ(controller_for(run).steps.generator, agents::StepGenerator::kCms);
}

TEST(Loader, AutoAlphaUsesEquations3To5) {
  const RunConfig run = parse_run_config(
      "targets: 8\narena: {width_m: 20, height_m: 20}\nsensors: {targets: {sensing_range_m: 1.0}}\n"
      "controller: {steps: {alpha: auto}}",
      "auto.yaml");
  EXPECT_TRUE(run.alpha_auto);
  // lambda = 1 / (2 r_v rho) = 25 m; delta = 1 / ln(25)^2; alpha = 1 - delta.
  const double delta = 1.0 / std::pow(std::log(25.0), 2);
  EXPECT_NEAR(controller_for(run).steps.alpha, 1.0 - delta, 1e-12);
}

TEST(Loader, FixedLengthWalksTheLevyMeanStepUnlessGiven) {
  RunConfig run = parse_run_config("strategy: fixed\n", "fl.yaml");
  EXPECT_FALSE(run.fixed_step_given);
  const agents::ControllerParams fl = controller_for(run);
  ASSERT_EQ(fl.steps.generator, agents::StepGenerator::kFixed);
  EXPECT_EQ(fl.steps.fixed_step_m, agents::mean_step_m(levy_controller_for(run).steps));
  EXPECT_GT(fl.steps.fixed_step_m, 2.0) << "the capped Cauchy walk's mean is 2.77 m";
  // "mean" says the same; a number overrides; a Levy strategy is untouched.
  EXPECT_EQ(controller_for(parse_run_config("strategy: fixed\ncontroller: {steps: {fixed_step_m: mean}}\n", "m.yaml"))
                .steps.fixed_step_m,
            fl.steps.fixed_step_m);
  run = parse_run_config("strategy: fixed\ncontroller: {steps: {fixed_step_m: 1.5}}\n", "n.yaml");
  EXPECT_TRUE(run.fixed_step_given);
  EXPECT_EQ(controller_for(run).steps.fixed_step_m, 1.5);
  // The mean follows the Levy walk FL is compared with: a larger cap, a longer mean.
  const double capped = controller_for(parse_run_config(
      "strategy: fixed\ncontroller: {steps: {max_step_m: 5}}\n", "c.yaml")).steps.fixed_step_m;
  EXPECT_LT(capped, fl.steps.fixed_step_m);
  EXPECT_NE(error_of("controller: {steps: {fixed_step_m: average}}\n"), "");
}

TEST(Loader, PheromoneModelsAndTheOldSwitch) {
  EXPECT_EQ(parse_run_config("", "e.yaml").controller.pheromone.model, agents::PheromoneModel::kDisperse);
  EXPECT_EQ(parse_run_config("controller: {pheromone: {model: avoid}}\n", "a.yaml").controller.pheromone.model,
            agents::PheromoneModel::kAvoid);
  EXPECT_EQ(parse_run_config("controller: {pheromone: {enabled: false}}\n", "o.yaml").controller.pheromone.model,
            agents::PheromoneModel::kOff);
  EXPECT_NE(error_of("controller: {pheromone: {model: attract}}\n").find("controller.pheromone.model"),
            std::string::npos);
  // decay needs the signal's half-life.
  const std::string decay = error_of("controller: {pheromone: {model: decay}}\n");
  EXPECT_NE(decay.find("pheromone_half_life_s"), std::string::npos) << decay;
  EXPECT_EQ(error_of("controller: {pheromone: {model: decay}}\n"
                     "sensors: {targets: {pheromone_half_life_s: 60}}\n"),
            "");
  // k_rep = 0 is allowed (the field switched off), a negative one is not.
  EXPECT_EQ(error_of("controller: {potential_field: {k_rep: 0}}\n"), "");
  EXPECT_NE(error_of("controller: {potential_field: {k_rep: -1}}\n"), "");
}

TEST(Loader, TheStepCapCanBeTheArenasDiagonal) {
  const auto big = parse_run_config("arena: {width_m: 50, height_m: 30}\ncontroller: {steps: {max_step_m: diagonal}}\n",
                                    "d.yaml");
  EXPECT_TRUE(big.max_step_diagonal);
  EXPECT_DOUBLE_EQ(controller_for(big).steps.max_step_m, std::sqrt(50.0 * 50.0 + 30.0 * 30.0));
  // FL's default step, the Levy walk's mean, is the mean under that cap too.
  RunConfig fl = big;
  fl.strategy = agents::Strategy::kFixed;
  agents::StepLengthParams capped = controller_for(big).steps;
  EXPECT_DOUBLE_EQ(controller_for(fl).steps.fixed_step_m, agents::mean_step_m(capped));
  EXPECT_EQ(parse_run_config("", "e.yaml").controller.steps.max_step_m, 28.28) << "a number otherwise";
  EXPECT_NE(error_of("controller: {steps: {max_step_m: long}}\n").find("max_step_m"), std::string::npos);
}

TEST(Loader, TheDeparturesRulesAreKeys) {
  const auto defaults = parse_run_config("", "e.yaml").controller;
  EXPECT_EQ(defaults.turn.model, agents::TurnModel::kGaussian);
  EXPECT_EQ(defaults.potential_field.neighbours, agents::FieldNeighbours::kAll);
  EXPECT_EQ(defaults.potential_field.after, agents::AfterField::kFreshStep);
  const auto set = parse_run_config(
      "controller: {turn: {model: uniform}, potential_field: {neighbours: nearest, after: resume_step}}\n",
      "d.yaml").controller;
  EXPECT_EQ(set.turn.model, agents::TurnModel::kUniform);
  EXPECT_EQ(set.potential_field.neighbours, agents::FieldNeighbours::kNearest);
  EXPECT_EQ(set.potential_field.after, agents::AfterField::kResumeStep);
  for (const char* bad : {"controller: {turn: {model: levy}}\n", "controller: {potential_field: {neighbours: sum}}\n",
                          "controller: {potential_field: {after: resume}}\n"}) {
    const std::string e = error_of(bad);
    EXPECT_NE(e.find("bad.yaml:1"), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
}

TEST(Loader, TargetPatchesAndTheSurveyAltitudeAreKeys) {
  const auto d = parse_run_config("", "e.yaml");
  EXPECT_EQ(d.scenario.target_patches.count, 0) << "uniform by default";
  EXPECT_EQ(d.controller.survey_altitude_m, 0.0) << "the free 3D walk by default";
  const auto set = parse_run_config("target_patches: {count: 2, radius_m: 3}\n", "p.yaml");
  EXPECT_EQ(set.scenario.target_patches.count, 2);
  EXPECT_EQ(set.scenario.target_patches.radius_m, 3.0);
  for (const char* bad : {"target_patches: {count: -1}\n", "target_patches: {radius_m: 0}\n",
                          "target_patches: {size: 2}\n"}) {
    const std::string e = error_of(bad);
    EXPECT_NE(e.find("bad.yaml:1"), std::string::npos) << e;
    EXPECT_NE(e.find("target_patches."), std::string::npos) << e;
  }
  const std::string flat = error_of("controller: {survey_altitude_m: 1}\n");
  EXPECT_NE(flat.find("survey_altitude_m"), std::string::npos) << flat;
  // In the water, the altitude must leave the surface's margin free.
  const std::string wet = "underwater: {depth_m: 5}\ncontroller: {depth_margin_m: 0.8, survey_altitude_m: ";
  EXPECT_EQ(parse_run_config(wet + "4.1}\n", "w.yaml").controller.survey_altitude_m, 4.1);
  const std::string shallow = error_of(wet + "4.2}\n");
  EXPECT_NE(shallow.find("underwater.depth_m"), std::string::npos) << shallow;
}

TEST(Loader, ExplicitPlacements) {
  const RunConfig run = parse_run_config(R"(
robots: 2
targets: 1
obstacles: {count: 0}
placements:
  obstacles: [{shape: cylinder, x_m: 5, y_m: 5, radius_m: 0.5}, {x_m: 10, y_m: 3, half_x_m: 1, half_y_m: 0.2, yaw_deg: 90}]
  targets: [{x_m: 15, y_m: 15}]
  robots: [{x_m: 2, y_m: 2, yaw_deg: 45}]
)",
                                         "placed.yaml");
  ASSERT_EQ(run.scenario.explicit_obstacles.size(), 2u);
  EXPECT_EQ(run.scenario.explicit_obstacles[0].kind, world::ShapeKind::kCylinder);
  EXPECT_EQ(run.scenario.explicit_obstacles[1].kind, world::ShapeKind::kBox);
  EXPECT_NEAR(run.scenario.explicit_obstacles[1].yaw_rad, M_PI / 2, 1e-12);
  ASSERT_EQ(run.scenario.explicit_targets.size(), 1u);
  EXPECT_DOUBLE_EQ(run.scenario.explicit_targets[0].x_m, 15.0);
  ASSERT_EQ(run.scenario.explicit_robots.size(), 1u);
  EXPECT_NEAR(run.scenario.explicit_robots[0].yaw_rad, M_PI / 4, 1e-12);
  EXPECT_TRUE(run.scenario.robots_clear_of_targets);
  EXPECT_FALSE(parse_run_config("placements: {robots_clear_of_targets: false}", "p.yaml")
                   .scenario.robots_clear_of_targets);
}

struct BadCase {
  const char* yaml;
  const char* must_contain[3];
};

TEST(Loader, EachBadFileGivesOneClearLine) {
  const BadCase cases[] = {
      {"robots: 10\nrobtos: 3\n", {"bad.yaml:2", "robtos", "unknown key"}},
      {"robots: ten\n", {"bad.yaml:1", "robots", "an integer in [1, 100000]"}},
      {"robots: 0\n", {"robots", "an integer in [1, 100000]", "got 0"}},
      {"robots: 2.5\n", {"robots", "an integer", "2.5"}},
      {"dt_s: -0.1\n", {"dt_s", "(0, 1]", "-0.1"}},
      {"arena: {width_m: big}\n", {"arena.width_m", "a number in (0, 10000]", "big"}},
      {"arena: 20\n", {"arena", "mapping", "bad.yaml:1"}},
      {"arena: {depth_m: 3}\n", {"arena.depth_m", "unknown key", "width_m"}},
      {"strategy: random\n", {"strategy", "levy+apf, levy, fixed, brownian, crw, ballistic", "random"}},
      {"controller: {steps: {alpha: 2.5}}\n", {"controller.steps.alpha", "(0, 2]", "2.5"}},
      {"controller: {steps: {generator: gauss}}\n", {"controller.steps.generator", "mantegna", "gauss"}},
      {"controller: {pheromone: {enabled: maybe}}\n", {"controller.pheromone.enabled", "true or false", "maybe"}},
      {"sensors: {ir: {angles_deg: [0, x]}}\n", {"sensors.ir.angles_deg", "item 1", "x"}},
      {"sensors: {ir: {angles_deg: 7}}\n", {"sensors.ir.angles_deg", "list", "bad.yaml:1"}},
      {"placements: {robots: [{x_m: 1, w_m: 2}]}\n", {"placements.robots[0].w_m", "unknown key", "x_m"}},
      {"underwater: {vehicle: submarine}\n", {"underwater.vehicle", "swarm-auv, bluerov2-heavy", "submarine"}},
      {"underwater: {ranging: {dropout_probability: 2}}\n",
       {"underwater.ranging.dropout_probability", "[0, 1]", "2"}},
      {"underwater: {vehicle: {added_mass: [1, 2]}}\n", {"underwater.vehicle.added_mass", "list of 6", "bad.yaml"}},
      {"underwater: {depth_m: 10, water: {current: {gauss_markov_tau: 3}}}\n",
       {"underwater.water.current.gauss_markov_tau", "unknown key", "gauss_markov_time_s"}},
      {"underwater: {depth_m: 10, start_depth: {min_m: 2, max_m: 12}}\n", {"start_depth", "depth_m", "bad.yaml"}},
      {"placements: {obstacles: [{shape: cone}]}\n", {"placements.obstacles[0].shape", "box, cylinder", "cone"}},
      {"robots: [1, 2\n", {"bad.yaml", "not valid YAML", ""}},
      {"controller: {catching: {catch_range_m: 2}}\nsensors: {targets: {sensing_range_m: 1}}\n",
       {"bad.yaml", "catch_range_m", "sensing_range_m"}},
      {"controller: {speed_mps: 5}\n", {"bad.yaml", "speed_mps", "max_speed_mps"}},
      {"seed: -3\n", {"seed", "non-negative integer", "-3"}},
      {"lockstep: {resend_after_s: 0}\n", {"lockstep.resend_after_s", "(0, 60]", "0"}},
      {"lockstep: {robots_per_topic: 0}\n", {"bad.yaml", "lockstep.robots_per_topic", "[1, 100000]"}},
      {"lockstep: {robots_per_topic: 2.5}\n", {"bad.yaml", "lockstep.robots_per_topic", "2.5"}},
  };
  for (const BadCase& c : cases) {
    const std::string msg = error_of(c.yaml);
    ASSERT_FALSE(msg.empty()) << "accepted: " << c.yaml;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
    for (const char* part : c.must_contain)
      EXPECT_NE(msg.find(part), std::string::npos) << "'" << part << "' not in: " << msg;
  }
}

TEST(Loader, AKeyGivenTwiceNamesItsSecondLine) {
  // yaml-cpp keeps both and reads the first: "robots: 10" then "robots: 12" ran with 10.
  EXPECT_EQ(error_of("robots: 10\nrobots: 12\n"),
            "bad.yaml:2: robots: key given twice in one mapping (first on line 1)");
  const BadCase cases[] = {
      {"controller:\n  steps:\n    alpha: 1\n    mu: 2\n    alpha: 1.5\n",
       {"bad.yaml:5: controller.steps.alpha", "given twice", "line 3"}},
      {"placements:\n  targets:\n    - {x_m: 1, x_m: 2}\n", {"bad.yaml:3: placements.targets[0].x_m", "given twice", ""}},
      {"arena: {width_m: 20}\narena: {height_m: 20}\n", {"bad.yaml:2: arena", "given twice", "line 1"}},
  };
  for (const BadCase& c : cases) {
    const std::string msg = error_of(c.yaml);
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    for (const char* part : c.must_contain)
      EXPECT_NE(msg.find(part), std::string::npos) << "'" << part << "' not in: " << msg;
  }
  // The same key in two mappings is not a repeat.
  EXPECT_EQ(error_of("robot: {max_turn_rate_radps: 3}\ncontroller: {max_turn_rate_radps: 2}\n"), "");
}

TEST(Loader, ErrorsCarryTheirKeyAndProblem) {
  try {
    parse_run_config("arena: {width_m: -1}\n", "bad.yaml");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "arena.width_m");
    EXPECT_EQ(e.problem(), "expected a number in (0, 10000], got -1");
    EXPECT_EQ(std::string(e.what()), "bad.yaml:1: arena.width_m: " + e.problem());
  }
  const ConfigError plain("something is wrong");
  EXPECT_EQ(plain.key(), "");
  EXPECT_EQ(plain.problem(), "something is wrong");
}

// The message of the ConfigError that parsing with settings gives, or "" if it parses.
std::string set_error_of(const std::string& yaml, const std::vector<KeySetting>& settings) {
  try {
    parse_run_config(yaml, "base.yaml", settings);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Loader, SettingsApplyToTheYamlBeforeItIsRead) {
  const RunConfig paper = load_run_config(LEVYSWARM_CONFIG_DIR "/paper.yaml");
  const RunConfig set = load_run_config(LEVYSWARM_CONFIG_DIR "/paper.yaml",
                                        {{"controller.potential_field.k_rep", "2"},
                                         {"sensors.targets.pheromone_radius_m", "1.5"},
                                         {"controller.steps.generator", "cms"},
                                         {"robots", "4"},
                                         {"robots", "5"}});  // the later one wins
  EXPECT_NE(paper.controller.potential_field.k_rep, 2.0);
  EXPECT_DOUBLE_EQ(set.controller.potential_field.k_rep, 2.0);
  EXPECT_DOUBLE_EQ(set.scenario.targets.pheromone_radius_m, 1.5);
  EXPECT_EQ(set.controller.steps.generator, agents::StepGenerator::kCms);
  EXPECT_EQ(set.scenario.robot_count, 5);
  EXPECT_EQ(set.controller.steps.mantegna_n, paper.controller.steps.mantegna_n) << "the rest is the file's";
  EXPECT_EQ(set.settings.size(), 5u);
  // Absent maps are created; a whole flow value replaces the key's.
  const RunConfig empty = parse_run_config("{}", "empty.yaml", {{"controller.potential_field.k_rep", "3"}});
  EXPECT_DOUBLE_EQ(empty.controller.potential_field.k_rep, 3.0);
  const RunConfig map = parse_run_config("", "empty.yaml", {{"arena", "{width_m: 30, height_m: 10}"}});
  EXPECT_DOUBLE_EQ(map.scenario.arena.width_m, 30.0);
  EXPECT_DOUBLE_EQ(map.scenario.arena.height_m, 10.0);
}

TEST(Loader, SettingsEnterTheRunHash) {
  const std::string file = LEVYSWARM_CONFIG_DIR "/paper.yaml";
  const uint64_t plain = run_hash(load_run_config(file));
  const uint64_t k2 = run_hash(load_run_config(file, {{"controller.potential_field.k_rep", "2"}}));
  const uint64_t k3 = run_hash(load_run_config(file, {{"controller.potential_field.k_rep", "3"}}));
  EXPECT_NE(plain, k2);
  EXPECT_NE(k2, k3);
  EXPECT_EQ(k2, run_hash(load_run_config(file, {{"controller.potential_field.k_rep", "2"}})));
  EXPECT_EQ(plain, run_hash(load_run_config(file, {})));
}

TEST(Loader, ParsesKeySettings) {
  const KeySetting a = parse_key_setting("controller.potential_field.k_rep=2");
  EXPECT_EQ(a.key, "controller.potential_field.k_rep");
  EXPECT_EQ(a.value, "2");
  const KeySetting b = parse_key_setting(" arena = {width_m: 30, height_m: 10} ");
  EXPECT_EQ(b.key, "arena");
  EXPECT_EQ(b.value, "{width_m: 30, height_m: 10}");
  EXPECT_EQ(parse_key_setting("description=a=b").value, "a=b") << "split at the first '='";
  const std::pair<const char*, const char*> bad[] = {
      {"robots", "--set robots: expected KEY=VALUE"},
      {"a..b=1", "--set a..b: expected a dotted key"},
      {"=1", "expected a dotted key"},
      {"robots=", "--set robots: expected a value"},
      {"robots=[1,", "--set robots: '[1,' is not valid YAML"},
      {"arena={width_m: 1, width_m: 2}", "--set arena: width_m: key given twice"},
  };
  for (const auto& [text, part] : bad) {
    try {
      parse_key_setting(text);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const ConfigError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
      EXPECT_NE(msg.find(part), std::string::npos) << "'" << part << "' not in: " << msg;
    }
  }
}

TEST(Loader, ABadSettingIsOneLineNamingIt) {
  EXPECT_EQ(set_error_of("{}", {{"controller.potential_field.k_rep", "-1"}}),
            "--set controller.potential_field.k_rep: expected a number >= 0, got -1");
  const std::pair<KeySetting, const char*> cases[] = {
      {{"controller.potential_field.k_rpe", "1"}, "--set controller.potential_field.k_rpe: unknown key (allowed here: after, k_rep"},
      {{"controller.nowhere.k_rep", "1"}, "--set controller.nowhere.k_rep: controller.nowhere: unknown key"},
      {{"robots", "many"}, "--set robots: expected an integer in [1, 100000], got 'many'"},
      {{"robots.x", "1"}, "--set robots.x: robots holds a value, not a mapping"},
      {{"controller.catching.catch_range_m", "5"}, "--set controller.catching.catch_range_m: controller.catching.catch_range_m ("},
      {{"controller.potential_field", "{rho_min_m: 5}"}, "--set controller.potential_field: potential_field.rho_min_m must be below"},
      {{"arena", "{width_m: 30, depth_m: 2}"}, "--set arena: arena.depth_m: unknown key"},
  };
  for (const auto& [setting, expected] : cases) {
    const std::string msg = set_error_of("robots: 3\n", {{"seed", "4"}, setting});
    EXPECT_EQ(msg.rfind(expected, 0), 0u) << "expected '" << expected << "...', got: " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
  // An error of the file itself still names the file and its line, not a setting.
  EXPECT_EQ(set_error_of("robots: 3\nrobots: 0\n", {{"seed", "4"}}).rfind("base.yaml:2: robots", 0), 0u);
  EXPECT_EQ(set_error_of("targets: -1\n", {{"controller.potential_field.k_rep", "2"}}).rfind("base.yaml:1: targets", 0), 0u);
}

TEST(Loader, ErrorKeyIndexFindsTheKeyAnErrorIsAbout) {
  const std::vector<std::string> keys = {"robots", "controller.potential_field", "sensors.targets.pheromone_radius_m"};
  EXPECT_EQ(error_key_index(ConfigError("f", 1, "robots", "x"), keys), 0);
  EXPECT_EQ(error_key_index(ConfigError("f", 1, "controller.potential_field.k_rep", "x"), keys), 1);  // inside
  EXPECT_EQ(error_key_index(ConfigError("f", 1, "sensors.targets", "x"), keys), 2);  // holds it
  EXPECT_EQ(error_key_index(ConfigError("f", 1, "sensors.targets_x", "x"), keys), -1);
  EXPECT_EQ(error_key_index(ConfigError("f", 1, "controller", "x"), keys), 1);
  EXPECT_EQ(error_key_index(ConfigError("f", 1, "targets", "x"), keys), -1);
  // No key: the one its text names, whole words only, then by dotted tail.
  EXPECT_EQ(error_key_index(ConfigError("sensors.targets.pheromone_radius_m must be small"), keys), 2);
  EXPECT_EQ(error_key_index(ConfigError("too many robots for the arena"), keys), 0);
  EXPECT_EQ(error_key_index(ConfigError("robots_x is wrong"), keys), -1);
  EXPECT_EQ(error_key_index(ConfigError("targets.pheromone_radius_m must be small"), keys), 2);
  EXPECT_EQ(error_key_index(ConfigError("nothing named"), keys), -1);
  EXPECT_EQ(error_key_index(ConfigError("potential_field.rho_min_m must be below rho0_m"), keys), 1);
  EXPECT_EQ(error_key_index(ConfigError("the potential_field is off"), keys), -1) << "a one-word tail alone";
}

TEST(Loader, UnderwaterScenarioSwitchesWorldAndController) {
  const RunConfig run = load_run_config(LEVYSWARM_CONFIG_DIR "/underwater.yaml");
  const auto& u = run.scenario.underwater;
  EXPECT_TRUE(u.enabled);
  EXPECT_DOUBLE_EQ(u.depth_m, 10.0);
  EXPECT_EQ(u.vehicle.name, "swarm-auv");
  EXPECT_DOUBLE_EQ(u.water.current.uniform_mps[0], 0.05);
  EXPECT_DOUBLE_EQ(u.ranging.dropout_probability, 0.1);
  EXPECT_TRUE(controller_for(run).three_d);
  EXPECT_FALSE(controller_for(parse_run_config("{}", "flat.yaml")).three_d);
  EXPECT_FALSE(parse_run_config("{}", "flat.yaml").scenario.underwater.enabled);
}

TEST(Loader, VehiclePresetsAndOverrides) {
  const RunConfig rov = parse_run_config(
      "robot: {radius_m: 0.4}\nobstacles: {clearance_m: 0.8}\nunderwater: {vehicle: bluerov2-heavy}\n", "rov.yaml");
  EXPECT_DOUBLE_EQ(rov.scenario.underwater.vehicle.mass_kg, 13.5);
  EXPECT_DOUBLE_EQ(rov.scenario.underwater.vehicle.added_mass[2], 18.68);
  const RunConfig heavy = parse_run_config(
      "underwater: {vehicle: {preset: swarm-auv, mass_kg: 2.1, cob_m: [0, 0, 0.02]}}\n", "h.yaml");
  EXPECT_DOUBLE_EQ(heavy.scenario.underwater.vehicle.mass_kg, 2.1);
  EXPECT_DOUBLE_EQ(heavy.scenario.underwater.vehicle.cob_m[2], 0.02);
  EXPECT_TRUE(heavy.scenario.underwater.enabled);
}

TEST(Loader, MissingFileIsAClearError) {
  try {
    load_run_config("/nonexistent/scenario.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scenario.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace levyswarm::config
