// Normal contact of the annular model (issue 14): at every radial station j of the strip the gap
// g_j(phi) = u_z,j(phi) - w_r0 (phi = n_w theta~), the point Kelvin-Voigt layer
// F_N = k g + d dg/dt with dg/dt = -(Omega / n_w) dg/dtheta~ = -Omega dg/dphi (the layer at the
// rotor at rest, Sec. 3.3 of the paper, eqs. 40, 46), cut at F_N >= 0 so that every station has
// its own zone (with AnnularProblem::compression_cut also at g > 0, the planar model's H(c) of
// eqs. 40-41: F_N jumps to d dg/dt where the layer starts to be compressed, and that end's motion
// adds a Leibniz term to the Jacobian). Fourier-Galerkin in phi with harmonics 0..M: the projections of F_N are
// integrated exactly between the roots of F_N (Gauss-Legendre on each sub-segment, as in the
// reduced and planar models). Unknowns: the u_z coefficients of every station, w_r0 and the
// cos/sin eigenstrain amplitudes; equations: u_z = E a - C_m P(F_N) per harmonic, the axial force
// balance F_axial = n_w int int F_N r dr dtheta~ (eq. 26 on the annulus) and the target
// first-harmonic amplitude (cos part = target, sin part = 0 at the target station). Newton with
// the exact Jacobian of the projections (the boundary terms vanish since F_N = 0 at the roots).
#include "annular_internal.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace usm::fem
{
void gauss_legendre(const unsigned int n, std::vector<double> &x, std::vector<double> &w)
{
  x.assign(n, 0.0), w.assign(n, 0.0);
  for (unsigned int i = 0; i < n; ++i)
  {
    double t = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it)
    {
      double p0 = 1, p1 = t;
      for (unsigned int k = 2; k <= n; ++k)
      {
        const double p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
        p0 = p1, p1 = p2;
      }
      dp = n * (t * p1 - p0) / (t * t - 1);
      const double dt = p1 / dp;
      t -= dt;
      if (std::abs(dt) < 1e-16)
        break;
    }
    x[i] = t;
    w[i] = 2 / ((1 - t * t) * dp * dp);
  }
}

void trig_values(const unsigned int M, const double phi, Eigen::VectorXd &v, Eigen::VectorXd &d)
{
  v.resize(2 * M + 1), d.resize(2 * M + 1);
  v(0) = 1, d(0) = 0;
  for (unsigned int m = 1; m <= M; ++m)
  {
    const double c = std::cos(m * phi), s = std::sin(m * phi);
    v(2 * m - 1) = c, v(2 * m) = s;
    d(2 * m - 1) = -double(m) * s, d(2 * m) = double(m) * c;
  }
}

namespace
{
/// Positive sub-segments of f on [-pi, pi) (periodic): roots bracketed on a sample grid and refined
/// by bisection to round-off. Whole period if f > 0 everywhere.
std::vector<std::array<double, 2>> positive_segments(const std::function<double(double)> &f, const unsigned int M)
{
  const unsigned int N = 64 * (M + 1);
  std::vector<double> roots;
  std::vector<int> up; // +1: f rises through the root
  double x0 = -M_PI, f0 = f(x0);
  const double first = f0;
  for (unsigned int i = 1; i <= N; ++i)
  {
    const double x1 = -M_PI + 2 * M_PI * i / N, f1 = i == N ? first : f(x1);
    if ((f0 > 0) != (f1 > 0))
    {
      double a = x0, b = x1, fa = f0;
      for (int it = 0; it < 80 && b - a > 1e-15; ++it)
      {
        const double c = 0.5 * (a + b), fc = f(c);
        if ((fc > 0) == (fa > 0))
          a = c, fa = fc;
        else
          b = c;
      }
      roots.push_back(0.5 * (a + b));
      up.push_back(f1 > 0 ? 1 : -1);
    }
    x0 = x1, f0 = f1;
  }
  std::vector<std::array<double, 2>> seg;
  if (roots.empty())
  {
    if (first > 0)
      seg.push_back({{-M_PI, M_PI}});
    return seg;
  }
  for (std::size_t i = 0; i < roots.size(); ++i)
    if (up[i] > 0)
    {
      const std::size_t k = (i + 1) % roots.size(); // the next root, falling
      double end = roots[k];
      if (k <= i)
        end += 2 * M_PI;
      seg.push_back({{roots[i], end}});
    }
  return seg;
}

/// Intersection of two sets of periodic segments (as positive_segments returns them).
std::vector<std::array<double, 2>> intersect(const std::vector<std::array<double, 2>> &x,
                                             const std::vector<std::array<double, 2>> &y)
{
  auto whole = [](const std::vector<std::array<double, 2>> &s) {
    return s.size() == 1 && s[0][1] - s[0][0] >= 2 * M_PI;
  };
  if (whole(x))
    return y;
  if (whole(y))
    return x;
  std::vector<std::array<double, 2>> out;
  for (const auto &a : x)
    for (const auto &b : y)
      for (const double shift : {-2 * M_PI, 0.0, 2 * M_PI})
      {
        double lo = std::max(a[0], b[0] + shift), hi = std::min(a[1], b[1] + shift);
        if (hi > lo)
        {
          const double k = std::floor((lo + M_PI) / (2 * M_PI)); // start in [-pi, pi)
          out.push_back({{lo - 2 * M_PI * k, hi - 2 * M_PI * k}});
        }
      }
  std::sort(out.begin(), out.end());
  return out;
}
} // namespace

