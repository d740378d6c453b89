#include "levyswarm/view/view_model.h"

#include <cmath>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include <nlohmann/json.hpp>

#include "levyswarm_msgs/msg/Arena.h"
#include "levyswarm_msgs/msg/BeaconStates.h"
#include "levyswarm_msgs/msg/GroundTruth.h"
#include "levyswarm_msgs/msg/RobotState.h"
#include "levyswarm_msgs/msg/RunStatus.h"

namespace levyswarm::view {

namespace {

// Decodes a payload (encapsulation header + CDR) into a generated message type; exact: every
// byte of it read, but for the alignment padding of its end (< 4).
template <class Msg>
bool decode(std::string_view bytes, Msg& msg, bool exact = false) {
  if (bytes.size() < 4) return false;
  try {
    eprosima::fastcdr::FastBuffer buffer(const_cast<char*>(bytes.data()), bytes.size());
    eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                               eprosima::fastcdr::Cdr::DDS_CDR);
    cdr.read_encapsulation();
    msg.deserialize(cdr);
    return !exact || bytes.size() - cdr.getSerializedDataLength() < 4;
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  } catch (const std::bad_alloc&) {
    return false;  // a corrupt sequence length
  }
}

// The arena as it was written before its 3D fields (Arena.depth, Obstacle.height) were added, in
// the recordings made until then: read field by field, exact, with depth and heights 0.
bool decode_arena_before_3d(std::string_view bytes, levyswarm_msgs::msg::Arena& m) {
  if (bytes.size() < 4) return false;
  try {
    eprosima::fastcdr::FastBuffer buffer(const_cast<char*>(bytes.data()), bytes.size());
    eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                               eprosima::fastcdr::Cdr::DDS_CDR);
    cdr.read_encapsulation();
    m.header().deserialize(cdr);
    uint64_t seed = 0;
    double v[6] = {};
    cdr >> seed;
    for (double& d : v) cdr >> d;
    m.seed(seed);
    m.width(v[0]);
    m.height(v[1]);
    m.robot_radius(v[2]);
    m.sensing_range(v[3]);
    m.dt(v[4]);
    m.max_time(v[5]);
    for (auto* list : {&m.walls(), &m.obstacles()}) {
      uint32_t n = 0;
      cdr >> n;
      if (n > bytes.size()) return false;  // a corrupt length
      list->resize(n);
      for (auto& o : *list) {
        uint8_t shape = 0;
        double f[6] = {};
        cdr >> shape;
        for (double& d : f) cdr >> d;
        o.shape(shape);
        o.x(f[0]);
        o.y(f[1]);
        o.yaw(f[2]);
        o.half_x(f[3]);
        o.half_y(f[4]);
        o.radius(f[5]);
      }
    }
    m.depth(0);
    return bytes.size() - cdr.getSerializedDataLength() < 4;
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  } catch (const std::bad_alloc&) {
    return false;
  }
}

ObstacleView obstacle_view(const levyswarm_msgs::msg::Obstacle& o) {
  return {o.shape(), o.x(), o.y(), o.yaw(), o.half_x(), o.half_y(), o.radius(), o.height()};
}

nlohmann::json obstacle_json(const ObstacleView& o) {
  if (o.shape == 1) return {{"shape", "cylinder"}, {"x", o.x_m}, {"y", o.y_m}, {"r", o.radius_m}};
  return {{"shape", "box"}, {"x", o.x_m}, {"y", o.y_m}, {"yaw", o.yaw_rad}, {"hx", o.half_x_m},
          {"hy", o.half_y_m}};
}

// Millimetres are enough for drawing and keep frames small.
double mm(double v) { return std::round(v * 1000.0) / 1000.0; }

const char* phase_name(int p) {
  switch (p) {
    case 0: return "waiting";
    case 1: return "running";
    case 2: return "finished";
    case 3: return "failed";
    default: return "unknown";
  }
}

}  // namespace

std::string_view mode_name(uint8_t mode) {
  switch (mode) {
    case 0: return "walking";
    case 1: return "turning";
    case 2: return "potential field";
    case 3: return "catching target";
    case 4: return "avoiding pheromone";
    default: return "unknown";
  }
}

void ViewModel::reset() {
  std::lock_guard lock(mutex_);
  scene_ = {};
  ++scene_version_;
  targets_.clear();
  bodies_.clear();
  modes_.clear();
  trails_.clear();
  step_ = 0;
  time_s_ = 0;
  phase_ = -1;
  ++frame_version_;
}

void ViewModel::reject() {
  std::lock_guard lock(mutex_);
  ++rejected_;
}

