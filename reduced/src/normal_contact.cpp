#include <usm/admissibility.hpp>
#include <usm/reduced/normal_contact.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace usm::reduced
{
namespace
{
/// theta = k c of the elastic contact of an imposed sinusoid A cos(kx) on a Winkler layer against
/// a rigid rotor: sin(theta) - theta cos(theta) = kappa (kappa >= pi: full contact).
double winkler_half_angle(const double kappa)
{
  double lo = 0.0, hi = M_PI;
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i)
  {
    const double t = 0.5 * (lo + hi);
    (std::sin(t) - t * std::cos(t) < kappa ? lo : hi) = t;
  }
  return 0.5 * (lo + hi);
}
} // namespace

NormalContactModel::NormalContactModel(const Scene &scene, const int harmonics)
  : scene_(scene), basis_(harmonics, 2.0 * M_PI / scene.motor.wavelength_m)
{
  const bool at_speed = scene_.reduced && scene_.reduced->normal_at_rotor_speed;
  d_ = derive(scene_, scene_.operating_point.frequency_hz,
              at_speed ? scene_.operating_point.rotor_speed_m_s : 0.0);
  tangential_projection_ = Eigen::VectorXd::Zero(basis_.size());

  // <M'', phi_j> per unit M_hat, by two partial integrations: -(nk)^2 <M, cos nkx>.
  // Square wave (22): M = M_hat sign(cos kx) -> -4 M_hat n k sin(n pi / 2); the printed load
  // vector (62) lacks the factor n (it is kept as an option for comparison).
  load_ = Eigen::VectorXd::Zero(basis_.size());
  const double k = basis_.wave_number();
  const bool   paper = scene_.reduced && scene_.reduced->paper_load_vector;
  for (int n = 1; n <= harmonics; ++n)
  {
    double v = 0.0;
    if (scene_.operating_point.excitation == Excitation::square_wave)
      v = -4.0 * (paper ? 1.0 : n) * k * std::sin(n * M_PI / 2.0);
    else if (n == 1)
      v = -k * k * wavelength() / 2.0; // M_hat cos(kx)
    load_(TrigBasis::cos_index(n)) = std::abs(v) < 1e-300 ? 0.0 : v;
  }
  amplitude_hint_ = scene_.operating_point.stator_amplitude_m.value_or(0.0);
}

void NormalContactModel::set_operating_point(const double frequency_hz, const double rotor_speed_m_s)
{
  const bool at_speed = scene_.reduced && scene_.reduced->normal_at_rotor_speed;
  scene_.operating_point.frequency_hz    = frequency_hz;
  scene_.operating_point.rotor_speed_m_s = rotor_speed_m_s;
  d_ = derive(scene_, frequency_hz, at_speed ? rotor_speed_m_s : 0.0);
}

double NormalContactModel::amplitude_scale() const
{
  return std::max({amplitude_hint_, 10.0 * d_.static_compression, 1e-12});
}

Eigen::VectorXd NormalContactModel::column_scales() const
{
  const int       n = basis_.harmonics();
  Eigen::VectorXd s = Eigen::VectorXd::Constant(unknowns(), amplitude_scale());
  s(4 * n + 1) = s(4 * n + 2) = 1.0 / basis_.wave_number();
  return s;
}

Eigen::VectorXd NormalContactModel::pack(const NormalSolution &s) const
{
  Eigen::VectorXd y(unknowns());
  y << s.A, s.B, s.C, s.D, s.w_r0, s.b, s.c;
  return y;
}

NormalSolution NormalContactModel::unpack(const Eigen::VectorXd &y, const double moment) const
{
  const int      n = basis_.harmonics();
  NormalSolution s;
  s.A    = y.segment(0, n);
  s.B    = y.segment(n, n);
  s.C    = y.segment(2 * n, n);
  s.D    = y.segment(3 * n, n);
  s.w_r0 = y(4 * n);
  s.b    = y(4 * n + 1);
  s.c    = y(4 * n + 2);
  s.moment_amplitude = moment;
  s.frequency_hz     = scene_.operating_point.frequency_hz;
  s.rotor_speed_m_s  = scene_.operating_point.rotor_speed_m_s;
  return s;
}

Eigen::VectorXd NormalContactModel::gap_coefficients(const NormalSolution &s) const
{
  const int       n = basis_.harmonics();
  Eigen::VectorXd g(basis_.size());
  g(0) = -s.w_r0;
  for (int i = 1; i <= n; ++i)
  {
    g(TrigBasis::cos_index(i)) = s.A(i - 1) - s.C(i - 1);
    g(TrigBasis::sin_index(i)) = s.B(i - 1) - s.D(i - 1);
  }
  return g;
}

