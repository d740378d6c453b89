#pragma once
// The 3D scene for Foxglove's 3D panel, built from what the view model holds (arena, ground
// truth, beacons): foxglove.SceneUpdate and foxglove.FrameTransform messages in Foxglove's JSON
// encoding, with their JSON schemas. Pure: no socket, no DDS.
//
// Frames: "world" (ENU, z up, the arena's corner at the origin) is the root; every robot has a
// frame "robot_<id>" (its body: x forward). Entities, all in "world":
//   "arena"        walls and obstacles (planar: boxes and cylinders 0.25 m high on a floor);
//                  underwater: the seabed at z = -depth, rocks standing on it, the walls as
//                  glass panes from the seabed to the surface, the water surface at z = 0
//   "robot_<id>"   in its own frame robot_<id> (frame-locked, moved by the transforms): body
//                  (planar: a disc; underwater: a hull along x), heading arrow and label,
//                  coloured by its controller's mode
//   "target_<id>"  a sphere, red while unfound, green once found, with the pheromone of its
//                  repel radius (planar: a disc; underwater: a sphere) once found

#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "levyswarm/view/view_model.h"

namespace levyswarm::view::foxglove {

inline constexpr std::string_view kSceneTopic = "/swarm/scene";
inline constexpr std::string_view kTransformsTopic = "/swarm/transforms";
inline constexpr std::string_view kSceneSchemaName = "foxglove.SceneUpdate";
inline constexpr std::string_view kTransformSchemaName = "foxglove.FrameTransform";
inline constexpr std::string_view kWorldFrame = "world";

/// Height of planar walls and obstacles as drawn, m (the planar world extrudes them).
inline constexpr double kPlanarObstacleHeightM = 0.25;

/// JSON schemas (draft 2020-12) of the two messages as this builder writes them.
std::string_view scene_update_schema();
std::string_view frame_transform_schema();

/// Which entities a SceneUpdate carries (entities stay in the 3D panel until replaced: each is
/// sent when it changes, now and then, and to every new subscriber).
struct SceneParts {
  bool arena = false;
  bool targets = false;
  bool all_robots = false;
  std::set<int32_t> robots;  ///< these robots' entities (all of them if all_robots)
};

/// A SceneUpdate at stamp_ns (simulated ns) with the parts of s asked for; empty if the arena is
/// not known yet or nothing is asked for. Positions and sizes are rounded to 0.1 mm.
std::string scene_update_json(const ViewSnapshot& s, int64_t stamp_ns, const SceneParts& parts);

/// One FrameTransform per robot: world -> robot_<id>, at stamp_ns.
std::vector<std::string> frame_transforms_json(const ViewSnapshot& s, int64_t stamp_ns);

/// RGBA of a controller mode (agents::Mode), as the page colours it; components in [0, 1].
struct Rgba {
  double r = 0, g = 0, b = 0, a = 1;
};
Rgba mode_colour(int mode);

/// The scene as a stream: fed the bus's messages (raw CDR, by ROS type name, timed in simulated
/// ns), it emits at every ground truth the robots' transforms, then a SceneUpdate of what changed,
/// stamped with its time: every entity with the first, whenever the arena changes, and once per
/// simulated second (so that a late subscriber or a seek into a recording finds them soon); the
/// targets whenever one is found; a robot whenever its mode changes.
/// Thread-safe; emit is called on the feeding thread.
class SceneStream {
 public:
  struct Out {
    bool scene = true;  ///< true: a SceneUpdate; false: a FrameTransform
    int64_t time_ns = 0;
    std::string json;
  };
  explicit SceneStream(std::function<void(const Out&)> emit) : emit_(std::move(emit)) {}
  void feed(std::string_view ros_name, int64_t time_ns, std::string_view cdr);
  /// The whole scene now (arena included), for a new subscriber; empty before the arena is
  /// known. time_ns: its stamp.
  std::string current(int64_t& time_ns) const;
  /// Payloads of the model that did not decode.
  uint64_t rejected() const { return model_.rejected(); }

 private:
  std::function<void(const Out&)> emit_;
  ViewModel model_;
  mutable std::mutex mutex_;
  uint64_t arena_version_ = ~uint64_t{0};
  int64_t arena_sent_ns_ = 0;
  int64_t last_ns_ = 0;
  std::string targets_sent_;  // what the targets were when last sent (ids, found, by whom)
  std::map<int32_t, int> modes_sent_;  // robot id -> the mode its entity was last sent with
};

}  // namespace levyswarm::view::foxglove
