#include <usm/roots.hpp>
#include <usm/reduced/studies.hpp>

#include <boost/math/tools/roots.hpp>
#include <fmt/format.h>

#include <cmath>

namespace usm::reduced
{
OperatingPointResult solve_operating_point(const Scene &scene, const int harmonics, const double rotor_speed,
                                           const NormalSolution *guess)
{
  Scene sc = scene;
  sc.operating_point.rotor_speed_m_s = rotor_speed;
  NormalContactModel model(sc, harmonics);
  const OperatingPoint &op = sc.operating_point;
  auto solve_normal = [&](const NormalSolution *g) {
    if (op.stator_amplitude_m)
      return model.solve_for_amplitude(*op.stator_amplitude_m, g);
    return model.solve_for_moment(*op.moment_amplitude_n, g);
  };
  OperatingPointResult r;
  r.rotor_speed_m_s = rotor_speed;
  r.normal = solve_normal(guess);
  r.tangential = TangentialContactModel(model, r.normal, rotor_speed).solve();
  if (!(sc.reduced && sc.reduced->coupled))
    return r;

  // Coupled mode: the (h/2) F_T' terms of the beam equations, iterated to a fixed point.
  const double lambda = sc.motor.wavelength_m;
  for (int it = 1; it <= 100; ++it)
  {
    model.set_tangential_projection(r.tangential.projection);
    const NormalSolution previous = r.normal;
    const double         f_prev   = r.tangential.motor_force;
    r.normal     = solve_normal(&previous);
    r.tangential = TangentialContactModel(model, r.normal, rotor_speed).solve();
    r.coupling_iterations = it;
    const double change = std::max(std::abs(r.normal.b - previous.b), std::abs(r.normal.c - previous.c)) / lambda;
    const double f_change = std::abs(r.tangential.motor_force - f_prev) / sc.motor.axial_force_n;
    if (change < 1e-12 && f_change < 1e-11)
      return r;
  }
  throw NotConverged("coupled mode: the normal/tangential fixed-point iteration did not converge in 100 steps", {});
}

double no_load_speed(const std::function<double(double)> &force_at_speed, const double speed_estimate)
{
  // F_motor > 0 at stall; the rotor runs with v_r < 0. Walk out until the force changes sign.
  const double f0 = force_at_speed(0.0);
  if (!(f0 > 0))
    throw std::runtime_error(fmt::format("no-load speed: the motor force at stall is {:.4g} N (not driving)", f0));
  double v_prev = 0.0, f_prev = f0;
  for (int i = 1; i <= 200; ++i)
  {
    const double v = speed_estimate * 0.1 * i, f = force_at_speed(v);
    if (f <= 0)
    {
      return bracketed_root(force_at_speed, v, f, v_prev, f_prev, 1e-13 * std::abs(speed_estimate));
    }
    v_prev = v;
    f_prev = f;
  }
  throw std::runtime_error("no-load speed: the motor force does not vanish up to 20x the pure-stick estimate");
}

namespace
{
/// Pure-stick no-load speed of a normal state (App. B, derived from eqs. (45), (48) with d = 0,
/// rigid rotor, u_c(c) = 0, int u_c = 0): v_r = -h_s v_w [w_s(c) - w_s(-b) - (b + c) w_s'(c)] / (b + c)^2.
double pure_stick_speed(const NormalContactModel &m, const NormalSolution &s)
{
  const double len = s.b + s.c, hs = m.scene().motor.stator.height_m;
  const double v_w = 2.0 * M_PI * s.frequency_hz / m.basis().wave_number();
  return -hs * v_w * (m.stator(s, s.c) - m.stator(s, -s.b) - len * m.stator(s, s.c, 1)) / (len * len);
}
} // namespace

SpeedForceCurve speed_force_curve(const Scene &scene, const int harmonics, const int points, const double beyond)
{
  NormalContactModel model(scene, harmonics);
  const NormalSolution normal = model.solve();
  const bool per_speed = scene.reduced && (scene.reduced->normal_at_rotor_speed || scene.reduced->coupled);
  NormalSolution last = normal;
  auto operating = [&](const double v) {
    if (!per_speed)
      return TangentialContactModel(model, normal, v).solve();
    OperatingPointResult r = solve_operating_point(scene, harmonics, v, &last);
    last = r.normal;
    return r.tangential;
  };
  auto force = [&](const double v) { return operating(v).motor_force; };
  SpeedForceCurve curve;
  if (normal.full_contact)
    throw std::runtime_error("speed-force: full contact (alpha = 1); the marching of Sec. 3.4 needs an entry point");
  const double estimate = pure_stick_speed(model, normal);
  curve.drives_at_stall = force(0.0) > 0;
  // without a driving force at stall there is no no-load speed; the curve then spans the
  // pure-stick estimate
  curve.no_load_speed_m_s = curve.drives_at_stall ? no_load_speed(force, estimate) : NAN;
  const double range = curve.drives_at_stall ? curve.no_load_speed_m_s : estimate;
  for (int i = 0; i < points; ++i)
  {
    const double v = beyond * range * i / (points - 1);
    const TangentialSolution t = operating(v);
    curve.points.add({v, t.motor_force, static_cast<double>(t.zones.size())});
    if (i == 0)
      curve.stall_force_n = t.motor_force;
  }
  return curve;
}

double linearised_frequency_hz(const Scene &scene, const double alpha)
{
  const Derived d = derive(scene);
  const double  k4 = std::pow(d.k, 4);
  const double  share = alpha + std::sin(2.0 * M_PI * alpha) / (2.0 * M_PI);
  return std::sqrt((d.EI_s * k4 + scene.motor.stator.foundation_n_m2 + d.k_z * share) / d.rhoA_s) / (2.0 * M_PI);
}

ReferenceState reference_state(const Scene &scene, const int harmonics)
{
  const Scene sc = reference_state_scene(scene);
  NormalContactModel   model(sc, harmonics);
  const NormalSolution s = model.solve();
  if (s.full_contact)
    throw std::runtime_error("reference state: full contact at the reference amplitude; App. B needs a contact zone");
  ReferenceState r{};
  r.c_star_m        = s.c;
  r.w_s_at_c_star_m = model.stator(s, s.c);
  const double omega_ref = 2.0 * M_PI * sc.motor.reference_frequency_hz;
  r.v_r_ref_eq_b1   = sc.motor.stator.height_m * omega_ref * r.w_s_at_c_star_m / (2.0 * r.c_star_m);
  r.v_r_pure_stick  = std::abs(pure_stick_speed(model, s));
  auto force = [&](double v) { return TangentialContactModel(model, s, v).solve().motor_force; };
  r.stall_force_n     = force(0.0);
  r.no_load_speed_m_s = no_load_speed(force, -r.v_r_pure_stick);

  const Derived d = derive(sc);
  const double  k4 = std::pow(d.k, 4), ks = sc.motor.stator.foundation_n_m2, kr = sc.motor.rotor.foundation_n_m2;
  r.f_free_hz       = std::sqrt((d.EI_s * k4 + ks) / d.rhoA_s) / (2 * M_PI);
  r.f_full_rigid_hz = std::sqrt((d.EI_s * k4 + ks + d.k_z) / d.rhoA_s) / (2 * M_PI);
  // two degrees of freedom (first harmonic of stator and rotor, coupled by k_z), v_r = 0
  const double a = d.EI_s * k4 + ks + d.k_z, b = d.EI_r * k4 + kr + d.k_z;
  const double ms = d.rhoA_s, mr = d.rhoA_r;
  const double tr = a / ms + b / mr, det = (a * b - d.k_z * d.k_z) / (ms * mr);
  const double disc = std::sqrt(std::max(0.0, tr * tr / 4 - det));
  r.f_full_flexible_low_hz  = std::sqrt(tr / 2 - disc) / (2 * M_PI);
  r.f_full_flexible_high_hz = std::sqrt(tr / 2 + disc) / (2 * M_PI);
  return r;
}
} // namespace usm::reduced
