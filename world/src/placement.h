#pragma once
// Occupancy grid of the arena inflated by a distance, used to keep the free space connected
// while obstacles are drawn and to pick reachable spawn points. Internal.

#include <cstdint>
#include <vector>

#include "geometry.h"

namespace levyswarm::world::internal {

/// Cells of an arena [0, width] x [0, height]. A cell is blocked when its centre lies within
/// inflation + half a cell diagonal of a shape or a wall: then every point of a free cell is
/// farther than `inflation` from everything, and a 4-connected path of free cells is a real
/// path for a disc of radius `inflation`. The grid is thus conservative: "connected" is never
/// claimed for a space that is not.
class OccupancyGrid {
 public:
  OccupancyGrid(double width_m, double height_m, double cell_m, double inflation_m);

  void block(const StaticShape& shape);
  /// Blocks the shape's cells and returns the indices of those that were free, for
  /// still_connected() and unblock().
  std::vector<int> block_new(const StaticShape& shape);
  /// Frees the cells block_new() returned (undoes it).
  void unblock(const std::vector<int>& cells);
  /// True if the free cells form one 4-connected component (and there is at least one).
  bool connected() const;
  /// connected(), given that the grid was connected before `added` were blocked: then it still
  /// is iff the free cells next to `added` lie in one component (a path of the old free space
  /// between two free cells leaves `added` next to one of them). A search from one of them
  /// stops once it has met them all, so it stays near the shape unless the shape cuts a passage.
  bool still_connected(const std::vector<int>& added) const;
  /// True if the cell holding (x, y) is free.
  bool free_at(double x_m, double y_m) const;

  int free_count() const;

 private:
  int nx_, ny_;
  double cell_, inflation_;
  std::vector<uint8_t> blocked_;
  // still_connected()'s scratch: a cell is seen when its stamp equals the search's.
  mutable std::vector<uint32_t> stamp_;
  mutable uint32_t search_ = 0;
};

}  // namespace levyswarm::world::internal