double AnnularModel::normal_force(const AnnularNormalState &s, const unsigned int j, const double phi) const
{
  const AnnularProblem &p = impl->problem;
  Eigen::VectorXd v, d;
  trig_values(s.harmonics, phi, v, d);
  const Eigen::Map<const Eigen::VectorXd> u(s.u_z[j].data(), s.u_z[j].size());
  const double g = u.dot(v) - s.rotor_position_m;
  if (p.compression_cut && g <= 0)
    return 0.0;
  return p.normal_stiffness_pa_m * g - p.normal_damping_pa_s_m * p.omega * u.dot(d);
}

std::array<std::vector<std::vector<double>>, 3>
AnnularModel::surface_response(const unsigned int M, const std::vector<std::vector<double>> &t_z,
                               const std::vector<std::vector<double>> &t_r,
                               const std::vector<std::vector<double>> &t_theta) const
{
  const Impl &I = *impl;
  const unsigned int S = I.radii.size(), B = 2 * M + 1;
  if (M > I.problem.harmonics)
    throw std::invalid_argument(fmt::format("annular model: M = {} outside 0..{}", M, I.problem.harmonics));
  if ((!t_r.empty() || !t_theta.empty()) && I.compliance[0].tt.size() == 0)
    throw std::invalid_argument("annular model: tangential surface loads need AnnularProblem::tangential_feedback "
                                "(models.fem.annular.tangential_feedback), which builds their compliances");
  for (const auto *t : {&t_z, &t_r, &t_theta})
    if (!t->empty() && (t->size() != S || std::any_of(t->begin(), t->end(), [&](const auto &c) { return c.size() < B; })))
      throw std::invalid_argument(fmt::format("annular model: a surface load needs {} stations x {} coefficients", S, B));
  std::array<std::vector<std::vector<double>>, 3> u;
  u.fill(std::vector<std::vector<double>>(S, std::vector<double>(B, 0.0)));
  // Harmonic m's base family (loads z, r ~ cos m phi, theta ~ sin m phi; m = 0: constants) responds
  // in the same patterns; the family shifted by a quarter period (phi -> phi - pi / 2m) maps
  // cos -> sin, sin -> -cos, with the same compliance (the operator is real and symmetric).
  for (unsigned int m = 0; m <= M; ++m)
  {
    const HarmonicCompliance &c = I.compliance[m];
    const unsigned int kc = m == 0 ? 0 : 2 * m - 1, ks = 2 * m, kt = m == 0 ? 0 : ks;
    const std::array<const Eigen::MatrixXd *, 3> Cz{{&c.zz, &c.rz, &c.tz}}, Cr{{&c.zr, &c.rr, &c.tr}},
      Ct{{&c.zt, &c.rt, &c.tt}};
    auto add = [&](const std::vector<std::vector<double>> &t, const std::array<const Eigen::MatrixXd *, 3> &C,
                   const unsigned int base, const bool theta_load) {
      if (t.empty())
        return;
      for (unsigned int j = 0; j < S; ++j)
        for (unsigned int l = 0; l < S; ++l)
        {
          const double a = t[l][base]; // base family's load amplitude
          u[0][j][kc] += (*C[0])(j, l) * a, u[1][j][kc] += (*C[1])(j, l) * a, u[2][j][kt] += (*C[2])(j, l) * a;
          if (m == 0)
            continue;
          // shifted family: load amplitude (z, r: the sin coefficient; theta: minus the cos one),
          // responses z, r in sin, theta in -cos
          const double b = theta_load ? -t[l][kc] : t[l][ks];
          u[0][j][ks] += (*C[0])(j, l) * b, u[1][j][ks] += (*C[1])(j, l) * b, u[2][j][kc] -= (*C[2])(j, l) * b;
        }
    };
    add(t_z, Cz, kc, false);
    add(t_r, Cr, kc, false);
    add(t_theta, Ct, kt, true);
  }
  return u;
}

