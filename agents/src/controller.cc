#include "levyswarm/agents/controller.h"
#include "levyswarm/agents/angles.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace levyswarm::agents {

std::string_view to_string(Mode m) {
  switch (m) {
    case Mode::kCollisionAvoidance: return "collision_avoidance";
    case Mode::kTurning: return "turning";
    case Mode::kPotentialField: return "potential_field";
    case Mode::kCatchingTarget: return "catching_target";
    case Mode::kAvoidingPheromone: return "avoiding_pheromone";
  }
  return "?";
}

std::string_view to_string(PheromoneModel m) {
  switch (m) {
    case PheromoneModel::kOff: return "off";
    case PheromoneModel::kAvoid: return "avoid";
    case PheromoneModel::kDisperse: return "disperse";
    case PheromoneModel::kDecay: return "decay";
    case PheromoneModel::kReflect: return "reflect";
  }
  return "?";
}

PheromoneModel pheromone_model_from_string(std::string_view name) {
  for (PheromoneModel m : {PheromoneModel::kOff, PheromoneModel::kAvoid, PheromoneModel::kDisperse,
                           PheromoneModel::kDecay, PheromoneModel::kReflect})
    if (name == to_string(m)) return m;
  throw std::invalid_argument("unknown pheromone model '" + std::string(name) +
                              "' (allowed: off, avoid, disperse, decay, reflect)");
}

