// The lawnmower survey (world/survey.h): it reports what the search's own target sensor can
// detect from a vehicle at a given altitude, rocks and range included.

#include <gtest/gtest.h>

#include <stdexcept>

#include "levyswarm/world/scenario.h"
#include "levyswarm/world/survey.h"

namespace levyswarm::world {
namespace {

// A 10 x 10 m patch 10 m deep with no random rocks: one target in the open, one in a bay of
// three tall box rocks open to the east, both 0.3 m over the seabed.
ScenarioConfig patch() {
  ScenarioConfig c;
  c.arena.width_m = 10;
  c.arena.height_m = 10;
  c.robot_count = 1;
  c.target_count = 2;
  c.obstacles.count = 0;
  c.underwater.enabled = true;
  c.underwater.depth_m = 10;
  c.underwater.target_detection_probability = 0.8;
  c.targets.sensing_range_m = 1.5;
  c.targets.line_of_sight = true;
  c.explicit_targets = {{3.0, 3.0, -9.7}, {7.0, 7.0, -9.7}};
  auto wall = [](double x, double y, double hx, double hy) {
    Obstacle o;
    o.kind = ShapeKind::kBox;
    o.x_m = x;
    o.y_m = y;
    o.half_x_m = hx;
    o.half_y_m = hy;
    o.height_m = 3.0;
    return o;
  };
  c.explicit_obstacles = {wall(6.4, 7.0, 0.1, 0.8), wall(7.0, 6.4, 0.7, 0.1), wall(7.0, 7.6, 0.7, 0.1)};
  c.explicit_robots = {{1.0, 1.0, 0.0, -2.0}};
  return c;
}

TEST(LawnmowerSurvey, SeesATargetInTheOpenFromLowAltitudeOnly) {
  const Scenario sc = build_scenario(patch(), 1);
  const SurveyResult low = lawnmower_survey(sc, {.altitude_m = 0.8, .spacing_m = 0.25});
  ASSERT_EQ(low.targets.size(), 2u);
  EXPECT_GT(low.targets[0].sightings, 10);
  EXPECT_LE(low.targets[0].nearest_m, 1.5);
  EXPECT_EQ(low.points, 40 * 40);
  // From 3 m over the seabed the 1.5 m sensor reaches nothing on it.
  const SurveyResult high = lawnmower_survey(sc, {.altitude_m = 3.0, .spacing_m = 0.25});
  EXPECT_EQ(high.targets[0].sightings, 0);
  EXPECT_EQ(high.targets[1].sightings, 0);
}

TEST(LawnmowerSurvey, RocksHideATargetOnlyWithLineOfSight) {
  ScenarioConfig c = patch();
  const SurveyResult hidden = lawnmower_survey(build_scenario(c, 1), {.altitude_m = 0.5, .spacing_m = 0.25});
  c.targets.line_of_sight = false;
  const SurveyResult seen = lawnmower_survey(build_scenario(c, 1), {.altitude_m = 0.5, .spacing_m = 0.25});
  // The bay's target is seen through its open side only; the open target's detection draws are
  // the same either way (one draw per target in range, hidden or not).
  EXPECT_GT(hidden.targets[1].sightings, 0);
  EXPECT_LT(2 * hidden.targets[1].sightings, seen.targets[1].sightings);
  EXPECT_EQ(hidden.targets[0].sightings, seen.targets[0].sightings);
}

TEST(LawnmowerSurvey, FliesOverRocksAndSkipsTheHullAgainstWalls) {
  const Scenario sc = build_scenario(patch(), 1);
  const SurveyResult r = lawnmower_survey(sc, {.altitude_m = 0.5, .spacing_m = 0.25});
  // The lanes nearest the walls (0.125 m from them) put the hull against the wall; over the
  // bay's rocks the survey flies at 0.5 m over their tops, so few points are lost to them.
  EXPECT_GE(r.points_skipped, 4 * 40 - 4);
  EXPECT_LT(r.points_skipped, 4 * 40 + 60);
}

TEST(LawnmowerSurvey, RefusesAPlanarScenarioAndABadPlan) {
  ScenarioConfig c = patch();
  const Scenario wet = build_scenario(c, 1);
  EXPECT_THROW(lawnmower_survey(wet, {.altitude_m = 1.0, .spacing_m = 0.0}), std::invalid_argument);
  EXPECT_THROW(lawnmower_survey(wet, {.altitude_m = 1.0, .spacing_m = 1e-9}), std::invalid_argument);
  EXPECT_THROW(lawnmower_survey(wet, {.altitude_m = -1.0, .spacing_m = 0.25}), std::invalid_argument);
  c.underwater.enabled = false;
  c.explicit_targets = {{3.0, 3.0, 0.0}, {7.0, 7.0, 0.0}};
  EXPECT_THROW(lawnmower_survey(build_scenario(c, 1), {}), std::invalid_argument);
}

}  // namespace
}  // namespace levyswarm::world
