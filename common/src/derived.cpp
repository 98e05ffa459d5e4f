#include <usm/derived.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace usm
{
Derived derive(const Scene &scene)
{
  return derive(scene, scene.operating_point.frequency_hz, scene.operating_point.rotor_speed_m_s);
}

Derived derive(const Scene &scene, const double frequency_hz, const double rotor_speed_m_s)
{
  const MotorData &m = scene.motor;
  Derived d{};
  d.k     = 2.0 * M_PI / m.wavelength_m;
  d.omega = 2.0 * M_PI * frequency_hz;
  d.v_w   = d.omega / d.k;
  d.v_r   = rotor_speed_m_s;
  d.v_d   = d.v_r - d.v_w;
  d.omega_ref = 2.0 * M_PI * m.reference_frequency_hz;

  const LayerData &c = m.layer;
  d.shear_modulus_c = c.youngs_modulus_pa / (2.0 * (1.0 + c.poisson_ratio));
  const double k_z0 = m.contact_width_m * c.youngs_modulus_pa / c.height_m;
  const double k_x0 = m.contact_width_m * d.shear_modulus_c / c.height_m;
  d.theta_c = c.loss_tangent / d.omega_ref; // eq. (28): the same tan(delta) in both directions
  d.eta_c   = c.loss_tangent / d.omega_ref;
  d.k_z = k_z0;
  d.k_x = c.tangential_stiffness_factor * k_x0;
  d.d_z = c.normal_damping_factor * k_z0 * d.theta_c;
  d.d_x = d.k_x * d.eta_c;

  const StatorData &s = m.stator;
  d.EI_s   = s.effective_modulus_pa() * s.width_m * std::pow(s.height_m, 3) / 12.0;
  d.rhoA_s = s.density_kg_m3 * s.width_m * s.height_m;
  const RotorData &r = m.rotor;
  d.EI_r   = r.youngs_modulus_pa * r.width_m * std::pow(r.height_m, 3) / 12.0;
  d.rhoA_r = r.density_kg_m3 * r.width_m * r.height_m;

  d.p = m.axial_force_n / (m.n_waves * m.wavelength_m);
  d.static_compression = d.p / d.k_z;
  d.force_scale    = m.axial_force_n;
  d.pressure_scale = d.p;
  return d;
}
Scene reference_state_scene(const Scene &scene)
{
  Scene sc = scene;
  sc.motor.rotor.rigid                  = true;
  sc.motor.layer.loss_tangent           = 0.0; // d_x = d_z = 0
  sc.motor.layer.normal_damping_factor  = 0.0;
  sc.operating_point.frequency_hz       = sc.motor.reference_frequency_hz;
  sc.operating_point.rotor_speed_m_s    = 0.0;
  if (!sc.operating_point.stator_amplitude_m)
  {
    sc.operating_point.stator_amplitude_m = 2e-6; // App. B: M is adjusted to give 2 um
    sc.operating_point.moment_amplitude_n.reset();
  }
  if (sc.reduced)
  {
    sc.reduced->coupled               = false;
    sc.reduced->normal_at_rotor_speed = false;
  }
  return sc;
}
LameConstants lame_constants(const double E, const double nu, const bool plane_stress)
{
  const double mu     = E / (2 * (1 + nu));
  double       lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
  if (plane_stress)
    lambda = 2 * lambda * mu / (lambda + 2 * mu);
  return {lambda, mu};
}

double winkler_half_angle(const double kappa)
{
  if (kappa >= M_PI)
    return M_PI;
  double lo = 0.0, hi = M_PI;
  for (int i = 0; i < 200; ++i) // 200 halvings: the bracket ends at adjacent doubles
  {
    const double t = 0.5 * (lo + hi);
    (std::sin(t) - t * std::cos(t) < kappa ? lo : hi) = t;
  }
  return 0.5 * (lo + hi);
}
double cowper_shear_coefficient(const double nu) { return 10 * (1 + nu) / (12 + 11 * nu); }

double flexural_branch_omega2(const BeamSection &s, const double q, const BeamTheory theory)
{
  if (!(s.youngs_modulus_pa > 0 && s.shear_modulus_pa > 0 && s.shear_coefficient > 0 && s.density_kg_m3 > 0 && s.width_m > 0 &&
        s.height_m > 0 && s.foundation_n_m2 >= 0))
    throw std::invalid_argument("flexural branch: E, G, kappa, rho, b, h > 0 and k_s >= 0");
  const double A = s.width_m * s.height_m, I = s.width_m * std::pow(s.height_m, 3) / 12;
  const double EI = s.youngs_modulus_pa * I, rhoA = s.density_kg_m3 * A, rhoI = s.density_kg_m3 * I;
  const double K = s.shear_coefficient * s.shear_modulus_pa * A, q2 = q * q, ks = s.foundation_n_m2;
  switch (theory)
  {
    case BeamTheory::bernoulli_euler:
      return (EI * q2 * q2 + ks) / rhoA;
    case BeamTheory::rotary_inertia: // kappa G -> infinity: (E I q^4 + k_s) / (rho A + rho I q^2)
      return (EI * q2 * q2 + ks) / (rhoA + rhoI * q2);
    case BeamTheory::shear: // rho I -> 0: the bending stiffness in series with the shear stiffness
      return (ks + EI * q2 * q2 * K / (EI * q2 + K)) / rhoA;
    case BeamTheory::timoshenko:
    {
      // a X^2 - b X + c = 0 in X = omega^2; the lower root without cancellation
      const double a = rhoA * rhoI, b = rhoA * (EI * q2 + K) + rhoI * (K * q2 + ks), c = K * EI * q2 * q2 + ks * (EI * q2 + K);
      return 2 * c / (b + std::sqrt(std::max(b * b - 4 * a * c, 0.0)));
    }
  }
  throw std::invalid_argument("flexural branch: unknown beam theory");
}
} // namespace usm
