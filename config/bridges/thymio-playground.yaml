# levyswarm-bridge for asebaplayground's simulated Thymio II (Debian package aseba 1.6.99): the
# same as thymio.yaml but for the motion calibration, measured in the playground itself.
# Pair it with the scenario config/thymio.yaml for the agent: its sensors.ir.angles_deg follow
# prox_indices. At connect the bridge loads its failsafe program on the robot (replacing any
# program there) and drives the motors only through it.
description: Thymio II simulated by asebaplayground
driver: thymio
loop:
  rate_hz: 10                # sensor frames per second
  command_timeout_s: 0.35    # motors stop when no command came for this long (a dead agent: < 0.5 s)
  world_timeout_s: 0.3       # ... or when the world's rt/clock, once heard, is silent this long
  max_linear_mps: 0.2        # the Thymio's top speed
  max_angular_radps: 4.0
  connect_timeout_s: 2.0
  retry_period_s: 1.0
  robot_timeout_s: 1.0       # no answer from the robot for this long: lost, motors stopped
thymio:
  address: 127.0.0.1:33333   # asebaplayground serves each robot on its own port
  node_id: -1                # -1: the first node that answers
  prox_indices: [0, 1, 2, 3, 4, 5, 6]
  # [raw prox.horizontal, range from the sensor in m], measured in asebaplayground 1.6.99 with a
  # wall straight ahead of prox.horizontal[2]; calibrate a real Thymio the same way (its
  # readings depend on the surface's colour and the ambient light).
  calibration: [[1500, 0.12], [1896, 0.10], [2397, 0.08], [3008, 0.06], [3686, 0.04],
                [4265, 0.02], [4450, 0.01]]
  ir_max_range_m: 0.13       # what "nothing seen" reads as
  # Motion calibration measured in asebaplayground 1.6.99 from its true poses (D-Bus,
  # tests/system/hw_bridge_tests.py thymio_calibration): slower than the real robot's datasheet.
  units_per_mps: 3070
  units_per_radps: 143
  max_target: 500
  # The failsafe on the robot: its timer (every failsafe_tick_ms) zeroes the motors unless the
  # bridge refreshed them within heartbeat_timeout_s (it does at every frame). A dead bridge,
  # host or link stops the robot within heartbeat_timeout_s.
  failsafe_tick_ms: 50
  heartbeat_timeout_s: 0.3
