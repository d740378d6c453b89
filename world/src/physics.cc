// Kinematic planar physics: integrate eq. 9 for a differential-drive body, then resolve
// penetrations found through Bullet's dynamic AABB tree by pushing bodies apart along exact 2D
// contact normals (a few Gauss-Seidel passes in index order, so the result is deterministic).
// A body that is still in contact after the passes gets its move undone; the state at the
// start of the step had no overlap, so undoing always terminates with none.
// Here too: WorldState, init_state (where the world's engine is chosen) and the public entry
// points that hand a step, a hash or a penetration check to that engine.

#include "physics.h"
#include "underwater_world.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace levyswarm::world {
namespace internal {
namespace {

// Float slack so the trees' float boxes always hold the exact double boxes.
constexpr double kFloatSlack_m = 1e-4;
constexpr int kSolverPasses = 4;
// Travel, in steps at full speed, that a robot leaf's fat box allows before re-insertion.
constexpr double kLeafMarginSteps = 4.0;
// Overlap left after the passes that is accepted as contact rather than undone.
constexpr double kAllowedPenetration_m = 1e-5;

btDbvtVolume to_volume(const Aabb2& b) {
  return btDbvtVolume::FromMM(
      btVector3(static_cast<float>(b.min_x - kFloatSlack_m),
                static_cast<float>(b.min_y - kFloatSlack_m), -1.0f),
      btVector3(static_cast<float>(b.max_x + kFloatSlack_m),
                static_cast<float>(b.max_y + kFloatSlack_m), 1.0f));
}

}  // namespace

Physics::Physics(const Scenario& scenario, const std::vector<BodyState>& bodies)
    : radius_(scenario.config.robot.radius_m),
      // Leaves are re-inserted only when a swept box leaves its fat leaf: a margin of a few
      // steps of travel makes that rare. Pairs are filtered by the exact boxes afterwards, so
      // the margin changes the cost, never the result.
      leaf_margin_(std::max(0.5 * scenario.config.robot.radius_m,
                            kLeafMarginSteps * scenario.config.robot.max_speed_mps *
                                scenario.config.dt_s)) {
  for (const Obstacle& o : scenario.walls) statics_.push_back(make_static_shape(o));
  for (const Obstacle& o : scenario.obstacles) statics_.push_back(make_static_shape(o));
  build(bodies);
}

Physics::Physics(const Physics& other, const std::vector<BodyState>& bodies)
    : radius_(other.radius_), leaf_margin_(other.leaf_margin_), statics_(other.statics_) {
  build(bodies);
}

Physics::~Physics() = default;

void Physics::build(const std::vector<BodyState>& bodies) {
  for (size_t k = 0; k < statics_.size(); ++k) {
    btDbvtNode* leaf = static_tree_.insert(to_volume(shape_aabb(statics_[k])), nullptr);
    leaf->dataAsInt = static_cast<int>(k);
  }
  static_tree_.optimizeTopDown();
  leaves_.resize(bodies.size());
  synced_x_.resize(bodies.size());
  synced_y_.resize(bodies.size());
  for (size_t i = 0; i < bodies.size(); ++i) {
    const Aabb2 box = disc_box(bodies[i].x_m, bodies[i].y_m, radius_, leaf_margin_);
    leaves_[i] = robot_tree_.insert(to_volume(box), nullptr);
    leaves_[i]->dataAsInt = static_cast<int>(i);
    synced_x_[i] = bodies[i].x_m;
    synced_y_[i] = bodies[i].y_m;
  }
  robot_tree_.optimizeTopDown();
}

void Physics::hold(int i, const Aabb2& box) {
  btDbvtVolume volume = to_volume(box);
  // Only re-inserts when the box leaves the fat leaf; the margin makes that rare.
  robot_tree_.update(leaves_[i], volume, static_cast<btScalar>(leaf_margin_));
}

void Physics::sync(const std::vector<BodyState>& bodies) {
  assert(bodies.size() == leaves_.size() && "bodies may move, not be added or removed");
  for (size_t i = 0; i < bodies.size(); ++i) {
    if (bodies[i].x_m == synced_x_[i] && bodies[i].y_m == synced_y_[i]) continue;
    hold(static_cast<int>(i), disc_box(bodies[i].x_m, bodies[i].y_m, radius_, 0.0));
    synced_x_[i] = bodies[i].x_m;
    synced_y_[i] = bodies[i].y_m;
  }
}

void Physics::tidy() {
  // Leaves re-inserted one by one degrade the tree; one incremental pass per step (as
  // btDbvtBroadphase does) keeps it in shape at a fraction of the cost of a periodic top-down
  // rebuild, which took a third of step() at 3000 robots. The tree's shape never changes a
  // result: candidate pairs are filtered exactly and sorted.
  robot_tree_.optimizeIncremental(1);
}

void Physics::mark_synced(const std::vector<BodyState>& bodies) {
  for (size_t i = 0; i < bodies.size(); ++i) {
    synced_x_[i] = bodies[i].x_m;
    synced_y_[i] = bodies[i].y_m;
  }
}

namespace {

// Wheel limits of a differential drive: v_l, v_r = v -/+ omega b / 2, each clamped.
void apply_wheel_limits(const RobotBodyConfig& body, double& v, double& omega) {
  omega = std::clamp(omega, -body.max_turn_rate_radps, body.max_turn_rate_radps);
  const double half_b = body.wheel_base_m / 2.0;
  const double v_left = std::clamp(v - omega * half_b, -body.max_speed_mps, body.max_speed_mps);
  const double v_right = std::clamp(v + omega * half_b, -body.max_speed_mps, body.max_speed_mps);
  v = (v_left + v_right) / 2.0;
  omega = (v_right - v_left) / body.wheel_base_m;
}

// Moves (x, y) by (dx, dy) but keeps it within `limit` of (ax, ay).
void push(double& x, double& y, double dx, double dy, double ax, double ay, double limit) {
  x += dx;
  y += dy;
  const double ox = x - ax;
  const double oy = y - ay;
  const double d2 = ox * ox + oy * oy;
  if (d2 > limit * limit) {
    const double s = limit / std::sqrt(d2);
    x = ax + ox * s;
    y = ay + oy * s;
  }
}

double robot_overlap(double r, double xi, double yi, double xj, double yj) {
  return 2.0 * r - std::hypot(xj - xi, yj - yi);
}

}  // namespace
}  // namespace internal

