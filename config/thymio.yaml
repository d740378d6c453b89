# Thymio II robots (real ones, or asebaplayground's) driven by levyswarm-agent through
# levyswarm-bridge (config/bridges/thymio.yaml): the paper's controller scaled to a Thymio's
# size, speed and seven horizontal IR sensors. docs/real-robots.md has the worked example.
# The world part (arena, obstacles) is only used if a world also runs (mixed swarms).
name: thymio
description: Thymio II robots in a 1 x 1 m arena, L+P, controller scaled to the Thymio
seed: 1
strategy: levy+apf          # levy+apf (L+P) | levy (L) | fixed (FL)
robots: 4
targets: 0
dt_s: 0.032                 # Webots' default basic time step
max_time_s: 600

arena:
  width_m: 1.0
  height_m: 1.0
  wall_thickness_m: 0.02

obstacles:
  count: 0
  min_size_m: 0.05          # a box's side or a cylinder's diameter
  max_size_m: 0.1
  cylinder_fraction: 0.5
  clearance_m: 0.25         # narrowest corridor kept open (2 robot diameters)

placements:
  robots_clear_of_targets: true   # no robot starts within a target's sensing range

robot:                      # Thymio II: 11 x 11 cm, 20 cm/s at full speed
  radius_m: 0.056
  max_speed_mps: 0.2
  max_turn_rate_radps: 3.0
  wheel_base_m: 0.0935

sensors:
  ir:
    # prox.horizontal[0..6]: front left to front right, then back left, back right
    angles_deg: [40, 20, 0, -20, -40, 170, -170]
    aperture_deg: 20
    rays_per_sensor: 3
    max_range_m: 0.13
    noise_stddev_m: 0.0
  neighbours:
    range_m: 0.3            # active range-and-bearing sensing (none on a bare Thymio)
  targets:
    sensing_range_m: 0.2    # r_v: a target "transmits within the same range as robot sensor"
    pheromone_radius_m: 0.4 # "wider than the sensing range"

controller:
  speed_mps: 0.08           # 8 cm/s: the paper's k scaled to a Thymio
  max_turn_rate_radps: 2.0
  heading_gain_per_s: 3.0
  steps:
    generator: mantegna     # eqs. 10-11 | cms (exact stable law) | power-law
    alpha: 1.0              # stability index, 0 < alpha <= 2, or auto (eqs. 3-5)
    mantegna_n: 100
    length_unit_m: 0.1      # one unit of |z|
    max_step_m: 1.41        # the arena's diagonal
    fixed_step_m: 0.1       # the FL baseline's step
  turn:
    turn_rate_stddev_radps: 1.5   # omega ~ N(0, 1.5) for each L = 0 phase (eq. 9)
    turn_duration_s: 1.0
  avoidance:
    ir_threshold_m: 0.07
    forward_half_angle_deg: 63
  potential_field:          # Khatib's repulsion, on for levy+apf only
    k_rep: 0.5
    rho0_m: 0.3
  pheromone:
    model: disperse         # off | avoid | disperse | decay (docs/experiments.md, "Pheromone models")
  catching:
    catch_range_m: 0.1
    approach_timeout_s: 20
    ignore_after_timeout_s: 30