namespace
{
/// The normal problem of harmonics 0..M (see the file's head): unknowns x = (u_z coefficients of
/// every station, w_r0, the cos and sin eigenstrain amplitudes), its residual and exact Jacobian.
struct NormalSystem
{
  NormalSystem(const AnnularModel::Impl &impl, const unsigned int harmonics, std::vector<std::vector<double>> fed_back_u_z)
    : I(impl), p(impl.problem), M(harmonics), S(impl.radii.size()), B(2 * harmonics + 1), n(S * B + 3), iw(S * B),
      iac(iw + 1), ias(iw + 2), kn(p.normal_stiffness_pa_m), dn(p.normal_damping_pa_s_m), Om(p.omega),
      target(p.target_amplitude_m), Fa(p.axial_force_n), offset(std::move(fed_back_u_z))
  {
    gauss_legendre(2 * M + 24, gx, gw);
  }

  // F_N projections of station j and their derivatives; the zone's segments.
  void project(const Eigen::VectorXd &x, const unsigned int j, Eigen::VectorXd &P, Eigen::MatrixXd &dP,
               Eigen::VectorXd &dPw, std::vector<std::array<double, 2>> *segments) const
  {
    const Eigen::VectorXd u = x.segment(j * B, B);
    const double w = x(iw);
    Eigen::VectorXd v, d;
    auto F = [&](double phi) {
      trig_values(M, phi, v, d);
      return kn * (u.dot(v) - w) - dn * Om * u.dot(d);
    };
    auto seg = positive_segments(F, M);
    if (p.compression_cut) // H(g): also where the layer is compressed
      seg = intersect(seg, positive_segments([&](double phi) { trig_values(M, phi, v, d); return u.dot(v) - w; }, M));
    P.setZero(B), dP.setZero(B, B), dPw.setZero(B);
    for (const auto &[a, b] : seg)
      for (unsigned int q = 0; q < gx.size(); ++q)
      {
        const double phi = 0.5 * (a + b) + 0.5 * (b - a) * gx[q], wq = 0.5 * (b - a) * gw[q];
        const double f = F(phi); // v, d at phi
        const Eigen::VectorXd c = v / M_PI;
        Eigen::VectorXd cw = c;
        cw(0) = 1 / (2 * M_PI);
        P += wq * f * cw;
        dP += wq * cw * (kn * v - dn * Om * d).transpose();
        dPw += -wq * kn * cw;
      }
    if (p.compression_cut) // an end at a root of g, where F_N jumps: its motion's Leibniz term
      for (const auto &[a, b] : seg)
        for (int side = 0; side < 2 && b - a < 2 * M_PI; ++side)
        {
          const double e = side == 0 ? a : b, sign = side == 0 ? -1.0 : 1.0;
          const double f = F(e); // v, d at e
          if (!(std::abs(f) > 1e-8 * kn * p.target_amplitude_m))
            continue; // a root of F_N: no jump
          const double slope = u.dot(d); // dg/dphi at e; de/du = -v / slope, de/dw = 1 / slope
          Eigen::VectorXd cw = v / M_PI;
          cw(0) = 1 / (2 * M_PI);
          dP += sign * f * cw * (-v / slope).transpose();
          dPw += sign * f * cw / slope;
        }
    if (segments)
      *segments = seg;
  }

