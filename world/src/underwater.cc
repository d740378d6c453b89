#include "levyswarm/world/underwater.h"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace levyswarm::world {

namespace {

using Vec3 = std::array<double, 3>;


// Row-major rotation matrix of a unit quaternion (w, x, y, z): world = R body.
struct Rot {
  double m[3][3];
  Vec3 apply(const Vec3& v) const {
    return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
            m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
  }
  Vec3 apply_transpose(const Vec3& v) const {
    return {m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
            m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
            m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2]};
  }
};

Rot rotation(double w, double x, double y, double z) {
  Rot r;
  r.m[0][0] = 1 - 2 * (y * y + z * z);
  r.m[0][1] = 2 * (x * y - w * z);
  r.m[0][2] = 2 * (x * z + w * y);
  r.m[1][0] = 2 * (x * y + w * z);
  r.m[1][1] = 1 - 2 * (x * x + z * z);
  r.m[1][2] = 2 * (y * z - w * x);
  r.m[2][0] = 2 * (x * z - w * y);
  r.m[2][1] = 2 * (y * z + w * x);
  r.m[2][2] = 1 - 2 * (x * x + y * y);
  return r;
}

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

btVector3 btv(double x, double y, double z) {
  return btVector3(static_cast<btScalar>(x), static_cast<btScalar>(y), static_cast<btScalar>(z));
}

btVector3 bt(const Vec3& v) {
  return btVector3(static_cast<btScalar>(v[0]), static_cast<btScalar>(v[1]),
                   static_cast<btScalar>(v[2]));
}
Vec3 from_bt(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

// Half of the hull's vertical extent in the world for rotation r.
double vertical_half_extent(const VehicleConfig& v, const Rot& r) {
  switch (v.hull) {
    case HullShape::kSphere: return 0.5 * v.length_m;
    case HullShape::kBox:
      return 0.5 * (std::abs(r.m[2][0]) * v.length_m + std::abs(r.m[2][1]) * v.width_m +
                    std::abs(r.m[2][2]) * v.height_m);
    case HullShape::kCylinder:
      return 0.5 * (std::abs(r.m[2][0]) * v.length_m +
                    std::hypot(r.m[2][1], r.m[2][2]) * v.width_m);
  }
  return 0.5 * v.height_m;
}

double clamp_abs(double v, double limit) { return std::clamp(v, -limit, limit); }

}  // namespace

double submerged_volume_fraction(HullShape hull, double s) {
  if (!(s > 0.0)) return 0.0;
  if (s >= 1.0) return 1.0;
  switch (hull) {
    case HullShape::kBox: return s;
    case HullShape::kSphere: return s * s * (3.0 - 2.0 * s);
    case HullShape::kCylinder: {
      // Circular segment of height s (in diameters): (theta - sin theta) / (2 pi).
      const double theta = 2.0 * std::acos(1.0 - 2.0 * s);
      return (theta - std::sin(theta)) / (2.0 * std::numbers::pi);
    }
  }
  return s;
}

struct UnderwaterSim::Impl {
  WaterConfig water;
  double dt = 0.0;
  double h = 0.0;  // substep
  uint64_t steps = 0;
  Rng current_rng;
  Vec3 gm_current = {0, 0, 0};  // Gauss-Markov part

  btDefaultCollisionConfiguration collision_config;
  btCollisionDispatcher dispatcher{&collision_config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &collision_config};

  struct Body {
    VehicleConfig vehicle;
    std::unique_ptr<btCollisionShape> shape;
    std::unique_ptr<btDefaultMotionState> motion;
    std::unique_ptr<btRigidBody> rigid;
    std::array<double, 3> eff_mass;    // m + added mass, surge / sway / heave, kg
    std::array<double, 3> eff_inertia; // I + added inertia, roll / pitch / yaw, kg m^2
    double bullet_mass = 0.0;
    Vec3 thrust = {0, 0, 0};
    ThrustRequest request;
    double submerged = 1.0;
  };
  std::vector<Body> bodies;
  std::vector<std::unique_ptr<btCollisionShape>> static_shapes;
  std::vector<std::unique_ptr<btCollisionObject>> statics;

