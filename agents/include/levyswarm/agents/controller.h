#pragma once
// The paper's controller (Fig. 4, section IV-A) as a pure function
// (params, state, sensor frame, rng) -> motion command.

#include <array>
#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

#include "levyswarm/agents/potential_field.h"
#include "levyswarm/agents/rng.h"
#include "levyswarm/agents/sensor_frame.h"
#include "levyswarm/agents/step_length.h"
#include "levyswarm/agents/turning.h"

namespace levyswarm::agents {

/// The states of Fig. 4, plus the pheromone avoidance the paper describes in section V-B.
enum class Mode : uint8_t {
  kCollisionAvoidance = 0,  ///< walking a step (L = 1) with IR obstacle avoidance
  kTurning = 1,             ///< L = 0: turning in place at the Gaussian rate omega
  kPotentialField = 2,      ///< a neighbour within rho_0: moving along the repulsive force
  kCatchingTarget = 3,      ///< an unfound target detected: approaching it, then claiming it
  kAvoidingPheromone = 4,   ///< a found target's repelling signal heard: steering away
};
inline constexpr int kModeCount = 5;
std::string_view to_string(Mode m);

/// Jasmine's six IR sensors, counter-clockwise from forward, in radians.
inline constexpr std::array<double, kJasmineIrCount> kJasmineIrAnglesRad = {
    0.0, 1.0471975511965976, 2.0943951023931953, 3.141592653589793, -2.0943951023931953,
    -1.0471975511965976};

struct AvoidanceParams {
  /// An IR range below this on a forward-facing sensor ends the step early, in metres.
  double ir_threshold_m = 0.15;
  /// Sensors within this angle of forward count as forward-facing, in radians.
  double forward_half_angle_rad = 1.1;
  /// Smallest turn rate when turning away from an obstacle, in radians per second.
  double min_avoid_turn_rate_radps = 1.0;
};

struct CatchParams {
  /// Distance at which the robot claims a target, in metres (within the sensing range).
  double catch_range_m = 0.5;
  /// Give up an approach after this long, in seconds (e.g. a target behind an obstacle).
  double approach_timeout_s = 20.0;
  /// After giving up, ignore that target for this long, in seconds.
  double ignore_after_timeout_s = 30.0;
};

/// How a robot reacts to a found target's repelling signal (docs/experiments.md, "Pheromone
/// models"). In every model a detected unfound target wins over the pheromone.
enum class PheromoneModel : uint8_t {
  kOff,       ///< the signal is ignored
  kAvoid,     ///< steer away while any signal is heard (a found target fences off its disc)
  kDisperse,  ///< entering a signal's radius ends the step: eq. 9's turn and a fresh step; that
              ///< signal is then ignored until the robot has left its radius
  kDecay,     ///< as kAvoid, with a signal whose radius fades (sensors.targets half-life)
  kReflect,   ///< as kDisperse, but the turn faces away from the signal (a reflecting edge)
};
/// "off", "avoid", "disperse", "decay", "reflect".
std::string_view to_string(PheromoneModel m);
/// Inverse of to_string; throws std::invalid_argument naming the allowed values.
PheromoneModel pheromone_model_from_string(std::string_view name);

struct PheromoneParams {
  /// The default is the reading under which the paper's own searches all end (see the docs).
  PheromoneModel model = PheromoneModel::kDisperse;
};

/// Which strategy a parameter set implements: the paper's L+P, L and FL, and the baselines the
/// search literature uses (docs/experiments.md, "Baselines").
enum class Strategy {
  kLevyApf,     ///< L+P: Levy steps, the potential field on
  kLevy,        ///< L: Levy steps
  kFixed,       ///< FL: constant steps of fixed_step_m
  kBrownian,    ///< BW: exponential steps of mean fixed_step_m (a Brownian walk's)
  kCorrelated,  ///< CRW: constant steps, each turn a wrapped Cauchy angle of E[cos] mean_cosine
  kBallistic,   ///< BA: straight on until an obstacle, a robot, a signal or a target cuts the walk
};
std::string_view to_string(Strategy s);
/// "levy+apf", "levy", "fixed", "brownian", "crw", "ballistic" (and the labels L+P, L, FL, BW,
/// CRW, BA); throws std::invalid_argument naming the allowed values.
Strategy strategy_from_string(std::string_view name);
/// Every strategy's name, in the enum's order: the one list flags and files check against.
std::vector<std::string_view> strategy_names();

struct ControllerParams {
  double speed_mps = 0.6;             ///< k of eq. 9, in metres per second
  double max_turn_rate_radps = 3.0;   ///< bound on the commanded yaw rate, in radians per second
  double max_vertical_mps = 0.3;      ///< bound on the commanded heave (3D), in metres per second
  double heading_gain_per_s = 3.0;    ///< yaw rate per radian of heading error, in 1/s
  /// Steering states (potential field, pheromone, approach) obey eq. 9: they turn in place
  /// (L = 0) while the heading error exceeds this, and translate without turning (L = 1)
  /// otherwise, in radians (2D).
  double align_tolerance_rad = 0.15;
  /// 3D search (the underwater world): step directions isotropic on the sphere, the field and
  /// the pheromone in 3D, the seabed and the surface as obstacles. false: the paper's 2D walk.
  /// Read once, where a Controller is built: it picks the walk's geometry.
  bool three_d = false;
  /// 3D: clearance to the seabed or the surface below which the robot treats it as an
  /// obstacle (ends the step and heads away), in metres.
  double depth_margin_m = 1.0;
  /// 3D: > 0 flies the search as survey AUVs do, at this altitude over the seabed (the
  /// altimeter's clearance below, rock tops included): every walk and turn is level and the
  /// heave holds the altitude, except while catching a target; in metres, 0 = the free 3D walk.
  double survey_altitude_m = 0.0;
  /// The altitude hold's heave per metre of altitude error, in 1/s.
  double altitude_gain_per_s = 1.0;
  StepLengthParams steps;
  TurnParams turn;
  AvoidanceParams avoidance;
  PotentialFieldParams potential_field;
  PheromoneParams pheromone;
  CatchParams catching;
  /// Angles of the IR sensors in the order of SensorFrame::ir_ranges_m, in radians.
  std::vector<double> ir_angles_rad{kJasmineIrAnglesRad.begin(), kJasmineIrAnglesRad.end()};
};

/// The strategies' presets: only L+P has the potential field; all keep the pheromone model, as in
/// the paper's experiments.
ControllerParams preset(Strategy s);

/// p turned into strategy s: FL and CRW switch the generator to fixed (CRW also the turn to
/// wrapped_cauchy), BW to exponential, BA to ballistic; L and L+P keep p's Levy generator
/// (mantegna when p's is a baseline's); the potential field is on only for L+P.
ControllerParams apply_strategy(ControllerParams p, Strategy s);

/// Throws std::invalid_argument naming the field if p is out of range.
void validate(const ControllerParams& p);

/// Counters for observers and results; never used to decide anything.
struct ControllerCounters {
  uint64_t steps_started = 0;     ///< walking phases begun (generator draws)
  /// Walking phases ended with some of their step left, whatever ended them: the sum of the
  /// four causes below.
  uint64_t steps_cut_short = 0;
  uint64_t steps_cut_by_obstacle = 0;   ///< a wall or obstacle ahead (3D: the seabed, the surface)
  uint64_t steps_cut_by_field = 0;      ///< the potential field took over (after: fresh_step)
  uint64_t steps_cut_by_pheromone = 0;  ///< a found target's signal (every model that reacts)
  uint64_t steps_cut_by_target = 0;     ///< an approach to a detected target began
  uint64_t turns = 0;             ///< turn phases begun
  uint64_t field_entries = 0;     ///< entries into the potential-field routine
  uint64_t pheromone_entries = 0; ///< entries into pheromone avoidance
  uint64_t claims_sent = 0;       ///< commands that carried a claim
  uint64_t approaches_abandoned = 0;
  uint64_t invalid_readings = 0;  ///< NaN, Inf or negative readings dropped from frames
  uint64_t dispersals = 0;        ///< disperse model: turns away on entering a signal's radius
  /// Simulated time spent in each Mode (indexed by its value), in seconds.
  std::array<double, kModeCount> time_in_mode_s{};
};

/// total += c, field by field (a swarm's totals; summed in robot id order, the sum is the same
/// bits in every way of running).
void accumulate(ControllerCounters& total, const ControllerCounters& c);

/// Everything the controller remembers between steps; exposed for observers and tests.
struct ControllerState {
  Mode mode = Mode::kCollisionAvoidance;
  SquareWave wave;              ///< L(t)
  double turn_rate_radps = 0.0; ///< omega of the current turn phase
  bool started = false;         ///< false until the first step has been drawn
  int32_t target_id = -1;       ///< target being approached in kCatchingTarget
  /// Time spent approaching target_id, in seconds; kept when an obstacle interrupts the
  /// approach and the robot comes back to the same target (approached_id).
  double approach_s = 0.0;
  int32_t approached_id = -1;   ///< the target approach_s belongs to, -1 after a claim or timeout
  /// Disperse model: repelling signals heard at the last step (ascending ids), and whether a
  /// newly entered signal still waits for its turn away.
  std::vector<int32_t> pheromone_heard;
  bool dispersal_pending = false;
  double dispersal_bearing_rad = 0.0;  ///< away from the newly entered signals, body frame
  double time_s = 0.0;          ///< controller's own clock: sum of dt, in seconds
  /// Targets ignored after an abandoned approach, with the time until which they are ignored.
  std::vector<std::pair<int32_t, double>> ignored_until_s;
  ControllerCounters counters;
  // 3D only: the current step's direction and speed.
  double dir_z = 0.0;           ///< vertical component of the step's unit direction
  double walk_speed_mps = 0.0;  ///< speed along the step's direction, in metres per second
};

/// A unit vector uniformly distributed on the sphere (z = cos(polar angle) uniform in [-1, 1],
/// azimuth uniform): a uniform polar angle would crowd the poles.
struct Direction3 {
  double x = 1.0, y = 0.0, z = 0.0;
};
Direction3 sample_isotropic_direction(Rng& rng);

namespace internal {
class Geometry;
}

/// A robot's controller: its params and the geometry of its walk, the paper's plane or (with
/// params.three_d) the underwater volume, chosen once here. Both run one state machine, Fig. 4's
/// checks in one order; what differs between the two is a named rule of the geometry
/// (agents/src/controller.cc).
class Controller {
 public:
  explicit Controller(ControllerParams params);

  const ControllerParams& params() const { return params_; }

  /// One control step of duration dt_s. Any frame is accepted: non-finite readings are dropped
  /// (and counted), and the result always satisfies |linear| <= speed_mps (linear >= 0),
  /// |angular| <= max_turn_rate_radps, |vertical| <= max_vertical_mps, all finite.
  MotionCommand step(ControllerState& s, const SensorFrame& frame, double dt_s, Rng& rng) const;

 private:
  ControllerParams params_;
  const internal::Geometry* geometry_;  ///< static storage, never null
};

/// Controller(p).step(s, frame, dt_s, rng) without keeping the Controller (tests, one-off
/// callers); a robot's loop keeps a Controller.
MotionCommand step(const ControllerParams& p, ControllerState& s, const SensorFrame& frame,
                   double dt_s, Rng& rng);

/// Bounds a command to the limits of p, mapping NaN to 0.
MotionCommand bound_command(MotionCommand c, const ControllerParams& p);

}  // namespace levyswarm::agents
