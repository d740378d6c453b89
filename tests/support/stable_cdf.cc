#include "stable_cdf.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace levyswarm::testing {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// n-point Gauss-Legendre rule on [-1, 1], nodes by Newton's method on P_n.
template <int N>
struct GaussLegendre {
  std::array<double, N> x{};
  std::array<double, N> w{};
  GaussLegendre() {
    for (int i = 0; i < N; ++i) {
      double z = std::cos(kPi * (i + 0.75) / (N + 0.5));
      double dp = 1.0;
      for (int iter = 0; iter < 100; ++iter) {
        double p0 = 1.0;
        double p1 = 0.0;
        for (int j = 1; j <= N; ++j) {
          const double p2 = p1;
          p1 = p0;
          p0 = ((2.0 * j - 1.0) * z * p1 - (j - 1.0) * p2) / j;
        }
        dp = N * (z * p0 - p1) / (z * z - 1.0);
        const double dz = p0 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      x[static_cast<std::size_t>(i)] = z;
      w[static_cast<std::size_t>(i)] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
  }
};

template <int N, class F>
double integrate_panel(const GaussLegendre<N>& gl, F&& f, double a, double b) {
  const double mid = 0.5 * (a + b);
  const double half = 0.5 * (b - a);
  double sum = 0.0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) {
    sum += gl.w[i] * f(mid + half * gl.x[i]);
  }
  return half * sum;
}

bool valid_law(double alpha, double gamma) {
  return alpha > 0.0 && alpha <= 2.0 && gamma > 0.0 && std::isfinite(gamma);
}

// ---- Real-axis quadrature of eq. 1 -------------------------------------------------------

// Integrates f over (0, Q] with panels [a, a + min(a, w_cap)]: they double in width from a
// tiny start (grading towards the cusp at q = 0) until the cap, a quarter period of sin(q x).
template <class F>
double integrate_real_axis(F&& f, double t, double alpha, double gamma) {
  static const GaussLegendre<10> gl;
  // exp(-41) = 1.6e-18 < 1e-17.
  const double q_max = std::pow(41.0 / gamma, 1.0 / alpha);
  double w_cap = q_max / 64.0;
  if (t > 0.0) w_cap = std::min(w_cap, kPi / (2.0 * t));
  // The integrands are bounded by max(1, t) near q = 0, so (0, a0] contributes < 1e-17.
  double a = 1e-17 / std::max(1.0, t);
  double sum = 0.0;
  while (a < q_max) {
    const double b = std::min(q_max, a + std::min(a, w_cap));
    sum += integrate_panel(gl, f, a, b);
    a = b;
  }
  return sum;
}

// ---- Quadrature along the ray q = s e^(i theta) ------------------------------------------
//
// For t = |x| > 0 the integrand exp(-gamma q^alpha) (e^(i q t) - 1) / q is analytic in the
// first quadrant and decays on arcs with arg q <= theta < pi / (2 alpha); its imaginary part on
// the real axis is that of eq. 1. Moving the path to the ray gives
//   int_0^inf exp(-gamma q^alpha) sin(q t) / q dq
//     = theta + int_0^inf exp(-E(s)) sin(psi(s)) / s ds,
//   E(s) = (gamma s^alpha + t s) sin(theta),  psi(s) = (t s - gamma s^alpha) cos(theta),
// where the constant theta is the part of the -1 term, (1/alpha) atan(tan(alpha theta)).
// theta = pi / (2 (1 + alpha)) makes alpha theta = pi/2 - theta, so both terms of E decay at
// the same rate and |psi'| <= cot(theta) E': in the variable E the integrand is e^(-E) times
// an oscillation of bounded frequency, whatever t is. The density likewise is
//   p(t) = (1/pi) int_0^inf exp(-E(s)) cos(theta + psi(s)) ds.
struct Ray {
  double t;
  double alpha;
  double gamma;
  double theta;
  double sin_theta;
  double cos_theta;