Eigen::VectorXd NormalContactModel::normal_force_coefficients(const NormalSolution &s) const
{
  // eq. (40) with w_c = g in contact (46); the layer material moves with v_d, so its compression
  // rate is v_d g'. (Eq. (47) writes -(v_w/v_d) w_s' - w_r' instead of g'; the two agree at v_r = 0,
  // where Sec. 3.3 solves the normal problem.)
  const Eigen::VectorXd g = gap_coefficients(s);
  return d_.k_z * g + damping_scale_ * d_.d_z * d_.v_d * (basis_.derivative_matrix() * g);
}

double NormalContactModel::stator(const NormalSolution &s, const double x, const int derivative) const
{
  Eigen::VectorXd phi, d1, d2;
  basis_.values(x, phi, d1, d2);
  double v = 0.0;
  for (int i = 1; i <= s.harmonics(); ++i)
  {
    const int ic = TrigBasis::cos_index(i), is = TrigBasis::sin_index(i);
    const double q = i * basis_.wave_number();
    switch (derivative)
    {
      case 0: v += s.A(i - 1) * phi(ic) + s.B(i - 1) * phi(is); break;
      case 1: v += s.A(i - 1) * d1(ic) + s.B(i - 1) * d1(is); break;
      case 2: v += s.A(i - 1) * d2(ic) + s.B(i - 1) * d2(is); break;
      case 3: v += q * q * q * (s.A(i - 1) * phi(is) - s.B(i - 1) * phi(ic)); break;
      default: throw std::logic_error("stator: derivative order > 3");
    }
  }
  return v;
}

double NormalContactModel::rotor(const NormalSolution &s, const double x, const int derivative) const
{
  NormalSolution r = s;
  r.A = s.C;
  r.B = s.D;
  return stator(r, x, derivative) + (derivative == 0 ? s.w_r0 : 0.0);
}

double NormalContactModel::normal_force(const NormalSolution &s, const double x) const
{
  if (!s.full_contact)
  {
    // inside [-b, c] modulo the wavelength
    const double lambda = wavelength();
    const double xi     = x - std::floor((x + s.b) / lambda) * lambda; // shift into [-b, -b + lambda)
    if (xi > s.c)
      return 0.0;
  }
  Eigen::VectorXd phi;
  basis_.values(x, phi);
  return normal_force_coefficients(s).dot(phi);
}

double NormalContactModel::stator_resonance_distance(const int n) const
{
  const double q = n * basis_.wave_number(), stat = d_.EI_s * std::pow(q, 4) + scene_.motor.stator.foundation_n_m2;
  return (stat - d_.rhoA_s * d_.v_w * d_.v_w * q * q) / stat;
}

double NormalContactModel::rotor_resonance_distance(const int n) const
{
  const double q = n * basis_.wave_number(), stat = d_.EI_r * std::pow(q, 4) + scene_.motor.rotor.foundation_n_m2;
  return (stat - d_.rhoA_r * d_.v_d * d_.v_d * q * q) / stat;
}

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

NormalSolution NormalContactModel::initial_guess(const double amplitude) const
{
  // A sinusoid w cos(k(x - x_c)) on the Winkler layer against a rigid rotor: the elastic half
  // angle theta, and the crest position x_c from the first-harmonic balance in the crest frame,
  //   (lambda/2) S w + P_cos = M L cos(k x_c),  (lambda/2) H w + P_sin = -M L sin(k x_c),
  // where P_sin comes from the layer damping (d_z v_d g') and H from the stator loss.
  const int    N = basis_.harmonics();
  const double k = basis_.wave_number(), lambda = wavelength(), half = 0.5 * lambda;
  NormalSolution s;
  s.A = s.B = s.C = s.D = Eigen::VectorXd::Zero(N);
  const double kappa = d_.p * lambda * k / (2.0 * d_.k_z * amplitude);
  const double theta = winkler_half_angle(std::min(kappa, 0.95 * M_PI)), c = theta / k;
  const double p_cos = d_.k_z * amplitude * (c + std::sin(2 * theta) / (2 * k) - std::cos(theta) * 2 * std::sin(theta) / k);
  const double p_sin = -damping_scale_ * d_.d_z * d_.v_d * amplitude * k * (c - std::sin(2 * theta) / (2 * k));
  const double S1 = scene_.motor.stator.foundation_n_m2 + d_.EI_s * std::pow(k, 4) - d_.rhoA_s * d_.v_w * d_.v_w * k * k;
  const double H1 = scene_.motor.stator.loss_factor / d_.omega_ref * d_.EI_s * d_.v_w * std::pow(k, 5);
  const double X = half * S1 * amplitude + p_cos, Y = half * H1 * amplitude + p_sin;
  const double kxc = std::atan2(-Y, X), xc = kxc / k;
  s.A(0) = amplitude * std::cos(kxc);
  s.B(0) = amplitude * std::sin(kxc);
  s.b    = c - xc;
  s.c    = c + xc;
  s.w_r0 = amplitude * std::cos(theta);
  s.moment_amplitude = std::hypot(X, Y) / load_(TrigBasis::cos_index(1));
  s.frequency_hz    = scene_.operating_point.frequency_hz;
  s.rotor_speed_m_s = scene_.operating_point.rotor_speed_m_s;
  return s;
}

