#pragma once
// The world-side sensor models: IR ranges, neighbours' range and bearing, beacons heard.

#include <cstdint>
#include <vector>

#include "levyswarm/world/beacon.h"
#include "levyswarm/world/scenario.h"
#include "levyswarm/world/world.h"

namespace levyswarm::world {

/// Another robot within communication range.
struct NeighbourReading {
  int32_t id = -1;           ///< the other robot's id
  double range_m = 0.0;      ///< centre-to-centre distance, in metres
  double bearing_rad = 0.0;  ///< direction in the body frame, CCW from forward, in (-pi, pi]
};

/// A target beacon heard by a robot.
struct BeaconReading {
  int32_t target_id = -1;
  double range_m = 0.0;      ///< horizontal distance from the robot's centre, in metres
  double bearing_rad = 0.0;  ///< direction in the body frame, CCW from forward, in (-pi, pi]
  bool repelling = false;    ///< true: a found target's pheromone; false: an unfound target
};

/// What one robot's sensors read at one step (the payload of rt/robot_<id>/sensors).
struct SensorReadings {
  int32_t robot_id = -1;
  uint64_t step = 0;
  double time_s = 0.0;                      ///< in seconds
  std::vector<double> ir_ranges_m;          ///< per IR sensor, in config order, in metres
  /// In a deterministic order (by grid cell, then id): sort by id if order matters to you.
  std::vector<NeighbourReading> neighbours;
  std::vector<BeaconReading> beacons;       ///< by ascending target id
};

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
