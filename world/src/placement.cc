#include "placement.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace levyswarm::world::internal {

OccupancyGrid::OccupancyGrid(double width_m, double height_m, double cell_m, double inflation_m)
    : nx_(static_cast<int>(std::ceil(width_m / cell_m))),
      ny_(static_cast<int>(std::ceil(height_m / cell_m))),
      cell_(cell_m),
      inflation_(inflation_m + cell_m * std::numbers::sqrt2 / 2.0),
      blocked_(static_cast<size_t>(nx_) * static_cast<size_t>(ny_), 0) {
  assert(nx_ > 0 && ny_ > 0);
  // The walls: the interior's boundary, inflated. The last column or row may stick out past
  // the interior; its centre test handles that too.
  for (int j = 0; j < ny_; ++j) {
    const double y = (j + 0.5) * cell_;
    for (int i = 0; i < nx_; ++i) {
      const double x = (i + 0.5) * cell_;
      const double wall = std::min({x, y, width_m - x, height_m - y});
      if (wall <= inflation_) blocked_[static_cast<size_t>(j) * nx_ + i] = 1;
    }
  }
}

void OccupancyGrid::block(const StaticShape& shape) { block_new(shape); }

std::vector<int> OccupancyGrid::block_new(const StaticShape& shape) {
  std::vector<int> added;
  const Aabb2 box = shape_aabb(shape);
  const int i0 = std::max(0, static_cast<int>(std::floor((box.min_x - inflation_) / cell_)));
  const int j0 = std::max(0, static_cast<int>(std::floor((box.min_y - inflation_) / cell_)));
  const int i1 = std::min(nx_ - 1, static_cast<int>(std::floor((box.max_x + inflation_) / cell_)));
  const int j1 = std::min(ny_ - 1, static_cast<int>(std::floor((box.max_y + inflation_) / cell_)));
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      uint8_t& cell = blocked_[static_cast<size_t>(j) * nx_ + i];
      if (cell) continue;
      if (signed_distance(shape, (i + 0.5) * cell_, (j + 0.5) * cell_) <= inflation_) {
        cell = 1;
        added.push_back(j * nx_ + i);
      }
    }
  }
  return added;
}

void OccupancyGrid::unblock(const std::vector<int>& cells) {
  for (int c : cells) blocked_[c] = 0;
}

bool OccupancyGrid::still_connected(const std::vector<int>& added) const {
  if (added.empty()) return true;  // nothing changed
  if (stamp_.size() != blocked_.size() || search_ > UINT32_MAX - 2) {
    stamp_.assign(blocked_.size(), 0);
    search_ = 0;
  }
  const uint32_t edge_stamp = ++search_;  // a free cell next to the added ones
  const uint32_t seen = ++search_;        // reached by the search
  auto neighbours = [&](int c, auto&& fn) {
    const int i = c % nx_, j = c / nx_;
    if (i > 0) fn(c - 1);
    if (i + 1 < nx_) fn(c + 1);
    if (j > 0) fn(c - nx_);
    if (j + 1 < ny_) fn(c + nx_);
  };
  size_t edges = 0;
  int start = -1;
  for (int c : added)
    neighbours(c, [&](int n) {
      if (!blocked_[n] && stamp_[n] != edge_stamp) {
        stamp_[n] = edge_stamp;
        ++edges;
        start = n;
      }
    });
  if (edges == 0) return false;  // the shape took the last free cells
  // From one edge cell until every edge cell is met (or its component is exhausted).
  size_t met = 1;
  std::vector<int> stack{start};
  stamp_[start] = seen;
  while (!stack.empty() && met < edges) {
    const int c = stack.back();
    stack.pop_back();
    neighbours(c, [&](int n) {
      if (blocked_[n] || stamp_[n] == seen) return;
      if (stamp_[n] == edge_stamp) ++met;
      stamp_[n] = seen;
      stack.push_back(n);
    });
  }
  return met == edges;
}

int OccupancyGrid::free_count() const {
  return static_cast<int>(std::count(blocked_.begin(), blocked_.end(), uint8_t{0}));
}

bool OccupancyGrid::connected() const {
  const auto first = std::find(blocked_.begin(), blocked_.end(), uint8_t{0});
  if (first == blocked_.end()) return false;
  std::vector<uint8_t> seen(blocked_.size(), 0);
  std::vector<int> stack{static_cast<int>(first - blocked_.begin())};
  seen[stack.back()] = 1;
  int reached = 0;
  while (!stack.empty()) {
    const int c = stack.back();
    stack.pop_back();
    ++reached;
    const int i = c % nx_;
    const int j = c / nx_;
    auto visit = [&](int n) {
      if (!blocked_[n] && !seen[n]) {
        seen[n] = 1;
        stack.push_back(n);
      }
    };
    if (i > 0) visit(c - 1);
    if (i + 1 < nx_) visit(c + 1);
    if (j > 0) visit(c - nx_);
    if (j + 1 < ny_) visit(c + nx_);
  }
  return reached == free_count();
}

bool OccupancyGrid::free_at(double x_m, double y_m) const {
  const int i = static_cast<int>(std::floor(x_m / cell_));
  const int j = static_cast<int>(std::floor(y_m / cell_));
  if (i < 0 || j < 0 || i >= nx_ || j >= ny_) return false;
  return blocked_[static_cast<size_t>(j) * nx_ + i] == 0;
}

}  // namespace levyswarm::world::internal
