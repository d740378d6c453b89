#pragma once
// The world-side sensor models: IR ranges, neighbours' range and bearing, beacons heard.

#include <cstdint>
#include <vector>

#include "levyswarm/agents/sensor_frame.h"
#include "levyswarm/world/beacon.h"
#include "levyswarm/world/scenario.h"
#include "levyswarm/world/world.h"

namespace levyswarm::world {

/// A neighbour and a beacon as the brain reads them: one definition, agents/sensor_frame.h (the
/// world's sensor models fill them; a neighbour is within communication range, and in sight
/// with line_of_sight).
using agents::BeaconReading;
using agents::NeighbourReading;

/// What one robot's sensors read at one step (the payload of rt/robot_<id>/sensors).
struct SensorReadings {
  int32_t robot_id = -1;
  uint64_t step = 0;
  double time_s = 0.0;                      ///< in seconds
  std::vector<double> ir_ranges_m;          ///< per IR sensor, in config order, in metres
  /// In a deterministic order (by grid cell, then id): sort by id if order matters to you.
  std::vector<NeighbourReading> neighbours;
  std::vector<BeaconReading> beacons;       ///< by ascending target id
  /// Underwater: from the hull to the seabed or a rock below, and to the surface, in metres
  /// (1e9 in the planar world).
  double clearance_below_m = 1.0e9;
  double clearance_above_m = 1.0e9;
};

/// In the plane: IR ranges (rays against walls, obstacles and robots); neighbours within
/// sensors.neighbours.range_m; unfound targets within sensors.targets.sensing_range_m; found
/// targets' pheromone within its radius (fading with pheromone_half_life_s, from found_at_s).
/// With line_of_sight (the default) a neighbour or an unfound target is read only if the
/// segment between the centres meets no wall or obstacle; robots never block, and the
/// pheromone (a radio message) is never blocked.
/// Underwater (scenario.config.underwater.enabled) the readings are: IR ranges from horizontal
/// sonar rays at the IR layout's angles (from the hull's rim, as in 2D); neighbours from
/// acoustic ranging (RangingConfig: the last update's readings, with range, bearing, elevation,
/// noise and dropouts; hidden by rocks with ranging.line_of_sight); targets by 3D distance with
/// a detection probability (hidden by rocks with sensors.targets.line_of_sight); clearances.
/// Fills out[i] with robot i's readings (out is resized; its vectors' capacity is reused).
/// Noise comes from a stream derived from (seed, robot, step), so the result does not depend on
/// evaluation order or on thread_count (>= 1; robots are split into contiguous chunks).
void sense_all(const Scenario& scenario, const WorldState& state, const BeaconSet& beacons,
               std::vector<SensorReadings>& out, int thread_count = 1);

/// One robot's readings; identical to sense_all's entry for that robot.
void sense(const Scenario& scenario, const WorldState& state, const BeaconSet& beacons,
           int robot_index, SensorReadings& out);

/// The scenario's targets as beacons: ids by index, unfound, repel radius =
/// config.targets.pheromone_radius_m.
BeaconSet make_beacons(const Scenario& scenario);

}  // namespace levyswarm::world
