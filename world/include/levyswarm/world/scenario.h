#pragma once
// The const description of one trial that build_scenario() derives from (config, seed) (STYLE
// item 7); the config itself is the plain model in scenario_config.h (world/model).
//
// Frame: ENU, metres, radians. The arena's free interior is [0, width_m] x [0, height_m]; the
// walls lie just outside it. A yaw of 0 faces +x; angles grow counter-clockwise.

#include <cstdint>
#include <vector>

#include "levyswarm/world/scenario_config.h"

namespace levyswarm::world {

/// The const description of one trial: a pure function of (config, seed).
struct Scenario {
  ScenarioConfig config;
  uint64_t seed = 0;
  std::vector<Obstacle> walls;      ///< the four walls (boxes)
  std::vector<Obstacle> obstacles;  ///< explicit, then random obstacles
  std::vector<Point3> targets;      ///< target positions; a target's id is its index
  std::vector<Pose2> robot_starts;  ///< start poses; a robot's id is its index
};

/// Builds the scenario of (config, seed): walls, obstacles, targets and start poses.
/// Obstacles never disconnect the free space (checked by a flood fill, see scenario.cc);
/// targets and robots lie in the connected free space, robots overlap nothing, and drawn robots
/// start out of every target's sensing range unless config.robots_clear_of_targets is false.
/// Throws std::invalid_argument for a bad config and std::runtime_error when the arena is too
/// crowded to place everything.
Scenario build_scenario(const ScenarioConfig& config, uint64_t seed);

}  // namespace levyswarm::world