NormalSolution NormalContactModel::newton(Eigen::VectorXd u, const bool amplitude_mode, const double target,
                                          const double moment) const
{
  const int    n       = static_cast<int>(u.size());
  const int    N       = basis_.harmonics();
  const double lambda  = wavelength();
  const double tol     = scene_.reduced ? scene_.reduced->tolerance : 1e-11;
  const int    max_it  = scene_.reduced ? scene_.reduced->max_iterations : 60;
  const double omega   = 2.0 * M_PI * scene_.operating_point.frequency_hz;
  const int    ib = 4 * N + 1, ic = 4 * N + 2;

  Eigen::VectorXd r, r_new, cs(n);
  Eigen::MatrixXd J;
  cs.head(unknowns()) = column_scales();
  if (amplitude_mode)
    cs(n - 1) = d_.k_z * amplitude_scale() * lambda / std::abs(load_(TrigBasis::cos_index(1)));

  auto feasible = [&](const Eigen::VectorXd &v) {
    const double len = v(ib) + v(ic);
    return len > 0.0 && len < lambda && std::abs(v(ib)) < lambda && std::abs(v(ic)) < lambda;
  };
  std::vector<double> history;
  full_residual(u, amplitude_mode, target, moment, omega, r, &J, nullptr);
  for (int it = 0; it <= max_it; ++it)
  {
    const double norm = r.norm();
    history.push_back(norm);
    if (!std::isfinite(norm))
      break;
    if (norm < tol)
    {
      NormalSolution s = unpack(u.head(unknowns()), amplitude_mode ? u(n - 1) : moment);
      s.iterations       = it;
      s.residual_history = history;
      check_admissible(s, amplitude_mode, target);
      return s;
    }
    if (it == max_it)
      break;
    Eigen::PartialPivLU<Eigen::MatrixXd> lu(J);
    const Eigen::VectorXd step = -(lu.solve(r));
    if (!step.allFinite())
      break;
    double t = 1.0;
    bool   accepted = false;
    for (int ls = 0; ls < 40; ++ls, t *= 0.5)
    {
      const Eigen::VectorXd trial = u + t * cs.cwiseProduct(step);
      if (!feasible(trial))
        continue;
      full_residual(trial, amplitude_mode, target, moment, omega, r_new, nullptr, nullptr);
      if (r_new.norm() < (1.0 - 1e-4 * t) * norm)
      {
        u        = trial;
        accepted = true;
        break;
      }
    }
    if (!accepted)
      break;
    full_residual(u, amplitude_mode, target, moment, omega, r, &J, nullptr);
  }
  throw NotConverged(fmt::format("normal contact: Newton did not converge after {} iterations "
                                 "(scaled residual {:.3e}, tolerance {:.1e}, contact [{:.4g}, {:.4g}] mm)",
                                 history.size() - 1, history.empty() ? NAN : history.back(), tol,
                                 -u(ib) * 1e3, u(ic) * 1e3),
                     history);
}

