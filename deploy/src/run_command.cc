#include "run_command.h"

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <thread>

#include <CLI/CLI.hpp>

#include "levyswarm/bus/exit_codes.h"
#include "levyswarm/process/command_line.h"
#include "levyswarm/sim/embedded_run.h"
#include "levyswarm/bus/security.h"
#include "levyswarm/bus/run_status.h"
#include "levyswarm/sim/recording.h"
#include "levyswarm/python/brain_host.h"
#include "picture.h"

namespace levyswarm::cli {

CLI::App* add_run(CLI::App& app, RunOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "run",
      "Run one search trial until every target is found or the time limit passes, and print "
      "one JSON line on stdout. By default every robot is a process on DDS (with a world and a "
      "beacon process); --embedded runs everything in this process.");
  LaunchOptions& l = o.launch;
  sub->add_option("scenario", l.scenario_file, "scenario YAML, e.g. config/paper.yaml")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_flag("--embedded", o.embedded, "world, beacons and every controller in this process");
  process::add_override_flags(*sub, l.overrides);
  sub->add_option("--trajectory", o.trajectory_file,
                  "write every body's pose per step to this CSV file");
  sub->add_option("--picture", o.picture_file,
                  "draw the arena, obstacles, targets and paths to this .png or .svg file")
      ->check(process::file_extension({".png", ".svg"}));
  sub->add_flag("-q,--quiet", l.quiet, "no progress on stderr");
  l.bus.domain = -1;
  process::add_bus_flags(*sub, l.bus);
  sub->get_option("--domain")->description(
      "DDS domain id (0-232); default: a free one on this host");
  sub->add_flag("--multicast", o.multicast,
                "distributed: discover by multicast instead of a Discovery Server in this process");
  sub->add_option("--robots-per-process", l.robots_per_agent_process,
                  "distributed: robots hosted by one agent process (default: lockstep.robots_per_topic, which is 1, "
                  "one process per robot, unless set; docs/distributed.md, \"Thousands of robots\")")
      ->check(CLI::Range(1, 100000));
  sub->add_option("--agent-nice", l.agent_nice,
                  "distributed: lower the agent processes' CPU priority by N (0-19) so that the world and the "
                  "Discovery Server keep the CPU while hundreds of agents start (bench/RESULTS.md)")
      ->check(CLI::Range(0, 19))
      ->capture_default_str();
  sub->add_option("--discovery-timeout", l.discovery_timeout_s,
                  "distributed: seconds the discovery barrier waits without any process newly matched "
                  "(with --security, default 20)")
      ->check(CLI::PositiveNumber)
      ->each([&o](const std::string&) { o.discovery_timeout_given = true; })
      ->capture_default_str();
  sub->add_option("--start-gap", l.start_gap_s,
                  "distributed: seconds between the starts of the beacon and of each agent process "
                  "(with --security, default 0.2: secure discovery misses far less; docs/security.md)")
      ->check(CLI::Range(0.0, 10.0))
      ->each([&o](const std::string&) { o.start_gap_given = true; })
      ->capture_default_str();
  sub->add_option("--step-deadline", l.step_deadline_s,
                  "seconds a robot may take to answer before it is held still (distributed), and a "
                  "Python brain's step before the brain fails")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_flag("--verbose-agents", l.verbose_agents, "distributed: every agent logs its summary");
  sub->add_option("--record", o.observe.record_file,
                  "distributed: record every topic of the bus to this MCAP file (simulated time)")
      ->check(process::file_extension({".mcap"}));
  sub->add_flag("--view", o.observe.view,
                "distributed: serve a live view of the run on a web page (see --view-port)");
  sub->add_option("--view-port", o.observe.view_port, "port of the live view (0: any free port)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  sub->add_option("--view-linger", o.view_linger_s,
                  "seconds the view stays up after the run (default: until Ctrl-C)");
  sub->add_option("--observers", o.observers,
                  "distributed: wait for N outside readers of rt/swarm/arena (a ROS 2 tool, another "
                  "DDS vendor's program) before step 0, so that they see the run from its start")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  sub->add_option("--pace", l.pace,
                  "distributed: at most this many simulated seconds per wall second, to watch "
                  "(e.g. 1 = real time; 0: as fast as it goes)")
      ->check(CLI::NonNegativeNumber);
  return sub;
}