  /// R(x), its Jacobian if J, the state's axial force, F_N projections and segments if st.
  void residual(const Eigen::VectorXd &x, Eigen::VectorXd &R, Eigen::MatrixXd *J, AnnularNormalState *st) const
  {
    R.setZero(n);
    if (J)
      J->setZero(n, n);
    std::vector<Eigen::VectorXd> P(S);
    std::vector<Eigen::MatrixXd> dP(S);
    std::vector<Eigen::VectorXd> dPw(S);
    for (unsigned int j = 0; j < S; ++j)
      project(x, j, P[j], dP[j], dPw[j], st ? &st->segments[j] : nullptr);
    for (unsigned int m = 0; m <= M; ++m)
    {
      const Eigen::MatrixXd &C = I.compliance[m].zz;
      for (unsigned int part = 0; part < (m == 0 ? 1u : 2u); ++part)
      {
        const unsigned int k = m == 0 ? 0 : 2 * m - 1 + part;
        for (unsigned int j = 0; j < S; ++j)
        {
          double r = x(j * B + k);
          for (unsigned int l = 0; l < S; ++l)
            r += C(j, l) * P[l](k); // the stator receives -F_N e_z
          if (m == 1)
            r -= I.compliance[1].ez(j) * x(part == 0 ? iac : ias);
          if (!offset.empty())
            r -= offset[j][k];
          R(j * B + k) = r;
          if (J)
          {
            (*J)(j * B + k, j * B + k) += 1;
            for (unsigned int l = 0; l < S; ++l)
            {
              for (unsigned int kk = 0; kk < B; ++kk)
                (*J)(j * B + k, l * B + kk) += C(j, l) * dP[l](k, kk);
              (*J)(j * B + k, iw) += C(j, l) * dPw[l](k);
            }
            if (m == 1)
              (*J)(j * B + k, part == 0 ? iac : ias) -= I.compliance[1].ez(j);
          }
        }
      }
    }
    // axial balance, scaled by the target amplitude over F_axial so that every row is a length
    double Fz = 0;
    for (unsigned int j = 0; j < S; ++j)
      Fz += I.weights[j] * 2 * M_PI * P[j](0);
    const double sb = target / Fa;
    R(iw) = sb * (Fz - Fa);
    if (J)
      for (unsigned int j = 0; j < S; ++j)
      {
        for (unsigned int kk = 0; kk < B; ++kk)
          (*J)(iw, j * B + kk) += sb * I.weights[j] * 2 * M_PI * dP[j](0, kk);
        (*J)(iw, iw) += sb * I.weights[j] * 2 * M_PI * dPw[j](0);
      }
    const unsigned int t = I.target;
    R(iac) = x(t * B + 1) - target;
    R(ias) = x(t * B + 2);
    if (J)
      (*J)(iac, t * B + 1) = 1, (*J)(ias, t * B + 2) = 1;
    if (st)
    {
      st->axial_force_n = Fz;
      for (unsigned int j = 0; j < S; ++j)
        st->force[j].assign(P[j].data(), P[j].data() + B);
    }
  }

  const AnnularModel::Impl &I;
  const AnnularProblem     &p;
  const unsigned int        M, S, B, n, iw, iac, ias;
  const double              kn, dn, Om, target, Fa;
  std::vector<double>       gx, gw;
  /// u_z of the stator under minus the fed-back F_T (a fixed load in this solve); empty: none
  const std::vector<std::vector<double>> offset;
};

/// Newton with backtracking on |R| / target from x; returns the iterations taken.
int newton(const NormalSystem &sys, Eigen::VectorXd &x)
{
  Eigen::VectorXd R;
  Eigen::MatrixXd J;
  int it = 0;
  for (; it < sys.p.max_iterations; ++it)
  {
    sys.residual(x, R, &J, nullptr);
    const double norm = R.norm() / sys.target;
    if (norm < sys.p.tolerance)
      break;
    const Eigen::VectorXd dx = J.partialPivLu().solve(-R);
    double step = 1;
    for (int ls = 0; ls < 30; ++ls, step *= 0.5)
    {
      Eigen::VectorXd Rt;
      sys.residual(x + step * dx, Rt, nullptr, nullptr);
      if (Rt.norm() / sys.target < (1 - 1e-4 * step) * norm || ls == 29)
        break;
    }
    x += step * dx;
  }
  return it;
}
} // namespace

