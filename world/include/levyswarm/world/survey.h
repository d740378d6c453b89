#pragma once
// A lawnmower survey of an underwater scenario's targets: whether each target can be detected
// at all by a vehicle flying at a given altitude, before any search strategy is blamed for
// missing it. One sensor is carried along lanes over the whole arena, at the altitude over the
// seabed (or the rock top) below it, as an AUV's altitude hold flies, and reads the world's own
// target sensor at every point: its radius, its detection probability and the rocks' line of
// sight are those of the search.

#include <cstdint>
#include <limits>
#include <vector>

#include "levyswarm/world/scenario.h"

namespace levyswarm::world {

struct SurveyPlan {
  double altitude_m = 1.0;  ///< the hull's clearance over the seabed or rock below, in metres
  double spacing_m = 0.25;  ///< between lanes and between points along a lane, in metres
};

struct TargetSighting {
  int target_id = 0;
  int sightings = 0;  ///< survey points whose sensor reported the target
  /// Distance from the nearest point that reported it, in metres (infinity if none did).
  double nearest_m = std::numeric_limits<double>::infinity();
};

struct SurveyResult {
  std::vector<TargetSighting> targets;  ///< by target id
  int64_t points = 0;          ///< points flown
  int64_t points_skipped = 0;  ///< where the hull would meet a rock or the column is too shallow
};

/// Flies the plan over `scenario` (which must be underwater). Throws std::invalid_argument for
/// a planar scenario, a spacing below 1 cm, more than 10^8 points or a negative altitude.
SurveyResult lawnmower_survey(const Scenario& scenario, const SurveyPlan& plan);

}  // namespace levyswarm::world