namespace {

// Secure simple discovery in Fast DDS 2.9 leaves an endpoint unmatched now and then
// (docs/security.md, measured): a start that misses waits out the barrier, so secure runs get a
// shorter barrier (a good start matches in 1-3 s) and more starts. Their processes start 0.2 s
// apart: all at once, 16 of 25 starts missed; spaced, 2 of 12 (bench/secure_starts.sh).
constexpr int kSecureStarts = 5;
constexpr double kSecureDiscoveryTimeoutS = 20.0;
constexpr double kSecureStartGapS = 0.2;

class ProgressLine {
 public:
  explicit ProgressLine(bool enabled) : enabled_(enabled), tty_(::isatty(2) != 0) {}
  void update(const sim::Progress& p) {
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

int run_embedded_command(const RunOptions& o, const std::atomic<bool>& stop) {
  const config::RunConfig run = config::resolve_run_config(o.launch.scenario_file, o.launch.overrides);
  const sim::Trial trial = sim::make_trial(run);
  const std::filesystem::path scene = o.picture_file.empty() ? "" : scene_file_for(o.picture_file);
  sim::RunTrace recorder(o.trajectory_file, scene.string(), world::init_state(trial.scenario));

  ProgressLine progress(!o.launch.quiet);
  // A Python brain's interpreter lives in this process as long as the run (its brains first).
  python::BrainHost host(run.brain, trial.controller,
                         {o.launch.step_deadline_s, python::package_dir_beside_executable()});
  sim::EmbeddedRunOptions opts;
  opts.brains = host.factory();
  opts.on_brain_fault = [](const sim::BrainFaultRecord& f) {
    std::fprintf(stderr, "levyswarm: %s; robot %d is held still from now on\n", f.error.c_str(), f.id);
  };
  opts.stop_requested = &stop;
  opts.progress_every = 250;
  opts.on_progress = [&](const sim::Progress& p) { progress.update(p); };
  if (recorder.wanted())
    opts.on_step = [&](const world::WorldState& s, const std::vector<agents::Mode>& modes) {
      recorder.add(s, modes);
    };
  sim::RunResult result = sim::run_embedded(trial, opts);
  result.interrupted = stop;
  progress.done();
  recorder.finish(trial, result);
  std::cout << sim::to_json_line(result) << std::endl;
  if (!scene.empty()) draw_picture(scene, o.picture_file);  // after the result: never lost to it
  if (stop) return bus::kExitInterrupted;
  return result.complete ? bus::kExitOk : bus::kExitIncomplete;  // a failed brain's run, as distributed
}

}  // namespace

int run_command(const RunOptions& o, const std::atomic<bool>& stop) {
  // File names (--picture, --record) were checked as the flags were read (process::file_extension).
  const bool observe = !o.observe.record_file.empty() || o.observe.view;
  if (o.embedded && (observe || o.launch.pace > 0 || o.observers > 0))
    throw std::runtime_error("--record, --view, --observers and --pace watch the bus: they need the distributed mode (no --embedded)");
  if (o.embedded) return run_embedded_command(o, stop);
  LaunchOptions l = o.launch;
  {
    // A Python brain is loaded here once first: a file that cannot load is one line and exit 2,
    // not one line per agent process and a stopped run.
    const config::RunConfig run = config::resolve_run_config(l.scenario_file, l.overrides);
    if (!run.brain.empty())
      python::BrainHost check(run.brain, config::controller_for(run),
                              {l.step_deadline_s, python::package_dir_beside_executable()});
  }
  // Fast DDS 2.9 cannot secure discovery through a Discovery Server (that came with 2.10): a
  // secure run discovers by multicast.
  const bool secure = !bus::resolve_security_dir(l.bus.security_dir).empty();
  l.discovery_server = !o.multicast && !secure;  // (and none given: launch() checks that)
  if (secure && !o.discovery_timeout_given) l.discovery_timeout_s = kSecureDiscoveryTimeoutS;
  if (secure && !o.start_gap_given) l.start_gap_s = kSecureStartGapS;
  if (secure && !o.multicast && !o.launch.quiet)
    std::cerr << "levyswarm run: security on: discovery by multicast (Fast DDS 2.9 cannot secure a "
                 "Discovery Server)\n";
  l.trajectory_file = o.trajectory_file;
  // The world writes the picture's scene; the picture is drawn here once the run is over.
  if (!o.picture_file.empty()) l.scene_file = scene_file_for(o.picture_file).string();
  // The recorder and the view join the run's bus before its processes start.
  std::unique_ptr<RunObserver> observer;
  l.observers = (observe ? 1 : 0) + o.observers;
  if (observe)
    l.on_bus_ready = [&](const bus::BusOptions& bo) {
      observer = std::make_unique<RunObserver>(o.observe, bo, o.launch.quiet);
    };
  std::string json;
  int code = 0;
  try {
    // Nothing is simulated before the barrier, so a fresh start gives the same result. Not
    // with an observer, whose recording would hold both starts.
    const int attempts = secure && !observe ? kSecureStarts : 1;
    int attempt = 1;
    for (;; ++attempt) {
      code = launch(l, stop, json);
      if (code != bus::kExitDiscoveryFailed || attempt == attempts || stop) break;
      std::cerr << "levyswarm run: secure discovery missed an endpoint (a Fast DDS 2.9 fault); "
                   "starting again (attempt " << attempt + 1 << " of " << attempts << ")\n";
    }
    // Said even with -q: a result is trusted more when one knows how it was got.
    if (attempt > 1 && code != bus::kExitDiscoveryFailed)
      std::cerr << "levyswarm run: this result needed " << attempt << " starts (secure discovery "
                   "missed an endpoint in " << attempt - 1 << "; nothing had been simulated)\n";
    if (code == bus::kExitDiscoveryFailed && !stop)
      std::cerr << "levyswarm run: discovery failed in " << attempt << " start(s) of "
                << l.discovery_timeout_s << " s each"
                << (o.discovery_timeout_given ? "" : " (--discovery-timeout S waits less)")
                << (secure ? "; secure discovery misses now and then (docs/security.md)" : "")
                << "\n";
  } catch (...) {
    std::error_code ignored;  // a failed run draws no picture: its scene file goes
    if (!l.scene_file.empty()) std::filesystem::remove(l.scene_file, ignored);
    // A failed run's recording is finished too: it shows what went wrong.
    if (observer) {
      try {
        observer->finish();
      } catch (...) {
      }
    }
    throw;
  }
  if (observer) {
    // The world has acknowledged "finished" from every reader, the observer's included: what
    // it recorded is complete.
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    observer->finish();
    if (!o.observe.record_file.empty() && !o.launch.quiet)
      std::fprintf(stderr, "levyswarm: recording written to %s\n", o.observe.record_file.c_str());
  }
  if (!json.empty()) std::cout << json << std::endl;
  if (!l.scene_file.empty() && std::filesystem::exists(l.scene_file)) draw_picture(l.scene_file, o.picture_file);
  if (observer && o.observe.view && !stop && o.view_linger_s != 0) {
    if (!o.launch.quiet)
      std::fprintf(stderr, "levyswarm: the run is over; the view stays on %s %s\n",
                   observer->view_url().c_str(), o.view_linger_s < 0 ? "until Ctrl-C" : "a while");
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.view_linger_s);
    while (!stop && (o.view_linger_s < 0 || std::chrono::steady_clock::now() < until))
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    return code;  // Ctrl-C here ends the view, not the run, which finished
  }
  return code;
}

}  // namespace levyswarm::cli
