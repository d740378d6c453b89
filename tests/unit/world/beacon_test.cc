#include "levyswarm/world/beacon.h"

#include <vector>

#include <gtest/gtest.h>

namespace levyswarm::world {
namespace {

BeaconSet two_targets(ClaimDistance distance = ClaimDistance::kHorizontal, uint64_t regrow_steps = 0) {
  Target a;
  a.id = 0;
  a.x_m = 5.0;
  a.y_m = 5.0;
  Target b;
  b.id = 1;
  b.x_m = 15.0;
  b.y_m = 15.0;
  return BeaconSet({a, b}, distance, regrow_steps);
}

TEST(BeaconSet, AcceptsAClaimWithinSensingRangeAndRecordsIt) {
  BeaconSet dut = two_targets();
  EXPECT_EQ(dut.claim(7, 0, 5.6, 5.8, 0.0, 120, 3.84, 1.0), ClaimResult::kAccepted);
  const Target& t = dut.targets()[0];
  EXPECT_TRUE(t.found);
  EXPECT_EQ(t.found_by, 7);
  EXPECT_EQ(t.found_at_step, 120u);
  EXPECT_DOUBLE_EQ(t.found_at_s, 3.84);
  EXPECT_EQ(dut.found_count(), 1);
  EXPECT_FALSE(dut.all_found());
  EXPECT_EQ(dut.counters().accepted, 1u);
}

TEST(BeaconSet, AThreeDimensionalClaimIsJudgedByTheThreeDimensionalDistance) {
  BeaconSet dut = two_targets(ClaimDistance::kSpatial);  // targets at z = 0
  // Horizontally on top of target 0, but 1.5 m above it: too far for a 1 m range in 3D.
  EXPECT_EQ(dut.claim(2, 0, 5.0, 5.0, 1.5, 10, 0.32, 1.0), ClaimResult::kTooFar);
  EXPECT_EQ(dut.claim(3, 1, 15.5, 15.0, -0.8, 11, 0.352, 1.0), ClaimResult::kAccepted);
  EXPECT_EQ(dut.counters().too_far, 1u);
}

TEST(BeaconSet, TheClaimRuleIsTheOneTheSetWasMadeWith) {
  // One claim, 1.5 m above target 0: near across the floor, too far in the water.
  BeaconSet floor = two_targets(ClaimDistance::kHorizontal);
  BeaconSet water = two_targets(ClaimDistance::kSpatial);
  EXPECT_EQ(floor.claim(2, 0, 5.0, 5.0, 1.5, 10, 0.32, 1.0), ClaimResult::kAccepted);
  EXPECT_EQ(water.claim(2, 0, 5.0, 5.0, 1.5, 10, 0.32, 1.0), ClaimResult::kTooFar);
  // A set rebuilt from reported states (the world from the beacon's messages) keeps its rule.
  const BeaconSet rebuilt(water.targets(), water.claim_distance());
  EXPECT_EQ(rebuilt.claim_distance(), ClaimDistance::kSpatial);
  EXPECT_EQ(BeaconSet().claim_distance(), ClaimDistance::kHorizontal);
}

TEST(BeaconSet, RejectsAClaimFromTooFar) {
  BeaconSet dut = two_targets();
  EXPECT_EQ(dut.claim(3, 0, 6.01, 5.0, 0.0, 1, 0.032, 1.0), ClaimResult::kTooFar);
  EXPECT_FALSE(dut.targets()[0].found);
  EXPECT_EQ(dut.targets()[0].found_by, -1);
  EXPECT_EQ(dut.counters().too_far, 1u);
  // The boundary counts as within range.
  EXPECT_EQ(dut.claim(3, 0, 6.0, 5.0, 0.0, 2, 0.064, 1.0), ClaimResult::kAccepted);
}

TEST(BeaconSet, FirstClaimWinsAndRepeatsAreIdempotent) {
  BeaconSet dut = two_targets();
  ASSERT_EQ(dut.claim(1, 1, 15.0, 15.5, 0.0, 10, 0.32, 1.0), ClaimResult::kAccepted);
  EXPECT_EQ(dut.claim(2, 1, 15.0, 15.2, 0.0, 11, 0.352, 1.0), ClaimResult::kAlreadyFound);
  EXPECT_EQ(dut.claim(1, 1, 15.0, 15.5, 0.0, 12, 0.384, 1.0), ClaimResult::kAlreadyFound);
  EXPECT_EQ(dut.targets()[1].found_by, 1);
  EXPECT_EQ(dut.targets()[1].found_at_step, 10u);
  EXPECT_EQ(dut.found_count(), 1);
  EXPECT_EQ(dut.counters().already_found, 2u);
}

TEST(BeaconSet, RejectsUnknownTargetsAndCountsThem) {
  BeaconSet dut = two_targets();
  EXPECT_EQ(dut.claim(0, 2, 5.0, 5.0, 0.0, 0, 0.0, 1.0), ClaimResult::kUnknownTarget);
  EXPECT_EQ(dut.claim(0, -1, 5.0, 5.0, 0.0, 0, 0.0, 1.0), ClaimResult::kUnknownTarget);
  EXPECT_EQ(dut.counters().unknown_target, 2u);
  EXPECT_EQ(dut.found_count(), 0);
}

TEST(BeaconSet, AllFoundOnceEveryTargetIsClaimed) {
  BeaconSet dut = two_targets();
  dut.claim(0, 0, 5.0, 5.0, 0.0, 0, 0.0, 1.0);
  EXPECT_FALSE(dut.all_found());
  const uint64_t before = beacon_hash(dut);
  dut.claim(0, 1, 15.0, 15.0, 0.0, 0, 0.0, 1.0);
  EXPECT_TRUE(dut.all_found());
  EXPECT_NE(beacon_hash(dut), before);
}

TEST(BeaconSet, RejectsIdsOutOfOrder) {
  Target a;
  a.id = 1;
  EXPECT_THROW(BeaconSet({a}, ClaimDistance::kHorizontal), std::invalid_argument);
}

TEST(BeaconSet, ARegrowingTargetIsFindableAgainAfterItsRegrowthAndEveryFindCounts) {
  BeaconSet dut = two_targets(ClaimDistance::kHorizontal, 100);
  ASSERT_EQ(dut.claim(7, 0, 5.0, 5.0, 0.0, 40, 1.28, 1.0), ClaimResult::kAccepted);
  // Not before its regrowth: still found, a claim is a repeat.
  EXPECT_EQ(dut.rearm(139), 0);
  EXPECT_EQ(dut.claim(8, 0, 5.0, 5.0, 0.0, 139, 4.448, 1.0), ClaimResult::kAlreadyFound);
  // At 40 + 100: unfound again, its last find kept.
  EXPECT_EQ(dut.rearm(140), 1);
  const Target& t = dut.targets()[0];
  EXPECT_FALSE(t.found);
  EXPECT_EQ(t.found_by, 7);
  EXPECT_EQ(t.found_at_step, 40u);
  EXPECT_EQ(dut.found_count(), 0);
  EXPECT_EQ(dut.rearm(141), 0);  // re-armed once
  EXPECT_EQ(dut.claim(8, 0, 5.2, 5.0, 0.0, 150, 4.8, 1.0), ClaimResult::kAccepted);
  EXPECT_EQ(t.found_by, 8);
  EXPECT_EQ(t.finds, 2u);
  EXPECT_EQ(dut.finds(), 2u);
  EXPECT_EQ(dut.counters().accepted, 2u);
  EXPECT_EQ(dut.rearm(249), 0);
  EXPECT_EQ(dut.rearm(250), 1);
}

TEST(BeaconSet, TargetsWithoutRegrowthAreNeverRearmed) {
  BeaconSet dut = two_targets();
  ASSERT_EQ(dut.claim(7, 0, 5.0, 5.0, 0.0, 40, 1.28, 1.0), ClaimResult::kAccepted);
  EXPECT_EQ(dut.rearm(1000000), 0);
  EXPECT_TRUE(dut.targets()[0].found);
  EXPECT_EQ(dut.finds(), 1u);
}

TEST(BeaconSet, ARebuiltSetKeepsItsFindsAndAFoundTargetCountsOne) {
  BeaconSet dut = two_targets(ClaimDistance::kHorizontal, 10);
  dut.claim(1, 0, 5.0, 5.0, 0.0, 0, 0.0, 1.0);
  dut.rearm(10);
  dut.claim(2, 0, 5.0, 5.0, 0.0, 12, 0.384, 1.0);
  dut.rearm(22);  // re-armed, two finds
  const BeaconSet rebuilt(dut.targets(), dut.claim_distance(), dut.regrow_steps());
  EXPECT_EQ(rebuilt.finds(), 2u);
  EXPECT_EQ(rebuilt.found_count(), 0);
  EXPECT_EQ(beacon_hash(rebuilt), beacon_hash(dut));
  // A found target given without a count (an older state) counts one find.
  Target t;
  t.id = 0;
  t.found = true;
  EXPECT_EQ(BeaconSet({t}, ClaimDistance::kHorizontal).finds(), 1u);
}

TEST(BeaconSet, TheHashCountsFindsOnlyWhereTargetsRegrow) {
  // Two sets equal in their last finds, one target found once more: the hash tells them apart.
  BeaconSet once = two_targets(ClaimDistance::kHorizontal, 10);
  BeaconSet twice = two_targets(ClaimDistance::kHorizontal, 10);
  twice.claim(3, 0, 5.0, 5.0, 0.0, 0, 0.0, 1.0);
  twice.rearm(20);
  for (BeaconSet* s : {&once, &twice}) s->claim(3, 0, 5.0, 5.0, 0.0, 20, 0.64, 1.0);
  EXPECT_NE(beacon_hash(once), beacon_hash(twice));
  // Without regrowth the finds are not hashed: the hash of every other trial is unchanged.
  std::vector<Target> targets = once.targets();
  const uint64_t plain = beacon_hash(BeaconSet(targets, ClaimDistance::kHorizontal));
  targets[0].finds = 5;
  EXPECT_EQ(beacon_hash(BeaconSet(targets, ClaimDistance::kHorizontal)), plain);
}

}  // namespace
}  // namespace levyswarm::world