WorldState::WorldState() = default;
WorldState::~WorldState() = default;
WorldState::WorldState(WorldState&&) noexcept = default;
WorldState& WorldState::operator=(WorldState&&) noexcept = default;

WorldState::WorldState(const WorldState& other)
    : bodies(other.bodies), step(other.step), time_s(other.time_s), counters(other.counters),
      underwater_(other.underwater_) {
  if (other.backend_) backend_ = other.backend_->copy_for(bodies);
}

WorldState& WorldState::operator=(const WorldState& other) {
  if (this != &other) {
    WorldState copy(other);
    *this = std::move(copy);
  }
  return *this;
}

WorldState init_state(const Scenario& scenario) {
  WorldState state;
  state.bodies.resize(scenario.robot_starts.size());
  for (size_t i = 0; i < scenario.robot_starts.size(); ++i) {
    const Pose2& p = scenario.robot_starts[i];
    state.bodies[i].x_m = p.x_m;
    state.bodies[i].y_m = p.y_m;
    state.bodies[i].yaw_rad = internal::wrap_angle(p.yaw_rad);
  }
  // The one place the world's engine is chosen.
  state.underwater_ = scenario.config.underwater.enabled;
  if (state.underwater_) {
    for (size_t i = 0; i < scenario.robot_starts.size(); ++i)
      state.bodies[i].z_m = scenario.robot_starts[i].z_m;
    state.backend_ = std::make_unique<internal::Underwater>(scenario, state.bodies);
  } else {
    state.backend_ = std::make_unique<internal::PlanarWorld>(scenario, state.bodies);
  }
  return state;
}

void step(const Scenario& scenario, WorldState& state, std::span<const BodyCommand> commands) {
  assert(state.initialised() && "step() needs a state from init_state()");
  state.backend().step(scenario, state, commands);
}

