#pragma once
// The seam between the bridge and one real robot. A driver speaks the robot's own protocol
// (Aseba, MAVLink, ...) and knows nothing of DDS; the bridge loop calls it at a fixed rate.

#include <cstdint>
#include <string>
#include <vector>

#include "levyswarm/agents/sensor_frame.h"

namespace levyswarm::hw_bridge {

/// What the robot's sensors read, and what it is asked to do: the brain's own structs
/// (agents/sensor_frame.h), so a real body's frame is a simulated body's frame. A driver fills a
/// frame's ir_ranges_m (in the order of the scenario's sensors.ir.angles_deg, ir_max_range_m when
/// nothing is seen), ir_max_range_m and, in 3D, the clearances (large if unknown); the bridge
/// sets its step, time and dt.
using agents::BodyCommand;
using agents::SensorFrame;

/// One real robot. Every call returns within about the timeout it is given and never throws on
/// what the robot sends: failures come back as false with last_error() set.
class Driver {
 public:
  virtual ~Driver() = default;
  /// Opens the link and learns what it must (e.g. variable offsets); false if the robot is not
  /// reachable within timeout_s.
  virtual bool connect(double timeout_s) = 0;
  /// Reads one sensor frame; false if the robot did not answer within timeout_s (link lost).
  virtual bool read(SensorFrame& out, double timeout_s) = 0;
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
