#pragma once
// A brain written in Python (docs/python.md): a class with reset(robot_id, params, rng) and
// step(frame) -> levyswarm.Command, one instance per robot, hosted behind agents::Brain so
// that the embedded run, levyswarm-agent and a bridged robot's agent run it unchanged.
// The frame, command and rng are the bindings of module levyswarm._brain
// (agents/python/module), bindings of the one in-memory schema (agents/sensor_frame.h).

#include <memory>
#include <string>

#include "levyswarm/agents/brain.h"

namespace levyswarm::python {

struct BrainHostOptions {
  /// A step that runs longer than this, in wall seconds, fails the brain (TimeoutError is
  /// raised inside it): the same deadline the world gives a robot's answer.
  double step_deadline_s = 5.0;
  /// Folder holding the levyswarm package (build/python), put first on sys.path when this
  /// process starts its own interpreter; empty: PYTHONPATH only.
  std::string package_dir;
};

/// The brains of a run: the paper's controller when spec is empty, else the Python class of
/// spec "python:FILE:CLASS". Starts an interpreter when the process has none (an executable)
/// and uses the running one otherwise (the levyswarm module); the interpreter and its watchdog
/// thread end with the host. Throws config::ConfigError, one line naming the file and line,
/// when the file cannot be loaded or has no such class. Every brain must be destroyed before
/// the host.
class BrainHost {
 public:
  BrainHost(const std::string& spec, const agents::ControllerParams& params, const BrainHostOptions& options = {});
  ~BrainHost();
  BrainHost(const BrainHost&) = delete;
  BrainHost& operator=(const BrainHost&) = delete;

  agents::BrainFactory factory() const { return factory_; }
  bool is_python() const { return impl_ != nullptr; }

  /// Lets other threads run Python while this one waits (levyswarm-agent's main thread, whose
  /// brains step on the bus's threads); a no-op without an interpreter of this host's own.
  void release_interpreter();

  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
  agents::BrainFactory factory_;
};

/// The folder of the levyswarm package beside this process's executable (bin/../python), or
/// empty when there is none.
std::string package_dir_beside_executable();

}  // namespace levyswarm::python