  Impl(const WaterConfig& w, double dt_s, uint64_t seed)
      : water(w), dt(dt_s), h(dt_s / w.substeps), current_rng(Rng::for_stream(seed, "world/current")) {
    world.setGravity(btVector3(0, 0, 0));  // weight is applied with buoyancy, per substep
    world.setInternalTickCallback(&Impl::pre_tick, this, true);
    // Stationary start of the Gauss-Markov part, so statistics do not depend on the time.
    if (water.current.gauss_markov_stddev_mps > 0.0)
      for (int a = 0; a < 2; ++a) gm_current[a] = water.current.gauss_markov_stddev_mps * current_rng.normal();
  }

  ~Impl() {
    for (auto& b : bodies) world.removeRigidBody(b.rigid.get());
    for (auto& s : statics) world.removeCollisionObject(s.get());
  }

  Vec3 current() const {
    const auto& u = water.current.uniform_mps;
    return {u[0] + gm_current[0], u[1] + gm_current[1], u[2] + gm_current[2]};
  }

  static Rot rot_of(const btRigidBody& r) {
    const btQuaternion q = r.getWorldTransform().getRotation();
    return rotation(q.w(), q.x(), q.y(), q.z());
  }

  // Buoyant force (N, up) and the fraction submerged of body b at its pose.
  std::pair<double, double> buoyancy(const Body& b) const {
    const Rot r = rot_of(*b.rigid);
    const double z = b.rigid->getWorldTransform().getOrigin().z();
    const double half = vertical_half_extent(b.vehicle, r);
    const double s = std::clamp((half - z) / (2.0 * half), 0.0, 1.0);  // share below z = 0
    const double f = submerged_volume_fraction(b.vehicle.hull, s);
    return {water.density_kgpm3 * water.gravity_mps2 * b.vehicle.volume_m3 * f, f};
  }

  static void pre_tick(btDynamicsWorld* w, btScalar) {
    static_cast<Impl*>(w->getWorldUserInfo())->apply_forces();
  }

  void apply_forces() {
    const Vec3 c = current();
    for (auto& b : bodies) {
      btRigidBody& rb = *b.rigid;
      rb.clearForces();
      const VehicleConfig& v = b.vehicle;
      const Rot r = rot_of(rb);
      const Vec3 vel = from_bt(rb.getLinearVelocity());
      const Vec3 omega_body = r.apply_transpose(from_bt(rb.getAngularVelocity()));
      const Vec3 vel_body = r.apply_transpose(vel);
      const Vec3 rel_body = r.apply_transpose({vel[0] - c[0], vel[1] - c[1], vel[2] - c[2]});

      // Fossen's D(nu_r) nu_r, diagonal, on the velocity relative to the water.
      Vec3 force_body, torque_body;
      for (int i = 0; i < 3; ++i) {
        force_body[i] = -(v.linear_damping[i] + v.quadratic_damping[i] * std::abs(rel_body[i])) *
                        rel_body[i];
        torque_body[i] =
            -(v.linear_damping[3 + i] + v.quadratic_damping[3 + i] * std::abs(omega_body[i])) *
            omega_body[i];
      }

      // Hydrostatics: weight at the CG, buoyancy at the CB.
      const double weight = v.mass_kg * water.gravity_mps2;
      const auto [buoy, fraction] = buoyancy(b);
      b.submerged = fraction;

      update_thrust(b, vel_body, vel[2], omega_body[2], weight);
      force_body[0] += b.thrust[0];
      force_body[2] += b.thrust[1];
      torque_body[2] += b.thrust[2];

      Vec3 force = r.apply(force_body);
      force[2] += buoy - weight;
      Vec3 torque = r.apply(torque_body);
      const Vec3 lever = r.apply(v.cob_m);
      const Vec3 t_b = cross(lever, {0.0, 0.0, buoy});
      for (int i = 0; i < 3; ++i) torque[i] += t_b[i];

      // Added mass folded in: acceleration = (M_RB + M_A)^-1 F along the body axes. Bullet has
      // one scalar mass, so the force is rescaled per body axis to give that acceleration.
      Vec3 fb = r.apply_transpose(force);
      for (int i = 0; i < 3; ++i) fb[i] *= b.bullet_mass / b.eff_mass[i];
      rb.applyCentralForce(bt(r.apply(fb)));
      rb.applyTorque(bt(torque));
    }
  }