NormalSolution NormalContactModel::solve_full_contact(const bool amplitude_mode, const double target,
                                                      const double moment) const
{
  // Contact over the whole wavelength: F_N = k_z g + d_z v_d g' everywhere; the problem is linear.
  const int    N = basis_.harmonics();
  const int    n = 4 * N + 1;
  const double lambda = wavelength(), half = 0.5 * lambda;
  const double v_w = d_.v_w, v_d = d_.v_d, dz = damping_scale_ * d_.d_z, kz = d_.k_z;
  const double hs = scene_.motor.stator.height_m, hr = scene_.motor.rotor.height_m;
  const Eigen::MatrixXd Q = basis_.gram(-half, half);
  const Eigen::MatrixXd W = kz * Q + dz * v_d * Q * basis_.derivative_matrix();
  const Eigen::VectorXd Dt = basis_.derivative_matrix().transpose() * tangential_projection_;
  const Eigen::MatrixXd G = gap_map(n);
  const Eigen::MatrixXd WG = W * G;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd f_moment = Eigen::VectorXd::Zero(n), f_rest = Eigen::VectorXd::Zero(n);
  const bool rigid = scene_.motor.rotor.rigid;
  add_harmonic_rows(K, WG, v_w, v_d);
  for (int i = 1; i <= N; ++i)
  {
    const int jc = TrigBasis::cos_index(i), js = TrigBasis::sin_index(i);
    f_moment(i - 1) = load_(jc);
    f_moment(N + i - 1) = load_(js);
    f_rest(i - 1) = 0.5 * hs * Dt(jc);
    f_rest(N + i - 1) = 0.5 * hs * Dt(js);
    if (!rigid)
    {
      f_rest(2 * N + i - 1) = 0.5 * hr * Dt(jc);
      f_rest(3 * N + i - 1) = 0.5 * hr * Dt(js);
    }
  }
  K.row(4 * N) = WG.row(0);
  f_rest(4 * N) = d_.p * lambda;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(K);
  const Eigen::VectorXd x_m = lu.solve(f_moment), x_r = lu.solve(f_rest);
  double M = moment;
  if (amplitude_mode)
  {
    // amplitude = |M x_m + x_r| in the first harmonic: a quadratic in M; the root with M of the
    // sign that puts the crest at x = 0 for positive stiffness is the larger one.
    const double a2 = x_m(0) * x_m(0) + x_m(N) * x_m(N);
    const double a1 = 2.0 * (x_m(0) * x_r(0) + x_m(N) * x_r(N));
    const double a0 = x_r(0) * x_r(0) + x_r(N) * x_r(N) - target * target;
    const double disc = a1 * a1 - 4 * a2 * a0;
    if (a2 <= 0 || disc < 0)
      throw NotConverged("full contact: the target amplitude cannot be reached", {});
    const double r1 = (-a1 + std::sqrt(disc)) / (2 * a2), r2 = (-a1 - std::sqrt(disc)) / (2 * a2);
    M = (r1 * x_m(0) + x_r(0) >= 0) ? r1 : r2;
  }
  const Eigen::VectorXd x = M * x_m + x_r;
  NormalSolution s;
  s.A = x.segment(0, N);
  s.B = x.segment(N, N);
  s.C = x.segment(2 * N, N);
  s.D = x.segment(3 * N, N);
  s.w_r0 = x(4 * N);
  s.b = s.c = half;
  s.full_contact = true;
  s.moment_amplitude = M;
  s.frequency_hz = scene_.operating_point.frequency_hz;
  s.rotor_speed_m_s = scene_.operating_point.rotor_speed_m_s;
  check_admissible(s, amplitude_mode, target);
  return s;
}

void NormalContactModel::check_admissible(const NormalSolution &s, const bool amplitude_mode, const double target) const
{
  // A small residual is not enough at extreme scene values: the target amplitude must be met, the
  // layer not be compressed through its height and the stator strain stay in linear theory.
  AdmissibilityCheck check(scene_.checks);
  if (amplitude_mode)
    check.amplitude(s.stator_amplitude(), target);
  const double lambda = wavelength(), len = s.full_contact ? lambda : s.b + s.c;
  const double from = s.full_contact ? -0.5 * lambda : -s.b;
  const Eigen::VectorXd g = gap_coefficients(s);
  const int samples = 8 * basis_.harmonics() + 32;
  Eigen::VectorXd phi;
  double compression = 0, deflection = 0;
  for (int i = 0; i <= samples; ++i)
  {
    basis_.values(from + len * i / samples, phi);
    compression = std::max(compression, g.dot(phi));
    deflection  = std::max(deflection, std::abs(stator(s, -0.5 * lambda + lambda * i / samples)));
  }
  check.layer_compression(compression, scene_.motor.layer.height_m);
  check.bending_strain(deflection, basis_.wave_number(), scene_.motor.stator.height_m);
  check.finite("moment amplitude", s.moment_amplitude);
  if (!check.ok()) // as a non-convergence, so that every continuation and retry treats it as one
    throw NotConverged(check.message("normal contact"), s.residual_history);
}

