// The reduced normal-contact model (Sec. 3.3): its unknowns and their packing, the fields they
// give (stator, rotor, gap, F_N of eqs. 40-41) and the checks of a solution.
#include <usm/admissibility.hpp>
#include <usm/derived.hpp>
#include <usm/reduced/normal_contact.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace usm::reduced
{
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

double NormalContactModel::stator_peak(const NormalSolution &s) const
{
  const int n = 8 * s.harmonics() + 64;
  double    peak = 0.0;
  for (int i = 0; i < n; ++i)
    peak = std::max(peak, std::abs(stator(s, wavelength() * (double(i) / n - 0.5))));
  return peak;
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
