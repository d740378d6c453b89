#include "levyswarm/view/foxglove_scene.h"

#include <cmath>

#include <nlohmann/json.hpp>

namespace levyswarm::view::foxglove {

namespace {

using nlohmann::json;

json time_json(int64_t ns) {
  if (ns < 0) ns = 0;
  return {{"sec", ns / 1000000000}, {"nsec", ns % 1000000000}};
}

// A tenth of a millimetre and a millionth of a quaternion's unit are more than the 3D panel
// shows, and keep a scene (one per step, in every recording) a third of its full-precision size.
double r4(double v) { return std::round(v * 1e4) / 1e4; }
double r6(double v) { return std::round(v * 1e6) / 1e6; }

json vec(double x, double y, double z) { return {{"x", r4(x)}, {"y", r4(y)}, {"z", r4(z)}}; }

// A rotation about z by yaw, then (pitch_rad) about the new y: a quaternion.
json quat(double yaw, double pitch = 0) {
  const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
  const double cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
  return {{"x", r6(-sy * sp)}, {"y", r6(cy * sp)}, {"z", r6(sy * cp)}, {"w", r6(cy * cp)}};
}

json pose(double x, double y, double z, double yaw = 0, double pitch = 0) {
  return {{"position", vec(x, y, z)}, {"orientation", quat(yaw, pitch)}};
}

json colour(const Rgba& c) { return {{"r", c.r}, {"g", c.g}, {"b", c.b}, {"a", c.a}}; }

json cube(json p, double sx, double sy, double sz, const Rgba& c) {
  return {{"pose", std::move(p)}, {"size", vec(sx, sy, sz)}, {"color", colour(c)}};
}

json cylinder(json p, double dx, double dy, double dz, const Rgba& c) {
  return {{"pose", std::move(p)}, {"size", vec(dx, dy, dz)}, {"bottom_scale", 1}, {"top_scale", 1},
          {"color", colour(c)}};
}

json sphere(json p, double d, const Rgba& c) {
  return {{"pose", std::move(p)}, {"size", vec(d, d, d)}, {"color", colour(c)}};
}

json text(json p, std::string s, double size, const Rgba& c) {
  return {{"pose", std::move(p)}, {"billboard", true}, {"font_size", size}, {"scale_invariant", false},
          {"color", colour(c)}, {"text", std::move(s)}};
}

json entity(std::string id, int64_t stamp_ns) {
  return {{"timestamp", time_json(stamp_ns)},
          {"frame_id", kWorldFrame},
          {"id", std::move(id)},
          {"lifetime", {{"sec", 0}, {"nsec", 0}}},
          {"frame_locked", false},
          {"metadata", json::array()},
          {"arrows", json::array()},
          {"cubes", json::array()},
          {"spheres", json::array()},
          {"cylinders", json::array()},
          {"lines", json::array()},
          {"triangles", json::array()},
          {"texts", json::array()},
          {"models", json::array()}};
}

json meta(std::string key, std::string value) { return {{"key", std::move(key)}, {"value", std::move(value)}}; }

const Rgba kWall{0.33, 0.43, 0.48, 1.0};
const Rgba kObstacle{0.56, 0.64, 0.68, 1.0};
const Rgba kFloor{0.96, 0.96, 0.95, 1.0};
const Rgba kSeabed{0.76, 0.70, 0.50, 1.0};
const Rgba kRock{0.45, 0.42, 0.38, 1.0};
const Rgba kGlass{0.55, 0.70, 0.80, 0.12};
const Rgba kSurface{0.01, 0.53, 0.82, 0.18};
const Rgba kUnfound{0.90, 0.22, 0.21, 1.0};
const Rgba kFound{0.18, 0.49, 0.20, 1.0};
const Rgba kPheromone{0.26, 0.63, 0.28, 0.2};
const Rgba kLabel{0.13, 0.13, 0.13, 1.0};

// One obstacle: planar, extruded kPlanarObstacleHeightM up from z = 0; underwater, a rock of its
// height standing on the seabed.
void add_obstacle(json& e, const ObstacleView& o, double base_z, double height, const Rgba& c) {
  const double z = base_z + height / 2;
  if (o.shape == 1)
    e["cylinders"].push_back(cylinder(pose(o.x_m, o.y_m, z), 2 * o.radius_m, 2 * o.radius_m, height, c));
  else
    e["cubes"].push_back(cube(pose(o.x_m, o.y_m, z, o.yaw_rad), 2 * o.half_x_m, 2 * o.half_y_m, height, c));
}

json arena_entity(const SceneView& sc, int64_t stamp_ns) {
  json e = entity("arena", stamp_ns);
  const double w = sc.width_m, h = sc.height_m;
  e["metadata"].push_back(meta("seed", std::to_string(sc.seed)));
  if (sc.depth_m > 0) {
    const double d = sc.depth_m;
    e["metadata"].push_back(meta("world", "underwater"));
    e["cubes"].push_back(cube(pose(w / 2, h / 2, -d - 0.05), w + 0.4, h + 0.4, 0.1, kSeabed));
    for (const auto& o : sc.walls) add_obstacle(e, o, -d, d, kGlass);
    for (const auto& o : sc.obstacles) add_obstacle(e, o, -d, o.height_m > 0 ? o.height_m : 1.0, kRock);
    e["cubes"].push_back(cube(pose(w / 2, h / 2, -0.005), w, h, 0.01, kSurface));
  } else {
    e["metadata"].push_back(meta("world", "planar"));
    e["cubes"].push_back(cube(pose(w / 2, h / 2, -0.01), w, h, 0.02, kFloor));
    for (const auto& o : sc.walls) add_obstacle(e, o, 0, kPlanarObstacleHeightM, kWall);
    for (const auto& o : sc.obstacles) add_obstacle(e, o, 0, kPlanarObstacleHeightM, kObstacle);
  }
  return e;
}

// A robot in its own frame (x forward), which the transforms move: the entity is sent again only
// when it looks different (its mode), not at every step.
json robot_entity(const BodyView& b, int mode, const SceneView& sc, int64_t stamp_ns) {
  json e = entity("robot_" + std::to_string(b.id), stamp_ns);
  e["frame_id"] = "robot_" + std::to_string(b.id);
  e["frame_locked"] = true;
  const double r = sc.robot_radius_m > 0 ? sc.robot_radius_m : 0.15;
  const Rgba c = mode_colour(mode);
  const bool auv = sc.depth_m > 0;
  e["metadata"].push_back(meta("mode", mode < 0 ? "" : std::string(mode_name(static_cast<uint8_t>(mode)))));
  if (auv)  // a hull along x (a cylinder's axis is its z: pitched onto x)
    e["cylinders"].push_back(cylinder(pose(0, 0, 0, 0, M_PI / 2), 0.6 * r, 0.6 * r, 2 * r, c));
  else
    e["cylinders"].push_back(cylinder(pose(0, 0, 0.05), 2 * r, 2 * r, 0.1, c));
  e["arrows"].push_back({{"pose", pose(0, 0, auv ? 0.0 : 0.12)},
                         {"shaft_length", r4(1.5 * r)},
                         {"shaft_diameter", r4(0.2 * r)},
                         {"head_length", r4(0.6 * r)},
                         {"head_diameter", r4(0.5 * r)},
                         {"color", colour(c)}});
  e["texts"].push_back(text(pose(0, 0, 2.5 * r), std::to_string(b.id), 0.25, kLabel));
  return e;
}

json target_entity(const TargetView& t, const SceneView& sc, int64_t stamp_ns) {
  json e = entity("target_" + std::to_string(t.id), stamp_ns);
  e["metadata"].push_back(meta("found", t.found ? "true" : "false"));
  e["metadata"].push_back(meta("found_by", std::to_string(t.found_by)));
  e["spheres"].push_back(sphere(pose(t.x_m, t.y_m, t.z_m + (sc.depth_m > 0 ? 0.0 : 0.1)), 0.2,
                                t.found ? kFound : kUnfound));
  if (t.found && t.repel_radius_m > 0) {
    const double d = 2 * t.repel_radius_m;
    if (sc.depth_m > 0)
      e["spheres"].push_back(sphere(pose(t.x_m, t.y_m, t.z_m), d, kPheromone));
    else
      e["cylinders"].push_back(cylinder(pose(t.x_m, t.y_m, 0.005), d, d, 0.01, kPheromone));
  }
  return e;
}

}  // namespace

Rgba mode_colour(int mode) {
  switch (mode) {
    case 0: return {0.12, 0.53, 0.90, 1};  // walking
    case 1: return {0.56, 0.14, 0.67, 1};  // turning
    case 2: return {0.98, 0.55, 0.0, 1};   // potential field
    case 3: return {0.90, 0.22, 0.21, 1};  // catching target
    case 4: return {0.26, 0.63, 0.28, 1};  // avoiding pheromone
    default: return {0.38, 0.49, 0.55, 1};
  }
}

std::string scene_update_json(const ViewSnapshot& s, int64_t stamp_ns, const SceneParts& parts) {
  if (!s.scene.known) return {};
  json entities = json::array();
  if (parts.arena) entities.push_back(arena_entity(s.scene, stamp_ns));
  if (parts.targets)
    for (const auto& t : s.targets) entities.push_back(target_entity(t, s.scene, stamp_ns));
  for (const auto& b : s.bodies) {
    if (!parts.all_robots && !parts.robots.count(b.id)) continue;
    const auto it = s.modes.find(b.id);
    entities.push_back(robot_entity(b, it == s.modes.end() ? -1 : it->second, s.scene, stamp_ns));
  }
  if (entities.empty()) return {};
  return json{{"deletions", json::array()}, {"entities", std::move(entities)}}.dump();
}

std::vector<std::string> frame_transforms_json(const ViewSnapshot& s, int64_t stamp_ns) {
  std::vector<std::string> out;
  for (const auto& b : s.bodies)
    out.push_back(json{{"timestamp", time_json(stamp_ns)},
                       {"parent_frame_id", kWorldFrame},
                       {"child_frame_id", "robot_" + std::to_string(b.id)},
                       {"translation", vec(b.x_m, b.y_m, b.z_m)},
                       {"rotation", quat(b.yaw_rad)}}
                      .dump());
  return out;
}

void SceneStream::feed(std::string_view ros_name, int64_t t, std::string_view cdr) {
  model_.feed(ros_name, cdr);
  if (ros_name != "levyswarm_msgs/msg/GroundTruth") return;
  const ViewSnapshot s = model_.snapshot();
  // The transforms first (a robot's entity is drawn where its frame is), arena or not.
  for (auto& tf : frame_transforms_json(s, t)) emit_({false, t, std::move(tf)});
  if (!s.scene.known) return;
  SceneParts parts;
  {
    std::lock_guard lock(mutex_);
    const uint64_t v = s.scene_version;
    parts.arena = v != arena_version_ || t - arena_sent_ns_ >= 1000000000 || t < arena_sent_ns_;
    if (parts.arena) {
      arena_version_ = v;
      arena_sent_ns_ = t;
    }
    // The targets when they change (a find), and with the arena.
    std::string targets;
    for (const auto& b : s.targets)
      targets += std::to_string(b.id) + (b.found ? "f" : "u") + std::to_string(b.found_by) + ",";
    parts.targets = parts.arena || targets != targets_sent_;
    targets_sent_ = std::move(targets);
    // A robot when it is new or its mode changed, and every robot with the arena.
    parts.all_robots = parts.arena;
    for (const auto& b : s.bodies) {
      const auto m = s.modes.find(b.id);
      const int mode = m == s.modes.end() ? -1 : m->second;
      const auto sent = modes_sent_.find(b.id);
      if (sent == modes_sent_.end() || sent->second != mode) parts.robots.insert(b.id);
      modes_sent_[b.id] = mode;
    }
    last_ns_ = t;
  }
  std::string scene = scene_update_json(s, t, parts);
  if (!scene.empty()) emit_({true, t, std::move(scene)});
}

std::string SceneStream::current(int64_t& t) const {
  {
    std::lock_guard lock(mutex_);
    t = last_ns_;
  }
  SceneParts all;
  all.arena = all.targets = all.all_robots = true;
  return scene_update_json(model_.snapshot(), t, all);
}

// Written for the fields above, after the definitions in foxglove/schemas (MIT).
std::string_view scene_update_schema() {
  return R"json({"$schema":"https://json-schema.org/draft/2020-12/schema","$id":"foxglove.SceneUpdate","title":"foxglove.SceneUpdate","description":"An update to the entities displayed in a 3D scene","type":"object","$defs":{
"time":{"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0,"maximum":999999999}}},
"vector3":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}},
"quaternion":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}},
"pose":{"type":"object","properties":{"position":{"$ref":"#/$defs/vector3"},"orientation":{"$ref":"#/$defs/quaternion"}}},
"color":{"type":"object","properties":{"r":{"type":"number"},"g":{"type":"number"},"b":{"type":"number"},"a":{"type":"number"}}},
"shape":{"type":"object","properties":{"pose":{"$ref":"#/$defs/pose"},"size":{"$ref":"#/$defs/vector3"},"color":{"$ref":"#/$defs/color"}}},
"cylinder":{"type":"object","properties":{"pose":{"$ref":"#/$defs/pose"},"size":{"$ref":"#/$defs/vector3"},"bottom_scale":{"type":"number"},"top_scale":{"type":"number"},"color":{"$ref":"#/$defs/color"}}},
"arrow":{"type":"object","properties":{"pose":{"$ref":"#/$defs/pose"},"shaft_length":{"type":"number"},"shaft_diameter":{"type":"number"},"head_length":{"type":"number"},"head_diameter":{"type":"number"},"color":{"$ref":"#/$defs/color"}}},
"text":{"type":"object","properties":{"pose":{"$ref":"#/$defs/pose"},"billboard":{"type":"boolean"},"font_size":{"type":"number"},"scale_invariant":{"type":"boolean"},"color":{"$ref":"#/$defs/color"},"text":{"type":"string"}}}},
"properties":{
"deletions":{"type":"array","items":{"type":"object","properties":{"timestamp":{"$ref":"#/$defs/time"},"type":{"type":"integer","description":"0 MATCHING_ID, 1 ALL"},"id":{"type":"string"}}}},
"entities":{"type":"array","items":{"type":"object","properties":{
"timestamp":{"$ref":"#/$defs/time"},"frame_id":{"type":"string"},"id":{"type":"string"},"lifetime":{"$ref":"#/$defs/time"},"frame_locked":{"type":"boolean"},
"metadata":{"type":"array","items":{"type":"object","properties":{"key":{"type":"string"},"value":{"type":"string"}}}},
"arrows":{"type":"array","items":{"$ref":"#/$defs/arrow"}},
"cubes":{"type":"array","items":{"$ref":"#/$defs/shape"}},
"spheres":{"type":"array","items":{"$ref":"#/$defs/shape"}},
"cylinders":{"type":"array","items":{"$ref":"#/$defs/cylinder"}},
"lines":{"type":"array","items":{"type":"object"}},
"triangles":{"type":"array","items":{"type":"object"}},
"texts":{"type":"array","items":{"$ref":"#/$defs/text"}},
"models":{"type":"array","items":{"type":"object"}}}}}}})json";
}

std::string_view frame_transform_schema() {
  return R"json({"$schema":"https://json-schema.org/draft/2020-12/schema","$id":"foxglove.FrameTransform","title":"foxglove.FrameTransform","description":"A transform between two reference frames in 3D space","type":"object","properties":{
"timestamp":{"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0,"maximum":999999999}}},
"parent_frame_id":{"type":"string"},"child_frame_id":{"type":"string"},
"translation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}},
"rotation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}}}})json";
}

}  // namespace levyswarm::view::foxglove
