#pragma once
// The targets as beacons: a pure model of detection claims and the repelling pheromone, which
// the beacon service (levyswarm-beacon) hosts on the bus. Nothing here is random.

#include <cstdint>
#include <vector>

namespace levyswarm::world {

/// One target beacon.
struct Target {
  int32_t id = -1;
  double x_m = 0.0;             ///< in metres
  double y_m = 0.0;             ///< in metres
  double z_m = 0.0;             ///< in metres
  bool found = false;           ///< once found, it emits the repelling pheromone
  int32_t found_by = -1;        ///< id of the robot whose claim was accepted, -1 if unfound
  double found_at_s = -1.0;     ///< simulated time of the accepted claim, in seconds
  uint64_t found_at_step = 0;   ///< step of the accepted claim
  double repel_radius_m = 3.0;  ///< pheromone radius, in metres
  /// Accepted claims of this target: 0 or 1, unless it regrows (BeaconSet's regrow_steps).
  uint32_t finds = 0;
};

/// What happened to a claim.
enum class ClaimResult {
  kAccepted,       ///< first valid claim: the target is now found by this robot
  kAlreadyFound,   ///< the target was found before; nothing changes (idempotent)
  kTooFar,         ///< the robot is not within the sensing range of the target
  kUnknownTarget,  ///< no target has this id
};

/// Counts of claims by outcome.
struct ClaimCounters {
  uint64_t accepted = 0;
  uint64_t already_found = 0;
  uint64_t too_far = 0;
  uint64_t unknown_target = 0;
};

/// How a claim's distance to its target is measured; fixed when the beacons are made.
enum class ClaimDistance : uint8_t {
  kHorizontal,  ///< in the x-y plane (the planar world, where bodies and targets share a floor)
  kSpatial,     ///< in 3D (the underwater world)
};

/// All targets of a trial. Target ids are 0..size()-1.
class BeaconSet {
 public:
  /// No targets.
  BeaconSet() = default;
  /// Targets at the given positions (x, y, z in metres), ids by index, each with
  /// repel_radius_m; their claims judged by `distance`. regrow_steps > 0: revisitable targets
  /// (rearm()); 0: a target is found once and for all. A found target counts at least one find.
  BeaconSet(const std::vector<Target>& targets, ClaimDistance distance, uint64_t regrow_steps = 0);

  /// Revisitable targets: every found target whose accepted claim is regrow_steps or more steps
  /// before `step` is unfound again (findable, its pheromone off); its last find (found_by,
  /// found_at_*) and its count of finds are kept. Call it at each control step before the
  /// beacons are sensed or claimed. Returns how many targets it re-armed; none when
  /// regrow_steps is 0.
  int rearm(uint64_t step);

  /// A claim by robot_id on target_id with the robot at (robot_x_m, robot_y_m, robot_z_m) in
  /// ground truth. Accepted only if its claim_distance() to the target is <= sensing_range_m;
  /// the first accepted claim wins; later ones are kAlreadyFound until the target is re-armed.
  /// Rejections are counted.
  ClaimResult claim(int32_t robot_id, int32_t target_id, double robot_x_m, double robot_y_m,
                    double robot_z_m, uint64_t step, double time_s, double sensing_range_m);

  const std::vector<Target>& targets() const { return targets_; }
  const ClaimCounters& counters() const { return counters_; }
  /// Targets found now (a re-armed one is not).
  int found_count() const { return found_count_; }
  /// Accepted claims over the run, re-finds of revisitable targets included.
  uint64_t finds() const { return finds_; }
  uint64_t regrow_steps() const { return regrow_steps_; }
  bool all_found() const { return found_count_ == static_cast<int>(targets_.size()); }
  /// The rule the set was made with (a set rebuilt from reported states keeps it).
  ClaimDistance claim_distance() const { return distance_; }

 private:
  std::vector<Target> targets_;
  ClaimDistance distance_ = ClaimDistance::kHorizontal;
  ClaimCounters counters_;
  int found_count_ = 0;
  uint64_t finds_ = 0;
  uint64_t regrow_steps_ = 0;
};

/// Hash of every target's found state (found, found_by, found_at_step; and its finds where
/// targets regrow).
uint64_t beacon_hash(const BeaconSet& beacons);

}  // namespace levyswarm::world