namespace {

bool finite_all(double a, double b, double c) {
  return std::isfinite(a) && std::isfinite(b) && std::isfinite(c);
}

// The frame with every unusable reading removed; the step loop never throws on bad input.
struct CleanFrame {
  std::vector<double> ir_m;
  std::vector<NeighbourReading> neighbours;
  std::vector<BeaconReading> beacons;
  /// To the seabed and the surface, in metres; an unreadable one counts as far (1e9).
  double clearance_below_m = 1e9;
  double clearance_above_m = 1e9;
};

CleanFrame sanitize(const SensorFrame& f, ControllerCounters& counters) {
  CleanFrame c;
  const double max_range =
      std::isfinite(f.ir_max_range_m) && f.ir_max_range_m > 0.0 ? f.ir_max_range_m : 1.0e9;
  c.ir_m.reserve(f.ir_ranges_m.size());
  for (double r : f.ir_ranges_m) {
    if (!std::isfinite(r) || r < 0.0) {
      ++counters.invalid_readings;
      c.ir_m.push_back(max_range);  // an unreadable sensor sees nothing
    } else {
      c.ir_m.push_back(std::min(r, max_range));
    }
  }
  for (const auto& n : f.neighbours) {
    if (finite_all(n.range_m, n.bearing_rad, n.elevation_rad) && n.range_m >= 0.0)
      c.neighbours.push_back(n);
    else
      ++counters.invalid_readings;
  }
  for (const auto& b : f.beacons) {
    if (finite_all(b.range_m, b.bearing_rad, b.elevation_rad) && b.range_m >= 0.0)
      c.beacons.push_back(b);
    else
      ++counters.invalid_readings;
  }
  if (std::isfinite(f.clearance_below_m)) c.clearance_below_m = f.clearance_below_m;
  if (std::isfinite(f.clearance_above_m)) c.clearance_above_m = f.clearance_above_m;
  return c;
}

// Whether a forward-facing IR sensor reads below threshold, and which way to turn away:
// -1 (clockwise) when the obstacle is more to the left, +1 when more to the right, 0 if dead ahead.
struct Blockage {
  bool blocked = false;
  int away_sign = 0;
};

Blockage forward_blockage(const ControllerParams& p, const std::vector<double>& ir_m) {
  Blockage b;
  double lateral = 0.0;
  const size_t n = std::min(ir_m.size(), p.ir_angles_rad.size());
  for (size_t i = 0; i < n; ++i) {
    const double angle = wrap_angle(p.ir_angles_rad[i]);
    if (std::abs(angle) > p.avoidance.forward_half_angle_rad) continue;
    const double depth = p.avoidance.ir_threshold_m - ir_m[i];
    if (depth <= 0.0) continue;
    b.blocked = true;
    lateral += depth * std::sin(angle);
  }
  if (lateral > 1e-12) b.away_sign = -1;
  if (lateral < -1e-12) b.away_sign = 1;
  return b;
}

MotionCommand steer(const ControllerParams& p, double heading_error_rad) {
  const double err = wrap_angle(heading_error_rad);
  MotionCommand c;
  c.angular_radps = std::clamp(p.heading_gain_per_s * err, -p.max_turn_rate_radps,
                               p.max_turn_rate_radps);
  c.linear_mps = p.speed_mps * std::max(0.0, std::cos(err));
  return c;
}

// Eq. 9 for the steering states (2D): x' = L k cos(theta), theta' = (1 - L) omega, so a robot
// either turns in place or translates, never both: it turns toward the wanted heading until it
// is within align_tolerance_rad of it, then goes straight at speed_mps.
MotionCommand drive(const ControllerParams& p, double heading_error_rad, double speed_mps) {
  const double err = wrap_angle(heading_error_rad);
  MotionCommand c;
  if (std::abs(err) > p.align_tolerance_rad)
    c.angular_radps = std::clamp(p.heading_gain_per_s * err, -p.max_turn_rate_radps,
                                 p.max_turn_rate_radps);
  else
    c.linear_mps = speed_mps;
  return c;
}

void begin_walk(const ControllerParams& p, ControllerState& s, Rng& rng) {
  s.mode = Mode::kCollisionAvoidance;
  start_walk(s.wave, sample_step_m(p.steps, rng), p.speed_mps);
  ++s.counters.steps_started;
}

void begin_turn(const ControllerParams& p, ControllerState& s, double omega_radps) {
  s.mode = Mode::kTurning;
  s.turn_rate_radps = std::clamp(omega_radps, -p.max_turn_rate_radps, p.max_turn_rate_radps);
  start_turn(s.wave, p.turn.turn_duration_s);
  ++s.counters.turns;
}

// A turn phase (L = 0) that ends facing heading_rad (body frame), at the fastest rate.
void begin_turn_to(const ControllerParams& p, ControllerState& s, double heading_rad) {
  const double angle = wrap_angle(heading_rad);
  s.mode = Mode::kTurning;
  s.turn_rate_radps = angle >= 0.0 ? p.max_turn_rate_radps : -p.max_turn_rate_radps;
  start_turn(s.wave, std::abs(angle) / p.max_turn_rate_radps);
  ++s.counters.turns;
}

// A turn phase consumes this tick too: L(t) = 0 from now on.
MotionCommand turning_command(ControllerState& s, double dt_s) {
  advance(s.wave, dt_s);
  MotionCommand c;
  c.angular_radps = s.turn_rate_radps;
  return c;
}

bool is_ignored(const ControllerState& s, int32_t id) {
  return std::any_of(s.ignored_until_s.begin(), s.ignored_until_s.end(),
                     [id](const auto& e) { return e.first == id; });
}

const BeaconReading* find_unfound(const CleanFrame& f, int32_t id) {
  for (const auto& b : f.beacons)
    if (b.target_id == id && !b.repelling) return &b;
  return nullptr;
}

const BeaconReading* nearest_unfound(const CleanFrame& f, const ControllerState& s) {
  const BeaconReading* best = nullptr;
  for (const auto& b : f.beacons) {
    if (b.repelling || is_ignored(s, b.target_id)) continue;
    // Ties go to the lower id so that the choice does not depend on the frame's order.
    if (!best || b.range_m < best->range_m ||
        (b.range_m == best->range_m && b.target_id < best->target_id))
      best = &b;
  }
  return best;
}

// A walk (L = 1) that still had some of its step left ends here: counted, in all and by cause.
void cut_step(ControllerState& s, uint64_t ControllerCounters::*cause) {
  if (s.mode != Mode::kCollisionAvoidance || !(s.wave.remaining_s > 0.0)) return;
  ++s.counters.steps_cut_short;
  ++(s.counters.*cause);
}

// The field and the pheromone: mode m from now on, an entry counted when it is new.
void enter(ControllerState& s, Mode m, uint64_t& entries) {
  if (s.mode != m) ++entries;
  s.mode = m;
}

// The 3D walk's motions, for the Spatial geometry below.

// A step along a fresh isotropic direction: turn in place by its azimuth (the robot has no
// compass: the azimuth is relative to its heading), then walk along it. `away` forces the sign
// of the vertical component (+1 up, -1 down, 0 free), for the seabed and the surface.
void begin_turn_3d(const ControllerParams& p, ControllerState& s, Rng& rng, int away,
                   double azimuth_rad) {
  const Direction3 d = sample_isotropic_direction(rng);
  double dz = d.z;
  if (away != 0) dz = away * std::abs(dz);
  if (p.survey_altitude_m > 0.0) dz = 0.0;  // level: the altitude hold keeps the height
  s.dir_z = dz;
  const double azimuth = std::isnan(azimuth_rad) ? std::atan2(d.y, d.x) : azimuth_rad;
  s.mode = Mode::kTurning;
  const double rate = p.max_turn_rate_radps;
  s.turn_rate_radps = azimuth >= 0.0 ? rate : -rate;
  start_turn(s.wave, std::abs(azimuth) / rate);
  ++s.counters.turns;
}

// Speed along a direction with vertical component dz, so that the heave stays within limits.
double walk_speed(const ControllerParams& p, double dz) {
  const double vertical = std::abs(dz) * p.speed_mps;
  if (vertical <= p.max_vertical_mps || vertical == 0.0) return p.speed_mps;
  return p.max_vertical_mps / std::abs(dz);
}

void begin_walk_3d(const ControllerParams& p, ControllerState& s, Rng& rng) {
  s.mode = Mode::kCollisionAvoidance;
  s.walk_speed_mps = walk_speed(p, s.dir_z);
  start_walk(s.wave, sample_step_m(p.steps, rng), s.walk_speed_mps);
  ++s.counters.steps_started;
}

MotionCommand walk_command(const ControllerState& s) {
  MotionCommand c;
  const double horizontal = std::sqrt(std::max(0.0, 1.0 - s.dir_z * s.dir_z));
  c.linear_mps = s.walk_speed_mps * horizontal;
  c.vertical_mps = s.walk_speed_mps * s.dir_z;
  return c;
}

// Heads along a 3D vector given in the level body frame.
MotionCommand steer_3d(const ControllerParams& p, const Eigen::Vector3d& v) {
  const double horizontal = v.head<2>().norm();
  MotionCommand c = steer(p, horizontal > 0.0 ? std::atan2(v.y(), v.x()) : 0.0);
  const double n = v.norm();
  if (n > 0.0) {
    c.linear_mps *= horizontal / n;
    c.vertical_mps = p.speed_mps * v.z() / n;
  }
  return c;
}

Eigen::Vector3d unit_from(double bearing, double elevation) {
  const double ce = std::cos(elevation);
  return {ce * std::cos(bearing), ce * std::sin(bearing), std::sin(elevation)};
}

// The catching-target rules of 2D and 3D alike (section IV-C): a robot that hears an unfound
// target approaches it; when that target is found (its pheromone is on) or lost, or the approach
// takes too long (then it is ignored for a while), the robot turns away to search elsewhere.
// may_enter: whether the robot's state lets it start an approach (Geometry::may_start_approach).
enum class Catching { kNo, kApproach, kTurnAway };
Catching update_catching(const ControllerParams& p, ControllerState& s, const CleanFrame& f,
                         double dt_s, bool may_enter, const BeaconReading*& target) {
  if (s.mode == Mode::kCatchingTarget && !find_unfound(f, s.target_id)) {
    s.target_id = -1;
    s.approached_id = -1;
    return Catching::kTurnAway;
  }
  if (s.mode != Mode::kCatchingTarget && may_enter) {
    if (const BeaconReading* b = nearest_unfound(f, s)) {
      cut_step(s, &ControllerCounters::steps_cut_by_target);
      s.mode = Mode::kCatchingTarget;
      s.target_id = b->target_id;
      // An approach an obstacle interrupted goes on with its clock, so the timeout still holds.
      if (b->target_id != s.approached_id) s.approach_s = 0.0;
      s.approached_id = b->target_id;
    }
  }
  if (s.mode != Mode::kCatchingTarget) return Catching::kNo;
  s.approach_s += dt_s;
  if (s.approach_s > p.catching.approach_timeout_s) {
    s.ignored_until_s.emplace_back(s.target_id, s.time_s + p.catching.ignore_after_timeout_s);
    s.target_id = -1;
    s.approached_id = -1;
    ++s.counters.approaches_abandoned;
    return Catching::kTurnAway;
  }
  target = find_unfound(f, s.target_id);
  return Catching::kApproach;
}

// Disperse and reflect models: the repelling signals heard now that were not heard at the last
// step, as a direction away from them (nearer ones weigh more), in the body frame; zero when
// none is new. The other models return zero.
Eigen::Vector3d newly_entered_signals(const ControllerParams& p, ControllerState& s,
                                      const CleanFrame& f) {
  Eigen::Vector3d away = Eigen::Vector3d::Zero();
  if (p.pheromone.model != PheromoneModel::kDisperse && p.pheromone.model != PheromoneModel::kReflect)
    return away;
  std::vector<int32_t> heard;
  for (const auto& b : f.beacons) {
    if (!b.repelling) continue;
    heard.push_back(b.target_id);
    if (std::binary_search(s.pheromone_heard.begin(), s.pheromone_heard.end(), b.target_id))
      continue;
    const double ce = std::cos(b.elevation_rad);
    away -= Eigen::Vector3d(ce * std::cos(b.bearing_rad), ce * std::sin(b.bearing_rad),
                            std::sin(b.elevation_rad)) /
            std::max(b.range_m, 0.05);
  }
  std::sort(heard.begin(), heard.end());
  heard.erase(std::unique(heard.begin(), heard.end()), heard.end());
  s.pheromone_heard = std::move(heard);
  return away;
}

// Avoid and decay models: away from every repelling signal heard, nearer ones weighing more (the
// floor keeps a reading at range 0 finite); zero for the other models or when none is heard.
Eigen::Vector3d away_from_signals(const ControllerParams& p, const CleanFrame& f) {
  Eigen::Vector3d away = Eigen::Vector3d::Zero();
  if (p.pheromone.model != PheromoneModel::kAvoid && p.pheromone.model != PheromoneModel::kDecay)
    return away;
  for (const auto& b : f.beacons) {
    if (!b.repelling) continue;
    away -= unit_from(b.bearing_rad, b.elevation_rad) / std::max(b.range_m, 0.05);
  }
  return away;
}

}  // namespace

