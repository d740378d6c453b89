# The experiment of Sutantyo et al. (SSRR 2010), section V: a walled 20 x 20 m arena with
# obstacles of different sizes and shapes at random, targets at random, robots deployed at
# random; the strategy L+P (Levy flight + potential field). Units are in every key's name.
# Every key is optional; what is left out takes the default in world/ and agents/ headers.
name: paper
description: 10 robots, 8 targets, L+P, the paper's 20 x 20 m arena
seed: 1
strategy: levy+apf          # levy+apf (L+P) | levy (L) | fixed (FL)
robots: 10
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
    angles_deg: [0, 60, 120, 180, -120, -60]   # Jasmine's layout
    aperture_deg: 28.6
    rays_per_sensor: 3
    max_range_m: 0.4
    noise_stddev_m: 0.0
  neighbours:
    range_m: 1.5            # active range-and-bearing sensing
    line_of_sight: true     # walls and obstacles hide a neighbour (IR does not pass them)
  targets:
    sensing_range_m: 1.0    # r_v: a target "transmits within the same range as robot sensor"
    pheromone_radius_m: 3.0 # "wider than the sensing range"
    line_of_sight: true     # walls and obstacles hide an unfound target; the pheromone is a
                            # radio message and is heard through them
    pheromone_half_life_s: 0  # 0: the pheromone never fades (else its radius halves per half-life)

controller:
  speed_mps: 0.6            # k = 60 cm/s (section V-A)
  max_turn_rate_radps: 3.0
  heading_gain_per_s: 3.0
  steps:
    generator: mantegna     # eqs. 10-11 | cms (exact stable law) | power-law
    alpha: 1.0              # stability index, 0 < alpha <= 2, or auto (eqs. 3-5)
    mantegna_n: 100
    length_unit_m: 1.0      # one unit of |z|
    max_step_m: 28.28       # the arena's diagonal
    fixed_step_m: mean      # FL's step: the mean step of this Levy walk (sample-steps --summary)
  turn:
    turn_rate_stddev_radps: 1.5   # omega ~ N(0, 1.5) for each L = 0 phase (eq. 9)
    turn_duration_s: 1.0
  avoidance:
    ir_threshold_m: 0.15
    forward_half_angle_deg: 63
  potential_field:          # Khatib's repulsion, on for levy+apf only
    k_rep: 0.5
    rho0_m: 1.5
    mobility_mps_per_n: 1.0 # speed = min_speed + mobility x |F|, up to speed_mps (section IV-A)
    min_speed_mps: 0.1
  pheromone:
    model: disperse         # off | avoid | disperse | decay (docs/experiments.md, "Pheromone models")
  catching:
    catch_range_m: 0.5
    approach_timeout_s: 20
    ignore_after_timeout_s: 30
