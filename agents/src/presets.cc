#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "levyswarm/agents/controller.h"

namespace levyswarm::agents {

std::string_view to_string(Strategy s) {
  switch (s) {
    case Strategy::kLevyApf: return "levy+apf";
    case Strategy::kLevy: return "levy";
    case Strategy::kFixed: return "fixed";
    case Strategy::kBrownian: return "brownian";
    case Strategy::kCorrelated: return "crw";
    case Strategy::kBallistic: return "ballistic";
  }
  return "?";
}

Strategy strategy_from_string(std::string_view name) {
  if (name == "levy+apf" || name == "L+P") return Strategy::kLevyApf;
  if (name == "levy" || name == "L") return Strategy::kLevy;
  if (name == "fixed" || name == "FL") return Strategy::kFixed;
  if (name == "brownian" || name == "BW") return Strategy::kBrownian;
  if (name == "crw" || name == "CRW") return Strategy::kCorrelated;
  if (name == "ballistic" || name == "BA") return Strategy::kBallistic;
  std::string allowed;
  for (auto n : strategy_names()) allowed += (allowed.empty() ? "" : ", ") + std::string(n);
  throw std::invalid_argument("unknown strategy '" + std::string(name) + "' (allowed: " + allowed + ")");
}

std::vector<std::string_view> strategy_names() {
  std::vector<std::string_view> names;
  for (Strategy s : {Strategy::kLevyApf, Strategy::kLevy, Strategy::kFixed, Strategy::kBrownian,
                     Strategy::kCorrelated, Strategy::kBallistic})
    names.push_back(to_string(s));
  return names;
}

ControllerParams preset(Strategy s) { return apply_strategy(ControllerParams{}, s); }

ControllerParams apply_strategy(ControllerParams p, Strategy s) {
  switch (s) {
    case Strategy::kFixed: p.steps.generator = StepGenerator::kFixed; break;
    case Strategy::kBrownian: p.steps.generator = StepGenerator::kExponential; break;
    case Strategy::kCorrelated:
      p.steps.generator = StepGenerator::kFixed;
      p.turn.model = TurnModel::kWrappedCauchy;
      break;
    case Strategy::kBallistic: p.steps.generator = StepGenerator::kBallistic; break;
    case Strategy::kLevyApf:
    case Strategy::kLevy:
      if (!is_levy(p.steps.generator)) p.steps.generator = StepGenerator::kMantegna;
      break;
  }
  p.potential_field.enabled = s == Strategy::kLevyApf;
  return p;
}

void validate(const ControllerParams& p) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string(name) + " must be a positive finite number");
  };
  auto non_negative = [](double v, const char* name) {
    if (!(v >= 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string(name) + " must be a finite number >= 0");
  };
  positive(p.speed_mps, "speed_mps");
  positive(p.max_turn_rate_radps, "max_turn_rate_radps");
  non_negative(p.max_vertical_mps, "max_vertical_mps");
  positive(p.heading_gain_per_s, "heading_gain_per_s");
  non_negative(p.depth_margin_m, "depth_margin_m");
  non_negative(p.survey_altitude_m, "survey_altitude_m");
  positive(p.altitude_gain_per_s, "altitude_gain_per_s");
  if (p.survey_altitude_m > 0.0 && !p.three_d)
    throw std::invalid_argument("survey_altitude_m is for the 3D (underwater) search only");
  if (p.survey_altitude_m > 0.0 && p.survey_altitude_m <= p.depth_margin_m) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "survey_altitude_m (%g) must exceed depth_margin_m (%g), or the seabed ends "
                  "every step", p.survey_altitude_m, p.depth_margin_m);
    throw std::invalid_argument(text);
  }
  validate(p.steps);
  non_negative(p.turn.turn_rate_stddev_radps, "turn.turn_rate_stddev_radps");
  positive(p.turn.turn_duration_s, "turn.turn_duration_s");
  if (!(p.turn.mean_cosine >= 0.0 && p.turn.mean_cosine < 1.0))
    throw std::invalid_argument("turn.mean_cosine must be in [0, 1)");
  non_negative(p.avoidance.ir_threshold_m, "avoidance.ir_threshold_m");
  positive(p.avoidance.forward_half_angle_rad, "avoidance.forward_half_angle_rad");
  non_negative(p.avoidance.min_avoid_turn_rate_radps, "avoidance.min_avoid_turn_rate_radps");
  non_negative(p.potential_field.k_rep, "potential_field.k_rep");
  non_negative(p.potential_field.mobility_mps_per_n, "potential_field.mobility_mps_per_n");
  non_negative(p.potential_field.min_speed_mps, "potential_field.min_speed_mps");
  positive(p.align_tolerance_rad, "align_tolerance_rad");
  positive(p.potential_field.rho0_m, "potential_field.rho0_m");
  positive(p.potential_field.rho_min_m, "potential_field.rho_min_m");
  if (p.potential_field.rho_min_m >= p.potential_field.rho0_m)
    throw std::invalid_argument("potential_field.rho_min_m must be below rho0_m");
  positive(p.catching.catch_range_m, "catching.catch_range_m");
  positive(p.catching.approach_timeout_s, "catching.approach_timeout_s");
  non_negative(p.catching.ignore_after_timeout_s, "catching.ignore_after_timeout_s");
  if (p.three_d && p.turn.model != TurnModel::kGaussian)
    throw std::invalid_argument("turn.model: " + std::string(to_string(p.turn.model)) +
                                " is for the 2D walk (a 3D step's direction is isotropic already)");
  for (double a : p.ir_angles_rad)
    if (!std::isfinite(a)) throw std::invalid_argument("ir_angles_rad must be finite");
}

}  // namespace levyswarm::agents
