# levyswarm-bridge for an ArduSub vehicle (BlueROV2 style) over MAVLink v2 on UDP. The bridge
# is the ground station: ArduSub sends to UDP 14550 by default. Pair it with a scenario whose
# sensors.ir.angles_deg are [0, 90, 180, -90] (the orientations below, counter-clockwise).
description: ArduSub vehicle with four horizontal and one downward distance sensor
driver: mavlink
loop:
  rate_hz: 10
  command_timeout_s: 0.35    # a dead agent stops the vehicle within 0.5 s of the kill
  world_timeout_s: 0.3
  max_linear_mps: 0.5
  max_angular_radps: 0.8
  max_vertical_mps: 0.3
mavlink:
  listen: 0.0.0.0:14550
  # vehicle: 192.168.2.2:14555   # where to send; default: wherever the vehicle's frames come from
  target_system: 1
  orientations: [0, 6, 4, 2]     # MAV_SENSOR_ORIENTATION: forward, left (yaw 270), back, right (yaw 90)
  ir_max_range_m: 5.0
  reading_timeout_s: 1.0
  link_timeout_s: 3.0
  max_tilt_rad: 0.35
  full_forward_mps: 1.0          # MANUAL_CONTROL x = 1000
  full_yaw_radps: 1.0            # r = 1000
  full_vertical_mps: 0.5         # z = 0 / 1000: full down / up