// The Fig. 4 rules that differ between the paper's plane and the underwater volume, each named;
// fig4_step applies them in its one order of checks. A Controller picks one geometry when it is
// built (geometry_for), so no step asks which world it is in.
namespace internal {

class Geometry {
 public:
  virtual ~Geometry() = default;
  /// The first phase of a run.
  virtual void begin_first_phase(const ControllerParams& p, ControllerState& s, Rng& rng) const = 0;
  /// Whether an approach to a heard target may begin in mode m.
  virtual bool may_start_approach(Mode m) const = 0;
  /// Whether an approach gives way to an obstacle ahead.
  virtual bool approach_avoids_obstacles() const = 0;
  /// Toward target, not yet within the catch range.
  virtual MotionCommand approach(const ControllerParams& p, const BeaconReading& target) const = 0;
  /// At the catch range: the motion that goes with the claim.
  virtual MotionCommand claiming(const ControllerParams& p, const BeaconReading& target) const = 0;
  /// The turn that ends a step, a lost or abandoned approach, or (disperse) entering a signal.
  virtual void begin_search_turn(const ControllerParams& p, ControllerState& s, Rng& rng) const = 0;
  /// Reflect model: a turn that ends facing azimuth_rad (body frame).
  virtual void begin_turn_facing(const ControllerParams& p, ControllerState& s, Rng& rng,
                                 double azimuth_rad) const = 0;
  /// The turn away from an obstacle: away_sign -1 clockwise, +1 counter-clockwise, 0 no wall
  /// ahead; depth_limit as depth_limit() returns it.
  virtual void begin_avoidance_turn(const ControllerParams& p, ControllerState& s, Rng& rng,
                                    int away_sign, int depth_limit) const = 0;
  /// The walking phase of a step, after its turn.
  virtual void begin_step(const ControllerParams& p, ControllerState& s, Rng& rng) const = 0;
  /// A fresh step once the field or the pheromone lets go.
  virtual void resume_walk(const ControllerParams& p, ControllerState& s, Rng& rng) const = 0;
  /// +1: the seabed is near and the step goes down; -1: the surface is near and it goes up; 0.
  virtual int depth_limit(const ControllerParams& p, double clearance_below_m,
                          double clearance_above_m, const ControllerState& s) const = 0;
  /// How strong a push (the field's force, the pheromone's) is in this space.
  virtual double size(const Eigen::Vector3d& push) const = 0;
  /// A steering state's command: along push (level body frame) at speed_mps.
  virtual MotionCommand steer_along(const ControllerParams& p, const Eigen::Vector3d& push,
                                    double speed_mps) const = 0;
  /// Walking the current step.
  virtual MotionCommand walk(const ControllerParams& p, const ControllerState& s) const = 0;
};

}  // namespace internal

