#include "levyswarm/python/brain_host.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <thread>

#include <pybind11/embed.h>
#include <pybind11/stl.h>

#include "levyswarm/config/loader.h"
#include "levyswarm/config/overrides.h"

namespace levyswarm::python {

namespace py = pybind11;
using Clock = std::chrono::steady_clock;

namespace {

// The first line of a Python object's str(), for one-line messages.
std::string first_line(const py::handle& h) {
  std::string s = py::str(h).cast<std::string>();
  const auto nl = s.find('\n');
  return nl == std::string::npos ? s : s.substr(0, nl);
}

}  // namespace

// The interpreter (when this host started it), the brain's class, and the watchdog that raises
// TimeoutError inside a step that overruns its deadline. Every Python object here is touched
// with the GIL held.
// Hidden, as pybind11's own types are (its objects are fields here).
struct __attribute__((visibility("hidden"))) BrainHost::Impl {
  bool own_interpreter = false;
  PyThreadState* released = nullptr;  // the main thread's state while other threads run Python
  std::string file;                   // as the spec gave it, for messages
  std::string file_abs;               // to find the brain's frame in a traceback
  py::object cls;
  py::object params;  // the dict every reset() gets
  PyTypeObject* command_type = nullptr;  // levyswarm.Command
  agents::ControllerParams limits;
  double deadline_s = 5.0;

  // The running step, as the watchdog sees it: no lock and no wake-up per step (a notify per
  // step cost two context switches, more than the brain itself).
  std::atomic<bool> active{false};
  std::atomic<uint64_t> generation{0};   // of the running step
  std::atomic<uint64_t> timed_out{0};    // the generation the watchdog interrupted
  std::atomic<int64_t> started_ns{0};    // steady clock
  std::atomic<unsigned long> thread_id{0};  // the Python thread running the step
  std::mutex m;  // quit, for the watchdog's sleep
  std::condition_variable cv;
  bool quit = false;
  std::thread watchdog;

  // "FILE:LINE: Type: message" of a Python error (where()).
  std::string describe(const py::error_already_set& e) const {
    std::string what;
    try {
      what = py::handle(e.type()).attr("__name__").cast<std::string>() + ": " + first_line(e.value());
    } catch (const std::exception&) {
      what = "an exception whose message cannot be read";  // its __str__ raised
    }
    return where(e) + ": " + what;
  }
  // The running call was interrupted by the watchdog (read before end_step).
  bool timed_out_now() const { return timed_out.load() == generation.load(); }
  // "FILE:LINE" of a Python error: the innermost frame in the brain's file, else the innermost
  // frame, else (a SyntaxError) where the parser stopped.
  std::string where(const py::error_already_set& e) const {
    std::string place;
    try {
      if (e.trace()) {
        const py::list frames = py::module_::import("traceback").attr("extract_tb")(e.trace());
        for (const auto& f : frames) {
          const std::string fn = f.attr("filename").cast<std::string>();
          const std::string at = ":" + std::to_string(f.attr("lineno").cast<int>());
          if (fn == file_abs) place = file + at;
          else if (place.empty() || place.rfind(file + ":", 0) != 0) place = fn + at;
        }
      }
      if (e.matches(PyExc_SyntaxError)) {
        const py::object line = e.value().attr("lineno");
        place = file + ":" + (line.is_none() ? std::string("?") : std::to_string(line.cast<int>()));
      }
    } catch (const std::exception&) {
      // a message without its place is still a message
    }
    return place.empty() ? file : place;
  }

  static int64_t now_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
  }
  // With the GIL held.
  void begin_step() {
    thread_id.store(PyThread_get_thread_ident(), std::memory_order_relaxed);
    started_ns.store(now_ns(), std::memory_order_relaxed);
    generation.fetch_add(1, std::memory_order_release);
    active.store(true, std::memory_order_release);
  }
  // True when the step overran (interrupted by the watchdog, or returned late).
  // With the GIL held.
  bool end_step() {
    active.store(false, std::memory_order_release);
    if (timed_out.load() == generation.load()) {
      // A TimeoutError the step returned before raising must not go off in the next robot's.
      PyThreadState_SetAsyncExc(thread_id.load(), nullptr);
      return true;
    }
    return static_cast<double>(now_ns() - started_ns.load()) > deadline_s * 1e9;
  }