AnnularNormalState AnnularModel::solve_normal(const unsigned int M, const AnnularSurfaceTraction *fed_back,
                                              const AnnularNormalState *start) const
{
  const Impl &I = *impl;
  const AnnularProblem &p = I.problem;
  if (M > p.harmonics || M < 1)
    throw std::invalid_argument(fmt::format("annular model: M = {} outside 1..{}", M, p.harmonics));
  const unsigned int S = I.radii.size(), B = 2 * M + 1, n = S * B + 3;
  // the stator's u_z under minus the fed-back F_T (a fixed load in this solve)
  std::vector<std::vector<double>> minus_theta, minus_r, offset;
  if (fed_back && !fed_back->empty())
  {
    auto minus = [](std::vector<std::vector<double>> t) {
      for (auto &c : t)
        for (double &v : c)
          v = -v;
      return t;
    };
    minus_theta = minus(fed_back->theta), minus_r = minus(fed_back->r);
    offset = surface_response(M, {}, minus_r, minus_theta)[0];
  }
  const NormalSystem sys(I, M, std::move(offset));
  const unsigned int iw = sys.iw, iac = sys.iac, ias = sys.ias;
  const double target = sys.target, Fa = sys.Fa;

  // Start: the linear full-contact state (every station in contact all round, the preload
  // compressing the layer), then Newton with backtracking on the residual.
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  if (start)
  {
    if (start->harmonics != M || start->u_z.size() != S)
      throw std::invalid_argument("annular model: a warm start needs a state of the same M and mesh");
    for (unsigned int j = 0; j < S; ++j)
      for (unsigned int k = 0; k < B; ++k)
        x(j * B + k) = start->u_z[j][k];
    x(iw) = start->rotor_position_m, x(iac) = start->excitation_cos, x(ias) = start->excitation_sin;
  }
  else
  {
    double W = 0;
    for (double w : I.weights)
      W += w;
    x(iw) = -Fa / (2 * M_PI * W * sys.kn) * 10; // deeply in contact: every station compressed all round
  }
  AnnularNormalState st;
  st.harmonics = M;
  st.segments.resize(S), st.force.resize(S);
  const int it = newton(sys, x);
  Eigen::VectorXd R;
  sys.residual(x, R, nullptr, &st);
  st.iterations = it;
  st.converged  = R.norm() / target < p.tolerance;
  st.rotor_position_m = x(iw);
  st.excitation_cos = x(iac), st.excitation_sin = x(ias);
  st.force_balance_relative = std::abs(st.axial_force_n - Fa) / Fa;
  st.amplitude_error_relative = std::hypot(x(I.target * B + 1) - target, x(I.target * B + 2)) / target;
  // u_z, and u_r, u_theta from the same loads (minus F_N, minus the fed-back F_T) and the drive
  if (fed_back)
    st.fed_back = *fed_back;
  st.u_z.assign(S, std::vector<double>(B, 0.0));
  for (unsigned int j = 0; j < S; ++j)
    for (unsigned int k = 0; k < B; ++k)
      st.u_z[j][k] = x(j * B + k);
  {
    std::vector<std::vector<double>> minus_force(S, std::vector<double>(B));
    for (unsigned int j = 0; j < S; ++j)
      for (unsigned int k = 0; k < B; ++k)
        minus_force[j][k] = -st.force[j][k];
    auto u = surface_response(M, minus_force, minus_r, minus_theta);
    const HarmonicCompliance &c = I.compliance[1];
    for (unsigned int j = 0; j < S; ++j) // the drive (m = 1): base pattern cos, shifted sin
    {
      u[1][j][1] += c.er(j) * x(iac), u[2][j][2] += c.et(j) * x(iac);
      u[1][j][2] += c.er(j) * x(ias), u[2][j][1] -= c.et(j) * x(ias);
    }
    st.u_r = std::move(u[1]), st.u_theta = std::move(u[2]);
  }
  // peak layer compression: sampled, for the admissibility check (layer strain below 1)
  for (unsigned int j = 0; j < S; ++j)
    for (const auto &[a, b] : st.segments[j])
      for (int i = 0; i <= 64; ++i)
      {
        Eigen::VectorXd v, d;
        trig_values(M, a + (b - a) * i / 64.0, v, d);
        const Eigen::Map<const Eigen::VectorXd> u(st.u_z[j].data(), B);
        st.peak_compression_m = std::max(st.peak_compression_m, u.dot(v) - st.rotor_position_m);
      }
  return st;
}
} // namespace usm::fem
