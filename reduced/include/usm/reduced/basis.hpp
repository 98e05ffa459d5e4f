// The Fourier-Galerkin basis of Sec. 3.2, eqs. (58)-(60): {1, cos(nkx), sin(nkx)}, n = 1..N,
// with the projections over a sub-interval of the wavelength in closed form.
#pragma once

#include <Eigen/Dense>

namespace usm::reduced
{
/// Index j: 0 -> 1, 2n-1 -> cos(nkx), 2n -> sin(nkx).
class TrigBasis
{
public:
  TrigBasis(int harmonics, double wave_number);

  int    harmonics() const { return n_; }
  int    size() const { return 2 * n_ + 1; }
  double wave_number() const { return k_; }
  static int cos_index(int n) { return 2 * n - 1; }
  static int sin_index(int n) { return 2 * n; }

  /// phi_j(x) and its first two derivatives.
  void values(double x, Eigen::VectorXd &phi) const;
  void values(double x, Eigen::VectorXd &phi, Eigen::VectorXd &dphi, Eigen::VectorXd &ddphi) const;

  /// D with phi_j' = sum_i D_ij phi_i, so that the coefficients of f' are D times those of f.
  const Eigen::MatrixXd &derivative_matrix() const { return d_; }

  /// G_ij = int_a^b phi_i phi_j dx, in closed form (product-to-sum formulas).
  Eigen::MatrixXd gram(double a, double b) const;
  /// int_a^b phi_j dx and int_a^b x phi_j dx.
  Eigen::VectorXd integrals(double a, double b) const;
  Eigen::VectorXd first_moments(double a, double b) const;

private:
  /// int_a^b cos(q k x) dx and int_a^b sin(q k x) dx for q = 0..2N.
  void frequency_integrals(double a, double b, Eigen::VectorXd &ic, Eigen::VectorXd &is) const;

  int             n_;
  double          k_;
  Eigen::MatrixXd d_;
};
} // namespace usm::reduced