  // Looks at the running step a few times per deadline (at most every 100 ms).
  void watch() {
    const auto period = std::chrono::duration<double>(std::min(0.1, deadline_s / 10));
    std::unique_lock lock(m);
    while (!cv.wait_for(lock, period, [&] { return quit; })) {
      const uint64_t g = generation.load(std::memory_order_acquire);
      if (!active.load() || timed_out.load() == g) continue;
      if (static_cast<double>(now_ns() - started_ns.load()) <= deadline_s * 1e9) continue;
      // Overdue: the GIL comes free at the step's next switch interval (a Python loop), or
      // when its blocking call returns.
      lock.unlock();
      const PyGILState_STATE gil = PyGILState_Ensure();
      if (active.load() && generation.load() == g) {
        timed_out.store(g);
        PyThreadState_SetAsyncExc(thread_id.load(), PyExc_TimeoutError);
      }
      PyGILState_Release(gil);
      lock.lock();
    }
  }
};

namespace {

py::dict params_dict(const agents::ControllerParams& p, double deadline_s) {
  py::dict d;
  d["speed_mps"] = p.speed_mps;
  d["max_turn_rate_radps"] = p.max_turn_rate_radps;
  d["max_vertical_mps"] = p.max_vertical_mps;
  d["heading_gain_per_s"] = p.heading_gain_per_s;
  d["three_d"] = p.three_d;
  d["depth_margin_m"] = p.depth_margin_m;
  d["survey_altitude_m"] = p.survey_altitude_m;
  d["altitude_gain_per_s"] = p.altitude_gain_per_s;
  d["ir_angles_rad"] = py::tuple(py::cast(p.ir_angles_rad));  // immutable: the dict's copy is shallow
  d["ir_threshold_m"] = p.avoidance.ir_threshold_m;
  d["catch_range_m"] = p.catching.catch_range_m;
  d["levy_alpha"] = p.steps.alpha;
  d["step_unit_m"] = p.steps.length_unit_m;
  d["max_step_m"] = p.steps.max_step_m;
  d["fixed_step_m"] = p.steps.fixed_step_m;
  d["step_deadline_s"] = deadline_s;
  return d;
}

// The limits a Python command is clamped to: the robot's, as the paper's controller's are
// (reverse allowed, unlike that controller's walk).
agents::MotionCommand clamp(agents::MotionCommand c, const agents::ControllerParams& p) {
  c.linear_mps = std::clamp(c.linear_mps, -p.speed_mps, p.speed_mps);
  c.angular_radps = std::clamp(c.angular_radps, -p.max_turn_rate_radps, p.max_turn_rate_radps);
  c.vertical_mps = p.three_d ? std::clamp(c.vertical_mps, -p.max_vertical_mps, p.max_vertical_mps) : 0.0;
  c.held = false;
  return c;
}

// The GIL for a brain's call, on whatever thread calls (a bus thread in levyswarm-agent). The
// thread's Python state is kept between calls: made and dropped per call, it cost a 16 KB frame
// stack mapped and unmapped per step, and 100 agent processes ran 2.5 times slower for it.
// The kept states are freed when the interpreter is finalized (BrainHost's end), after every
// brain and the bus's threads are gone; a later interpreter's states never equal a freed pointer
// that is still in use, as each thread compares with the state it now has.
class BrainGil {
 public:
  BrainGil() {
    thread_local PyThreadState* kept = nullptr;
    if (PyThreadState_Get() != kept) {
      gil_.inc_ref();
      kept = PyThreadState_Get();
    }
  }

 private:
  py::gil_scoped_acquire gil_;
};

// begin_step() to end_step() around one call into the brain, whatever leaves it.
class StepWindow {
 public:
  explicit StepWindow(BrainHost::Impl& h) : h_(h) { h_.begin_step(); }
  ~StepWindow() {
    if (open_) h_.end_step();
  }
  bool close() {  // true when the call overran its deadline
    open_ = false;
    return h_.end_step();
  }

 private:
  BrainHost::Impl& h_;
  bool open_ = true;
};

class PythonBrain final : public agents::Brain {
 public:
  PythonBrain(std::shared_ptr<BrainHost::Impl> host, int32_t id, uint64_t seed)
      : host_(std::move(host)), who_("robot " + std::to_string(id)) {
    BrainGil gil;
    try {
      instance_ = host_->cls();
      // Each robot its own params (a brain may change its dict) and its rng: Python's own object
      // (a copy of the robot's stream), which a brain may keep. reset() has the step deadline.
      StepWindow window(*host_);
      instance_.attr("reset")(id, host_->params.attr("copy")(), py::cast(Rng::for_robot(seed, static_cast<uint32_t>(id))));
      if (window.close()) fault_ = who_ + ": " + host_->file + ": reset " + late_message();
      step_ = instance_.attr("step");
    } catch (const py::error_already_set& e) {
      fault_ = who_ + ": " + (host_->timed_out_now() ? host_->where(e) + ": reset " + late_message() : host_->describe(e)) +
               " (in reset)";
    } catch (const std::exception& e) {
      fault_ = who_ + ": " + host_->file + ": " + e.what() + " (in reset)";
    }
  }
  ~PythonBrain() override {
    BrainGil gil;
    frame_object_ = py::object();
    step_ = py::object();
    instance_ = py::object();
  }

