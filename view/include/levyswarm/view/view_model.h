#pragma once
// What the live view shows, built from the bus's messages (raw CDR, as a tap or a recording
// gives them): the arena, the targets, every body with its controller's mode, the time. Knows
// no DDS and no web server; turns its state into the JSON the page draws.

#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace levyswarm::view {

struct ObstacleView {
  int shape = 0;  ///< 0 box, 1 cylinder
  double x_m = 0, y_m = 0, yaw_rad = 0, half_x_m = 0, half_y_m = 0, radius_m = 0;
  double height_m = 0;  ///< underwater: a rock's height above the seabed; 0 planar
};

struct SceneView {
  bool known = false;
  uint64_t seed = 0;
  double width_m = 0, height_m = 0, robot_radius_m = 0, sensing_range_m = 0, max_time_s = 0;
  double depth_m = 0;  ///< underwater: water depth (seabed at z = -depth_m); 0 planar
  std::vector<ObstacleView> walls, obstacles;
};

struct TargetView {
  int32_t id = 0;
  double x_m = 0, y_m = 0, z_m = 0;
  bool found = false;
  int32_t found_by = -1;
  double found_at_s = -1;
  double repel_radius_m = 0;
};

struct BodyView {
  int32_t id = 0;
  double x_m = 0, y_m = 0, z_m = 0, yaw_rad = 0;
};

/// A copy of what the model holds at one moment (for the Foxglove scene).
struct ViewSnapshot {
  SceneView scene;
  std::vector<TargetView> targets;
  std::vector<BodyView> bodies;
  std::map<int32_t, uint8_t> modes;  ///< robot id -> agents::Mode
  uint64_t step = 0;
  double time_s = 0;  ///< simulated, s
  uint64_t scene_version = 0;  ///< grows whenever the scene (arena) changes
};

/// A robot's trail: a point whenever it has moved this far since the last one, m ...
inline constexpr double kTrailSpacingM = 0.02;
/// ... and at most this many points per robot (the page keeps as many).
inline constexpr std::size_t kTrailPoints = 400;

/// Thread-safe: a tap feeds it from DDS threads while the publisher reads it.
class ViewModel {
 public:
  /// One message by its ROS type name ("levyswarm_msgs/msg/GroundTruth"). Types the view does
  /// not use are ignored; a payload that does not decode is counted and dropped.
  void feed(std::string_view ros_name, std::string_view cdr);

  /// Forgets everything (a recording played again from its start).
  void reset();

  /// Scene JSON ({"type":"scene", ...}); its version grows whenever the scene changes.
  std::string scene_json(uint64_t& version) const;
  /// Frame JSON ({"type":"frame", ...}). rtf: simulated seconds per wall second; a run that
  /// has finished or failed gets "rtf": null (nothing runs any more, so no factor is true).
  std::string frame_json(double rtf, bool live, const std::string& source) const;
  /// Every robot's trail so far ({"type":"trails","step":k,"robots":{"3":[[x,y],...]}}, m), for
  /// a page that connects late: it draws the trails from before it was opened.
  std::string trails_json() const;
  ViewSnapshot snapshot() const;
  /// Grows with every message that changed what is drawn.
  uint64_t frame_version() const;
  double sim_time_s() const;
  uint64_t rejected() const;

 private:
  void reject();
  mutable std::mutex mutex_;
  SceneView scene_;
  uint64_t scene_version_ = 0;
  std::vector<TargetView> targets_;
  std::vector<BodyView> bodies_;
  std::map<int32_t, uint8_t> modes_;
  std::map<int32_t, std::deque<std::pair<double, double>>> trails_;
  uint64_t step_ = 0;
  double time_s_ = 0;
  int phase_ = -1;
  uint64_t frame_version_ = 0;
  uint64_t rejected_ = 0;
};

/// The controller mode's name (agents::Mode), e.g. "potential field".
std::string_view mode_name(uint8_t mode);

}  // namespace levyswarm::view
