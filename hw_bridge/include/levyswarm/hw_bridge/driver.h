#pragma once
// The seam between the bridge and one real robot. A driver speaks the robot's own protocol
// (Aseba, MAVLink, ...) and knows nothing of DDS; the bridge loop calls it at a fixed rate.

#include <cstdint>
#include <string>
#include <vector>

namespace levyswarm::hw_bridge {

/// What the robot's sensors read at one tick, already in SI units.
struct BodyReading {
  /// Range to the nearest surface per IR/distance sensor, in the order of the scenario's
  /// sensors.ir.angles_deg, in metres; ir_max_range_m when nothing is seen.
  std::vector<double> ir_ranges_m;
  double ir_max_range_m = 0.1;       ///< reading when nothing is seen, in metres
  double clearance_below_m = 1.0e9;  ///< 3D: distance to the seabed, in metres (large if unknown)
  double clearance_above_m = 1.0e9;  ///< 3D: distance to the surface, in metres (large if unknown)
};

/// A motion request in the body frame (REP-103: x forward, z up).
struct BodyCommand {
  double linear_mps = 0.0;     ///< forward speed, in metres per second
  double angular_radps = 0.0;  ///< yaw rate, counter-clockwise, in radians per second
  double vertical_mps = 0.0;   ///< heave, up positive, in metres per second (3D bodies)
};

/// One real robot. Every call returns within about the timeout it is given and never throws on
/// what the robot sends: failures come back as false with last_error() set.
class Driver {
 public:
  virtual ~Driver() = default;
  /// Opens the link and learns what it must (e.g. variable offsets); false if the robot is not
  /// reachable within timeout_s.
  virtual bool connect(double timeout_s) = 0;
  /// Reads one sensor frame; false if the robot did not answer within timeout_s (link lost).
  virtual bool read(BodyReading& out, double timeout_s) = 0;
  /// Sends one motion command; false if the link is gone.
  virtual bool write(const BodyCommand& command) = 0;
  /// Stops the motors and waits, within about a second, until the robot confirms it (read-back
  /// or acknowledgement); true if it did. Best effort: also called when the link is believed lost.
  virtual bool stop() = 0;
  /// Drops the link without losing what was sent (half-close, drain); connect() may be called again.
  virtual void disconnect() = 0;
  /// After a failed connect(): true when retrying cannot help and the robot must not be driven
  /// (e.g. a vehicle with no failsafe of its own); last_error() says why, in one line.
  virtual bool refused() const { return false; }
  /// Called once per bridge tick, before read(), with a monotonic clock in seconds
  /// (for protocols with periodic duties, e.g. MAVLink's 1 Hz heartbeat).
  virtual void tick(double now_s) { (void)now_s; }
  virtual std::string last_error() const = 0;
  virtual std::string describe() const = 0;  ///< e.g. "thymio-II at 127.0.0.1:33333"
};

}  // namespace levyswarm::hw_bridge
