#pragma once
// Exact 2D geometry of the planar world: static shapes with their rotation cached, signed
// distances, circle contacts and ray casts. Internal to the world library.

#include <limits>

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
double ray_circle(double cx, double cy, double radius, double ox, double oy, double dx,
                  double dy);

/// atan2(y, x) in (-pi, pi], within a few ulp of std::atan2 but about twice as fast (Cephes'
/// rational atan after range reduction); the neighbour and beacon sensors call it per pair.
double fast_atan2(double y, double x);

/// Wraps an angle to (-pi, pi].
double wrap_angle(double a);

}  // namespace levyswarm::world::internal