  void update_thrust(Body& b, const Vec3& vel_body, double heave_world, double yaw_rate,
                     double weight) {
    const VehicleConfig& v = b.vehicle;
    const ThrusterConfig& t = v.thrusters;
    Vec3 demand = {0, 0, 0};
    if (b.request.active) {
      const ThrustRequest& q = b.request;
      auto ff = [&](int axis, double cmd) {
        return (v.linear_damping[axis] + v.quadratic_damping[axis] * std::abs(cmd)) * cmd;
      };
      const double trim = weight - water.density_kgpm3 * water.gravity_mps2 * v.volume_m3;
      demand[0] = ff(0, q.surge_mps) + t.speed_gain_per_s * b.eff_mass[0] * (q.surge_mps - vel_body[0]);
      demand[1] = ff(2, q.heave_mps) + trim +
                  t.speed_gain_per_s * b.eff_mass[2] * (q.heave_mps - heave_world);
      demand[2] = ff(5, q.yaw_rate_radps) +
                  t.speed_gain_per_s * b.eff_inertia[2] * (q.yaw_rate_radps - yaw_rate);
    }
    const double a = t.response_time_s > 0.0 ? h / (t.response_time_s + h) : 1.0;
    const double limits[3] = {t.max_surge_n, t.max_heave_n, t.max_yaw_nm};
    for (int i = 0; i < 3; ++i)
      b.thrust[i] = clamp_abs(b.thrust[i] + a * (clamp_abs(demand[i], limits[i]) - b.thrust[i]),
                              limits[i]);
  }

  void add_static(std::unique_ptr<btCollisionShape> shape, const btTransform& tr) {
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(shape.get());
    obj->setWorldTransform(tr);
    obj->setFriction(0.5);
    world.addCollisionObject(obj.get());
    static_shapes.push_back(std::move(shape));
    statics.push_back(std::move(obj));
  }
};

UnderwaterSim::UnderwaterSim(const WaterConfig& water, double dt_s, uint64_t seed) {
  water.validate();
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) throw std::invalid_argument("dt_s must be > 0");
  impl_ = std::make_unique<Impl>(water, dt_s, seed);
}

UnderwaterSim::~UnderwaterSim() = default;

int UnderwaterSim::add_body(const VehicleConfig& v, double x, double y, double z, double yaw) {
  v.validate();
  Impl::Body b;
  b.vehicle = v;
  switch (v.hull) {
    case HullShape::kSphere: b.shape = std::make_unique<btSphereShape>(static_cast<btScalar>(0.5 * v.length_m)); break;
    case HullShape::kBox:
      b.shape = std::make_unique<btBoxShape>(
          btv(0.5 * v.length_m, 0.5 * v.width_m, 0.5 * v.height_m));
      break;
    case HullShape::kCylinder:
      b.shape = std::make_unique<btCylinderShapeX>(
          btv(0.5 * v.length_m, 0.5 * v.width_m, 0.5 * v.width_m));
      break;
  }
  for (int i = 0; i < 3; ++i) {
    b.eff_mass[i] = v.mass_kg + v.added_mass[i];
    b.eff_inertia[i] = v.inertia_kgm2[i] + v.added_mass[3 + i];
  }
  b.bullet_mass = b.eff_mass[0];
  btTransform tr;
  tr.setIdentity();
  tr.setOrigin(btv(x, y, z));
  btQuaternion q;
  q.setEulerZYX(static_cast<btScalar>(yaw), 0, 0);
  tr.setRotation(q);
  b.motion = std::make_unique<btDefaultMotionState>(tr);
  const btVector3 inertia = bt(b.eff_inertia);
  btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(b.bullet_mass), b.motion.get(), b.shape.get(),
                                                inertia);
  info.m_friction = 0.5;
  info.m_restitution = 0.0;
  b.rigid = std::make_unique<btRigidBody>(info);
  b.rigid->setActivationState(DISABLE_DEACTIVATION);  // a drifting body never sleeps
  b.rigid->setFlags(b.rigid->getFlags() | BT_DISABLE_WORLD_GRAVITY);
  b.rigid->setGravity(btVector3(0, 0, 0));
  impl_->world.addRigidBody(b.rigid.get());
  impl_->bodies.push_back(std::move(b));
  const int index = static_cast<int>(impl_->bodies.size()) - 1;
  impl_->bodies.back().submerged = impl_->buoyancy(impl_->bodies.back()).second;
  return index;
}

