#pragma once
// Thymio II over Aseba on TCP (a real Thymio behind asebaswitch/Thymio Suite, or a simulated one
// in asebaplayground). Implements the handful of messages it needs itself instead of linking
// Dashel and libasebacore: five message types, no threads of its own, no LGPL linking question,
// and the bridge's timeouts stay in its own hands.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "levyswarm/hw_bridge/aseba.h"
#include "levyswarm/hw_bridge/aseba_failsafe.h"
#include "levyswarm/hw_bridge/driver.h"

namespace levyswarm::hw_bridge {

struct ThymioConfig {
  std::string host = "127.0.0.1";
  int port = 33333;   ///< Aseba TCP port (asebaplayground: one per robot; asebaswitch: 33333)
  int node_id = -1;   ///< Aseba node id; -1: the first node that answers LIST_NODES
  /// prox.horizontal index for each range the bus carries, in the scenario's sensor order.
  std::vector<int> prox_indices{0, 1, 2, 3, 4, 5, 6};
  /// Calibration (raw prox value, range in metres), raw increasing; piecewise linear between
  /// points, the last range above the last point, ir_max_range_m below the first (nothing seen).
  std::vector<std::pair<double, double>> calibration{
      {1500, 0.12}, {1896, 0.10}, {2397, 0.08}, {3008, 0.06}, {3686, 0.04}, {4265, 0.02}, {4450, 0.01}};
  double ir_max_range_m = 0.13;    ///< range reported when nothing is seen, in metres
  /// Calibration of the motion: motor.*.target units per m/s of forward speed (both wheels),
  /// and per rad/s of yaw rate (added to the right wheel, taken from the left). The real
  /// Thymio II's from its datasheet (500 units = 20 cm/s, wheel base 9.35 cm); the playground's
  /// differ (config/bridges/thymio-playground.yaml).
  double units_per_mps = 2500.0;
  double units_per_radps = 116.9;
  int max_target = 500;            ///< |motor.*.target| limit, in Thymio units
  /// The failsafe program's timer tick, in ms, and the heartbeat timeout: the motors are zeroed
  /// by the robot itself when the bridge has not refreshed them for this long, in s.
  int failsafe_tick_ms = 50;
  double heartbeat_timeout_s = 0.3;
};

/// Range in metres for one raw prox.horizontal value (pure; exposed for tests).
double prox_to_range(const ThymioConfig& c, double raw);
/// Wheel targets (left, right) in Thymio units for (v, omega): v * units_per_mps -+ omega *
/// units_per_radps; both scaled down together when one would pass max_target, so that the turn
/// radius is kept (pure; exposed for tests).
std::pair<int, int> wheel_targets(const ThymioConfig& c, double linear_mps, double angular_radps);

class ThymioDriver : public Driver {
 public:
  explicit ThymioDriver(ThymioConfig config);
  ~ThymioDriver() override;
  bool connect(double timeout_s) override;
  bool read(SensorFrame& out, double timeout_s) override;
  bool write(const BodyCommand& command) override;
  bool stop() override;
  void disconnect() override;
  std::string last_error() const override { return error_; }
  std::string describe() const override;

  /// The node's description as learnt in connect() (for tests and logs).
  const aseba::NodeDescription& description() const { return description_; }
  /// Where the failsafe program lives on the node (valid once connected).
  const aseba::FailsafeLayout& failsafe() const { return failsafe_; }

 private:
  struct Link;
  bool send(const std::vector<uint8_t>& bytes);
  // Waits for a message from the node accepted by want(), until timeout_s.
  template <class F>
  bool wait_for(F want, double timeout_s);
  // Drops what is queued (answers to other clients of a switch, late ones).
  bool drop_queued();
  // Reads count words at start; false if no answer within timeout_s.
  bool get(uint16_t start, uint16_t count, std::vector<int16_t>& values, double timeout_s);
  // Loads the failsafe program and waits until its timer ticks.
  bool load_failsafe(double timeout_s);
  bool write_targets(int left, int right, int ttl);

  ThymioConfig config_;
  std::unique_ptr<Link> link_;
  aseba::NodeDescription description_;
  uint16_t node_ = 0;
  uint16_t prox_offset_ = 0, prox_size_ = 0;
  uint16_t left_target_ = 0, right_target_ = 0;
  aseba::FailsafeLayout failsafe_;
  int ttl_ticks_ = 1;
  bool loaded_ = false;
  // The failsafe's tick count as last read, and when it last changed (steady clock, s).
  int16_t last_ticks_ = 0;
  double ticks_changed_s_ = 0;
  std::string error_;
};

}  // namespace levyswarm::hw_bridge
