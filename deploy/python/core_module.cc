// levyswarm._core: one embedded trial from Python, its result as `levyswarm run --embedded`
// prints it, and the bodies' poses as arrays (deploy/python/levyswarm/__init__.py wraps it).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cstdio>
#include <string>
#include <vector>

#include "levyswarm/config/loader.h"
#include "levyswarm/config/overrides.h"
#include "levyswarm/python/brain_host.h"
#include "levyswarm/sim/embedded_run.h"
#include "levyswarm/sim/result.h"
#include "levyswarm/sim/trial.h"

namespace py = pybind11;
using namespace levyswarm;

namespace {

struct Poses {
  int every = 0;  // 0: none kept
  std::vector<double> time_s;
  std::vector<double> xyzyaw;  // frames x robots x 4
};

// The trial of (scenario, overrides) in this process; the JSON line and, with poses.every > 0,
// every every-th step's poses. The GIL is released while the world steps; a Python brain takes
// it back for its own steps. Ctrl-C stops the run (KeyboardInterrupt).
std::string run_trial(const std::string& scenario, const config::RunOverrides& o, double step_deadline_s,
                      Poses& poses) {
  const config::RunConfig run = config::resolve_run_config(scenario, o);
  const sim::Trial trial = sim::make_trial(run);
  python::BrainHost host(run.brain, trial.controller, {step_deadline_s, ""});
  sim::EmbeddedRunOptions eo;
  eo.brains = host.factory();
  std::atomic<bool> stop{false};
  bool interrupted = false;
  eo.stop_requested = &stop;
  eo.progress_every = 250;
  eo.on_progress = [&](const sim::Progress&) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      interrupted = true;
      stop = true;
    }
  };
  eo.on_brain_fault = [](const sim::BrainFaultRecord& f) {
    std::fprintf(stderr, "levyswarm: %s; robot %d is held still from now on\n", f.error.c_str(), f.id);
  };
  if (poses.every > 0)
    eo.on_step = [&](const world::WorldState& s, const std::vector<agents::Mode>&) {
      if (s.step % static_cast<uint64_t>(poses.every) != 0) return;
      poses.time_s.push_back(s.time_s);
      for (const auto& b : s.bodies) poses.xyzyaw.insert(poses.xyzyaw.end(), {b.x_m, b.y_m, b.z_m, b.yaw_rad});
    };
  sim::RunResult r;
  {
    py::gil_scoped_release nogil;
    r = sim::run_embedded(trial, eo);
  }
  if (interrupted) throw py::error_already_set();  // the KeyboardInterrupt PyErr_CheckSignals set
  return sim::to_json_line(r);
}

config::RunOverrides overrides(std::optional<uint64_t> seed, const std::vector<std::string>& sets,
                               std::optional<double> max_time_s, std::optional<std::string> brain,
                               std::optional<int> robots, std::optional<int> targets,
                               std::optional<std::string> strategy) {
  config::RunOverrides o;
  o.seed = seed;
  o.sets = sets;
  o.max_time_s = max_time_s;
  o.brain = std::move(brain);
  o.robots = robots;
  o.targets = targets;
  o.strategy = std::move(strategy);
  return o;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "levyswarm's embedded trial (the world, the beacons and every brain in this process).";
  py::module_::import("levyswarm._brain");  // a Python brain's types
  static py::exception<config::ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const config::ConfigError& e) {
      config_error(e.what());
    }
  });
  m.def(
      "run_json",
      [](const std::string& scenario, std::optional<uint64_t> seed, const std::vector<std::string>& sets,
         std::optional<double> max_time_s, std::optional<std::string> brain, std::optional<int> robots,
         std::optional<int> targets, std::optional<std::string> strategy, double step_deadline_s) {
        Poses none;
        return run_trial(scenario, overrides(seed, sets, max_time_s, brain, robots, targets, strategy),
                         step_deadline_s, none);
      },
      py::arg("scenario"), py::arg("seed") = py::none(), py::arg("sets") = std::vector<std::string>{},
      py::arg("max_time_s") = py::none(), py::arg("brain") = py::none(), py::arg("robots") = py::none(),
      py::arg("targets") = py::none(), py::arg("strategy") = py::none(), py::arg("step_deadline_s") = 5.0,
      "the run's JSON line");
  m.def(
      "run_poses",
      [](const std::string& scenario, std::optional<uint64_t> seed, const std::vector<std::string>& sets,
         std::optional<double> max_time_s, std::optional<std::string> brain, std::optional<int> robots,
         std::optional<int> targets, std::optional<std::string> strategy, double step_deadline_s, int every) {
        if (every < 1) throw std::invalid_argument("every must be >= 1 (steps between kept poses)");
        Poses p;
        p.every = every;
        const std::string json = run_trial(scenario, overrides(seed, sets, max_time_s, brain, robots, targets, strategy),
                                           step_deadline_s, p);
        const auto frames = static_cast<py::ssize_t>(p.time_s.size());
        const py::ssize_t robots_n = frames ? static_cast<py::ssize_t>(p.xyzyaw.size()) / (4 * frames) : 0;
        py::array_t<double> poses({frames, robots_n, py::ssize_t{4}});
        std::copy(p.xyzyaw.begin(), p.xyzyaw.end(), poses.mutable_data());
        py::array_t<double> times(frames);
        std::copy(p.time_s.begin(), p.time_s.end(), times.mutable_data());
        return py::make_tuple(json, times, poses);
      },
      py::arg("scenario"), py::arg("seed") = py::none(), py::arg("sets") = std::vector<std::string>{},
      py::arg("max_time_s") = py::none(), py::arg("brain") = py::none(), py::arg("robots") = py::none(),
      py::arg("targets") = py::none(), py::arg("strategy") = py::none(), py::arg("step_deadline_s") = 5.0,
      py::arg("every") = 1, "(the run's JSON line, times in s, poses frames x robots x (x_m, y_m, z_m, yaw_rad))");
}
