#pragma once
// What a robot's brain receives from its body each control step, and what it sends back: the one
// in-memory form of a reading and of a command (STYLE.md item 16). The world's sensor models
// fill a SensorFrame, a real robot's driver fills one, the brain reads one; idl/codec is the one
// place that turns them into bus messages and back. The same structs serve a simulated body and
// a real one (DESIGN.md, "Processes and the bus").
// All readings are relative to the robot: body frame, x forward, y left, z up (REP-103).

#include <cstdint>
#include <optional>
#include <vector>

namespace levyswarm::agents {

/// Index of the six Jasmine IR sensors; angles in JasmineLayout (controller.h).
inline constexpr int kJasmineIrCount = 6;

/// A neighbour measured by active sensing: range and bearing only, never its position.
struct NeighbourReading {
  int32_t id = -1;           ///< robot id when the sensor can tell it, else -1
  double range_m = 0.0;      ///< centre-to-centre distance, in metres
  double bearing_rad = 0.0;  ///< azimuth in the body frame, counter-clockwise from x, in radians
  double elevation_rad = 0.0;  ///< above the body's x-y plane (3D only), in radians
};

/// A target beacon heard by the robot: an unfound target within sensing range, or the
/// repelling pheromone of a found target within the awareness radius.
struct BeaconReading {
  int32_t target_id = -1;
  double range_m = 0.0;        ///< in metres
  double bearing_rad = 0.0;    ///< body frame, in radians
  double elevation_rad = 0.0;  ///< 3D only, in radians
  bool repelling = false;      ///< true once the target is found (pheromone on)
};

/// One control step's sensor frame (the payload of rt/robot_<id>/sensors).
struct SensorFrame {
  uint64_t step = 0;    ///< lockstep index k of the frame (a real body: its frame counter)
  double time_s = 0.0;  ///< time of the frame, in seconds (simulated, or a real body's clock)
  double dt_s = 0.0;    ///< control period the answer will be applied for, in seconds
  /// IR ranges to the nearest surface per sensor, in metres; ir_max_range_m when nothing is
  /// seen. Ordered as the body's layout (six for Jasmine).
  std::vector<double> ir_ranges_m;
  double ir_max_range_m = 0.2;  ///< max range of the IR sensors, in metres
  /// Neighbours within communication range; the world lists them in a deterministic order (by
  /// grid cell, then id): sort by id if order matters to you.
  std::vector<NeighbourReading> neighbours;
  std::vector<BeaconReading> beacons;  ///< by ascending target id
  /// Depth limits seen by the body in 3D: distance below to the seabed and above to the
  /// surface, in metres (infinity in 2D).
  double clearance_below_m = 1.0e9;
  double clearance_above_m = 1.0e9;
};

/// A motion request to a body (rt/robot_<id>/cmd_motion): what the world's physics and a real
/// robot's driver obey.
struct BodyCommand {
  double linear_mps = 0.0;     ///< forward speed (surge underwater), in metres per second
  double angular_radps = 0.0;  ///< yaw rate, counter-clockwise, in radians per second
  double vertical_mps = 0.0;   ///< heave (3D only, up positive), in metres per second
  /// No command arrived for this step: the body stands still (its thrusters off underwater).
  bool held = false;
};

/// The brain's answer for one step: the body command, plus an optional claim.
struct MotionCommand : BodyCommand {
  std::optional<int32_t> claim_target;  ///< target id the robot claims to have caught
};

}  // namespace levyswarm::agents
