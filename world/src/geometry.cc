#include "geometry.h"

#include <algorithm>
#include <cmath>
#include <cstring>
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

bool segment_blocked(const StaticShape& s, double ax, double ay, double bx, double by) {
  const double dx = bx - ax;
  const double dy = by - ay;
  const double length = std::sqrt(dx * dx + dy * dy);
  if (length == 0.0) return signed_distance(s, ax, ay) <= 0.0;
  return ray_cast(s, ax, ay, dx / length, dy / length) <= length;
}

bool segment_interval(const StaticShape& s, double ax, double ay, double dx, double dy,
                      double& t0, double& t1) {
  double lo = 0.0;
  double hi = 1.0;
  if (s.kind == ShapeKind::kCylinder) {
    // |m + t d|^2 <= r^2 with m = a - c: a quadratic in t.
    const double mx = ax - s.cx;
    const double my = ay - s.cy;
    const double a = dx * dx + dy * dy;
    const double b = mx * dx + my * dy;
    const double c = mx * mx + my * my - s.radius * s.radius;
    if (a == 0.0) {
      if (c > 0.0) return false;
    } else {
      const double disc = b * b - a * c;
      if (disc < 0.0) return false;
      const double root = std::sqrt(disc);
      lo = std::max(lo, (-b - root) / a);
      hi = std::min(hi, (-b + root) / a);
    }
  } else {
    double lx, ly;
    to_local(s, ax, ay, lx, ly);
    const double o[2] = {lx, ly};
    const double d[2] = {s.cos_yaw * dx + s.sin_yaw * dy, -s.sin_yaw * dx + s.cos_yaw * dy};
    const double h[2] = {s.hx, s.hy};
    for (int k = 0; k < 2; ++k) {
      if (d[k] == 0.0) {
        if (std::abs(o[k]) > h[k]) return false;
        continue;
      }
      double e0 = (-h[k] - o[k]) / d[k];
      double e1 = (h[k] - o[k]) / d[k];
      if (e0 > e1) std::swap(e0, e1);
      lo = std::max(lo, e0);
      hi = std::min(hi, e1);
    }
  }
  if (lo > hi) return false;
  t0 = lo;
  t1 = hi;
  return true;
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

namespace {

void body_bearings_scalar(double c, double s, const double* dx, const double* dy, double* out,
                          int n) {
  for (int k = 0; k < n; ++k) out[k] = fast_atan2(c * dy[k] - s * dx[k], c * dx[k] + s * dy[k]);
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define LEVYSWARM_HAS_AVX2_KERNEL 1

// GCC vector extensions: 4 doubles in one AVX2 register.
using Vec4 = double __attribute__((vector_size(32)));
using Mask4 = long long __attribute__((vector_size(32)));

// fast_atan2's operations written lane-wise, in the same order: each lane rounds exactly as the
// scalar code does (target "avx2" does not enable FMA, so nothing is contracted), so results
// are bit-identical to body_bearings_scalar.
__attribute__((target("avx2"))) void body_bearings_avx2(double c, double s, const double* dx,
                                                         const double* dy, double* out, int n) {
  constexpr double kPi = std::numbers::pi;
  constexpr double kTan3PiBy8 = 2.41421356237309504880;
  constexpr double kMoreBits = 6.123233995736765886130e-17;
  const Mask4 abs_bits = {0x7FFFFFFFFFFFFFFFLL, 0x7FFFFFFFFFFFFFFFLL, 0x7FFFFFFFFFFFFFFFLL,
                          0x7FFFFFFFFFFFFFFFLL};
  const Vec4 zero = {0.0, 0.0, 0.0, 0.0};
  for (int k = 0; k < n; k += 4) {
    Vec4 vx, vy;
    const int lanes = n - k < 4 ? n - k : 4;
    if (lanes == 4) {
      std::memcpy(&vx, dx + k, sizeof vx);  // one unaligned vector load each
      std::memcpy(&vy, dy + k, sizeof vy);
    } else {
      // The tail is padded with (1, 0), whose bearing is computed but not stored.
      double px[4] = {1.0, 1.0, 1.0, 1.0};
      double py[4] = {0.0, 0.0, 0.0, 0.0};
      for (int m = 0; m < lanes; ++m) {
        px[m] = dx[k + m];
        py[m] = dy[k + m];
      }
      std::memcpy(&vx, px, sizeof vx);
      std::memcpy(&vy, py, sizeof vy);
    }
    const Vec4 x = c * vx + s * vy;
    const Vec4 y = c * vy - s * vx;
    const Vec4 ax = (Vec4)((Mask4)x & abs_bits);
    const Vec4 ay = (Vec4)((Mask4)y & abs_bits);
    const Mask4 big = ay > kTan3PiBy8 * ax;
    const Mask4 mid = ay > 0.66 * ax;
    const Vec4 num = big ? -ax : (mid ? ay - ax : ay);
    const Vec4 den = big ? ay : (mid ? ay + ax : ax);
    const Vec4 base = big ? zero + kPi / 2 : (mid ? zero + kPi / 4 : zero);
    const Vec4 extra = big ? zero + kMoreBits : (mid ? zero + 0.5 * kMoreBits : zero);
    // den = 0 only for x = y = 0; divide by 1 there and return 0 below, as fast_atan2 does.
    const Mask4 origin = den == 0.0;
    const Vec4 t = num / (origin ? zero + 1.0 : den);
    const Vec4 z = t * t;
    const Vec4 p =
        (((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z -
          7.500855792314704667340e1) * z - 1.228866684490136173410e2) * z -
        6.485021904942025371773e1;
    const Vec4 q =
        ((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z +
          4.328810604912902668951e2) * z + 4.853903996359136964868e2) * z +
        1.945506571482613964425e2;
    Vec4 a = base + (t * (z * p / q) + t + extra);
    a = x < 0.0 ? kPi - a : a;
    a = y < 0.0 ? -a : a;
    a = origin ? zero : a;
    if (lanes == 4) {
      std::memcpy(out + k, &a, sizeof a);
    } else {
      double pa[4];
      std::memcpy(pa, &a, sizeof a);
      for (int m = 0; m < lanes; ++m) out[k + m] = pa[m];
    }
  }
}
#endif

}  // namespace

void body_bearings(double c, double s, const double* dx, const double* dy, double* out, int n) {
#ifdef LEVYSWARM_HAS_AVX2_KERNEL
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) {
    body_bearings_avx2(c, s, dx, dy, out, n);
    return;
  }
#endif
  body_bearings_scalar(c, s, dx, dy, out, n);
}

}  // namespace levyswarm::world::internal