NormalSolution NormalContactModel::solve_for_amplitude(const double amplitude, const NormalSolution *guess) const
{
  if (!(amplitude > 0))
    throw std::invalid_argument("solve_for_amplitude: amplitude must be positive");
  const_cast<NormalContactModel *>(this)->amplitude_hint_ = amplitude;
  const double lambda = wavelength(), k = basis_.wave_number();
  const double kappa  = d_.p * lambda * k / (2.0 * d_.k_z * amplitude);

  // Full contact where the stator amplitude is small against the static layer compression.
  auto try_full = [&]() -> std::optional<NormalSolution> {
    try
    {
      NormalSolution f = solve_full_contact(true, amplitude, 0.0);
      if (consistency_violation(f) < 1e-9)
        return f;
    }
    catch (const NotConverged &)
    {}
    return std::nullopt;
  };
  if ((guess && guess->full_contact) || (!guess && kappa >= M_PI))
    if (auto f = try_full())
      return *f;

  NormalSolution start = (guess && !guess->full_contact) ? *guess : initial_guess(amplitude);
  auto run = [&](const NormalSolution &g) {
    Eigen::VectorXd u(unknowns() + 1);
    u << pack(g), g.moment_amplitude;
    NormalSolution s = newton(u, true, amplitude, 0.0);
    return s;
  };
  try
  {
    return run(start);
  }
  catch (const NotConverged &first)
  {
    if (auto f = try_full())
      return *f;
    // Sec. 3.3: solve the elastic problem (symmetric) first, then increase d_z step by step.
    const double full_scale = damping_scale_;
    auto *self = const_cast<NormalContactModel *>(this);
    NormalSolution current = initial_guess(amplitude);
    double reached = 0.0, step = 0.25 * full_scale;
    try
    {
      self->damping_scale_ = 0.0;
      current = run(current);
      while (reached < full_scale && step > 1e-4 * std::max(full_scale, 1e-300))
      {
        const double next = std::min(full_scale, reached + step);
        self->damping_scale_ = next;
        try
        {
          current = run(current);
          reached = next;
          step *= 1.5;
        }
        catch (const NotConverged &)
        {
          step *= 0.5;
        }
      }
    }
    catch (const NotConverged &)
    {
    }
    self->damping_scale_ = full_scale;
    if (reached >= full_scale && full_scale > 0)
      return current;
    throw first;
  }
}

NormalSolution NormalContactModel::solve_for_moment(const double moment, const NormalSolution *guess) const
{
  const double lambda = wavelength(), k = basis_.wave_number(), half = 0.5 * lambda;
  auto run = [&](const NormalSolution &g) {
    return newton(pack(g), false, 0.0, moment);
  };
  if (guess)
  {
    if (guess->full_contact)
    {
      NormalSolution f = solve_full_contact(false, 0.0, moment);
      if (consistency_violation(f) < 1e-9)
        return f;
    }
    else
      return run(*guess);
  }
  // Start: the first-harmonic balance of an imposed sinusoid on the elastic Winkler layer,
  // r(w) = (lambda/2) S_1 w + P_1(w) - M_hat <M'', cos kx>; the root of largest amplitude (the
  // resonant branch) is taken. Several roots mean several steady states (the jump of Fig. 5).
  const double S1 = scene_.motor.stator.foundation_n_m2 + d_.EI_s * std::pow(k, 4) - d_.rhoA_s * d_.v_w * d_.v_w * k * k;
  auto residual_1 = [&](const double w) {
    const double a = std::abs(w);
    const double kappa = d_.p * lambda * k / (2.0 * d_.k_z * a);
    double P1;
    if (kappa >= M_PI)
      P1 = d_.k_z * w * half;
    else
    {
      const double th = winkler_half_angle(kappa), c = th / k;
      P1 = d_.k_z * w * (c + std::sin(2 * th) / (2 * k) - std::cos(th) * 2 * std::sin(th) / k);
    }
    return half * S1 * w + P1 - moment * load_(TrigBasis::cos_index(1));
  };
  const double a0 = std::max(d_.static_compression, 1e-12);
  double best = 0.0;
  int    roots = 0;
  for (const double sign : {1.0, -1.0})
  {
    double prev_w = sign * a0 * 1e-3, prev_r = residual_1(prev_w);
    for (int i = 1; i <= 400; ++i)
    {
      const double w = sign * a0 * 1e-3 * std::pow(10.0, 7.0 * i / 400.0), rr = residual_1(w);
      if ((rr > 0) != (prev_r > 0))
      {
        double lo = prev_w, hi = w, rlo = prev_r;
        for (int j = 0; j < 100; ++j)
        {
          const double mid = 0.5 * (lo + hi), rm = residual_1(mid);
          ((rm > 0) == (rlo > 0) ? lo : hi) = mid;
          if ((rm > 0) == (rlo > 0))
            rlo = rm;
        }
        ++roots;
        if (std::abs(lo) > std::abs(best))
          best = lo;
      }
      prev_w = w;
      prev_r = rr;
    }
  }
  if (best == 0.0)
    throw NotConverged(fmt::format("normal contact: no steady state found for M_hat = {:.6g} N m", moment), {});
  NormalSolution s = solve_for_amplitude(std::abs(best));
  s.candidate_states = roots;
  if ((s.moment_amplitude > 0) != (moment > 0))
  {
    // shift by half a wavelength: M(x + lambda/2) = -M(x), so the same contact state at -M_hat
    for (int n = 1; n <= basis_.harmonics(); n += 2)
    {
      s.A(n - 1) = -s.A(n - 1);
      s.B(n - 1) = -s.B(n - 1);
      s.C(n - 1) = -s.C(n - 1);
      s.D(n - 1) = -s.D(n - 1);
    }
    s.b -= half;
    s.c += half;
    s.moment_amplitude = -s.moment_amplitude;
  }
  if (s.full_contact)
  {
    NormalSolution f = solve_full_contact(false, 0.0, moment);
    if (consistency_violation(f) < 1e-9)
      return f;
    throw NotConverged("normal contact: full contact state is not consistent", {});
  }
  NormalSolution result = run(s);
  result.candidate_states = roots;
  return result;
}

