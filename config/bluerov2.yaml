# An ArduSub vehicle (BlueROV2 style) driven by levyswarm-agent through levyswarm-bridge
# (config/bridges/bluerov2.yaml): four horizontal distance sensors in the bridge's order.
name: bluerov2
description: MAVLink vehicles in a 20 x 20 m pool, L+P, four distance sensors
seed: 1
strategy: levy+apf          # levy+apf (L+P) | levy (L) | fixed (FL)
robots: 4
targets: 8
dt_s: 0.032                 # Webots' default basic time step
max_time_s: 3600

arena:
  width_m: 20
  height_m: 20
  wall_thickness_m: 0.1

obstacles:
  count: 20
  min_size_m: 0.4           # a box's side or a cylinder's diameter
  max_size_m: 2.0
  cylinder_fraction: 0.5
  clearance_m: 0.6          # narrowest corridor kept open (2 robot diameters)

placements:
  robots_clear_of_targets: true   # no robot starts within a target's sensing range

robot:                      # a two-wheeled body with six IR sensors, like Jasmine, scaled up
  radius_m: 0.15
  max_speed_mps: 0.6
  max_turn_rate_radps: 3.0
  wheel_base_m: 0.25

sensors:
  ir:
    angles_deg: [0, 90, 180, -90]   # forward, left, back, right (bridges/bluerov2.yaml)
    aperture_deg: 28.6
    rays_per_sensor: 3
    max_range_m: 5.0
    noise_stddev_m: 0.0
  neighbours:
    range_m: 1.5            # active range-and-bearing sensing
  targets:
    sensing_range_m: 1.0    # r_v: a target "transmits within the same range as robot sensor"
    pheromone_radius_m: 3.0 # "wider than the sensing range"

controller:
  speed_mps: 0.3            # a cautious ROV speed
  max_turn_rate_radps: 3.0
  heading_gain_per_s: 3.0
  steps:
    generator: mantegna     # eqs. 10-11 | cms (exact stable law) | power-law
    alpha: 1.0              # stability index, 0 < alpha <= 2, or auto (eqs. 3-5)
    mantegna_n: 100
    length_unit_m: 1.0      # one unit of |z|
    max_step_m: 28.28       # the arena's diagonal
    fixed_step_m: 1.0       # the FL baseline's step
  turn:
    turn_rate_stddev_radps: 1.5   # omega ~ N(0, 1.5) for each L = 0 phase (eq. 9)
    turn_duration_s: 1.0
  avoidance:
    ir_threshold_m: 1.0
    forward_half_angle_deg: 63
  potential_field:          # Khatib's repulsion, on for levy+apf only
    k_rep: 0.5
    rho0_m: 1.5
  pheromone:
    model: disperse         # off | avoid | disperse | decay (docs/experiments.md, "Pheromone models")
  catching:
    catch_range_m: 0.5
    approach_timeout_s: 20
    ignore_after_timeout_s: 30
