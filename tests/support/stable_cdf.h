#pragma once
// Independent test oracle for the symmetric alpha-stable law of paper eq. 1 (PAPER-NOTES,
// "Eq. 1"): the law with characteristic function exp(-gamma |q|^alpha), computed only from that
// characteristic function by numerical quadrature, never from a sampler's formula.

#include <cstddef>
#include <functional>
#include <vector>

namespace levyswarm::testing {

/// CDF F(x) = 1/2 + (1/pi) int_0^inf exp(-gamma q^alpha) sin(q x) / q dq, 0 < alpha <= 2,
/// gamma > 0. Evaluated on the ray q = s e^(i theta), theta = pi / (2 (1 + alpha)), where the
/// integrand decays like exp(-(gamma s^alpha + |x| s) sin theta) and oscillates at most a few
/// dozen times for any x; Gauss-Legendre panels, graded towards s = 0. Absolute error ~1e-12,
/// cost ~10 us. NaN for arguments out of range.
double stable_cdf(double x, double alpha, double gamma = 1.0);

/// Density p(x) = (1/pi) int_0^inf exp(-gamma q^alpha) cos(q x) dq, by the same method.
double stable_pdf(double x, double alpha, double gamma = 1.0);

/// The same CDF by the literal real-axis integral of eq. 1: composite Gauss-Legendre over panels
/// no wider than a quarter of the period 2 pi / |x|, dyadically graded towards q = 0 (the cusp of
/// exp(-q^alpha) for alpha < 1), up to where exp(-gamma q^alpha) < 1e-17. Cost grows like
/// |x| (41 / gamma)^(1 / alpha); it cross-checks stable_cdf at moderate |x|.
double stable_cdf_real_axis(double x, double alpha, double gamma = 1.0);

/// Density by the literal real-axis integral, as stable_cdf_real_axis.
double stable_pdf_real_axis(double x, double alpha, double gamma = 1.0);

/// x with stable_cdf(x, alpha, gamma) = p, 0 < p < 1 (safeguarded Newton).
double stable_quantile(double p, double alpha, double gamma = 1.0);

/// Rigorous bounds on the Kolmogorov-Smirnov distance D = sup_x |F_n(x) - F(x)|.
struct KsBounds {
  double lower;  ///< D restricted to the order statistics where cdf was evaluated
  double upper;  ///< bound over all x from the monotonicity of F and F_n
};

/// KS distance of an ascending sample against cdf, evaluating cdf at every stride-th order
/// statistic (and the last). stride = 1 gives the exact D (lower == upper); a larger stride
/// widens the bracket by about 2 stride / n.
KsBounds ks_distance(const std::vector<double>& sorted, const std::function<double(double)>& cdf,
                     std::size_t stride = 1);

/// 1% critical value of the one-sample KS statistic for large n: 1.628 / sqrt(n).
double ks_critical_1pct(std::size_t n);

}  // namespace levyswarm::testing