  agents::MotionCommand step(const agents::SensorFrame& frame, double /*dt_s: frame.dt_s*/) override {
    if (!fault_.empty()) throw agents::BrainFault(fault_);
    BrainGil gil;
    try {
      return checked_step(frame);
    } catch (const agents::BrainFault&) {
      throw;
    } catch (const py::error_already_set& e) {
      fail(host_->describe(e), frame);  // raised outside the brain's call (a broken __str__, say)
    } catch (const std::exception& e) {
      fail(host_->file + ": " + e.what(), frame);
    }
  }

 private:
  agents::MotionCommand checked_step(const agents::SensorFrame& frame) {
    py::object out;
    {
      StepWindow window(*host_);
      try {
        out = step_(frame_for(frame));
      } catch (const py::error_already_set& e) {
        const bool late = window.close();
        // Ctrl-C in the levyswarm module (Python's own signal handling): the run stops, as
        // without a Python brain; the robot is not at fault.
        if (!host_->own_interpreter && e.matches(PyExc_KeyboardInterrupt)) {
          PyErr_SetInterrupt();
          agents::MotionCommand still;
          return still;
        }
        // Overdue: the TimeoutError the watchdog raised, at the line it interrupted.
        if (late) fail(host_->where(e) + ": " + late_message(), frame);
        fail(host_->describe(e), frame);
      }
      if (window.close()) fail(step_place() + ": " + late_message(), frame);
    }
    agents::MotionCommand c;
    // A Command's value without pybind11's per-cast type lookup (a hash of the type's name); a
    // subclass, or a Command whose __init__ never ran, through the checked cast.
    if (PyObject_TypeCheck(out.ptr(), host_->command_type)) {
      const auto vh = reinterpret_cast<py::detail::instance*>(out.ptr())->get_value_and_holder();
      if (!vh.holder_constructed())  // Command.__new__ without __init__: no value at all
        fail(step_place() + ": step returned a Command that was never initialised", frame);
      if (Py_TYPE(out.ptr()) == host_->command_type) {
        c = *vh.value_ptr<agents::MotionCommand>();
      } else {
        try {
          c = out.cast<agents::MotionCommand>();
        } catch (const std::exception&) {
          fail(step_place() + ": step returned a Command that cannot be read", frame);
        }
      }
    } else {
      fail(step_place() + ": step returned " + py::type::handle_of(out).attr("__name__").cast<std::string>() +
               ", expected levyswarm.Command",
           frame);
    }
    for (const auto& [name, v] : {std::pair{"linear_mps", c.linear_mps}, std::pair{"angular_radps", c.angular_radps},
                                  std::pair{"vertical_mps", c.vertical_mps}})
      if (!std::isfinite(v))
        fail(step_place() + ": step returned a Command with " + name + " = " + std::to_string(v), frame);
    return clamp(c, host_->limits);
  }

  [[noreturn]] void fail(const std::string& what, const agents::SensorFrame& frame) {
    fault_ = who_ + ": " + what + " (at step " + std::to_string(frame.step) + ")";
    throw agents::BrainFault(fault_);
  }
  // FILE:LINE of the brain's step method.
  std::string step_place() const {
    try {
      return host_->file + ":" + std::to_string(step_.attr("__func__").attr("__code__").attr("co_firstlineno").cast<int>());
    } catch (const std::exception&) {
      return host_->file;
    }
  }
  std::string late_message() const {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", host_->deadline_s);
    return std::string("step ran past its deadline of ") + buf + " s";
  }

  // The Frame step() is given, filled in place step after step (no Python allocation), until
  // the brain keeps a reference to it: then the next step gets a new one, so a kept frame
  // never changes under the brain.
  py::handle frame_for(const agents::SensorFrame& f) {
    if (!frame_object_ || Py_REFCNT(frame_object_.ptr()) > 1) {
      frame_object_ = py::cast(agents::SensorFrame{});
      frame_ = frame_object_.cast<agents::SensorFrame*>();
    }
    *frame_ = f;  // the vectors keep their capacity
    return frame_object_;
  }

  std::shared_ptr<BrainHost::Impl> host_;
  std::string who_;
  py::object instance_;
  py::object step_;
  py::object frame_object_;
  agents::SensorFrame* frame_ = nullptr;  // frame_object_'s value
  std::string fault_;  // set once the brain failed: it answers no more
};

}  // namespace