  Ray(double t_in, double alpha_in, double gamma_in)
      : t(t_in),
        alpha(alpha_in),
        gamma(gamma_in),
        theta(kPi / (2.0 * (1.0 + alpha_in))),
        sin_theta(std::sin(theta)),
        cos_theta(std::cos(theta)) {}

  // s with gamma s^alpha + t s = c (c > 0): Newton in log s, from the right, where the
  // function is convex, so it converges monotonically.
  double solve(double c) const {
    double s = std::pow(c / gamma, 1.0 / alpha);
    if (t <= 0.0) return s;
    s = std::min(s, c / t);
    for (int iter = 0; iter < 200; ++iter) {
      const double g_term = gamma * std::pow(s, alpha);
      const double f = g_term + t * s - c;
      const double df = alpha * g_term + t * s;
      const double du = f / df;
      s *= std::exp(-du);
      if (std::abs(du) < 1e-9) break;
    }
    return s;
  }
};

// Integrates f over [delta, s_end] on panels a fixed step of E wide, each split further so
// that no panel spans more than a factor 4 in s (the s^(alpha-1) behaviour near s = 0).
template <class F>
double integrate_ray(const Ray& ray, double delta, F&& f) {
  static const GaussLegendre<12> gl;
  // Beyond E = 38 the integrand is below e^(-38) = 3e-17.
  constexpr double kEnd = 38.0;
  const double step = 5.0 * ray.sin_theta;
  const int panels = static_cast<int>(std::ceil(kEnd / step));
  double sum = 0.0;
  double a = delta;
  for (int k = 1; k <= panels; ++k) {
    const double b = ray.solve(k * step / ray.sin_theta);
    if (b <= a) continue;
    const int pieces = std::max(1, static_cast<int>(std::ceil(std::log(b / a) / std::log(4.0))));
    const double ratio = std::pow(b / a, 1.0 / pieces);
    double lo = a;
    for (int j = 0; j < pieces; ++j) {
      const double hi = (j + 1 == pieces) ? b : lo * ratio;
      sum += integrate_panel(gl, f, lo, hi);
      lo = hi;
    }
    a = b;
  }
  return sum;
}

// Lower end of the ray quadrature: below it, gamma s^alpha and t s are < 3e-8, so the
// integrands equal their first-order expansions to ~1e-15.
double ray_delta(const Ray& ray) {
  double delta = std::pow(3e-8 / ray.gamma, 1.0 / ray.alpha);
  if (ray.t > 0.0) delta = std::min(delta, 3e-8 / ray.t);
  return delta;
}

}  // namespace

double stable_cdf(double x, double alpha, double gamma) {
  if (std::isnan(x) || !valid_law(alpha, gamma)) return kNaN;
  if (x == 0.0) return 0.5;
  if (std::isinf(x)) return x > 0.0 ? 1.0 : 0.0;
  const Ray ray(std::abs(x), alpha, gamma);
  const double delta = ray_delta(ray);
  auto integrand = [&ray](double s) {
    const double g_term = ray.gamma * std::pow(s, ray.alpha);
    const double e = (g_term + ray.t * s) * ray.sin_theta;
    const double psi = (ray.t * s - g_term) * ray.cos_theta;
    return std::exp(-e) * std::sin(psi) / s;
  };
  // int_0^delta of the integrand is cos(theta) (t delta - gamma delta^alpha / alpha).
  const double head = ray.cos_theta * (ray.t * delta - ray.gamma * std::pow(delta, alpha) / alpha);
  const double integral = ray.theta + head + integrate_ray(ray, delta, integrand);
  const double upper = std::clamp(0.5 + integral / kPi, 0.0, 1.0);
  return x > 0.0 ? upper : 1.0 - upper;
}

