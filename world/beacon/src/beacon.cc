#include "levyswarm/world/beacon.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace levyswarm::world {

BeaconSet::BeaconSet(const std::vector<Target>& targets, ClaimDistance distance, uint64_t regrow_steps)
    : targets_(targets), distance_(distance), regrow_steps_(regrow_steps) {
  for (size_t i = 0; i < targets_.size(); ++i) {
    Target& t = targets_[i];
    if (t.id != static_cast<int32_t>(i)) {
      throw std::invalid_argument("BeaconSet: target " + std::to_string(i) + " has id " +
                                  std::to_string(t.id) + "; ids must be 0..n-1 in order");
    }
    if (t.found) ++found_count_;
    if (t.found && t.finds == 0) t.finds = 1;
    finds_ += t.finds;
  }
}

int BeaconSet::rearm(uint64_t step) {
  if (regrow_steps_ == 0) return 0;
  int rearmed = 0;
  for (Target& t : targets_) {
    if (!t.found || step < t.found_at_step || step - t.found_at_step < regrow_steps_) continue;
    t.found = false;
    --found_count_;
    ++rearmed;
  }
  return rearmed;
}

ClaimResult BeaconSet::claim(int32_t robot_id, int32_t target_id, double robot_x_m,
                             double robot_y_m, double robot_z_m, uint64_t step, double time_s,
                             double sensing_range_m) {
  if (target_id < 0 || target_id >= static_cast<int32_t>(targets_.size())) {
    ++counters_.unknown_target;
    return ClaimResult::kUnknownTarget;
  }
  Target& t = targets_[target_id];
  if (t.found) {
    ++counters_.already_found;
    return ClaimResult::kAlreadyFound;
  }
  // The evidence is ground truth: a claim is only as good as the claimant's real position.
  const double distance =
      distance_ == ClaimDistance::kSpatial
          ? std::hypot(robot_x_m - t.x_m, robot_y_m - t.y_m, robot_z_m - t.z_m)
          : std::hypot(robot_x_m - t.x_m, robot_y_m - t.y_m);
  if (!(distance <= sensing_range_m)) {
    ++counters_.too_far;
    return ClaimResult::kTooFar;
  }
  t.found = true;
  t.found_by = robot_id;
  t.found_at_s = time_s;
  t.found_at_step = step;
  ++t.finds;
  ++finds_;
  ++found_count_;
  ++counters_.accepted;
  return ClaimResult::kAccepted;
}

uint64_t beacon_hash(const BeaconSet& beacons) {
  uint64_t h = 0xCBF29CE484222325ULL;
  auto mix = [&h](uint64_t v) {
    h ^= v + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
    h *= 0x100000001B3ULL;
  };
  for (const Target& t : beacons.targets()) {
    mix(static_cast<uint64_t>(t.found));
    mix(static_cast<uint64_t>(static_cast<uint32_t>(t.found_by)));
    mix(t.found_at_step);
    if (beacons.regrow_steps() > 0) mix(t.finds);  // only there: every other hash is unchanged
  }
  return h;
}

}  // namespace levyswarm::world
