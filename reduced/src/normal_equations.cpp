// The reduced normal-contact equations (Sec. 3.3, eqs. 33-45): the beams' harmonic rows, the
// gap map, the residual and Jacobian of the Fourier-Galerkin system in phases (contact_terms,
// residual_rows, jacobian_rows, omega_derivative) and their scaling.
#include <usm/admissibility.hpp>
#include <usm/reduced/normal_contact.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace usm::reduced
{
NormalContactModel::BeamStiffness NormalContactModel::beam_stiffness(const double q, const double v_w, const double v_d) const
{
  // harmonic of wave number q in eqs. (36), (37): stator k_s + EI q^4 - rho A v_w^2 q^2 and its
  // loss eta_s EI v_w q^5 (eta_s [s] = loss factor / Omega_ref); rotor with v_d
  const double eta = scene_.motor.stator.loss_factor / d_.omega_ref;
  return {scene_.motor.stator.foundation_n_m2 + d_.EI_s * std::pow(q, 4) - d_.rhoA_s * v_w * v_w * q * q,
          eta * d_.EI_s * v_w * std::pow(q, 5),
          scene_.motor.rotor.foundation_n_m2 + d_.EI_r * std::pow(q, 4) - d_.rhoA_r * v_d * v_d * q * q};
}

void NormalContactModel::add_harmonic_rows(Eigen::MatrixXd &A, const Eigen::MatrixXd &projection, const double v_w,
                                           const double v_d) const
{
  const int    N = basis_.harmonics();
  const double k = basis_.wave_number(), half = 0.5 * wavelength();
  for (int i = 1; i <= N; ++i)
  {
    const auto [S, H, R] = beam_stiffness(i * k, v_w, v_d);
    const int jc = TrigBasis::cos_index(i), js = TrigBasis::sin_index(i);
    A.row(i - 1)     = projection.row(jc);
    A.row(N + i - 1) = projection.row(js);
    A(i - 1, i - 1) += half * S;
    A(i - 1, N + i - 1) -= half * H;
    A(N + i - 1, i - 1) += half * H;
    A(N + i - 1, N + i - 1) += half * S;
    if (scene_.motor.rotor.rigid)
    {
      A(2 * N + i - 1, 2 * N + i - 1) = 1.0;
      A(3 * N + i - 1, 3 * N + i - 1) = 1.0;
    }
    else
    {
      A.row(2 * N + i - 1) = -projection.row(jc);
      A.row(3 * N + i - 1) = -projection.row(js);
      A(2 * N + i - 1, 2 * N + i - 1) += half * R;
      A(3 * N + i - 1, 3 * N + i - 1) += half * R;
    }
  }
}

Eigen::MatrixXd NormalContactModel::gap_map(const int columns) const
{
  // gamma = G u: gap coefficients from [A, B, C, D, w_r0, ...] (g = w_s - w_r)
  const int       N = basis_.harmonics();
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(basis_.size(), columns);
  G(0, 4 * N) = -1.0;
  for (int i = 1; i <= N; ++i)
  {
    G(TrigBasis::cos_index(i), i - 1)         = 1.0;
    G(TrigBasis::cos_index(i), 2 * N + i - 1) = -1.0;
    G(TrigBasis::sin_index(i), N + i - 1)     = 1.0;
    G(TrigBasis::sin_index(i), 3 * N + i - 1) = -1.0;
  }
  return G;
}

Eigen::VectorXd NormalContactModel::residual_row_scales(const int n, const bool amplitude_mode, const double v_w,
                                                        const double v_d) const
{
  const int    N = basis_.harmonics(), ib = 4 * N + 1, ic = 4 * N + 2, iM = 4 * N + 3;
  const double k = basis_.wave_number(), lambda = wavelength(), half = 0.5 * lambda, kz = d_.k_z;
  const bool   rigid = scene_.motor.rotor.rigid;
  const double a0 = amplitude_scale(), F0 = kz * a0 * lambda;
  Eigen::VectorXd rs = Eigen::VectorXd::Constant(n, 1.0 / F0);
  for (int i = 1; i <= N; ++i)
  {
    // beam rows: scaled by the size of their own terms, so that stiff beams (large E I (nk)^4)
    // do not put the Newton tolerance below round-off
    const double q = i * k;
    const double S = std::abs(scene_.motor.stator.foundation_n_m2 + d_.EI_s * std::pow(q, 4)) + d_.rhoA_s * v_w * v_w * q * q;
    const double R = std::abs(scene_.motor.rotor.foundation_n_m2 + d_.EI_r * std::pow(q, 4)) + d_.rhoA_r * v_d * v_d * q * q;
    rs(i - 1) = rs(N + i - 1) = 1.0 / (F0 + half * S * a0);
    if (!rigid)
      rs(2 * N + i - 1) = rs(3 * N + i - 1) = 1.0 / (F0 + half * R * a0);
  }
  rs(ib) = 1.0 / a0;
  rs(ic) = 1.0 / (kz * a0);
  if (amplitude_mode)
    rs(iM) = 1.0 / a0;
  for (int i = 2 * N; i < 4 * N && rigid; ++i)
    rs(i) = 1.0 / a0;
  return rs;
}

NormalContactModel::ContactTerms NormalContactModel::contact_terms(const Eigen::VectorXd &u, const bool amplitude_mode,
                                                                  const double moment, const double omega) const
{
  ContactTerms t;
  t.N = basis_.harmonics(), t.ny = unknowns();
  t.n = t.ny + (amplitude_mode ? 1 : 0);
  t.k = basis_.wave_number(), t.lambda = wavelength(), t.half = 0.5 * t.lambda;
  t.M = amplitude_mode ? u(4 * t.N + 3) : moment;
  t.rigid = scene_.motor.rotor.rigid;

  // kinematics at this Omega (the rotor speed of the normal problem stays as set)
  t.v_w = omega / t.k, t.v_d = d_.v_r - t.v_w;
  t.dz  = damping_scale_ * d_.d_z, t.kz = d_.k_z;
  t.eta = scene_.motor.stator.loss_factor / d_.omega_ref; // eta_s of eq. (24) [s]

  t.s = unpack(u.head(t.ny), t.M);
  t.g = gap_coefficients(t.s);
  const Eigen::MatrixXd &Dm = basis_.derivative_matrix();
  t.Q  = basis_.gram(-t.s.b, t.s.c);
  t.QD = t.Q * Dm;
  t.P  = t.kz * (t.Q * t.g) + t.dz * t.v_d * (t.QD * t.g); // <F_N, phi_j>
  t.Dt = Dm.transpose() * tangential_projection_;         // <F_T, phi_j'>

  basis_.values(t.s.c, t.phic, t.dphic, t.ddphic);
  basis_.values(-t.s.b, t.phib, t.dphib, t.ddphib);
  t.FNc = t.kz * t.g.dot(t.phic) + t.dz * t.v_d * t.g.dot(t.dphic);
  t.FNb = t.kz * t.g.dot(t.phib) + t.dz * t.v_d * t.g.dot(t.dphib);
  return t;
}

void NormalContactModel::residual_rows(const ContactTerms &t, const bool amplitude_mode, const double target,
                                       Eigen::VectorXd &r) const
{
  const int    N = t.N, iW = 4 * N, ib = 4 * N + 1, ic = 4 * N + 2, iM = 4 * N + 3;
  const double hs = scene_.motor.stator.height_m, hr = scene_.motor.rotor.height_m;
  const NormalSolution &s = t.s;
  r.setZero(t.n);
  for (int i = 1; i <= N; ++i)
  {
    const double q = i * t.k;
    const auto [S, H, R] = beam_stiffness(q, t.v_w, t.v_d);
    const int    jc = TrigBasis::cos_index(i), js = TrigBasis::sin_index(i);
    // stator (36), with the F_T term from virtual work of -F_T at z = h_s/2: -(h_s/2) F_T'
    r(i - 1)     = t.half * (S * s.A(i - 1) - H * s.B(i - 1)) + t.P(jc) - t.M * load_(jc) - 0.5 * hs * t.Dt(jc);
    r(N + i - 1) = t.half * (H * s.A(i - 1) + S * s.B(i - 1)) + t.P(js) - t.M * load_(js) - 0.5 * hs * t.Dt(js);
    // rotor (37), foundation on the fluctuation only
    if (t.rigid)
    {
      r(2 * N + i - 1) = s.C(i - 1);
      r(3 * N + i - 1) = s.D(i - 1);
    }
    else
    {
      r(2 * N + i - 1) = t.half * R * s.C(i - 1) - t.P(jc) - 0.5 * hr * t.Dt(jc);
      r(3 * N + i - 1) = t.half * R * s.D(i - 1) - t.P(js) - 0.5 * hr * t.Dt(js);
    }
  }
  r(iW) = t.P(0) - d_.p * t.lambda; // <F_N, 1> = <p, 1>
  r(ib) = t.g.dot(t.phic);          // (42): contact begins at C
  r(ic) = t.FNb;                    // (43): F_N vanishes at B
  if (amplitude_mode)
    r(iM) = std::hypot(s.A(0), s.B(0)) - target;
}

void NormalContactModel::jacobian_rows(const ContactTerms &t, const bool amplitude_mode, Eigen::MatrixXd &J) const
{
  const int N = t.N, n = t.n, iW = 4 * N, ib = 4 * N + 1, ic = 4 * N + 2, iM = 4 * N + 3;
  const NormalSolution &s = t.s;
  const Eigen::MatrixXd G  = gap_map(n);                                  // d gamma / d u: constant
  const Eigen::MatrixXd WG = (t.kz * t.Q + t.dz * t.v_d * t.QD) * G;      // d<F_N, phi>/du through gamma
  // d<F_N, phi>/dc = F_N(c) phi(c); d/db = F_N(-b) phi(-b) (Leibniz rule on [-b, c])
  Eigen::MatrixXd dP = WG;
  dP.col(ic) += t.FNc * t.phic;
  dP.col(ib) += t.FNb * t.phib;
  J.setZero(n, n);
  add_harmonic_rows(J, dP, t.v_w, t.v_d);
  if (amplitude_mode)
    for (int i = 1; i <= N; ++i)
    {
      J(i - 1, iM)     = -load_(TrigBasis::cos_index(i));
      J(N + i - 1, iM) = -load_(TrigBasis::sin_index(i));
    }
  J.row(iW) = dP.row(0);
  J.row(ib) = (t.phic.transpose() * G);
  J(ib, ic) += t.g.dot(t.dphic);
  J.row(ic) = (t.kz * t.phib + t.dz * t.v_d * t.dphib).transpose() * G;
  J(ic, ib) += -(t.kz * t.g.dot(t.dphib) + t.dz * t.v_d * t.g.dot(t.ddphib));
  if (amplitude_mode)
  {
    const double a = std::max(std::hypot(s.A(0), s.B(0)), 1e-300);
    J(iM, 0) = s.A(0) / a;
    J(iM, N) = s.B(0) / a;
  }
}

void NormalContactModel::omega_derivative(const ContactTerms &t, Eigen::VectorXd &dw) const
{
  const int N = t.N, iW = 4 * N, ic = 4 * N + 2;
  const NormalSolution &s = t.s;
  dw.setZero(t.n);
  const double    dvd = -1.0 / t.k; // d v_d / d Omega
  const Eigen::VectorXd dP = t.dz * dvd * (t.QD * t.g);
  for (int i = 1; i <= N; ++i)
  {
    const double q = i * t.k;
    const double dS = -d_.rhoA_s * 2.0 * t.v_w / t.k * q * q;
    const double dH = t.eta * d_.EI_s * std::pow(q, 5) / t.k;
    const double dR = -d_.rhoA_r * 2.0 * t.v_d * dvd * q * q;
    const int jc = TrigBasis::cos_index(i), js = TrigBasis::sin_index(i);
    dw(i - 1)     = t.half * (dS * s.A(i - 1) - dH * s.B(i - 1)) + dP(jc);
    dw(N + i - 1) = t.half * (dH * s.A(i - 1) + dS * s.B(i - 1)) + dP(js);
    if (!t.rigid)
    {
      dw(2 * N + i - 1) = t.half * dR * s.C(i - 1) - dP(jc);
      dw(3 * N + i - 1) = t.half * dR * s.D(i - 1) - dP(js);
    }
  }
  dw(iW) = dP(0);
  dw(ic) = t.dz * dvd * t.g.dot(t.dphib);
}

void NormalContactModel::full_residual(const Eigen::VectorXd &u, const bool amplitude_mode,
                                       const double target, const double moment, const double omega,
                                       Eigen::VectorXd &r, Eigen::MatrixXd *jac,
                                       Eigen::VectorXd *d_omega) const
{
  const ContactTerms t = contact_terms(u, amplitude_mode, moment, omega);
  residual_rows(t, amplitude_mode, target, r);
  if (jac)
    jacobian_rows(t, amplitude_mode, *jac);
  if (d_omega)
    omega_derivative(t, *d_omega);

  // scaling: rows to O(1), columns to the unknowns' natural size
  const int       n = t.n, ny = t.ny, iM = 4 * t.N + 3;
  const double    a0 = amplitude_scale(), F0 = t.kz * a0 * t.lambda;
  const Eigen::VectorXd rs = residual_row_scales(n, amplitude_mode, t.v_w, t.v_d);
  Eigen::VectorXd cs(n);
  cs.head(ny) = column_scales();
  if (amplitude_mode)
    cs(iM) = F0 / std::abs(load_(TrigBasis::cos_index(1)));
  r = rs.cwiseProduct(r);
  if (jac)
    *jac = rs.asDiagonal() * (*jac) * cs.asDiagonal();
  if (d_omega)
    *d_omega = rs.cwiseProduct(*d_omega);
}

void NormalContactModel::residual(const Eigen::VectorXd &y, const double moment, const double omega,
                                  Eigen::VectorXd &r, Eigen::MatrixXd *jac, Eigen::VectorXd *d_omega) const
{
  full_residual(y, false, 0.0, moment, omega, r, jac, d_omega);
}
} // namespace usm::reduced
