// The occupancy grid's incremental connectivity check (world/src/placement.h) against the full
// flood fill, over random obstacles that often cut the arena.
#include "placement.h"

#include <gtest/gtest.h>

#include <vector>

#include "levyswarm/agents/rng.h"

namespace levyswarm::world::internal {
namespace {

TEST(OccupancyGrid, StillConnectedAgreesWithTheFloodFillAndUnblockUndoes) {
  Rng rng(3);
  int kept = 0, refused = 0;
  for (int arena = 0; arena < 20; ++arena) {
    OccupancyGrid grid(10.0, 6.0, 0.1, 0.2);
    ASSERT_TRUE(grid.connected());
    for (int k = 0; k < 60; ++k) {
      Obstacle o;
      o.kind = rng.uniform01() < 0.5 ? ShapeKind::kBox : ShapeKind::kCylinder;
      o.x_m = rng.uniform(0.0, 10.0);
      o.y_m = rng.uniform(0.0, 6.0);
      o.yaw_rad = rng.uniform(-3.0, 3.0);
      o.half_x_m = rng.uniform(0.05, 2.5);  // long walls: many draws cut the arena in two
      o.half_y_m = rng.uniform(0.05, 0.3);
      o.radius_m = rng.uniform(0.1, 1.0);
      const int free_before = grid.free_count();
      const std::vector<int> added = grid.block_new(make_static_shape(o));
      EXPECT_EQ(grid.free_count(), free_before - static_cast<int>(added.size()));
      const bool still = grid.still_connected(added);
      ASSERT_EQ(still, grid.connected()) << "arena " << arena << " obstacle " << k;
      if (still) {
        ++kept;
      } else {
        ++refused;
        grid.unblock(added);
        EXPECT_EQ(grid.free_count(), free_before);
        ASSERT_TRUE(grid.connected());
      }
    }
  }
  // Both answers occur often enough for the agreement to mean something.
  EXPECT_GT(kept, 100);
  EXPECT_GT(refused, 100);
}

}  // namespace
}  // namespace levyswarm::world::internal