void ViewModel::feed(std::string_view ros_name, std::string_view cdr) {
  if (ros_name == "levyswarm_msgs/msg/GroundTruth") {
    levyswarm_msgs::msg::GroundTruth m;
    if (!decode(cdr, m)) return reject();
    std::lock_guard lock(mutex_);
    if (m.step() < step_ && !bodies_.empty()) return;  // an older sample (a second writer, a replay restart)
    step_ = m.step();
    time_s_ = m.time();
    bodies_.clear();
    for (const auto& b : m.bodies()) {
      bodies_.push_back({b.id(), b.x(), b.y(), b.z(), b.yaw()});
      auto& trail = trails_[b.id()];
      if (trail.empty() || std::hypot(trail.back().first - b.x(), trail.back().second - b.y()) > kTrailSpacingM)
        trail.emplace_back(b.x(), b.y());
      if (trail.size() > kTrailPoints) trail.pop_front();
    }
    ++frame_version_;
  } else if (ros_name == "levyswarm_msgs/msg/RobotState") {
    levyswarm_msgs::msg::RobotState m;
    if (!decode(cdr, m)) return reject();
    std::lock_guard lock(mutex_);
    modes_[m.robot_id()] = m.mode();
    ++frame_version_;
  } else if (ros_name == "levyswarm_msgs/msg/BeaconStates") {
    levyswarm_msgs::msg::BeaconStates m;
    if (!decode(cdr, m)) return reject();
    std::lock_guard lock(mutex_);
    targets_.clear();
    for (const auto& t : m.targets())
      targets_.push_back({t.id(), t.x(), t.y(), t.z(), t.found(), t.found_by(), t.found_at(), t.repel_radius()});
    ++frame_version_;
  } else if (ros_name == "levyswarm_msgs/msg/Arena") {
    levyswarm_msgs::msg::Arena m;
    if (!decode(cdr, m, true) && !decode_arena_before_3d(cdr, m = {})) return reject();
    std::lock_guard lock(mutex_);
    scene_ = {};
    scene_.known = true;
    scene_.seed = m.seed();
    scene_.width_m = m.width();
    scene_.height_m = m.height();
    scene_.robot_radius_m = m.robot_radius();
    scene_.sensing_range_m = m.sensing_range();
    scene_.max_time_s = m.max_time();
    scene_.depth_m = m.depth();
    for (const auto& w : m.walls()) scene_.walls.push_back(obstacle_view(w));
    for (const auto& o : m.obstacles()) scene_.obstacles.push_back(obstacle_view(o));
    ++scene_version_;
    ++frame_version_;
  } else if (ros_name == "levyswarm_msgs/msg/RunStatus") {
    levyswarm_msgs::msg::RunStatus m;
    if (!decode(cdr, m)) return reject();
    std::lock_guard lock(mutex_);
    phase_ = m.phase();
    ++frame_version_;
  }
}

std::string ViewModel::scene_json(uint64_t& version) const {
  std::lock_guard lock(mutex_);
  version = scene_version_;
  nlohmann::json j = {{"type", "scene"}, {"known", scene_.known}};
  if (scene_.known) {
    j["seed"] = scene_.seed;
    j["width"] = scene_.width_m;
    j["height"] = scene_.height_m;
    j["robot_radius"] = scene_.robot_radius_m;
    j["sensing_range"] = scene_.sensing_range_m;
    j["max_time"] = scene_.max_time_s;
    auto& w = j["walls"] = nlohmann::json::array();
    for (const auto& o : scene_.walls) w.push_back(obstacle_json(o));
    auto& obs = j["obstacles"] = nlohmann::json::array();
    for (const auto& o : scene_.obstacles) obs.push_back(obstacle_json(o));
  }
  return j.dump();
}

std::string ViewModel::frame_json(double rtf, bool live, const std::string& source) const {
  std::lock_guard lock(mutex_);
  nlohmann::json j = {{"type", "frame"},   {"step", step_},       {"t", time_s_},
                      {"rtf", nullptr}, {"live", live},
                      {"source", source},  {"phase", phase_name(phase_)}, {"rejected", rejected_}};
  if (phase_ != 2 && phase_ != 3) j["rtf"] = std::round(rtf * 100.0) / 100.0;
  auto& robots = j["robots"] = nlohmann::json::array();
  for (const auto& b : bodies_) {
    const auto it = modes_.find(b.id);
    const int mode = it == modes_.end() ? -1 : it->second;
    robots.push_back({{"id", b.id}, {"x", mm(b.x_m)}, {"y", mm(b.y_m)}, {"z", mm(b.z_m)},
                      {"yaw", std::round(b.yaw_rad * 1000.0) / 1000.0}, {"mode", mode},
                      {"mode_name", mode < 0 ? "" : std::string(mode_name(static_cast<uint8_t>(mode)))}});
  }
  auto& targets = j["targets"] = nlohmann::json::array();
  int found = 0;
  for (const auto& t : targets_) {
    found += t.found ? 1 : 0;
    targets.push_back({{"id", t.id}, {"x", mm(t.x_m)}, {"y", mm(t.y_m)}, {"z", mm(t.z_m)},
                       {"found", t.found}, {"found_by", t.found_by}, {"found_at", t.found_at_s},
                       {"repel_radius", t.repel_radius_m}});
  }
  j["found"] = found;
  return j.dump();
}

std::string ViewModel::trails_json() const {
  std::lock_guard lock(mutex_);
  nlohmann::json j = {{"type", "trails"}, {"step", step_}};
  auto& robots = j["robots"] = nlohmann::json::object();
  for (const auto& [id, trail] : trails_) {
    auto& pts = robots[std::to_string(id)] = nlohmann::json::array();
    for (const auto& [x, y] : trail) pts.push_back({mm(x), mm(y)});
  }
  return j.dump();
}

ViewSnapshot ViewModel::snapshot() const {
  std::lock_guard lock(mutex_);
  return {scene_, targets_, bodies_, modes_, step_, time_s_, scene_version_};
}

uint64_t ViewModel::frame_version() const {
  std::lock_guard lock(mutex_);
  return frame_version_;
}

double ViewModel::sim_time_s() const {
  std::lock_guard lock(mutex_);
  return time_s_;
}

uint64_t ViewModel::rejected() const {
  std::lock_guard lock(mutex_);
  return rejected_;
}

}  // namespace levyswarm::view