void UnderwaterSim::add_static_box(double x, double y, double z, double hx, double hy, double hz,
                                   double yaw) {
  btTransform tr;
  tr.setIdentity();
  tr.setOrigin(btv(x, y, z));
  btQuaternion q;
  q.setEulerZYX(static_cast<btScalar>(yaw), 0, 0);
  tr.setRotation(q);
  impl_->add_static(std::make_unique<btBoxShape>(btv(hx, hy, hz)), tr);
}

void UnderwaterSim::add_static_cylinder(double x, double y, double z, double radius, double hh) {
  btTransform tr;
  tr.setIdentity();
  tr.setOrigin(btv(x, y, z));
  impl_->add_static(std::make_unique<btCylinderShapeZ>(btv(radius, radius, hh)), tr);
}

void UnderwaterSim::add_static_plane(double nx, double ny, double nz, double offset) {
  btTransform tr;
  tr.setIdentity();
  impl_->add_static(std::make_unique<btStaticPlaneShape>(btv(nx, ny, nz), static_cast<btScalar>(offset)), tr);
}

void UnderwaterSim::set_velocity(int i, const std::array<double, 3>& v,
                                 const std::array<double, 3>& w) {
  impl_->bodies.at(i).rigid->setLinearVelocity(bt(v));
  impl_->bodies.at(i).rigid->setAngularVelocity(bt(w));
}

void UnderwaterSim::set_position(int i, double x, double y, double z) {
  auto& b = impl_->bodies.at(i);
  btTransform tr = b.rigid->getWorldTransform();
  tr.setOrigin(btv(x, y, z));
  b.rigid->setWorldTransform(tr);
  b.rigid->getMotionState()->setWorldTransform(tr);
  b.submerged = impl_->buoyancy(b).second;
}

void UnderwaterSim::set_orientation(int i, double roll, double pitch, double yaw) {
  btRigidBody& rb = *impl_->bodies.at(i).rigid;
  btTransform tr = rb.getWorldTransform();
  btQuaternion q;
  q.setEulerZYX(static_cast<btScalar>(yaw), static_cast<btScalar>(pitch),
                static_cast<btScalar>(roll));
  tr.setRotation(q);
  rb.setWorldTransform(tr);
  rb.getMotionState()->setWorldTransform(tr);
}

void UnderwaterSim::set_request(int i, const ThrustRequest& r) { impl_->bodies.at(i).request = r; }

void UnderwaterSim::step() {
  Impl& s = *impl_;
  const auto& gm = s.water.current;
  if (gm.gauss_markov_stddev_mps > 0.0) {
    const double a = std::exp(-s.dt / gm.gauss_markov_time_s);
    const double sd = gm.gauss_markov_stddev_mps * std::sqrt(1.0 - a * a);
    for (int i = 0; i < 2; ++i) s.gm_current[i] = a * s.gm_current[i] + sd * s.current_rng.normal();
  }
  // One fixed substep per call: Bullet's own accumulator works in float time and could take
  // seven or nine substeps for a step of eight; the pre-tick callback runs in each.
  for (int k = 0; k < s.water.substeps; ++k)
    s.world.stepSimulation(static_cast<btScalar>(s.h), 0, static_cast<btScalar>(s.h));
  ++s.steps;
}

int UnderwaterSim::body_count() const { return static_cast<int>(impl_->bodies.size()); }

