#include "geometry.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace levyswarm::world::internal {

StaticShape make_static_shape(const Obstacle& obstacle) {
  StaticShape s;
  s.kind = obstacle.kind;
  s.cx = obstacle.x_m;
  s.cy = obstacle.y_m;
  s.cos_yaw = std::cos(obstacle.yaw_rad);
  s.sin_yaw = std::sin(obstacle.yaw_rad);
  s.hx = obstacle.half_x_m;
  s.hy = obstacle.half_y_m;
  s.radius = obstacle.radius_m;
  return s;
}

Aabb2 shape_aabb(const StaticShape& s) {
  if (s.kind == ShapeKind::kCylinder) {
    return {s.cx - s.radius, s.cy - s.radius, s.cx + s.radius, s.cy + s.radius};
  }
  const double ex = std::abs(s.cos_yaw) * s.hx + std::abs(s.sin_yaw) * s.hy;
  const double ey = std::abs(s.sin_yaw) * s.hx + std::abs(s.cos_yaw) * s.hy;
  return {s.cx - ex, s.cy - ey, s.cx + ex, s.cy + ey};
}

namespace {

// Point in the box's frame.
void to_local(const StaticShape& s, double x, double y, double& lx, double& ly) {
  const double dx = x - s.cx;
  const double dy = y - s.cy;
  lx = s.cos_yaw * dx + s.sin_yaw * dy;
  ly = -s.sin_yaw * dx + s.cos_yaw * dy;
}

}  // namespace

double signed_distance(const StaticShape& s, double x, double y) {
  if (s.kind == ShapeKind::kCylinder) return std::hypot(x - s.cx, y - s.cy) - s.radius;
  double lx, ly;
  to_local(s, x, y, lx, ly);
  const double qx = std::abs(lx) - s.hx;
  const double qy = std::abs(ly) - s.hy;
  const double outside = std::hypot(std::max(qx, 0.0), std::max(qy, 0.0));
  return outside + std::min(std::max(qx, qy), 0.0);
}

bool circle_contact(const StaticShape& s, double x, double y, double radius, Contact& out) {
  if (s.kind == ShapeKind::kCylinder) {
    const double dx = x - s.cx;
    const double dy = y - s.cy;
    const double d2 = dx * dx + dy * dy;
    const double reach = radius + s.radius;
    if (d2 >= reach * reach) return false;
    const double d = std::sqrt(d2);
    out.depth = reach - d;
    if (d > 0.0) {
      out.nx = dx / d;
      out.ny = dy / d;
    } else {
      out.nx = 1.0;  // centres coincide: any direction is exact; pick a fixed one
      out.ny = 0.0;
    }
    return true;
  }
  double lx, ly;
  to_local(s, x, y, lx, ly);
  const double qx = std::abs(lx) - s.hx;
  const double qy = std::abs(ly) - s.hy;
  double nlx, nly, dist;
  if (qx > 0.0 || qy > 0.0) {
    // Outside: the nearest point is the clamped point.
    const double px = std::clamp(lx, -s.hx, s.hx);
    const double py = std::clamp(ly, -s.hy, s.hy);
    const double ex = lx - px;
    const double ey = ly - py;
    const double d2 = ex * ex + ey * ey;
    if (d2 >= radius * radius) return false;
    dist = std::sqrt(d2);
    nlx = ex / dist;
    nly = ey / dist;
  } else if (qx > qy) {
    // Inside: leave through the nearest face.
    dist = qx;
    nlx = lx >= 0.0 ? 1.0 : -1.0;
    nly = 0.0;
  } else {
    dist = qy;
    nlx = 0.0;
    nly = ly >= 0.0 ? 1.0 : -1.0;
  }
  out.depth = radius - dist;
  out.nx = s.cos_yaw * nlx - s.sin_yaw * nly;
  out.ny = s.sin_yaw * nlx + s.cos_yaw * nly;
  return true;
}

double ray_circle(double cx, double cy, double radius, double ox, double oy, double dx,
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

double ray_cast(const StaticShape& s, double ox, double oy, double dx, double dy) {
  if (s.kind == ShapeKind::kCylinder) return ray_circle(s.cx, s.cy, s.radius, ox, oy, dx, dy);
  double lx, ly;
  to_local(s, ox, oy, lx, ly);
  const double ldx = s.cos_yaw * dx + s.sin_yaw * dy;
  const double ldy = -s.sin_yaw * dx + s.cos_yaw * dy;
  // Slab test in the box frame.
  double t_near = -kInf;
  double t_far = kInf;
  const double o[2] = {lx, ly};
  const double d[2] = {ldx, ldy};
  const double h[2] = {s.hx, s.hy};
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (std::abs(o[k]) > h[k]) return kInf;
      continue;
    }
    const double inv = 1.0 / d[k];
    double t0 = (-h[k] - o[k]) * inv;
    double t1 = (h[k] - o[k]) * inv;
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return kInf;
  }
  if (t_far < 0.0) return kInf;
  return std::max(t_near, 0.0);
}

double fast_atan2(double y, double x) {
  // Cephes atan.c (S. Moshier), accurate to about 1 ulp, with the range reduction written
  // without branches: bearings of neighbours are random, so branches would mispredict.
  constexpr double kPi = std::numbers::pi;
  constexpr double kTan3PiBy8 = 2.41421356237309504880;
  constexpr double kMoreBits = 6.123233995736765886130e-17;
  const double ax = std::abs(x);
  const double ay = std::abs(y);
  const bool big = ay > kTan3PiBy8 * ax;
  const bool mid = ay > 0.66 * ax;
  const double num = big ? -ax : (mid ? ay - ax : ay);
  const double den = big ? ay : (mid ? ay + ax : ax);
  const double base = big ? kPi / 2 : (mid ? kPi / 4 : 0.0);
  const double extra = big ? kMoreBits : (mid ? 0.5 * kMoreBits : 0.0);
  if (den == 0.0) return 0.0;  // x = y = 0
  const double t = num / den;
  const double z = t * t;
  const double p =
      (((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z -
        7.500855792314704667340e1) * z - 1.228866684490136173410e2) * z -
      6.485021904942025371773e1;
  const double q =
      ((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z +
        4.328810604912902668951e2) * z + 4.853903996359136964868e2) * z +
      1.945506571482613964425e2;
  double a = base + (t * (z * p / q) + t + extra);  // atan(ay / ax) in [0, pi/2]
  a = x < 0.0 ? kPi - a : a;
  return y < 0.0 ? -a : a;
}

double wrap_angle(double a) {
  constexpr double kPi = std::numbers::pi;
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  if (a > -kPi && a <= kPi) return a;
  if (a > kPi && a <= 3 * kPi) return a - kTwoPi;
  if (a > -3 * kPi && a <= -kPi) return a + kTwoPi;
  a = std::fmod(a + kPi, kTwoPi);
  if (a <= 0.0) a += kTwoPi;
  return a - kPi;
}

}  // namespace levyswarm::world::internal
