#pragma once
// The engine behind a WorldState, chosen once by init_state() from the scenario: the planar
// world (PlanarWorld, physics.h) or the underwater one (Underwater, underwater_world.h).
// world::step, sense_all, sense, state_hash and max_penetration_m hand their work to it and never
// ask which one it is. Internal to the world library.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "levyswarm/world/beacon.h"
#include "levyswarm/world/scenario.h"
#include "levyswarm/world/sensors.h"
#include "levyswarm/world/world.h"

namespace levyswarm::world::internal {

class Backend {
 public:
  virtual ~Backend() = default;

  /// The engine of a copy of the state whose bodies are `bodies`; throws std::logic_error if
  /// this engine cannot be copied.
  virtual std::unique_ptr<Backend> copy_for(const std::vector<BodyState>& bodies) const = 0;
  /// world::step: moves state.bodies by one step, then advances state.step and state.time_s.
  virtual void step(const Scenario& scenario, WorldState& state,
                    std::span<const BodyCommand> commands) = 0;
  /// world::sense_all.
  virtual void sense_all(const Scenario& scenario, const WorldState& state,
                         const BeaconSet& beacons, std::vector<SensorFrame>& out,
                         int thread_count) const = 0;
  /// world::sense.
  virtual void sense(const Scenario& scenario, const WorldState& state, const BeaconSet& beacons,
                     int robot_index, SensorFrame& out) const = 0;
  /// state_hash's hash of the bodies, h, with the engine's own state beyond them folded in.
  virtual uint64_t extend_hash(uint64_t h) const = 0;
  /// world::max_penetration_m.
  virtual double max_penetration_m(const Scenario& scenario, const WorldState& state) const = 0;
};

/// One mixing step of state_hash: h with v folded in.
inline uint64_t mix_hash(uint64_t h, uint64_t v) {
  h ^= v + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
  return h * 0x100000001B3ULL;
}

}  // namespace levyswarm::world::internal
