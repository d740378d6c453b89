#pragma once
// The world-side sensor models: IR ranges, neighbours' range and bearing, beacons heard.

#include <cstdint>
#include <vector>

#include "levyswarm/agents/sensor_frame.h"
#include "levyswarm/world/beacon.h"
#include "levyswarm/world/scenario.h"
#include "levyswarm/world/world.h"

namespace levyswarm::world {

/// What a robot's sensors read is the brain's SensorFrame (agents/sensor_frame.h): the world's
/// sensor models fill it directly (a neighbour is within communication range, and in sight with
/// line_of_sight). dt_s is the driver's to set: the control period is not the world's.
using agents::BeaconReading;
using agents::NeighbourReading;
using agents::SensorFrame;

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
/// Fills out[i] with robot i's readings (all but dt_s) (out is resized; its vectors' capacity is reused).
/// Noise comes from a stream derived from (seed, robot, step), so the result does not depend on
/// evaluation order or on thread_count (>= 1; robots are split into contiguous chunks).
void sense_all(const Scenario& scenario, const WorldState& state, const BeaconSet& beacons,
               std::vector<SensorFrame>& out, int thread_count = 1);

/// One robot's readings; identical to sense_all's entry for that robot.
void sense(const Scenario& scenario, const WorldState& state, const BeaconSet& beacons,
           int robot_index, SensorFrame& out);

/// The scenario's targets as beacons: ids by index, unfound, repel radius =
/// config.targets.pheromone_radius_m.
BeaconSet make_beacons(const Scenario& scenario);

}  // namespace levyswarm::world
