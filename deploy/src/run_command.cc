#include "run_command.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "atomic_file.h"
#include "embedded_run.h"

#ifndef LEVYSWARM_SCRIPTS_DIR
#define LEVYSWARM_SCRIPTS_DIR "deploy/scripts"
#endif

namespace levyswarm::cli {

CLI::App* add_run(CLI::App& app, RunOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "run", "Run one search trial until every target is found or the time limit passes; "
             "prints one JSON line on stdout");
  sub->add_option("scenario", o.scenario_file, "scenario YAML, e.g. config/paper.yaml")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_flag("--embedded", o.embedded,
                "world, beacons and every controller in this one process");
  sub->add_option("--seed", o.seed, "trial seed (overrides the file)");
  sub->add_option("--robots", o.robots, "number of robots")->check(CLI::Range(1, 100000));
  sub->add_option("--targets", o.targets, "number of targets")->check(CLI::Range(0, 100000));
  sub->add_option("--strategy", o.strategy, "levy+apf | levy | fixed")
      ->check(CLI::IsMember({"levy+apf", "levy", "fixed"}));
  sub->add_option("--max-time", o.max_time_s, "time limit, in simulated seconds")
      ->check(CLI::PositiveNumber);
  sub->add_option("--trajectory", o.trajectory_file,
                  "write every body's pose per step to this CSV file");
  sub->add_option("--picture", o.picture_file,
                  "draw the arena, obstacles, targets and paths to this .png or .svg file");
  sub->add_flag("-q,--quiet", o.quiet, "no progress on stderr");
  return sub;
}

config::RunConfig resolve_run_config(const RunOptions& o) {
  config::RunConfig run = config::load_run_config(o.scenario_file);
  if (o.seed) run.seed = *o.seed;
  if (o.robots) run.scenario.robot_count = *o.robots;
  if (o.targets) run.scenario.target_count = *o.targets;
  if (o.strategy) run.strategy = agents::strategy_from_string(*o.strategy);
  if (o.max_time_s) run.scenario.max_time_s = *o.max_time_s;
  try {
    config::validate(run);
  } catch (const config::ConfigError& e) {
    throw config::ConfigError(o.scenario_file + " with the command line's overrides: " + e.what());
  }
  return run;
}

namespace {

// Paths kept for the picture: a point whenever a robot has moved 5 cm.
struct PathRecorder {
  explicit PathRecorder(const world::WorldState& s) : paths(s.bodies.size()) {
    for (std::size_t i = 0; i < s.bodies.size(); ++i)
      paths[i].push_back({s.bodies[i].x_m, s.bodies[i].y_m});
  }
  void add(const world::WorldState& s) {
    for (std::size_t i = 0; i < s.bodies.size(); ++i) {
      const auto& last = paths[i].back();
      const double dx = s.bodies[i].x_m - last[0], dy = s.bodies[i].y_m - last[1];
      if (dx * dx + dy * dy >= 0.0025) paths[i].push_back({s.bodies[i].x_m, s.bodies[i].y_m});
    }
  }
  void finish(const std::vector<world::BodyState>& bodies) {
    for (std::size_t i = 0; i < bodies.size(); ++i) paths[i].push_back({bodies[i].x_m, bodies[i].y_m});
  }
  std::vector<std::vector<std::array<double, 2>>> paths;
};

nlohmann::json obstacle_json(const world::Obstacle& o) {
  nlohmann::json j;
  j["shape"] = o.kind == world::ShapeKind::kBox ? "box" : "cylinder";
  j["x_m"] = o.x_m;
  j["y_m"] = o.y_m;
  j["yaw_rad"] = o.yaw_rad;
  j["half_x_m"] = o.half_x_m;
  j["half_y_m"] = o.half_y_m;
  j["radius_m"] = o.radius_m;
  return j;
}

void draw_picture(const std::string& out_file, const Trial& trial, const RunResult& result,
                  const PathRecorder& rec) {
  const auto& sc = trial.scenario;
  nlohmann::json scene;
  scene["title"] = trial.strategy + ", seed " + std::to_string(result.seed) + ", " +
                   std::to_string(result.robots) + " robots, " + std::to_string(result.targets) +
                   " targets";
  scene["arena"] = {{"width_m", sc.config.arena.width_m}, {"height_m", sc.config.arena.height_m}};
  for (const auto& o : sc.obstacles) scene["obstacles"].push_back(obstacle_json(o));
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
  scene["paths"] = rec.paths;
  scene["search_time_s"] = result.search_time_s;
  scene["all_found"] = result.all_found;

  const auto scene_file = std::filesystem::temp_directory_path() /
                          ("levyswarm-scene-" + std::to_string(::getpid()) + ".json");
  write_file_atomically(scene_file, scene.dump());
  const char* dir = std::getenv("LEVYSWARM_SCRIPTS_DIR");
  const std::string script = std::string(dir ? dir : LEVYSWARM_SCRIPTS_DIR) + "/draw_run.py";
  const std::string cmd = "/usr/bin/python3 '" + script + "' '" + scene_file.string() + "' '" +
                          out_file + "'";
  const int rc = std::system(cmd.c_str());
  std::filesystem::remove(scene_file);
  if (rc != 0) throw std::runtime_error("drawing " + out_file + " failed (" + script + ")");
}

class ProgressLine {
 public:
  explicit ProgressLine(bool enabled) : enabled_(enabled), tty_(::isatty(2) != 0) {}
  void update(const Progress& p) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(tty_ ? 250 : 5000)) return;
    last_ = now;
    const double wall = std::chrono::duration<double>(now - start_).count();
    std::fprintf(stderr, "%st = %7.1f / %.0f s simulated, %d/%d targets found, %.0fx real time%s",
                 tty_ ? "\r" : "", p.sim_time_s, p.max_time_s, p.found, p.targets,
                 wall > 0 ? p.sim_time_s / wall : 0.0, tty_ ? "  " : "\n");
    std::fflush(stderr);
    dirty_ = tty_;
  }
  void done() {
    if (dirty_) std::fputc('\n', stderr);
  }

 private:
  bool enabled_;
  bool tty_;
  bool dirty_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace

int run_command(const RunOptions& o, const std::atomic<bool>& stop_requested) {
  if (!o.embedded)
    throw std::runtime_error(
        "the distributed mode (one process per robot on DDS) is not built yet; use --embedded");
  if (!o.picture_file.empty()) {
    const auto ext = std::filesystem::path(o.picture_file).extension();
    if (ext != ".png" && ext != ".svg")
      throw std::runtime_error("--picture " + o.picture_file + ": expected a .png or .svg file");
  }
  const config::RunConfig run = resolve_run_config(o);
  const Trial trial = make_trial(run);

  std::optional<AtomicFile> trajectory;
  if (!o.trajectory_file.empty()) {
    trajectory.emplace(o.trajectory_file);
    trajectory->write("step,time_s,robot,x_m,y_m,yaw_rad,mode\n");
  }
  std::optional<PathRecorder> paths;
  world::WorldState initial = world::init_state(trial.scenario);
  if (!o.picture_file.empty()) paths.emplace(initial);

  ProgressLine progress(!o.quiet);
  EmbeddedRunOptions opts;
  opts.stop_requested = &stop_requested;
  opts.progress_every = 250;
  opts.on_progress = [&](const Progress& p) { progress.update(p); };
  std::vector<world::BodyState> last_bodies;
  if (trajectory || paths) {
    opts.on_step = [&](const world::WorldState& s, const std::vector<agents::Mode>& modes) {
      if (trajectory) {
        std::FILE* f = trajectory->stream();
        for (std::size_t i = 0; i < s.bodies.size(); ++i)
          std::fprintf(f, "%llu,%.3f,%zu,%.5f,%.5f,%.5f,%s\n",
                       static_cast<unsigned long long>(s.step), s.time_s, i, s.bodies[i].x_m,
                       s.bodies[i].y_m, s.bodies[i].yaw_rad,
                       std::string(agents::to_string(modes[i])).c_str());
      }
      if (paths) {
        paths->add(s);
        last_bodies = s.bodies;
      }
    };
  }
  const RunResult result = run_embedded(trial, opts);
  progress.done();

  if (trajectory) trajectory->commit();
  if (paths) {
    paths->finish(last_bodies);
    draw_picture(o.picture_file, trial, result, *paths);
  }
  std::cout << to_json_line(result) << std::endl;
  return stop_requested ? 130 : EXIT_SUCCESS;
}

}  // namespace levyswarm::cli