UnderwaterBodyState UnderwaterSim::body(int i) const {
  const auto& b = impl_->bodies.at(i);
  UnderwaterBodyState st;
  const btTransform& tr = b.rigid->getWorldTransform();
  st.position_m = from_bt(tr.getOrigin());
  const btQuaternion q = tr.getRotation();
  st.orientation = {q.w(), q.x(), q.y(), q.z()};
  st.velocity_mps = from_bt(b.rigid->getLinearVelocity());
  st.angular_velocity_radps = from_bt(b.rigid->getAngularVelocity());
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  st.roll_rad = std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
  st.pitch_rad = std::asin(std::clamp(2 * (w * y - z * x), -1.0, 1.0));
  st.yaw_rad = std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
  st.thrust = b.thrust;
  st.submerged_fraction = b.submerged;
  return st;
}

const VehicleConfig& UnderwaterSim::vehicle(int i) const { return impl_->bodies.at(i).vehicle; }
std::array<double, 3> UnderwaterSim::current_mps() const { return impl_->current(); }
double UnderwaterSim::buoyancy_n(int i) const { return impl_->buoyancy(impl_->bodies.at(i)).first; }
double UnderwaterSim::time_s() const { return static_cast<double>(impl_->steps) * impl_->dt; }
uint64_t UnderwaterSim::step_count() const { return impl_->steps; }
double UnderwaterSim::dt_s() const { return impl_->dt; }

namespace {
// The closest hit that is not the ignored body.
struct IgnoringRay : btCollisionWorld::ClosestRayResultCallback {
  IgnoringRay(const btVector3& a, const btVector3& b, const btCollisionObject* ignore)
      : ClosestRayResultCallback(a, b), ignore_(ignore) {}
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    if (static_cast<const btCollisionObject*>(proxy->m_clientObject) == ignore_) return false;
    return ClosestRayResultCallback::needsCollision(proxy);
  }
  const btCollisionObject* ignore_;
};
}  // namespace

double UnderwaterSim::ray_cast(const std::array<double, 3>& from, const std::array<double, 3>& dir,
                               double max_range_m, int ignore) const {
  const btVector3 a = bt(from);
  const btVector3 b = bt({from[0] + dir[0] * max_range_m, from[1] + dir[1] * max_range_m,
                          from[2] + dir[2] * max_range_m});
  const btCollisionObject* skip =
      ignore >= 0 && ignore < body_count() ? impl_->bodies[ignore].rigid.get() : nullptr;
  IgnoringRay cb(a, b, skip);
  impl_->world.rayTest(a, b, cb);
  if (!cb.hasHit()) return max_range_m;
  return std::clamp(static_cast<double>(cb.m_closestHitFraction), 0.0, 1.0) * max_range_m;
}

int UnderwaterSim::contact_count() const {
  int n = 0;
  auto* d = impl_->world.getDispatcher();
  for (int i = 0; i < d->getNumManifolds(); ++i) n += d->getManifoldByIndexInternal(i)->getNumContacts();
  return n;
}

double UnderwaterSim::max_penetration_m() const {
  double worst = 0.0;
  auto* d = impl_->world.getDispatcher();
  for (int i = 0; i < d->getNumManifolds(); ++i) {
    const btPersistentManifold* m = d->getManifoldByIndexInternal(i);
    for (int k = 0; k < m->getNumContacts(); ++k)
      worst = std::max(worst, -static_cast<double>(m->getContactPoint(k).getDistance()));
  }
  return worst;
}

uint64_t UnderwaterSim::hash() const {
  uint64_t h = 0xCBF29CE484222325ULL;
  auto mix = [&h](uint64_t v) {
    h ^= v + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
    h *= 0x100000001B3ULL;
  };
  auto mixd = [&mix](double d) { mix(std::bit_cast<uint64_t>(d)); };
  mix(impl_->steps);
  for (double c : impl_->gm_current) mixd(c);
  for (int i = 0; i < body_count(); ++i) {
    const UnderwaterBodyState s = body(i);
    for (double v : s.position_m) mixd(v);
    for (double v : s.orientation) mixd(v);
    for (double v : s.velocity_mps) mixd(v);
    for (double v : s.angular_velocity_radps) mixd(v);
    for (double v : s.thrust) mixd(v);
  }
  return h;
}

}  // namespace levyswarm::world
