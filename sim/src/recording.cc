#include "levyswarm/sim/recording.h"

#include <cstdio>

#include "levyswarm/sim/json_text.h"

namespace levyswarm::sim {

namespace {

nlohmann::json obstacle_json(const world::Obstacle& o) {
  return {{"shape", o.kind == world::ShapeKind::kBox ? "box" : "cylinder"},
          {"x_m", o.x_m},
          {"y_m", o.y_m},
          {"yaw_rad", o.yaw_rad},
          {"half_x_m", o.half_x_m},
          {"half_y_m", o.half_y_m},
          {"radius_m", o.radius_m},
          {"height_m", o.height_m}};
}

}  // namespace

RunTrace::RunTrace(const std::string& trajectory_file, const std::string& scene_file,
                   const world::WorldState& initial)
    : scene_file_(scene_file), underwater_(initial.underwater()) {
  if (!trajectory_file.empty()) {
    trajectory_.emplace(trajectory_file);
    trajectory_->write(underwater_ ? "step,time_s,robot,x_m,y_m,z_m,yaw_rad,mode\n"
                                   : "step,time_s,robot,x_m,y_m,yaw_rad,mode\n");
  }
  for (const auto& b : initial.bodies) {
    paths_.push_back({{b.x_m, b.y_m}});
    last_.push_back({b.x_m, b.y_m});
    depths_.push_back({b.z_m});
    last_z_.push_back(b.z_m);
  }
}

void RunTrace::add(const world::WorldState& s, const std::vector<agents::Mode>& modes) {
  if (trajectory_) {
    std::FILE* f = trajectory_->stream();
    for (std::size_t i = 0; i < s.bodies.size(); ++i) {
      const char* mode = i < modes.size() ? agents::to_string(modes[i]).data() : "";
      if (underwater_)
        std::fprintf(f, "%llu,%.3f,%zu,%.5f,%.5f,%.5f,%.5f,%s\n",
                     static_cast<unsigned long long>(s.step), s.time_s, i, s.bodies[i].x_m,
                     s.bodies[i].y_m, s.bodies[i].z_m, s.bodies[i].yaw_rad, mode);
      else
        std::fprintf(f, "%llu,%.3f,%zu,%.5f,%.5f,%.5f,%s\n", static_cast<unsigned long long>(s.step),
                     s.time_s, i, s.bodies[i].x_m, s.bodies[i].y_m, s.bodies[i].yaw_rad, mode);
    }
  }
  if (scene_file_.empty()) return;
  // A point of the path whenever a robot has moved 5 cm.
  for (std::size_t i = 0; i < s.bodies.size(); ++i) {
    last_[i] = {s.bodies[i].x_m, s.bodies[i].y_m};
    last_z_[i] = s.bodies[i].z_m;
    const auto& p = paths_[i].back();
    const double dx = last_[i][0] - p[0], dy = last_[i][1] - p[1];
    const double dz = last_z_[i] - depths_[i].back();
    if (dx * dx + dy * dy + dz * dz >= 0.0025) {
      paths_[i].push_back(last_[i]);
      depths_[i].push_back(last_z_[i]);
    }
  }
}

nlohmann::json RunTrace::scene(const Trial& trial, const RunResult& result) {
  for (std::size_t i = 0; i < paths_.size(); ++i) {
    paths_[i].push_back(last_[i]);
    depths_[i].push_back(last_z_[i]);
  }
  const auto& sc = trial.scenario;
  nlohmann::json scene;
  scene["title"] = trial.strategy + ", seed " + std::to_string(result.seed) + ", " +
                   std::to_string(result.robots) + " robots, " + std::to_string(result.targets) +
                   " targets";
  scene["arena"] = {{"width_m", sc.config.arena.width_m}, {"height_m", sc.config.arena.height_m}};
  scene["obstacles"] = nlohmann::json::array();
  for (const auto& o : sc.obstacles) scene["obstacles"].push_back(obstacle_json(o));
  scene["targets"] = nlohmann::json::array();
  for (std::size_t i = 0; i < sc.targets.size(); ++i) {
    const auto& t = result.outcome[i];
    scene["targets"].push_back({{"x_m", sc.targets[i].x_m},
                                {"y_m", sc.targets[i].y_m},
                                {"found", t.found},
                                {"found_by", t.found_by},
                                {"found_at_s", t.found_at_s}});
  }
  scene["sensing_range_m"] = sc.config.targets.sensing_range_m;
  scene["pheromone_radius_m"] = sc.config.targets.pheromone_radius_m;
  scene["robot_radius_m"] = sc.config.robot.radius_m;
  scene["paths"] = paths_;
  if (underwater_) {  // the picture adds a side view
    scene["depth_m"] = sc.config.underwater.depth_m;
    scene["depth_paths"] = depths_;
    for (std::size_t i = 0; i < sc.targets.size(); ++i) scene["targets"][i]["z_m"] = sc.targets[i].z_m;
  }
  scene["search_time_s"] = result.search_time_s;
  scene["all_found"] = result.all_found;
  return scene;
}

void RunTrace::finish(const Trial& trial, const RunResult& result) {
  if (trajectory_) trajectory_->commit();
  if (!scene_file_.empty()) write_file_atomically(scene_file_, json_text(scene(trial, result)));
}

}  // namespace levyswarm::sim