BrainHost::BrainHost(const std::string& spec, const agents::ControllerParams& params, const BrainHostOptions& o) {
  if (spec.empty()) {
    factory_ = agents::controller_brains(params);
    return;
  }
  const config::PythonBrainSpec s = config::parse_python_brain(spec);
  impl_ = std::make_shared<Impl>();
  Impl& h = *impl_;
  h.file = s.file;
  h.file_abs = std::filesystem::absolute(s.file).lexically_normal().string();
  h.limits = params;
  h.deadline_s = o.step_deadline_s;
  if (!Py_IsInitialized()) {
    // A Python configuration, not an isolated one: PYTHONPATH counts. No signal handlers: the
    // process's own SIGINT and SIGTERM stop it.
    PyConfig config;
    PyConfig_InitPythonConfig(&config);
    config.install_signal_handlers = 0;
    config.parse_argv = 0;
    py::initialize_interpreter(&config, 0, nullptr, false);
    h.own_interpreter = true;
  }
  {
    py::gil_scoped_acquire gil;
    try {
      py::module_ sys = py::module_::import("sys");
      py::list path = sys.attr("path");
      const std::string brain_dir = std::filesystem::path(h.file_abs).parent_path().string();
      // Once: each levyswarm.run() in one interpreter loads the brain again.
      if (!path.contains(py::str(brain_dir))) path.insert(0, brain_dir);
      if (h.own_interpreter && !o.package_dir.empty() && !path.contains(py::str(o.package_dir)))
        path.insert(0, o.package_dir);
      py::module_::import("levyswarm._brain");  // the frame, command and rng types
      h.command_type = reinterpret_cast<PyTypeObject*>(py::type::of<agents::MotionCommand>().ptr());
    } catch (const py::error_already_set& e) {
      throw config::ConfigError("--brain " + spec + ": cannot import levyswarm._brain (" + first_line(e.value()) +
                                "); is PYTHONPATH the build's python folder? (docs/python.md)");
    }
    try {
      py::module_ util = py::module_::import("importlib.util");
      const std::string name = "levyswarm_brain_" + std::filesystem::path(s.file).stem().string();
      py::object mspec = util.attr("spec_from_file_location")(name, h.file_abs);
      py::object module = util.attr("module_from_spec")(mspec);
      py::module_::import("sys").attr("modules")[py::str(name)] = module;
      mspec.attr("loader").attr("exec_module")(module);
      if (!py::hasattr(module, s.class_name.c_str()))
        throw config::ConfigError("--brain " + spec + ": " + s.file + " has no class " + s.class_name);
      h.cls = module.attr(s.class_name.c_str());
      for (const char* method : {"reset", "step"})
        if (!py::hasattr(h.cls, method))
          throw config::ConfigError("--brain " + spec + ": class " + s.class_name + " has no method " + method +
                                    " (a brain has reset(robot_id, params, rng) and step(frame))");
      h.params = params_dict(params, o.step_deadline_s);
    } catch (const py::error_already_set& e) {
      throw config::ConfigError("--brain " + spec + ": " + h.describe(e));
    }
  }
  h.watchdog = std::thread([&h] { h.watch(); });
  auto impl = impl_;
  factory_ = [impl](int32_t id, uint64_t seed) -> std::unique_ptr<agents::Brain> {
    return std::make_unique<PythonBrain>(impl, id, seed);
  };
}

void BrainHost::release_interpreter() {
  if (impl_ && impl_->own_interpreter && !impl_->released) impl_->released = PyEval_SaveThread();
}

BrainHost::~BrainHost() {
  factory_ = nullptr;  // it holds the host's state too
  if (!impl_) return;
  {
    std::lock_guard lock(impl_->m);
    impl_->quit = true;
  }
  impl_->cv.notify_all();
  // The watchdog may be waiting for the GIL (a step that overran in a long C call): never join
  // it while holding the GIL (levyswarm run --embedded's main thread, the module's caller).
  if (impl_->watchdog.joinable()) {
    PyThreadState* held = PyGILState_Check() ? PyEval_SaveThread() : nullptr;
    impl_->watchdog.join();
    if (held) PyEval_RestoreThread(held);
  }
  if (impl_->released) PyEval_RestoreThread(impl_->released);
  const bool own = impl_->own_interpreter;
  {
    py::gil_scoped_acquire gil;
    impl_->cls = py::object();
    impl_->params = py::object();
  }
  impl_.reset();
  if (own) py::finalize_interpreter();
}

std::string package_dir_beside_executable() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  const auto dir = exe.parent_path().parent_path() / "python";
  return std::filesystem::is_directory(dir / "levyswarm", ec) ? dir.string() : "";
}

}  // namespace levyswarm::python
