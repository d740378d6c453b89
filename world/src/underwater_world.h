#pragma once
// The underwater world behind WorldState when scenario.config.underwater.enabled: the Bullet
// bodies and static geometry (underwater.h), and the acoustic ranging readings held between
// updates. Internal to the world library.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "backend.h"
#include "geometry.h"
#include "levyswarm/world/scenario.h"
#include "levyswarm/world/sensors.h"
#include "levyswarm/world/underwater.h"
#include "levyswarm/world/world.h"

namespace levyswarm::world::internal {

class Underwater final : public Backend {
 public:
  Underwater(const Scenario& scenario, std::vector<BodyState>& bodies);

  /// Throws std::logic_error: Bullet's contact caches cannot be copied.
  std::unique_ptr<Backend> copy_for(const std::vector<BodyState>& bodies) const override;
  void step(const Scenario& scenario, WorldState& state,
            std::span<const BodyCommand> commands) override;
  /// Robot by robot, in id order (thread_count is not used).
  void sense_all(const Scenario& scenario, const WorldState& state, const BeaconSet& beacons,
                 std::vector<SensorFrame>& out, int thread_count) const override;
  void sense(const Scenario& scenario, const WorldState& state, const BeaconSet& beacons,
             int robot_index, SensorFrame& out) const override;
  /// h with the Bullet world's hash (UnderwaterSim::hash) folded in.
  uint64_t extend_hash(uint64_t h) const override { return mix_hash(h, sim.hash()); }
  double max_penetration_m(const Scenario&, const WorldState&) const override {
    return sim.max_penetration_m();
  }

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

/// Half of a level hull's vertical extent, in metres.
double hull_half_height(const VehicleConfig& v);

}  // namespace levyswarm::world::internal
