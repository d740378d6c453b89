#pragma once
// The robots' bodies: a fixed-step step(const Scenario&, WorldState&, ...) (STYLE item 7) over
// one engine that init_state() chooses from the scenario: the planar world (Bullet's dynamic
// AABB trees find candidate contacts, resolved exactly in 2D; physics.cc) or the underwater one
// (Bullet rigid bodies in a water column; underwater.h). No Bullet header leaks out of this file.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "levyswarm/agents/sensor_frame.h"
#include "levyswarm/world/scenario.h"

namespace levyswarm::world {

namespace internal {
class Backend;
}

/// A motion command for one body, as on rt/robot_<id>/cmd_motion: the brain's (sensor_frame.h).
using agents::BodyCommand;

/// One body's kinematic state.
struct BodyState {
  double x_m = 0.0;            ///< in metres
  double y_m = 0.0;            ///< in metres
  double yaw_rad = 0.0;        ///< in radians, in (-pi, pi]
  double linear_mps = 0.0;     ///< forward speed of the last step (after wheel limits), in m/s
  double angular_radps = 0.0;  ///< turn rate applied in the last step, in rad/s
  // Underwater only (0 in the planar world):
  double z_m = 0.0;            ///< depth coordinate, up positive, in metres
  double roll_rad = 0.0;       ///< in radians
  double pitch_rad = 0.0;      ///< in radians
  double vertical_mps = 0.0;   ///< vertical velocity, up positive, in m/s
};

/// Event counters since init_state().
struct WorldCounters {
  uint64_t robot_contacts = 0;     ///< robot-robot contacts resolved (per pair and step)
  uint64_t static_contacts = 0;    ///< robot-obstacle or robot-wall contacts resolved
  uint64_t blocked_moves = 0;      ///< moves undone because a contact could not be resolved
  uint64_t rejected_commands = 0;  ///< commands with non-finite values, treated as held
};

/// Everything that changes during a run. Copyable (the copy rebuilds its own broadphase).
class WorldState {
 public:
  std::vector<BodyState> bodies;  ///< indexed by robot id
  uint64_t step = 0;              ///< steps taken
  double time_s = 0.0;            ///< simulated time, in seconds (step * dt)
  WorldCounters counters;

  WorldState();
  ~WorldState();
  WorldState(const WorldState& other);
  WorldState& operator=(const WorldState& other);
  WorldState(WorldState&&) noexcept;
  WorldState& operator=(WorldState&&) noexcept;

  /// True once made by init_state().
  bool initialised() const { return backend_ != nullptr; }
  /// True for the underwater world (the scenario's underwater.enabled), fixed by init_state().
  bool underwater() const { return underwater_; }
  /// The engine init_state() chose, internal to the world library; only after init_state().
  internal::Backend& backend() { return *backend_; }
  const internal::Backend& backend() const { return *backend_; }

 private:
  std::unique_ptr<internal::Backend> backend_;
  bool underwater_ = false;
  friend WorldState init_state(const Scenario& scenario);
};

/// The state at time 0: every robot at its start pose, at rest. Copying an underwater state is
/// not supported (Bullet's contact caches cannot be copied): the copy throws std::logic_error.
WorldState init_state(const Scenario& scenario);

/// Advances the world by one step of scenario.config.dt_s. Underwater: commands[i] is a request
/// to robot i's thrusters (surge linear_mps, heave vertical_mps, yaw rate angular_radps); a held
/// or missing command switches them off, and the body drifts (underwater.h). Planar: commands[i] drives robot i; a robot
/// with no entry, or a held one, does not drive (others can still push it). (v, omega) maps to
/// wheel speeds v -/+ omega * wheel_base / 2, each clamped to max_speed_mps (eq. 9 on two
/// wheels). Bodies never pass through walls, obstacles or each other: a move that cannot be
/// resolved is undone. Non-finite commands are counted and treated as held; step never throws.
void step(const Scenario& scenario, WorldState& state, std::span<const BodyCommand> commands);

/// Hash of every body's pose and velocity bits, the step count and the time.
uint64_t state_hash(const WorldState& state);

/// Largest penetration depth between any two bodies or a body and a static shape, in metres
/// (0 if nothing overlaps). Brute force over all pairs: for tests and checks, not the step loop.
double max_penetration_m(const Scenario& scenario, const WorldState& state);

}  // namespace levyswarm::world
