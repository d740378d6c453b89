// The lawnmower survey (survey.h): one body of the scenario's vehicle placed point by point,
// sensed by the underwater world's own sense(). At each point the body is first put just below
// the surface to read the clearance to whatever lies below (seabed or rock top), then lowered
// to the survey altitude over it. A point where a level sonar ray meets a rock within 5 cm of
// the hull is skipped: the hull would touch the rock there.

#include "levyswarm/world/survey.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "levyswarm/world/sensors.h"
#include "levyswarm/world/world.h"
#include "underwater_world.h"

namespace levyswarm::world {

namespace {
constexpr double kMinSpacing_m = 0.01;
constexpr int64_t kMaxPoints = 100'000'000;
}  // namespace

SurveyResult lawnmower_survey(const Scenario& scenario, const SurveyPlan& plan) {
  if (!scenario.config.underwater.enabled)
    throw std::invalid_argument("a lawnmower survey needs an underwater scenario");
  if (!(plan.spacing_m >= kMinSpacing_m) || !std::isfinite(plan.spacing_m))
    throw std::invalid_argument("the survey's spacing must be a number of metres >= 0.01");
  if (!(plan.altitude_m >= 0.0) || !std::isfinite(plan.altitude_m))
    throw std::invalid_argument("the survey's altitude must be a finite number of metres >= 0");

  Scenario one = scenario;  // a single body: no other vehicle in the sonar's way
  one.robot_starts.resize(1);
  one.config.robot_count = 1;
  WorldState state = init_state(one);
  const BeaconSet beacons = make_beacons(one);
  const double half = internal::hull_half_height(one.config.underwater.vehicle);
  const double top_z = -(half + 0.05);
  constexpr double kTouch_m = 0.05;

  SurveyResult out;
  for (size_t k = 0; k < one.targets.size(); ++k) out.targets.push_back({static_cast<int>(k)});
  SensorFrame frame;
  auto read_at = [&](double x, double y, double z) {
    BodyState& b = state.bodies[0];
    b.x_m = x;
    b.y_m = y;
    b.z_m = z;
    ++state.step;  // a fresh detection draw at every reading
    sense(one, state, beacons, 0, frame);
  };
  const double width = one.config.arena.width_m, height = one.config.arena.height_m;
  // Points by index, not by adding up the spacing (which stops moving once it is below the
  // coordinate's precision).
  const auto count = [&](double extent) { return static_cast<int64_t>(std::ceil(extent / plan.spacing_m - 0.5)); };
  const int64_t lanes = count(height), per_lane = count(width);
  if (lanes * per_lane > kMaxPoints)
    throw std::invalid_argument("a survey of " + std::to_string(lanes * per_lane) +
                                " points: give a wider spacing (at most " + std::to_string(kMaxPoints) + ")");
  for (int64_t lane = 0; lane < lanes; ++lane) {
    const double y = (static_cast<double>(lane) + 0.5) * plan.spacing_m;
    for (int64_t k = 0; k < per_lane; ++k) {
      const double s = (static_cast<double>(k) + 0.5) * plan.spacing_m;
      const double x = lane % 2 == 0 ? s : width - s;  // back and forth
      ++out.points;
      read_at(x, y, top_z);
      const double floor_z = top_z - half - frame.clearance_below_m;
      const double z = floor_z + half + plan.altitude_m;
      if (z > top_z) {
        ++out.points_skipped;
        continue;
      }
      read_at(x, y, z);
      if (!frame.ir_ranges_m.empty() &&
          *std::min_element(frame.ir_ranges_m.begin(), frame.ir_ranges_m.end()) < kTouch_m) {
        ++out.points_skipped;
        continue;
      }
      for (const BeaconReading& r : frame.beacons) {
        if (r.repelling || r.target_id < 0 || r.target_id >= static_cast<int>(out.targets.size()))
          continue;
        TargetSighting& t = out.targets[r.target_id];
        ++t.sightings;
        t.nearest_m = std::min(t.nearest_m, r.range_m);
      }
    }
  }
  return out;
}

}  // namespace levyswarm::world