namespace {

// The paper's walk on the floor (Fig. 4 and eq. 9; docs/experiments.md lists the departures).
class Planar final : public internal::Geometry {
 public:
  // The initial state is the walking phase of a first step (section IV-A).
  void begin_first_phase(const ControllerParams& p, ControllerState& s, Rng& rng) const override {
    begin_walk(p, s, rng);
  }
  // From walking ("if the robot found the object of interest during the 'Collision Avoidance'
  // state"), and from pheromone avoidance, since a detected unfound target wins over it.
  bool may_start_approach(Mode m) const override {
    return m == Mode::kCollisionAvoidance || m == Mode::kAvoidingPheromone;
  }
  // The IR sensors guard the approach; the robot comes back to the target from its next walk.
  bool approach_avoids_obstacles() const override { return true; }
  MotionCommand approach(const ControllerParams& p, const BeaconReading& target) const override {
    return drive(p, target.bearing_rad, p.speed_mps);
  }
  // A wheeled robot stops to claim.
  MotionCommand claiming(const ControllerParams&, const BeaconReading&) const override { return {}; }
  // Eq. 9's turn at a Gaussian rate, or (turn model uniform) to a uniformly drawn heading.
  void begin_search_turn(const ControllerParams& p, ControllerState& s, Rng& rng) const override {
    if (p.turn.model == TurnModel::kUniform)
      begin_turn_to(p, s, rng.uniform(-std::numbers::pi, std::numbers::pi));
    else if (p.turn.model == TurnModel::kWrappedCauchy)
      begin_turn_to(p, s, draw_wrapped_cauchy(p.turn.mean_cosine, rng));
    else
      begin_turn(p, s, draw_turn_rate(p.turn, p.max_turn_rate_radps, rng));
  }
  void begin_turn_facing(const ControllerParams& p, ControllerState& s, Rng&,
                         double azimuth_rad) const override {
    begin_turn_to(p, s, azimuth_rad);
  }
  // Away from the blocked side at a Gaussian rate no slower than min_avoid_turn_rate_radps (a
  // floor has no depth limit, so there is always a wall and a side).
  void begin_avoidance_turn(const ControllerParams& p, ControllerState& s, Rng& rng, int away_sign,
                            int) const override {
    const double magnitude = std::max(std::abs(draw_turn_rate(p.turn, p.max_turn_rate_radps, rng)),
                                      p.avoidance.min_avoid_turn_rate_radps);
    begin_turn(p, s, away_sign * magnitude);
  }
  void begin_step(const ControllerParams& p, ControllerState& s, Rng& rng) const override {
    begin_walk(p, s, rng);
  }
  void resume_walk(const ControllerParams& p, ControllerState& s, Rng& rng) const override {
    begin_walk(p, s, rng);
  }
  // A floor has neither seabed nor surface.
  int depth_limit(const ControllerParams&, double, double, const ControllerState&) const override {
    return 0;
  }
  // Only the level part moves a robot on a floor.
  double size(const Eigen::Vector3d& push) const override { return push.head<2>().norm(); }
  // Eq. 9: turn in place until aligned, then translate.
  MotionCommand steer_along(const ControllerParams& p, const Eigen::Vector3d& push,
                            double speed_mps) const override {
    return drive(p, std::atan2(push.y(), push.x()), speed_mps);
  }
  MotionCommand walk(const ControllerParams& p, const ControllerState&) const override {
    MotionCommand c;
    c.linear_mps = p.speed_mps;
    return c;
  }
};

// The underwater walk (docs/underwater.md, "Search in 3D"): steps along isotropic directions,
// the field and the pheromone in 3D, the seabed and the surface as obstacles.
class Spatial final : public internal::Geometry {
 public:
  // Every step begins by turning to its direction, the first one too.
  void begin_first_phase(const ControllerParams& p, ControllerState& s, Rng& rng) const override {
    begin_search_turn(p, s, rng);
  }
  // From every state: the underwater walk was built so, and docs/underwater.md's hash pins it.
  bool may_start_approach(Mode) const override { return true; }
  // No: the approach closes the vertical gap too and is not cut by the sonar or the depth
  // limits (as built; docs/underwater.md's hash pins it). The timeout still ends it.
  bool approach_avoids_obstacles() const override { return false; }
  // Turning and translating at once; the vertical gap closes in proportion, the horizontal one
  // slows within the catch range.
  MotionCommand approach(const ControllerParams& p, const BeaconReading& target) const override {
    MotionCommand c = steer(p, target.bearing_rad);
    c.vertical_mps = p.heading_gain_per_s * target.range_m * std::sin(target.elevation_rad);
    c.linear_mps *=
        std::min(1.0, target.range_m * std::cos(target.elevation_rad) / p.catching.catch_range_m);
    return c;
  }
  // Holds position while it claims, still turning toward the target.
  MotionCommand claiming(const ControllerParams& p, const BeaconReading& target) const override {
    MotionCommand c = steer(p, target.bearing_rad);
    c.linear_mps = 0.0;
    c.vertical_mps = 0.0;
    return c;
  }
  // A fresh isotropic direction.
  void begin_search_turn(const ControllerParams& p, ControllerState& s, Rng& rng) const override {
    begin_turn_3d(p, s, rng, 0, std::numeric_limits<double>::quiet_NaN());
  }
  void begin_turn_facing(const ControllerParams& p, ControllerState& s, Rng& rng,
                         double azimuth_rad) const override {
    begin_turn_3d(p, s, rng, 0, azimuth_rad);
  }
  // A fresh direction away from the seabed or surface; with a wall ahead, its azimuth is turned
  // away from the blocked side by 0.5 to pi.
  void begin_avoidance_turn(const ControllerParams& p, ControllerState& s, Rng& rng, int away_sign,
                            int depth_limit) const override {
    const double azimuth = away_sign != 0 ? away_sign * rng.uniform(0.5, std::numbers::pi)
                                          : std::numeric_limits<double>::quiet_NaN();
    begin_turn_3d(p, s, rng, depth_limit, azimuth);
  }
  void begin_step(const ControllerParams& p, ControllerState& s, Rng& rng) const override {
    begin_walk_3d(p, s, rng);
  }
  // A fresh direction, starting where the field or the pheromone left the robot's heading.
  void resume_walk(const ControllerParams& p, ControllerState& s, Rng& rng) const override {
    begin_turn_3d(p, s, rng, 0, 0.0);
    begin_walk_3d(p, s, rng);
  }
  // Only a walking step has a vertical direction; in the other modes (dz = 0) either clearance
  // below the margin is a limit.
  int depth_limit(const ControllerParams& p, double clearance_below_m, double clearance_above_m,
                  const ControllerState& s) const override {
    const double dz = s.mode == Mode::kCollisionAvoidance ? s.dir_z : 0.0;
    if (clearance_below_m < p.depth_margin_m && dz <= 0.0) return 1;
    if (clearance_above_m < p.depth_margin_m && dz >= 0.0) return -1;
    return 0;
  }
  double size(const Eigen::Vector3d& push) const override { return push.norm(); }
  // Heading and heave at once, the speed shared along the push.
  MotionCommand steer_along(const ControllerParams& p, const Eigen::Vector3d& push,
                            double speed_mps) const override {
    MotionCommand c = steer_3d(p, push);
    const double scale = speed_mps / p.speed_mps;
    c.linear_mps *= scale;
    c.vertical_mps *= scale;
    return c;
  }
  MotionCommand walk(const ControllerParams&, const ControllerState& s) const override {
    return walk_command(s);
  }
};

const Planar kPlanar;
const Spatial kSpatial;

// The one place where the scenario's choice becomes a geometry.
const internal::Geometry& geometry_for(const ControllerParams& p) {
  if (p.three_d) return kSpatial;
  return kPlanar;
}

// A wall ahead (the IR sensors, or 3D's level sonar) or a depth limit (3D's seabed, surface).
struct Obstacle {
  Blockage blockage;
  int depth_limit = 0;
  bool any() const { return blockage.blocked || depth_limit != 0; }
};

Obstacle obstacle_ahead(const internal::Geometry& g, const ControllerParams& p,
                        const ControllerState& s, const CleanFrame& f) {
  return {forward_blockage(p, f.ir_m), g.depth_limit(p, f.clearance_below_m, f.clearance_above_m, s)};
}

// Meeting an obstacle ends the step (counted when walking) with a turn away from it; with a
// wall dead ahead the side is a coin toss.
MotionCommand turn_away_from(const internal::Geometry& g, const ControllerParams& p,
                             ControllerState& s, const Obstacle& o, double dt_s, Rng& rng) {
  cut_step(s, &ControllerCounters::steps_cut_by_obstacle);
  int away_sign = 0;
  if (o.blockage.blocked) {
    away_sign = o.blockage.away_sign;
    if (away_sign == 0) away_sign = rng.uniform01() < 0.5 ? -1 : 1;
  }
  g.begin_avoidance_turn(p, s, rng, away_sign, o.depth_limit);
  return turning_command(s, dt_s);
}

// The state machine of Fig. 4, once for both geometries (docs/experiments.md lists where it
// departs from the paper). The order of checks: catching target (lost or given up, claiming,
// approaching), entering a found target's signal, the turn phase, obstacles, the potential
// field, the pheromone, and the walk.
MotionCommand fig4_step(const internal::Geometry& g, const ControllerParams& p, ControllerState& s,
                        const CleanFrame& f, double dt_s, Rng& rng) {
  if (!s.started) {
    s.started = true;
    g.begin_first_phase(p, s, rng);
  }
  const Eigen::Vector3d entered = newly_entered_signals(p, s, f);

  const BeaconReading* target = nullptr;
  const Catching catching = update_catching(p, s, f, dt_s, g.may_start_approach(s.mode), target);
  if (catching == Catching::kTurnAway) {
    g.begin_search_turn(p, s, rng);
    return turning_command(s, dt_s);
  }
  if (catching == Catching::kApproach) {
    if (target->range_m <= p.catching.catch_range_m) {
      MotionCommand c = g.claiming(p, *target);
      c.claim_target = target->target_id;
      ++s.counters.claims_sent;
      return c;
    }
    if (g.approach_avoids_obstacles()) {
      const Obstacle o = obstacle_ahead(g, p, s, f);
      if (o.any()) {
        s.target_id = -1;  // approached_id keeps the approach's clock for the way back
        return turn_away_from(g, p, s, o, dt_s, rng);
      }
    }
    return g.approach(p, *target);
  }

  // Entering a found target's signal ends the step: a turn (disperse: as when a step ends;
  // reflect: to face away from the signal), then a fresh step.
  if (entered.head<2>().squaredNorm() > 0.0) {
    ++s.counters.dispersals;
    cut_step(s, &ControllerCounters::steps_cut_by_pheromone);
    if (p.pheromone.model == PheromoneModel::kReflect)
      g.begin_turn_facing(p, s, rng, std::atan2(entered.y(), entered.x()));
    else
      g.begin_search_turn(p, s, rng);
    return turning_command(s, dt_s);
  }

  if (s.mode == Mode::kTurning) {
    if (s.wave.remaining_s > 0.0) return turning_command(s, dt_s);
    g.begin_step(p, s, rng);
  }

  // Every moving mode (L = 1) avoids obstacles first; meeting one ends the step early.
  const Obstacle o = obstacle_ahead(g, p, s, f);
  if (o.any()) return turn_away_from(g, p, s, o, dt_s, rng);

  if (p.potential_field.enabled) {
    const Eigen::Vector3d force = total_repulsive_force(f.neighbours, p.potential_field);
    const double size = g.size(force);
    const bool resume = p.potential_field.after == AfterField::kResumeStep;
    if (size > 0.0) {
      if (!resume) cut_step(s, &ControllerCounters::steps_cut_by_field);
      enter(s, Mode::kPotentialField, s.counters.field_entries);
      // Away along the force, as fast as the force says (section IV-A), within the body's limit.
      return g.steer_along(p, force, field_speed_mps(size, p.potential_field, p.speed_mps));
    }
    // Dispersed: a fresh step, or the rest of the one the field interrupted.
    if (s.mode == Mode::kPotentialField) {
      if (resume)
        s.mode = Mode::kCollisionAvoidance;
      else
        g.resume_walk(p, s, rng);
    }
  }

  const Eigen::Vector3d away = away_from_signals(p, f);
  if (g.size(away) > 0.0) {
    cut_step(s, &ControllerCounters::steps_cut_by_pheromone);
    enter(s, Mode::kAvoidingPheromone, s.counters.pheromone_entries);
    return g.steer_along(p, away, p.speed_mps);
  }
  if (s.mode == Mode::kAvoidingPheromone) g.resume_walk(p, s, rng);

  // Walking the current step; when it is used up, L(t) drops to 0 and a turn begins.
  s.mode = Mode::kCollisionAvoidance;
  if (s.wave.remaining_s <= 0.0) {
    g.begin_search_turn(p, s, rng);
    return turning_command(s, dt_s);
  }
  advance(s.wave, dt_s);
  return g.walk(p, s);
}

// The survey's heave toward its altitude over the seabed; without an altimeter reading, none.
double hold_altitude(const ControllerParams& p, double clearance_below_m) {
  if (clearance_below_m >= 1e9) return 0.0;
  return p.altitude_gain_per_s * (p.survey_altitude_m - clearance_below_m);
}

// Everything of a step around the state machine: the frame cleaned, the clocks, the bounds.
MotionCommand run_step(const internal::Geometry& g, const ControllerParams& p, ControllerState& s,
                       const SensorFrame& frame, double dt_s, Rng& rng) {
  if (!std::isfinite(dt_s) || dt_s < 0.0) {
    ++s.counters.invalid_readings;
    dt_s = 0.0;
  }
  const CleanFrame f = sanitize(frame, s.counters);
  s.time_s += dt_s;
  std::erase_if(s.ignored_until_s, [&](const auto& e) { return e.second <= s.time_s; });
  MotionCommand c = fig4_step(g, p, s, f, dt_s, rng);
  if (p.survey_altitude_m > 0.0 && s.mode != Mode::kCatchingTarget)
    c.vertical_mps = hold_altitude(p, f.clearance_below_m);
  c = bound_command(c, p);
  s.counters.time_in_mode_s[static_cast<int>(s.mode)] += dt_s;
  return c;
}

}  // namespace