NormalSolution NormalContactModel::solve() const
{
  const OperatingPoint &op = scene_.operating_point;
  return op.stator_amplitude_m ? solve_for_amplitude(*op.stator_amplitude_m) : solve_for_moment(*op.moment_amplitude_n);
}

double NormalContactModel::consistency_violation(const NormalSolution &s) const
{
  const ContactCheck c = check_contact(s);
  return std::max(c.tension, c.penetration);
}

NormalContactModel::ContactCheck NormalContactModel::check_contact(const NormalSolution &s) const
{
  // Sample the wavelength: inside the zone F_N must not pull; outside, the stator must not
  // penetrate the layer surface, which relaxes from its exit compression with d_z/k_z.
  const double lambda = wavelength();
  const double scale  = d_.k_z * std::max(d_.static_compression, amplitude_scale() * 1e-3);
  const Eigen::VectorXd g = gap_coefficients(s), f = normal_force_coefficients(s);
  const int    samples = 16 * basis_.harmonics() + 64;
  const double tau = damping_scale_ * d_.d_z / d_.k_z; // relaxation time of the layer
  Eigen::VectorXd phi;
  basis_.values(-s.b, phi);
  const double g_exit = g.dot(phi);
  ContactCheck worst{0.0, 0.0};
  for (int i = 0; i <= samples; ++i)
  {
    if (s.full_contact)
    {
      basis_.values(-0.5 * lambda + lambda * i / samples, phi);
      worst.tension = std::max(worst.tension, -f.dot(phi) / scale);
      continue;
    }
    const double len = s.b + s.c;
    if (i < samples / 2)
    {
      const double x = -s.b + len * (i + 0.5) / (samples / 2);
      basis_.values(x, phi);
      worst.tension = std::max(worst.tension, -f.dot(phi) / scale);
    }
    else
    {
      const double dist = (lambda - len) * (i - samples / 2 + 0.5) / (samples - samples / 2 + 1);
      basis_.values(-s.b - dist, phi);
      const double t = dist / std::abs(d_.v_d);
      const double layer = tau > 0 ? g_exit * std::exp(-t / tau) : 0.0;
      worst.penetration = std::max(worst.penetration, (g.dot(phi) - layer) * d_.k_z / scale);
    }
  }
  return worst;
}

double NormalContactModel::relaxation_residual(const NormalSolution &s) const
{
  if (s.full_contact)
    return 0.0;
  const double tau = damping_scale_ * d_.d_z / d_.k_z;
  if (tau <= 0)
    return 0.0;
  return std::exp(-(wavelength() - s.b - s.c) / std::abs(d_.v_d) / tau);
}
} // namespace usm::reduced
