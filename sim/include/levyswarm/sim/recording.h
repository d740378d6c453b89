#pragma once
// What a run can leave behind besides its JSON line: every body's pose per step (CSV) and the
// scene of its picture (JSON: the arena, the targets found or not, every robot's path), both
// written atomically. The picture itself is drawn from the scene by the front door
// (deploy/src/picture.h), not here.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "levyswarm/sim/atomic_file.h"
#include "levyswarm/sim/trial.h"

namespace levyswarm::sim {

class RunTrace {
 public:
  /// Either file may be empty (not wanted). Throws std::runtime_error for a file that cannot be
  /// created.
  RunTrace(const std::string& trajectory_file, const std::string& scene_file, const world::WorldState& initial);
  bool wanted() const { return trajectory_.has_value() || !scene_file_.empty(); }
  /// After every step; modes may be empty (the world process does not know the brains' modes).
  void add(const world::WorldState& state, const std::vector<agents::Mode>& modes);
  /// Commits the trajectory and writes the scene.
  void finish(const Trial& trial, const RunResult& result);

 private:
  nlohmann::json scene(const Trial& trial, const RunResult& result);

  std::optional<AtomicFile> trajectory_;
  std::string scene_file_;
  std::vector<std::vector<std::array<double, 2>>> paths_;
  std::vector<std::array<double, 2>> last_;
  bool underwater_ = false;
  std::vector<std::vector<double>> depths_;  // underwater: z of each path point, in metres
  std::vector<double> last_z_;
};

}  // namespace levyswarm::sim
