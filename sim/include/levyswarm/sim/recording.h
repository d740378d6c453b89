#pragma once
// What a run can leave behind besides its JSON line: every body's pose per step (CSV) and a
// picture of the arena with every robot's path. Both are written atomically.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "levyswarm/sim/atomic_file.h"
#include "levyswarm/sim/trial.h"

namespace levyswarm::sim {

class RunRecorder {
 public:
  /// Either file may be empty (not wanted). Throws std::runtime_error for a picture that is
  /// not .png or .svg, or a file that cannot be created.
  RunRecorder(const std::string& trajectory_file, const std::string& picture_file,
              const world::WorldState& initial);
  bool wanted() const { return trajectory_.has_value() || !picture_file_.empty(); }
  /// After every step; modes may be empty (the world process does not know the brains' modes).
  void add(const world::WorldState& state, const std::vector<agents::Mode>& modes);
  /// Commits the trajectory and draws the picture.
  void finish(const Trial& trial, const RunResult& result);

 private:
  std::optional<AtomicFile> trajectory_;
  std::string picture_file_;
  std::vector<std::vector<std::array<double, 2>>> paths_;
  std::vector<std::array<double, 2>> last_;
  bool underwater_ = false;
  std::vector<std::vector<double>> depths_;  // underwater: z of each path point, in metres
  std::vector<double> last_z_;
};

/// Checks a --picture file name; throws std::runtime_error if it is neither .png nor .svg.
void check_picture_name(const std::string& file);

}  // namespace levyswarm::sim
