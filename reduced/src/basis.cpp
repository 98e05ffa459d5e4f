#include <usm/reduced/basis.hpp>

#include <cmath>

namespace usm::reduced
{
TrigBasis::TrigBasis(const int harmonics, const double wave_number)
  : n_(harmonics), k_(wave_number), d_(Eigen::MatrixXd::Zero(2 * harmonics + 1, 2 * harmonics + 1))
{
  for (int n = 1; n <= n_; ++n)
  {
    d_(sin_index(n), cos_index(n)) = -n * k_; // (cos nkx)' = -nk sin nkx
    d_(cos_index(n), sin_index(n)) = n * k_;  // (sin nkx)' =  nk cos nkx
  }
}

void TrigBasis::values(const double x, Eigen::VectorXd &phi) const
{
  phi.resize(size());
  phi(0) = 1.0;
  const double c1 = std::cos(k_ * x), s1 = std::sin(k_ * x);
  double c = 1.0, s = 0.0;
  for (int n = 1; n <= n_; ++n)
  {
    const double cn = c * c1 - s * s1, sn = s * c1 + c * s1; // angle addition, no further trig calls
    c = cn;
    s = sn;
    phi(cos_index(n)) = c;
    phi(sin_index(n)) = s;
  }
}

void TrigBasis::values(const double x, Eigen::VectorXd &phi, Eigen::VectorXd &dphi,
                       Eigen::VectorXd &ddphi) const
{
  values(x, phi);
  dphi.resize(size());
  ddphi.resize(size());
  dphi(0) = ddphi(0) = 0.0;
  for (int n = 1; n <= n_; ++n)
  {
    const double q = n * k_, c = phi(cos_index(n)), s = phi(sin_index(n));
    dphi(cos_index(n))  = -q * s;
    dphi(sin_index(n))  = q * c;
    ddphi(cos_index(n)) = -q * q * c;
    ddphi(sin_index(n)) = -q * q * s;
  }
}

void TrigBasis::frequency_integrals(const double a, const double b, Eigen::VectorXd &ic,
                                    Eigen::VectorXd &is) const
{
  const int m = 2 * n_;
  ic.resize(m + 1);
  is.resize(m + 1);
  ic(0) = b - a;
  is(0) = 0.0;
  const double ca = std::cos(k_ * a), sa = std::sin(k_ * a), cb = std::cos(k_ * b), sb = std::sin(k_ * b);
  double cqa = 1, sqa = 0, cqb = 1, sqb = 0;
  for (int q = 1; q <= m; ++q)
  {
    double t = cqa * ca - sqa * sa;
    sqa      = sqa * ca + cqa * sa;
    cqa      = t;
    t        = cqb * cb - sqb * sb;
    sqb      = sqb * cb + cqb * sb;
    cqb      = t;
    const double w = q * k_;
    ic(q) = (sqb - sqa) / w;
    is(q) = (cqa - cqb) / w;
  }
}

Eigen::MatrixXd TrigBasis::gram(const double a, const double b) const
{
  Eigen::VectorXd ic, is;
  frequency_integrals(a, b, ic, is);
  const int       nb = size();
  Eigen::MatrixXd g(nb, nb);
  // frequency and kind of basis function j (the constant is cos 0)
  auto freq   = [](int j) { return (j + 1) / 2; };
  auto is_sin = [](int j) { return j > 0 && j % 2 == 0; };
  for (int i = 0; i < nb; ++i)
    for (int j = i; j < nb; ++j)
    {
      const int m = freq(i), n = freq(j), dm = std::abs(m - n), sm = m + n;
      double    v;
      if (!is_sin(i) && !is_sin(j))
        v = 0.5 * (ic(dm) + ic(sm));
      else if (is_sin(i) && is_sin(j))
        v = 0.5 * (ic(dm) - ic(sm));
      else
      {
        const int ms = is_sin(i) ? m : n, mc = is_sin(i) ? n : m; // sin(ms) cos(mc)
        v = 0.5 * (is(sm) + (ms >= mc ? 1.0 : -1.0) * is(std::abs(ms - mc)));
      }
      g(i, j) = g(j, i) = v;
    }
  return g;
}

Eigen::VectorXd TrigBasis::integrals(const double a, const double b) const
{
  Eigen::VectorXd ic, is, r(size());
  frequency_integrals(a, b, ic, is);
  r(0) = b - a;
  for (int n = 1; n <= n_; ++n)
  {
    r(cos_index(n)) = ic(n);
    r(sin_index(n)) = is(n);
  }
  return r;
}

Eigen::VectorXd TrigBasis::first_moments(const double a, const double b) const
{
  Eigen::VectorXd r(size());
  r(0) = 0.5 * (b * b - a * a);
  for (int n = 1; n <= n_; ++n)
  {
    const double q = n * k_;
    auto pc = [q](double x) { return x * std::sin(q * x) / q + std::cos(q * x) / (q * q); };
    auto ps = [q](double x) { return -x * std::cos(q * x) / q + std::sin(q * x) / (q * q); };
    r(cos_index(n)) = pc(b) - pc(a);
    r(sin_index(n)) = ps(b) - ps(a);
  }
  return r;
}
} // namespace usm::reduced
