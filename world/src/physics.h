#pragma once
// The broadphase behind WorldState: Bullet's dynamic AABB trees (btDbvt, the structure inside
// btDbvtBroadphase) over the static shapes and over the robots' discs. Queries are exact-box
// filters on top of the trees; narrow phase is exact 2D geometry (geometry.h). Internal.

#include <BulletCollision/BroadphaseCollision/btDbvt.h>

#include <cstdint>
#include <utility>
#include <vector>

#include "backend.h"
#include "geometry.h"
#include "levyswarm/world/world.h"

namespace levyswarm::world::internal {

/// Visits the leaves of `tree` whose box meets [min, max]; `visit(int index)` is called with the
/// index stored in the leaf. `stack` is scratch space (one per thread).
template <class Visit>
void query_tree(const btDbvt& tree, const Aabb2& box, std::vector<const btDbvtNode*>& stack,
                Visit&& visit) {
  if (tree.m_root == nullptr) return;
  const float min_x = static_cast<float>(box.min_x);
  const float min_y = static_cast<float>(box.min_y);
  const float max_x = static_cast<float>(box.max_x);
  const float max_y = static_cast<float>(box.max_y);
  stack.clear();
  stack.push_back(tree.m_root);
  while (!stack.empty()) {
    const btDbvtNode* n = stack.back();
    stack.pop_back();
    const btVector3& lo = n->volume.Mins();
    const btVector3& hi = n->volume.Maxs();
    if (lo.x() > max_x || hi.x() < min_x || lo.y() > max_y || hi.y() < min_y) continue;
    if (n->isinternal()) {
      stack.push_back(n->childs[0]);
      stack.push_back(n->childs[1]);
    } else {
      visit(n->dataAsInt);
    }
  }
}

/// Scratch space of pair traversals.
using NodePairs = std::vector<std::pair<const btDbvtNode*, const btDbvtNode*>>;

/// Visits each pair of leaves whose boxes meet, once: from two trees (`a` first in each pair),
/// or from one tree with itself (a == b: pairs of distinct leaves, in no particular order).
/// `visit(int index_a, int index_b)` gets the indices stored in the leaves. One traversal of
/// both trees costs less than a query per leaf, and finds each pair once instead of twice.
template <class Visit>
void leaf_pairs(const btDbvt& a, const btDbvt& b, NodePairs& stack, Visit&& visit) {
  if (a.m_root == nullptr || b.m_root == nullptr) return;
  auto meet = [](const btDbvtNode* p, const btDbvtNode* q) {
    const btVector3& p_lo = p->volume.Mins();
    const btVector3& p_hi = p->volume.Maxs();
    const btVector3& q_lo = q->volume.Mins();
    const btVector3& q_hi = q->volume.Maxs();
    return p_lo.x() <= q_hi.x() && q_lo.x() <= p_hi.x() && p_lo.y() <= q_hi.y() &&
           q_lo.y() <= p_hi.y();
  };
  stack.clear();
  stack.emplace_back(a.m_root, b.m_root);
  while (!stack.empty()) {
    const auto [p, q] = stack.back();
    stack.pop_back();
    if (p == q) {  // a subtree with itself
      if (p->isinternal()) {
        stack.emplace_back(p->childs[0], p->childs[0]);
        stack.emplace_back(p->childs[1], p->childs[1]);
        stack.emplace_back(p->childs[0], p->childs[1]);
      }
      continue;
    }
    if (!meet(p, q)) continue;
    if (p->isinternal() && q->isinternal()) {
      stack.emplace_back(p->childs[0], q->childs[0]);
      stack.emplace_back(p->childs[0], q->childs[1]);
      stack.emplace_back(p->childs[1], q->childs[0]);
      stack.emplace_back(p->childs[1], q->childs[1]);
    } else if (p->isinternal()) {
      stack.emplace_back(p->childs[0], q);
      stack.emplace_back(p->childs[1], q);
    } else if (q->isinternal()) {
      stack.emplace_back(p, q->childs[0]);
      stack.emplace_back(p, q->childs[1]);
    } else {
      visit(p->dataAsInt, q->dataAsInt);
    }
  }
}

class Physics {
 public:
  Physics(const Scenario& scenario, const std::vector<BodyState>& bodies);
  /// A fresh broadphase over the same statics for `bodies` (copying a WorldState).
  Physics(const Physics& other, const std::vector<BodyState>& bodies);
  ~Physics();
  Physics(const Physics&) = delete;
  Physics& operator=(const Physics&) = delete;

  const std::vector<StaticShape>& statics() const { return statics_; }
  const btDbvt& static_tree() const { return static_tree_; }
  const btDbvt& robot_tree() const { return robot_tree_; }

  /// Makes robot i's leaf hold `box` (grown by a margin when it has to move).
  void hold(int i, const Aabb2& box);
  /// Makes every leaf hold its body's disc again if a pose changed outside step().
  void sync(const std::vector<BodyState>& bodies);
  /// Records that leaves hold these bodies (after step()).
  void mark_synced(const std::vector<BodyState>& bodies);
  /// Keeps the robot tree balanced; call once per step.
  void tidy();

  double radius() const { return radius_; }

  // Scratch space of step(), kept to avoid allocations.
  NodePairs pair_stack;
  std::vector<double> old_x, old_y, new_x, new_y;
  std::vector<Aabb2> swept;
  std::vector<std::pair<int, int>> robot_pairs, static_pairs;
  std::vector<uint8_t> reverted;

 private:
  void build(const std::vector<BodyState>& bodies);

  double radius_;
  double leaf_margin_;
  std::vector<StaticShape> statics_;
  btDbvt static_tree_;
  btDbvt robot_tree_;
  std::vector<btDbvtNode*> leaves_;
  std::vector<double> synced_x_, synced_y_;
};

/// The planar world behind WorldState: kinematic discs on the broadphase; step() and
/// max_penetration_m() in physics.cc, the sensors in sensors.cc.
class PlanarWorld final : public Backend {
 public:
  PlanarWorld(const Scenario& scenario, const std::vector<BodyState>& bodies)
      : physics_(scenario, bodies) {}
  /// A fresh broadphase over other's statics for `bodies` (copying a WorldState).
  PlanarWorld(const PlanarWorld& other, const std::vector<BodyState>& bodies)
      : physics_(other.physics_, bodies) {}

  std::unique_ptr<Backend> copy_for(const std::vector<BodyState>& bodies) const override;
  void step(const Scenario& scenario, WorldState& state,
            std::span<const BodyCommand> commands) override;
  void sense_all(const Scenario& scenario, const WorldState& state, const BeaconSet& beacons,
                 std::vector<SensorFrame>& out, int thread_count) const override;
  void sense(const Scenario& scenario, const WorldState& state, const BeaconSet& beacons,
             int robot_index, SensorFrame& out) const override;
  /// The bodies are the whole planar state: h as it is.
  uint64_t extend_hash(uint64_t h) const override { return h; }
  double max_penetration_m(const Scenario& scenario, const WorldState& state) const override;

 private:
  Physics physics_;
};

/// Box of a disc, grown by `pad`.
inline Aabb2 disc_box(double x, double y, double r, double pad) {
  return {x - r - pad, y - r - pad, x + r + pad, y + r + pad};
}

inline bool boxes_meet(const Aabb2& a, const Aabb2& b) {
  return a.min_x <= b.max_x && b.min_x <= a.max_x && a.min_y <= b.max_y && b.min_y <= a.max_y;
}

}  // namespace levyswarm::world::internal
