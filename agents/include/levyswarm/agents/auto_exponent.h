#pragma once
// The "auto" exponent mode: Viswanathan et al.'s optimum (paper eqs. 3-5) from the scenario's
// target density and sensing range.
//
// In eqs. 2-5 the paper's "alpha" is the power-law exponent mu of P(l) ~ l^-mu; the generator's
// stability index is alpha = mu - 1 (PAPER-NOTES, "Step lengths").

namespace levyswarm::agents {

struct ExponentChoice {
  double lambda_m = 0.0;      ///< mean free path between targets, in metres
  double ratio = 0.0;         ///< lambda / r_v (dimensionless)
  double delta = 0.0;         ///< eq. 5: 1 / (ln(lambda / r_v))^2
  double mu = 2.0;            ///< eq. 4: optimal power-law exponent, 2 - delta
  double alpha = 1.0;         ///< stability index of the generator, mu - 1
  double mean_flights = 1.0;  ///< eq. 3: flights between successive targets, (lambda/r_v)^((mu-1)/2)
  bool clamped = false;       ///< true when lambda / r_v was too small for eq. 5 and mu was clamped
};

/// Mean free path lambda = 1 / (2 r_v rho) of a searcher with sensing radius r_v among targets
/// of areal density rho (per square metre), as in Viswanathan et al. (1999).
double mean_free_path_2d(double target_density_per_m2, double sensing_range_m);

/// 3D analogue, lambda = 1 / (pi r_v^2 rho), rho per cubic metre.
double mean_free_path_3d(double target_density_per_m3, double sensing_range_m);

/// Eq. 5: delta = 1 / (ln(lambda / r_v))^2 for the ratio lambda / r_v (> 1).
double eq5_delta(double lambda_over_rv);

/// Eqs. 4-5 as the paper writes them, without the auto mode's clamp: mu_opt = 2 - delta.
double unclamped_optimal_mu(double lambda_over_rv);

/// Eq. 3: the mean number of flights between successive targets, (lambda / r_v)^((mu - 1) / 2).
double mean_flights(double lambda_over_rv, double mu);

/// Eqs. 3-5 for the given lambda and r_v. mu is kept in [kMuMin, 2]; a ratio below e^(1/(2-kMuMin))
/// gives mu = kMuMin with clamped = true. Throws std::invalid_argument for non-positive inputs.
ExponentChoice optimal_exponent(double lambda_m, double sensing_range_m);

/// Smallest mu the auto mode returns (alpha = 0.1).
inline constexpr double kMuMin = 1.1;

}  // namespace levyswarm::agents
