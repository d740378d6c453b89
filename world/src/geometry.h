#pragma once
// Exact 2D geometry of the planar world: static shapes with their rotation cached, signed
// distances, circle contacts and ray casts. Internal to the world library.

#include <cmath>
#include <limits>

#include "levyswarm/agents/angles.h"
#include "levyswarm/world/scenario.h"

namespace levyswarm::world::internal {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// An obstacle or wall with its rotation cached (boxes) for fast queries.
struct StaticShape {
  ShapeKind kind = ShapeKind::kBox;
  double cx = 0.0, cy = 0.0;   // centre, m
  double cos_yaw = 1.0, sin_yaw = 0.0;
  double hx = 0.0, hy = 0.0;   // box half-extents, m
  double radius = 0.0;         // cylinder radius, m
};

StaticShape make_static_shape(const Obstacle& obstacle);

/// Axis-aligned bounds of a shape, in metres.
struct Aabb2 {
  double min_x, min_y, max_x, max_y;
};
Aabb2 shape_aabb(const StaticShape& shape);

/// Signed distance from (x, y) to the shape's surface, in metres (negative inside).
double signed_distance(const StaticShape& shape, double x, double y);

/// Penetration of a circle into a shape: depth > 0 and the unit normal pointing out of the
/// shape towards the circle's centre. Returns false if they do not overlap.
struct Contact {
  double depth = 0.0;
  double nx = 0.0, ny = 0.0;
};
bool circle_contact(const StaticShape& shape, double x, double y, double radius, Contact& out);

/// Distance along a ray (origin (ox, oy), unit direction (dx, dy)) to the first hit, or kInf.
/// An origin inside the shape hits at 0.
double ray_cast(const StaticShape& shape, double ox, double oy, double dx, double dy);
/// Inline: the IR sensors call it per ray and nearby robot.
inline double ray_circle(double cx, double cy, double radius, double ox, double oy, double dx,
                         double dy) {
  const double mx = ox - cx;
  const double my = oy - cy;
  const double c = mx * mx + my * my - radius * radius;
  if (c <= 0.0) return 0.0;
  const double b = mx * dx + my * dy;
  if (b >= 0.0) return kInf;
  const double disc = b * b - c;
  if (disc < 0.0) return kInf;
  return -b - std::sqrt(disc);
}

/// True if the segment from (ax, ay) to (bx, by) meets the shape (touching counts): the first
/// hit of the ray from a towards b lies no farther than b (ray_cast's exact geometry). A
/// segment of length 0 is blocked only by a shape containing it. The line-of-sight sensors
/// call it per pair.
bool segment_blocked(const StaticShape& shape, double ax, double ay, double bx, double by);

/// The part of the segment a + t (dx, dy), t in [0, 1], inside the shape (closed): writes
/// [t0, t1] and returns true, or returns false if they do not meet. The 3D line of sight uses
/// it for a rock's footprint.
bool segment_interval(const StaticShape& shape, double ax, double ay, double dx, double dy,
                      double& t0, double& t1);

/// A found target's pheromone radius at time_s, in metres: radius_m halved every half_life_s
/// since found_at_s (never grows before found_at_s); half_life_s <= 0 returns radius_m as is.
inline double pheromone_radius(double radius_m, double found_at_s, double time_s,
                               double half_life_s) {
  if (!(half_life_s > 0.0)) return radius_m;
  const double elapsed = time_s > found_at_s ? time_s - found_at_s : 0.0;
  return radius_m * std::exp2(-elapsed / half_life_s);
}

/// atan2(y, x) in (-pi, pi], within a few ulp of std::atan2 but about twice as fast (Cephes'
/// rational atan after range reduction); the neighbour and beacon sensors call it per pair.
double fast_atan2(double y, double x);

/// out[k] = fast_atan2(c * dy[k] - s * dx[k], c * dx[k] + s * dy[k]) for k < n: the bearings
/// of offsets (dx, dy) in a frame turned by the angle whose cosine and sine are (c, s).
/// Bit-identical to the scalar expression (the same IEEE operations, no fused multiply-add),
/// four lanes at a time where the CPU has AVX2 (checked at run time), else one at a time.
void body_bearings(double c, double s, const double* dx, const double* dy, double* out, int n);

using levyswarm::wrap_angle;  // levyswarm/agents/angles.h

}  // namespace levyswarm::world::internal
