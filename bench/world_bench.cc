// Embedded real-time factor of the world (physics + all sensors) at dt = 32 ms.
//
//   levyswarm_world_bench [--robots 10,100,1000,3000] [--threads 1] [--seconds 3] [--seed 1]
//                         [--radius R] [--steps N] [--line-of-sight 1]
//
// Robots follow a toy random walk (forward at k, a new Gaussian turn rate about once a second,
// turn in place when the front IR sensors see something); the real controller is not part of
// the world library. Prints one Markdown table row per swarm size.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "levyswarm/agents/rng.h"
#include "levyswarm/world/scenario.h"
#include "levyswarm/world/sensors.h"
#include "levyswarm/world/world.h"

namespace {

using Clock = std::chrono::steady_clock;

// CPU time of the whole process, in seconds: less sensitive than wall time to other load.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
using namespace levyswarm;
using namespace levyswarm::world;

constexpr double kEpuckRadius_m = 0.037;
constexpr double kEpuckWheelBase_m = 0.053;

struct Options {
  std::vector<int> robots = {10, 100, 1000, 3000};
  int threads = 1;
  double seconds = 3.0;  // wall time per swarm size
  uint64_t seed = 1;
  double radius_m = 0.0;  // 0: the default body, e-puck size only if that cannot be placed
  int steps = 0;          // > 0: exactly this many timed steps instead of --seconds
  bool line_of_sight = true;  // neighbours and targets hidden by walls and obstacles
};

Options parse(int argc, char** argv) {
  Options o;
  for (int k = 1; k < argc; ++k) {
    const std::string flag = argv[k];
    if (k + 1 >= argc) throw std::invalid_argument("missing value after " + flag);
    const std::string value = argv[++k];
    if (flag == "--robots") {
      o.robots.clear();
      std::stringstream list(value);
      for (std::string item; std::getline(list, item, ',');) o.robots.push_back(std::stoi(item));
    } else if (flag == "--threads") {
      o.threads = std::stoi(value);
    } else if (flag == "--seconds") {
      o.seconds = std::stod(value);
    } else if (flag == "--seed") {
      o.seed = std::stoull(value);
    } else if (flag == "--radius") {
      o.radius_m = std::stod(value);
    } else if (flag == "--steps") {
      o.steps = std::stoi(value);
    } else if (flag == "--line-of-sight") {
      if (value != "0" && value != "1") throw std::invalid_argument("--line-of-sight takes 0 or 1");
      o.line_of_sight = value == "1";
    } else {
      throw std::invalid_argument("unknown flag " + flag);
    }
  }
  return o;
}

struct Walker {
  Rng rng;
  double omega = 0.0;
};

BodyCommand drive(const ScenarioConfig& c, const SensorFrame& r, Walker& w) {
  const double front = std::min({r.ir_ranges_m[0], r.ir_ranges_m[1], r.ir_ranges_m.back()});
  if (front < 0.1) {
    // Turn away from the nearer side.
    const double left = r.ir_ranges_m[1];
    const double right = r.ir_ranges_m.back();
    return {0.0, left < right ? -2.0 : 2.0, 0.0, false};
  }
  if (w.rng.uniform01() < c.dt_s) w.omega = w.rng.normal(0.0, 1.0);
  return {c.robot.max_speed_mps, w.omega, 0.0, false};
}

void run(const Options& o, int n) {
  ScenarioConfig c;
  c.robot_count = n;
  c.neighbours.line_of_sight = o.line_of_sight;
  c.targets.line_of_sight = o.line_of_sight;
  if (o.radius_m > 0.0) c.robot.radius_m = o.radius_m;
  std::string body = "r = " + std::to_string(c.robot.radius_m).substr(0, 5) + " m";
  Scenario sc;
  try {
    sc = build_scenario(c, o.seed);
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "%d robots: %s\n  -> e-puck body instead (r = %.3f m)\n", n, e.what(),
                 kEpuckRadius_m);
    c.robot.radius_m = kEpuckRadius_m;
    c.robot.wheel_base_m = kEpuckWheelBase_m;
    sc = build_scenario(c, o.seed);
    body = "r = 0.037 m (e-puck)";
  }
  WorldState state = init_state(sc);
  const BeaconSet beacons = make_beacons(sc);
  std::vector<Walker> walkers;
  for (int i = 0; i < n; ++i) walkers.push_back({Rng::for_robot(o.seed, static_cast<uint32_t>(i))});
  std::vector<SensorFrame> readings;
  std::vector<BodyCommand> commands(n);

  double sense_s = 0.0;
  double physics_s = 0.0;
  double control_s = 0.0;
  double sense_cpu_s = 0.0;    // summed over sensing threads
  double physics_cpu_s = 0.0;  // step() is single-threaded
  uint64_t neighbours = 0;
  uint64_t steps = 0;
  const int warmup = 20;
  const auto start = Clock::now();
  double cpu_start = 0.0;
  for (int k = 0;; ++k) {
    const double c0 = cpu_seconds();
    const auto t0 = Clock::now();
    sense_all(sc, state, beacons, readings, o.threads);
    const auto t1 = Clock::now();
    const double c1 = cpu_seconds();
    for (int i = 0; i < n; ++i) {
      commands[i] = drive(c, readings[i], walkers[i]);
      neighbours += readings[i].neighbours.size();
    }
    const double c2 = cpu_seconds();
    const auto t2 = Clock::now();
    step(sc, state, commands);
    const auto t3 = Clock::now();
    const double c3 = cpu_seconds();
    if (k < warmup) {
      neighbours = 0;
      cpu_start = cpu_seconds();
      continue;
    }
    sense_s += std::chrono::duration<double>(t1 - t0).count();
    control_s += std::chrono::duration<double>(t2 - t1).count();
    physics_s += std::chrono::duration<double>(t3 - t2).count();
    sense_cpu_s += c1 - c0;
    physics_cpu_s += c3 - c2;
    ++steps;
    if (o.steps > 0 ? steps >= static_cast<uint64_t>(o.steps)
                    : std::chrono::duration<double>(t3 - start).count() > o.seconds && steps >= 50) {
      break;
    }
  }
  const double cpu_s = cpu_seconds() - cpu_start;
  const double per_step = static_cast<double>(steps);
  const double sim_s = per_step * c.dt_s;
  const double world_s = sense_s + physics_s;
  std::printf(
      "| %d | %s | %d | %llu | %.3f | %.3f | %.3f | %.3f | %.3f | %.1f | %.1f | %.1f | %.1f | "
      "%llu | %llu |\n",
      n, body.c_str(), o.threads, static_cast<unsigned long long>(steps),
      1e3 * sense_s / per_step, 1e3 * physics_s / per_step, 1e3 * sense_cpu_s / per_step,
      1e3 * physics_cpu_s / per_step, 1e3 * control_s / per_step,
      sim_s / world_s, sim_s / (world_s + control_s), sim_s / cpu_s,
      static_cast<double>(neighbours) / per_step / n,
      static_cast<unsigned long long>(state.counters.robot_contacts),
      static_cast<unsigned long long>(state.counters.blocked_moves));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    std::printf(
        "| robots | body | threads | steps | sense ms/step | physics ms/step | sense CPU ms/step | "
        "physics CPU ms/step | walker ms/step | RTF world | RTF with walker | RTF by CPU time | "
        "neighbours/robot | robot contacts | blocked moves |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (int n : o.robots) run(o, n);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "levyswarm_world_bench: %s\n", e.what());
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}
