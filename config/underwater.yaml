# The paper's search made 3D, as its target application (the ANGELS project) is: a 20 x 20 m
# patch of sea 10 m deep, rocks on the seabed, targets on or near the seabed, 10 small AUVs.
# The underwater section switches the world to the 3D physics and sensors (docs/underwater.md)
# and the controller to the 3D walk; every key left out takes its default in world/ and agents/.
name: underwater
description: 10 AUVs, 6 targets near the seabed, L+P, a 20 x 20 x 10 m volume
seed: 1
strategy: levy+apf          # levy+apf (L+P) | levy (L) | fixed (FL)
robots: 10
targets: 6
dt_s: 0.032
max_time_s: 3600
control_period_steps: 4     # the AUVs think every 0.128 s; physics runs at 0.032 s / 8 substeps

arena:                      # the horizontal extent; the walls become vertical planes
  width_m: 20
  height_m: 20

obstacles:                  # rocks: footprints drawn as in 2D, heights drawn in underwater.rocks
  count: 12
  min_size_m: 0.5
  max_size_m: 2.5
  cylinder_fraction: 0.5
  clearance_m: 0.8

robot:
  radius_m: 0.15            # the AUV's horizontal half-length (placement and sonar rim)
  max_speed_mps: 0.6
  max_turn_rate_radps: 1.5

sensors:
  ir:                       # underwater these are level sonar beams (IR does not carry in water)
    angles_deg: [0, 45, 90, 180, -90, -45]
    aperture_deg: 20
    rays_per_sensor: 3
    max_range_m: 2.0
    noise_stddev_m: 0.02
  targets:
    sensing_range_m: 1.5    # 3D detection radius
    pheromone_radius_m: 4.0 # 3D radius of a found target's repelling signal
    line_of_sight: true     # a rock hides an unfound target; the pheromone (radio) passes rock
    pheromone_half_life_s: 0  # 0: never fades

underwater:
  enabled: true
  depth_m: 10
  vehicle: swarm-auv        # or bluerov2-heavy, or a map {preset: ..., mass_kg: ..., ...}
  water:
    density_kgpm3: 1025
    gravity_mps2: 9.81
    substeps: 8
    current:
      uniform_mps: [0.05, 0.02, 0.0]
      gauss_markov_stddev_mps: 0.03
      gauss_markov_time_s: 60
  ranging:                  # acoustic modems / blue-light ranging between AUVs
    range_m: 4.0
    range_noise_stddev_m: 0.05
    bearing_noise_stddev_rad: 0.05
    elevation_noise_stddev_rad: 0.05
    dropout_probability: 0.1
    update_period_s: 0.512
    line_of_sight: true     # a rock between two AUVs hides them from each other
  target_detection_probability: 0.8   # per control step within the detection radius
  rocks:
    min_height_m: 0.5
    max_height_m: 2.5
  targets:                  # drawn targets lie this far above the seabed
    min_height_m: 0.1
    max_height_m: 0.5
  start_depth:              # drawn AUVs start at these depths
    min_m: 1.0
    max_m: 4.0

controller:
  speed_mps: 0.5
  max_turn_rate_radps: 1.0
  max_vertical_mps: 0.3
  heading_gain_per_s: 2.0
  depth_margin_m: 0.8
  steps:
    generator: mantegna
    alpha: 1.0
    length_unit_m: 1.0
    max_step_m: 30.0        # about the volume's diagonal
    fixed_step_m: mean      # FL: the mean step of the Levy walk
  avoidance:
    ir_threshold_m: 0.8
    forward_half_angle_deg: 50
  potential_field:
    k_rep: 0.5
    rho0_m: 2.0
  catching:
    catch_range_m: 0.6
    approach_timeout_s: 40
    ignore_after_timeout_s: 30
