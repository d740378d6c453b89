#pragma once
// A scenario laid out by hand for the world's tests: these robots, obstacles and targets and
// nothing placed at random.

#include <utility>
#include <vector>

#include "levyswarm/world/scenario.h"

namespace levyswarm::testing {

/// A ScenarioConfig with exactly these robot poses, obstacles and targets (no random obstacles).
inline world::ScenarioConfig crafted(std::vector<world::Pose2> robots,
                                     std::vector<world::Obstacle> obstacles = {},
                                     std::vector<world::Point3> targets = {}) {
  world::ScenarioConfig c;
  c.obstacles.count = 0;
  c.robot_count = static_cast<int>(robots.size());
  c.target_count = static_cast<int>(targets.size());
  c.explicit_robots = std::move(robots);
  c.explicit_obstacles = std::move(obstacles);
  c.explicit_targets = std::move(targets);
  return c;
}

}  // namespace levyswarm::testing
