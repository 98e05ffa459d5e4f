// Closed-form projections of the Fourier-Galerkin basis against high-order quadrature, the
// derivative matrix, and the projected load <M'', phi> of the square-wave moment (22).
#define BOOST_TEST_MODULE projections
#include <boost/test/unit_test.hpp>

#include "fixtures.hpp"

#include <usm/reduced/basis.hpp>
#include <usm/reduced/normal_contact.hpp>

using usm::reduced::TrigBasis;
namespace tt = boost::test_tools;

namespace
{
double phi(const int j, const double k, const double x)
{
  if (j == 0)
    return 1.0;
  const int n = (j + 1) / 2;
  return j % 2 ? std::cos(n * k * x) : std::sin(n * k * x);
}
} // namespace

BOOST_AUTO_TEST_CASE(gram_integrals_moments_against_quadrature)
{
  const double lambda = 0.0234, k = 2 * M_PI / lambda;
  const TrigBasis basis(12, k);
  // intervals inside, across and longer than the wavelength, including a reversed one
  for (const auto [a, b] : std::vector<std::pair<double, double>>{{-0.003, 0.0027}, {-0.011, 0.019}, {0.004, 0.0041}, {0.002, -0.001}})
  {
    const Eigen::MatrixXd g = basis.gram(a, b);
    const Eigen::VectorXd i1 = basis.integrals(a, b), m1 = basis.first_moments(a, b);
    for (int i = 0; i < basis.size(); ++i)
    {
      BOOST_TEST(i1(i) == fixtures::integrate([&](double x) { return phi(i, k, x); }, a, b), tt::tolerance(1e-9));
      const double mq = fixtures::integrate([&](double x) { return x * phi(i, k, x); }, a, b);
      BOOST_TEST(std::abs(m1(i) - mq) < 1e-12 * lambda * lambda);
      for (int j = 0; j < basis.size(); ++j)
      {
        const double q = fixtures::integrate([&](double x) { return phi(i, k, x) * phi(j, k, x); }, a, b);
        BOOST_TEST(std::abs(g(i, j) - q) < 1e-12 * lambda, "G(" << i << "," << j << ") on [" << a << "," << b << "]");
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(derivative_matrix_against_finite_differences)
{
  const double k = 2 * M_PI / 0.0234, h = 1e-7;
  const TrigBasis basis(5, k);
  Eigen::VectorXd p0, p1, p2, d1, d2, e1, e2;
  const double x = 0.00123;
  basis.values(x, p0, d1, d2);
  basis.values(x + h, p1);
  basis.values(x - h, p2);
  const Eigen::VectorXd fd = (p1 - p2) / (2 * h);
  for (int j = 0; j < basis.size(); ++j)
  {
    BOOST_TEST(std::abs(d1(j) - fd(j)) < 1e-5 * k);
    // phi_j' = sum_i D_ij phi_i
    BOOST_TEST(std::abs(basis.derivative_matrix().col(j).dot(p0) - d1(j)) < 1e-10 * k);
    BOOST_TEST(std::abs(d2(j) - (p1(j) - 2 * p0(j) + p2(j)) / (h * h)) < 1e-3 * k * k);
  }
}

BOOST_AUTO_TEST_CASE(square_wave_load_vector)
{
  // <M'', cos nkx> = <M, (cos nkx)''> with M = M_hat on |x| < lambda/4, -M_hat elsewhere (eq. 22),
  // integrated piecewise where M is constant
  const usm::Scene scene = fixtures::reference();
  const usm::reduced::NormalContactModel model(scene, 9);
  const double lambda = scene.motor.wavelength_m, k = 2 * M_PI / lambda;
  for (int n = 1; n <= 9; ++n)
  {
    auto dd = [&](double x) { return -(n * k) * (n * k) * std::cos(n * k * x); };
    const double q = fixtures::integrate(dd, -lambda / 4, lambda / 4) - fixtures::integrate(dd, lambda / 4, 3 * lambda / 4);
    const double v = model.load_vector()(TrigBasis::cos_index(n));
    BOOST_TEST(std::abs(v - q) < 1e-9 * k * n, "n = " << n << ": closed form " << v << ", quadrature " << q);
    BOOST_TEST(model.load_vector()(TrigBasis::sin_index(n)) == 0.0);
  }
  // the printed eq. (62) lacks the factor n: identical for n = 1, a factor 3 apart for n = 3
  const usm::reduced::NormalContactModel paper(fixtures::reference({"models.reduced.load_vector=paper"}), 3);
  BOOST_TEST(paper.load_vector()(1) == model.load_vector()(1), tt::tolerance(1e-14));
  BOOST_TEST(3 * paper.load_vector()(5) == model.load_vector()(5), tt::tolerance(1e-14));
}