MotionCommand bound_command(MotionCommand c, const ControllerParams& p) {
  auto bound = [](double v, double lo, double hi) {
    return std::isnan(v) ? 0.0 : std::clamp(v, lo, hi);
  };
  c.linear_mps = bound(c.linear_mps, 0.0, p.speed_mps);
  c.angular_radps = bound(c.angular_radps, -p.max_turn_rate_radps, p.max_turn_rate_radps);
  c.vertical_mps = bound(c.vertical_mps, -p.max_vertical_mps, p.max_vertical_mps);
  return c;
}

void accumulate(ControllerCounters& total, const ControllerCounters& c) {
  total.steps_started += c.steps_started;
  total.steps_cut_short += c.steps_cut_short;
  total.steps_cut_by_obstacle += c.steps_cut_by_obstacle;
  total.steps_cut_by_field += c.steps_cut_by_field;
  total.steps_cut_by_pheromone += c.steps_cut_by_pheromone;
  total.steps_cut_by_target += c.steps_cut_by_target;
  total.turns += c.turns;
  total.field_entries += c.field_entries;
  total.pheromone_entries += c.pheromone_entries;
  total.claims_sent += c.claims_sent;
  total.approaches_abandoned += c.approaches_abandoned;
  total.invalid_readings += c.invalid_readings;
  total.dispersals += c.dispersals;
  for (int m = 0; m < kModeCount; ++m) total.time_in_mode_s[m] += c.time_in_mode_s[m];
}

Direction3 sample_isotropic_direction(Rng& rng) {
  const double z = rng.uniform(-1.0, 1.0);
  const double phi = rng.uniform(-std::numbers::pi, std::numbers::pi);
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

Controller::Controller(ControllerParams params)
    : params_(std::move(params)), geometry_(&geometry_for(params_)) {}

MotionCommand Controller::step(ControllerState& s, const SensorFrame& frame, double dt_s,
                               Rng& rng) const {
  return run_step(*geometry_, params_, s, frame, dt_s, rng);
}

MotionCommand step(const ControllerParams& p, ControllerState& s, const SensorFrame& frame,
                   double dt_s, Rng& rng) {
  return run_step(geometry_for(p), p, s, frame, dt_s, rng);
}

}  // namespace levyswarm::agents