namespace internal {

std::unique_ptr<Backend> PlanarWorld::copy_for(const std::vector<BodyState>& bodies) const {
  return std::make_unique<PlanarWorld>(*this, bodies);
}

void PlanarWorld::step(const Scenario& scenario, WorldState& state,
                       std::span<const BodyCommand> commands) {
  Physics& ph = physics_;
  ph.sync(state.bodies);
  const RobotBodyConfig& body = scenario.config.robot;
  const double dt = scenario.config.dt_s;
  const double r = body.radius_m;
  // No body is pushed farther than this in one step, so candidate pairs found once hold.
  const double push_limit = std::max(0.5 * r, body.max_speed_mps * dt);
  const int n = static_cast<int>(state.bodies.size());

  ph.old_x.resize(n);
  ph.old_y.resize(n);
  ph.new_x.resize(n);
  ph.new_y.resize(n);
  ph.swept.resize(n);

  // 1. Kinematics (eq. 9), midpoint heading over the step.
  for (int i = 0; i < n; ++i) {
    BodyState& b = state.bodies[i];
    double v = 0.0;
    double omega = 0.0;
    if (i < static_cast<int>(commands.size()) && !commands[i].held) {
      const BodyCommand& c = commands[i];
      if (std::isfinite(c.linear_mps) && std::isfinite(c.angular_radps)) {
        v = c.linear_mps;
        omega = c.angular_radps;
        apply_wheel_limits(body, v, omega);
      } else {
        ++state.counters.rejected_commands;
      }
    }
    ph.old_x[i] = b.x_m;
    ph.old_y[i] = b.y_m;
    const double heading = b.yaw_rad + 0.5 * omega * dt;
    b.x_m += v * dt * std::cos(heading);
    b.y_m += v * dt * std::sin(heading);
    b.yaw_rad = wrap_angle(b.yaw_rad + omega * dt);
    b.linear_mps = v;
    b.angular_radps = omega;
    ph.new_x[i] = b.x_m;
    ph.new_y[i] = b.y_m;
    // Everything the body can occupy this step: its old disc, or its new one pushed.
    ph.swept[i] = {std::min(b.x_m - push_limit, ph.old_x[i]) - r,
                   std::min(b.y_m - push_limit, ph.old_y[i]) - r,
                   std::max(b.x_m + push_limit, ph.old_x[i]) + r,
                   std::max(b.y_m + push_limit, ph.old_y[i]) + r};
    ph.hold(i, ph.swept[i]);
  }

  // 2. Candidate pairs from the trees, then the exact boxes, in (i, j) order.
  ph.robot_pairs.clear();
  ph.static_pairs.clear();
  leaf_pairs(ph.robot_tree(), ph.robot_tree(), ph.pair_stack, [&](int a, int b) {
    const int i = std::min(a, b);
    const int j = std::max(a, b);
    if (boxes_meet(ph.swept[i], ph.swept[j])) ph.robot_pairs.emplace_back(i, j);
  });
  std::sort(ph.robot_pairs.begin(), ph.robot_pairs.end());
  leaf_pairs(ph.static_tree(), ph.robot_tree(), ph.pair_stack, [&](int k, int i) {
    if (boxes_meet(ph.swept[i], shape_aabb(ph.statics()[k]))) ph.static_pairs.emplace_back(i, k);
  });
  std::sort(ph.static_pairs.begin(), ph.static_pairs.end());

  // 3. Push apart: statics push a body fully out, two bodies share the overlap.
  auto resolve_statics = [&](bool count) {
    for (const auto& [i, k] : ph.static_pairs) {
      BodyState& b = state.bodies[i];
      Contact c;
      if (!circle_contact(ph.statics()[k], b.x_m, b.y_m, r, c)) continue;
      if (count) ++state.counters.static_contacts;
      push(b.x_m, b.y_m, c.nx * c.depth, c.ny * c.depth, ph.new_x[i], ph.new_y[i], push_limit);
    }
  };
  for (int pass = 0; pass < kSolverPasses; ++pass) {
    resolve_statics(pass == 0);
    for (const auto& [i, j] : ph.robot_pairs) {
      BodyState& a = state.bodies[i];
      BodyState& b = state.bodies[j];
      const double dx = b.x_m - a.x_m;
      const double dy = b.y_m - a.y_m;
      const double d2 = dx * dx + dy * dy;
      if (d2 >= 4.0 * r * r) continue;
      if (pass == 0) ++state.counters.robot_contacts;
      const double d = std::sqrt(d2);
      const double nx = d > 0.0 ? dx / d : 1.0;
      const double ny = d > 0.0 ? dy / d : 0.0;
      const double half = 0.5 * (2.0 * r - d);
      push(a.x_m, a.y_m, -nx * half, -ny * half, ph.new_x[i], ph.new_y[i], push_limit);
      push(b.x_m, b.y_m, nx * half, ny * half, ph.new_x[j], ph.new_y[j], push_limit);
    }
  }
  resolve_statics(false);

  // 4. Undo the moves that still overlap, until nothing does.
  ph.reverted.assign(n, 0);
  auto revert = [&](int i) {
    if (ph.reverted[i]) return false;
    ph.reverted[i] = 1;
    state.bodies[i].x_m = ph.old_x[i];
    state.bodies[i].y_m = ph.old_y[i];
    ++state.counters.blocked_moves;
    return true;
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (const auto& [i, k] : ph.static_pairs) {
      const BodyState& b = state.bodies[i];
      if (r - signed_distance(ph.statics()[k], b.x_m, b.y_m) > kAllowedPenetration_m) {
        changed |= revert(i);
      }
    }
    for (const auto& [i, j] : ph.robot_pairs) {
      const BodyState& a = state.bodies[i];
      const BodyState& b = state.bodies[j];
      if (robot_overlap(r, a.x_m, a.y_m, b.x_m, b.y_m) > kAllowedPenetration_m) {
        changed |= revert(i);
        changed |= revert(j);
      }
    }
  }
  ph.mark_synced(state.bodies);
  ph.tidy();

  ++state.step;
  state.time_s = static_cast<double>(state.step) * dt;
}

double PlanarWorld::max_penetration_m(const Scenario& scenario, const WorldState& state) const {
  const double r = scenario.config.robot.radius_m;
  double worst = 0.0;
  std::vector<StaticShape> shapes;
  for (const Obstacle& o : scenario.walls) shapes.push_back(make_static_shape(o));
  for (const Obstacle& o : scenario.obstacles) shapes.push_back(make_static_shape(o));
  for (size_t i = 0; i < state.bodies.size(); ++i) {
    const BodyState& a = state.bodies[i];
    for (const auto& s : shapes) {
      worst = std::max(worst, r - signed_distance(s, a.x_m, a.y_m));
    }
    for (size_t j = i + 1; j < state.bodies.size(); ++j) {
      const BodyState& b = state.bodies[j];
      worst = std::max(worst, robot_overlap(r, a.x_m, a.y_m, b.x_m, b.y_m));
    }
  }
  return worst;
}

}  // namespace internal

uint64_t state_hash(const WorldState& state) {
  uint64_t h = 0xCBF29CE484222325ULL;
  auto mix = [&h](uint64_t v) { h = internal::mix_hash(h, v); };
  mix(state.step);
  mix(std::bit_cast<uint64_t>(state.time_s));
  mix(state.bodies.size());
  for (const BodyState& b : state.bodies) {
    mix(std::bit_cast<uint64_t>(b.x_m));
    mix(std::bit_cast<uint64_t>(b.y_m));
    mix(std::bit_cast<uint64_t>(b.yaw_rad));
    mix(std::bit_cast<uint64_t>(b.linear_mps));
    mix(std::bit_cast<uint64_t>(b.angular_radps));
  }
  // What the engine holds beyond the bodies (underwater: the Bullet world; planar: nothing, so
  // planar hashes are what they always were). A state not made by init_state() has no engine.
  return state.initialised() ? state.backend().extend_hash(h) : h;
}

double max_penetration_m(const Scenario& scenario, const WorldState& state) {
  assert(state.initialised() && "max_penetration_m() needs a state from init_state()");
  return state.backend().max_penetration_m(scenario, state);
}

}  // namespace levyswarm::world