double stable_pdf(double x, double alpha, double gamma) {
  if (std::isnan(x) || !valid_law(alpha, gamma)) return kNaN;
  if (std::isinf(x)) return 0.0;
  const Ray ray(std::abs(x), alpha, gamma);
  const double delta = ray_delta(ray);
  auto integrand = [&ray](double s) {
    const double g_term = ray.gamma * std::pow(s, ray.alpha);
    const double e = (g_term + ray.t * s) * ray.sin_theta;
    const double psi = (ray.t * s - g_term) * ray.cos_theta;
    return std::exp(-e) * std::cos(ray.theta + psi);
  };
  const double head = ray.cos_theta * delta;
  return std::max(0.0, (head + integrate_ray(ray, delta, integrand)) / kPi);
}

double stable_cdf_real_axis(double x, double alpha, double gamma) {
  if (std::isnan(x) || !valid_law(alpha, gamma)) return kNaN;
  if (x == 0.0) return 0.5;
  if (std::isinf(x)) return x > 0.0 ? 1.0 : 0.0;
  auto integrand = [x, alpha, gamma](double q) {
    return std::exp(-gamma * std::pow(q, alpha)) * std::sin(q * x) / q;
  };
  return 0.5 + integrate_real_axis(integrand, std::abs(x), alpha, gamma) / kPi;
}

double stable_pdf_real_axis(double x, double alpha, double gamma) {
  if (std::isnan(x) || !valid_law(alpha, gamma)) return kNaN;
  if (std::isinf(x)) return 0.0;
  auto integrand = [x, alpha, gamma](double q) {
    return std::exp(-gamma * std::pow(q, alpha)) * std::cos(q * x);
  };
  return integrate_real_axis(integrand, std::abs(x), alpha, gamma) / kPi;
}

double stable_quantile(double p, double alpha, double gamma) {
  if (!(p > 0.0 && p < 1.0) || !valid_law(alpha, gamma)) return kNaN;
  if (p == 0.5) return 0.0;
  if (p < 0.5) return -stable_quantile(1.0 - p, alpha, gamma);
  // Bracket [0, hi] with F(hi) >= p, then Newton steps kept inside the bracket.
  double lo = 0.0;
  double hi = 1.0;
  while (stable_cdf(hi, alpha, gamma) < p) {
    lo = hi;
    hi *= 2.0;
  }
  double x = 0.5 * (lo + hi);
  for (int iter = 0; iter < 200; ++iter) {
    const double f = stable_cdf(x, alpha, gamma) - p;
    (f > 0.0 ? hi : lo) = x;
    const double density = stable_pdf(x, alpha, gamma);
    double next = density > 0.0 ? x - f / density : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - x) <= 1e-13 * std::max(1.0, std::abs(x))) return next;
    x = next;
  }
  return x;
}

KsBounds ks_distance(const std::vector<double>& sorted, const std::function<double(double)>& cdf,
                     std::size_t stride) {
  const std::size_t n = sorted.size();
  if (n == 0) return {kNaN, kNaN};
  stride = std::max<std::size_t>(1, stride);
  const auto dn = static_cast<double>(n);
  // F_n jumps from k/n to (k+1)/n at the k-th order statistic (0-based).
  KsBounds d{0.0, 0.0};
  std::size_t prev = 0;
  double f_prev = 0.0;
  bool first = true;
  for (std::size_t k = 0;; k = std::min(n - 1, k + stride)) {
    const double f = cdf(sorted[k]);
    const auto dk = static_cast<double>(k);
    d.lower = std::max({d.lower, (dk + 1.0) / dn - f, f - dk / dn});
    if (!first && k > prev + 1) {
      // Between evaluated order statistics, F lies in [f_prev, f] and F_n in
      // [(prev+1)/n, k/n].
      d.upper = std::max({d.upper, dk / dn - f_prev, f - (static_cast<double>(prev) + 1.0) / dn});
    }
    first = false;
    prev = k;
    f_prev = f;
    if (k == n - 1) break;
  }
  d.upper = std::max(d.upper, d.lower);
  return d;
}

double ks_critical_1pct(std::size_t n) { return 1.628 / std::sqrt(static_cast<double>(n)); }

}  // namespace levyswarm::testing
