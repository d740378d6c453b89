#pragma once
// The underwater world behind WorldState when scenario.config.underwater.enabled: the Bullet
// bodies and static geometry (underwater.h), and the acoustic ranging readings held between
// updates. Internal to the world library.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "geometry.h"
#include "levyswarm/world/scenario.h"
#include "levyswarm/world/sensors.h"
#include "levyswarm/world/underwater.h"
#include "levyswarm/world/world.h"

namespace levyswarm::world::internal {

class Underwater {
 public:
  Underwater(const Scenario& scenario, std::vector<BodyState>& bodies);

  UnderwaterSim sim;
  /// Per robot: the neighbours of the last ranging update (with noise and dropouts applied).
  std::vector<std::vector<NeighbourReading>> ranging;
  /// Physics steps between ranging updates, >= 1.
  uint64_t ranging_period_steps = 1;
  /// The rocks for line of sight: footprints, their boxes, and their extent in z (seabed to
  /// top), in metres. Walls, seabed and surface never lie between two points in the water.
  std::vector<StaticShape> rocks;
  std::vector<Aabb2> rock_box;
  std::vector<double> rock_bottom_z, rock_top_z;

  /// True if a rock meets the 3D segment from a to b (touching counts).
  bool rock_between(const std::array<double, 3>& a, const std::array<double, 3>& b) const;

  /// Takes a new set of ranging readings for every robot at `step`.
  void refresh_ranging(const Scenario& scenario, uint64_t step);
  /// Copies the Bullet bodies' poses and velocities into `bodies`.
  void copy_bodies(std::vector<BodyState>& bodies) const;
};

/// step() for the underwater world.
void step_underwater(const Scenario& scenario, WorldState& state,
                     std::span<const BodyCommand> commands);

/// sense() for the underwater world.
void sense_underwater(const Scenario& scenario, const WorldState& state, const BeaconSet& beacons,
                      int robot, SensorFrame& out);

/// Half of a level hull's vertical extent, in metres.
double hull_half_height(const VehicleConfig& v);

}  // namespace levyswarm::world::internal
