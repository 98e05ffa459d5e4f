// Internal data of the annular model (fem/annular): the dense strip compliances of every harmonic.
#pragma once

#include <usm/fem/annular.hpp>

#include <Eigen/Dense>

#include <vector>

namespace usm::fem
{
/// Strip compliance of one harmonic m: displacement of station j per unit nodal *traction* value
/// at station k (the unit nodal force response times the top face's r-weighted mass matrix), for a
/// normal (u_z) load in the base pattern cos(m phi); u_theta then has the pattern sin(m phi).
struct HarmonicCompliance
{
  Eigen::MatrixXd zz, rz, tz; ///< S x S
  /// with AnnularProblem::tangential_feedback, the responses to a radial load (pattern cos m phi,
  /// as u_z) and to a circumferential load (pattern sin m phi, as u_theta; m = 0: constant): the
  /// same three components; else empty
  Eigen::MatrixXd zr, rr, tr, zt, rt, tt;
  Eigen::VectorXd ez, er, et; ///< m = 1: response to the unit eigenstrain (base pattern); else empty
};

struct AnnularModel::Impl
{
  AnnularProblem                  problem;
  std::vector<AnnularHarmonic>    info;
  std::vector<HarmonicCompliance> compliance; ///< m = 0..M
  std::vector<double>             radii, weights;
  Eigen::MatrixXd                 face_mass;  ///< int N_j N_k r dr over the strip top
  unsigned int                    target = 0;
  unsigned int                    n_dofs = 0;
  double                          setup_time_s = 0;
};

/// Builds every harmonic's compliance (compliance.cc).
void build_compliance(AnnularModel::Impl &impl);

/// Gauss-Legendre nodes and weights on [-1, 1].
void gauss_legendre(unsigned int n, std::vector<double> &x, std::vector<double> &w);

/// Trigonometric basis in phi of the state's layout: 1, cos phi, sin phi, ..., cos M phi, sin M phi.
void trig_values(unsigned int M, double phi, Eigen::VectorXd &value, Eigen::VectorXd &derivative);
} // namespace usm::fem
