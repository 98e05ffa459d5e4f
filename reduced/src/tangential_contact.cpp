#include <usm/admissibility.hpp>
#include <usm/reduced/tangential_contact.hpp>

#include <boost/math/tools/roots.hpp>
#include <fmt/format.h>

#include <cmath>

namespace usm::reduced
{
namespace
{
Eigen::VectorXd field_coefficients(const Eigen::VectorXd &cosines, const Eigen::VectorXd &sines, double mean)
{
  const int       n = static_cast<int>(cosines.size());
  Eigen::VectorXd v(2 * n + 1);
  v(0) = mean;
  for (int i = 1; i <= n; ++i)
  {
    v(TrigBasis::cos_index(i)) = cosines(i - 1);
    v(TrigBasis::sin_index(i)) = sines(i - 1);
  }
  return v;
}
} // namespace

TangentialContactModel::TangentialContactModel(const NormalContactModel &normal, const NormalSolution &state,
                                               const double rotor_speed)
  : normal_(normal), state_(state), v_r_(rotor_speed)
{
  const Scene &sc = normal.scene();
  d_   = derive(sc, state.frequency_hz, rotor_speed);
  mu_  = sc.motor.friction_coefficient;
  fn_  = normal.normal_force_coefficients(state);
  ws_  = field_coefficients(state.A, state.B, 0.0);
  wr_  = field_coefficients(state.C, state.D, state.w_r0);
  arm_r_ = 0.5 * sc.motor.rotor.height_m + sc.motor.layer.height_m;
  if (state.full_contact)
    throw std::invalid_argument("tangential contact: full contact (alpha = 1) has no entry point; "
                                "the marching of Sec. 3.4 does not apply");
}

double TangentialContactModel::normal_force(const double x) const
{
  Eigen::VectorXd phi;
  normal_.basis().values(x, phi);
  return fn_.dot(phi);
}

double TangentialContactModel::stator_surface_velocity(const double x) const
{
  Eigen::VectorXd phi, d1, d2;
  normal_.basis().values(x, phi, d1, d2);
  return 0.5 * normal_.scene().motor.stator.height_m * d_.v_w * ws_.dot(d2);
}

ZoneProfile TangentialContactModel::stick_profile(const double x0, const double u0) const
{
  // eq. (48): v_rel = 0 -> v_d u_c' = v_s - v_r - v_d (h_r/2 + h_c) w_r''
  const Eigen::MatrixXd &D = normal_.basis().derivative_matrix();
  ZoneProfile p;
  p.trig = (0.5 * normal_.scene().motor.stator.height_m * d_.v_w / d_.v_d) * (D * ws_) - arm_r_ * (D * wr_);
  p.trig(0) = 0.0;
  p.linear  = -v_r_ / d_.v_d;
  p.constant = 0.0;
  p.constant = u0 - u_value(p, x0, 0);
  return p;
}

ZoneProfile TangentialContactModel::slip_profile(const double x0, const double u0, const int sign) const
{
  // eq. (51): v_d d_x u' + k_x u = sign mu F_N; particular solution harmonic by harmonic (60),
  // homogeneous solution (53) decaying along the material path (v_d < 0).
  const int   N = normal_.basis().harmonics();
  const double k = normal_.basis().wave_number(), a = d_.v_d * d_.d_x, kx = d_.k_x, sm = sign * mu_;
  ZoneProfile p;
  p.trig = Eigen::VectorXd::Zero(2 * N + 1);
  p.constant = sm * fn_(0) / kx;
  for (int n = 1; n <= N; ++n)
  {
    const double q = n * k, fc = fn_(TrigBasis::cos_index(n)), fs = fn_(TrigBasis::sin_index(n));
    const double det = kx * kx + a * a * q * q;
    p.trig(TrigBasis::cos_index(n)) = sm * (kx * fc - a * q * fs) / det;
    p.trig(TrigBasis::sin_index(n)) = sm * (a * q * fc + kx * fs) / det;
  }
  if (d_.d_x > 0)
  {
    p.exp_rate      = -kx / a;
    p.exp_origin    = x0;
    p.exp_amplitude = 0.0;
    p.exp_amplitude = u0 - u_value(p, x0, 0);
  }
  return p;
}

double TangentialContactModel::u_value(const ZoneProfile &p, const double x, const int derivative) const
{
  Eigen::VectorXd phi, d1, d2;
  normal_.basis().values(x, phi, d1, d2);
  const double e = p.exp_amplitude != 0.0 ? p.exp_amplitude * std::exp(p.exp_rate * (x - p.exp_origin)) : 0.0;
  if (derivative == 0)
    return p.trig.tail(p.trig.size() - 1).dot(phi.tail(phi.size() - 1)) + p.linear * x + p.constant + e;
  return p.trig.tail(p.trig.size() - 1).dot(d1.tail(d1.size() - 1)) + p.linear + p.exp_rate * e;
}

double TangentialContactModel::zone_force(const Zone &z, const double x) const
{
  if (!z.stick)
    return z.sign * mu_ * normal_force(x); // eq. (50)
  return d_.k_x * u_value(z.u, x, 0) + d_.v_d * d_.d_x * u_value(z.u, x, 1); // eq. (49)
}

double TangentialContactModel::zone_relative_velocity(const Zone &z, const double x) const
{
  Eigen::VectorXd phi, d1, d2;
  normal_.basis().values(x, phi, d1, d2);
  const double v_s  = 0.5 * normal_.scene().motor.stator.height_m * d_.v_w * ws_.dot(d2);
  const double v_rb = d_.v_d * arm_r_ * wr_.dot(d2);
  return v_s - v_r_ - v_rb - d_.v_d * u_value(z.u, x, 1);
}

double TangentialContactModel::zone_end(const Zone &z, const double from) const
{
  const double lower = -state_.b;
  auto indicator = [&](const double x) {
    return z.stick ? mu_ * normal_force(x) - std::abs(zone_force(z, x)) // stick: f of Sec. 3.4
                   : z.sign * zone_relative_velocity(z, x);             // slip: sign(v_rel) kept
  };
  const double len = state_.b + state_.c;
  double h = std::min(len / 400.0, normal_.wavelength() / (40.0 * normal_.basis().harmonics()));
  if (d_.d_x > 0) // resolve the relaxation length |v_d| d_x / k_x of eq. (53)
    h = std::min(h, 0.25 * std::abs(d_.v_d) * d_.d_x / d_.k_x);
  double x_prev = from, f_prev = indicator(from);
  while (x_prev > lower)
  {
    const double x = std::max(lower, x_prev - h), f = indicator(x);
    if (f < 0.0 && f_prev >= 0.0)
    {
      boost::uintmax_t it = 200;
      const auto tol = [len](double a, double b) { return std::abs(a - b) < 1e-14 * len; };
      const auto root = boost::math::tools::toms748_solve(indicator, x, x_prev, f, f_prev, tol, it);
      return 0.5 * (root.first + root.second);
    }
    x_prev = x;
    f_prev = f;
  }
  return lower;
}

TangentialSolution TangentialContactModel::solve() const
{
  TangentialSolution t;
  const double lower = -state_.b, len = state_.b + state_.c;
  const double probe = 1e-7 * len;
  double x0 = state_.c, u0 = 0.0; // eq. (41)/(44): the layer enters undeformed
  for (int count = 0; x0 > lower; ++count)
  {
    if (count > 10000)
      throw NotConverged("tangential contact: more than 10000 stick/slip subzones; giving up", {});
    // Decide the state just downstream of x0 (eqs. 65, 66 at C; the indicator changes later).
    Zone z{true, 0, x0, lower, stick_profile(x0, u0)};
    const double xp = std::max(lower, x0 - probe);
    const double f  = mu_ * normal_force(xp) - std::abs(zone_force(z, xp));
    if (f < 0.0)
    {
      const int sign = zone_force(z, xp) >= 0 ? 1 : -1;
      z = Zone{false, sign, x0, lower, slip_profile(x0, u0, sign)};
    }
    z.downstream = zone_end(z, xp);
    const double end = z.downstream;
    t.zones.push_back(z);
    u0 = u_value(z.u, end, 0);
    x0 = end;
  }
  // transition points p_i (eq. 57): where the state changes; a subzone that restarts in the same
  // state (a probe decided within round-off) is not a transition
  std::vector<double> points{state_.c};
  for (std::size_t i = 0; i < t.zones.size(); ++i)
  {
    const bool last = i + 1 == t.zones.size();
    if (last || t.zones[i].stick != t.zones[i + 1].stick || t.zones[i].sign != t.zones[i + 1].sign)
      points.push_back(t.zones[i].downstream);
  }
  t.transition_points = points;

  for (const Zone &z : t.zones)
    t.force_integral += zone_integral(z);
  const int nw = normal_.scene().motor.n_waves;
  t.motor_force_eq45 = nw * t.force_integral;
  t.motor_force      = -t.motor_force_eq45;
  {
    // |F_T| <= mu F_N pointwise, so |F_motor| <= mu n_w int F_N = mu F_axial (eqs. 43, 45)
    AdmissibilityCheck check(normal_.scene().checks);
    check.motor_force(t.motor_force, mu_, normal_.scene().motor.axial_force_n);
    if (!check.ok())
      throw NotConverged(check.message("tangential contact"), {});
  }

  // <F_T, phi_j> by composite Gauss-Legendre on each subzone (F_T is smooth inside a subzone)
  static const double gx[8] = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274, 0.6178762444026438,
                               0.7554044083550030, 0.8656312023878318, 0.9445750230732326, 0.9894009349916499};
  static const double gw[8] = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025, 0.1495959888165767,
                               0.1246289712555339, 0.0951585116824928, 0.0622535239386479, 0.0271524594117541};
  const TrigBasis &basis = normal_.basis();
  t.projection = Eigen::VectorXd::Zero(basis.size());
  Eigen::VectorXd phi;
  double piece = normal_.wavelength() / (8.0 * basis.harmonics());
  if (d_.d_x > 0)
    piece = std::min(piece, std::abs(d_.v_d) * d_.d_x / d_.k_x);
  for (const Zone &z : t.zones)
  {
    const double a = z.downstream, b = z.upstream;
    const int    m = std::max(1, static_cast<int>(std::ceil((b - a) / piece)));
    for (int j = 0; j < m; ++j)
    {
      const double lo = a + (b - a) * j / m, hi = a + (b - a) * (j + 1) / m, mid = 0.5 * (lo + hi), hw = 0.5 * (hi - lo);
      for (int q = 0; q < 8; ++q)
        for (const double sgn : {-1.0, 1.0})
        {
          const double x = mid + sgn * hw * gx[q];
          basis.values(x, phi);
          t.projection += (gw[q] * hw * zone_force(z, x)) * phi;
        }
    }
  }
  return t;
}

double TangentialContactModel::zone_integral(const Zone &z) const
{
  const TrigBasis &basis = normal_.basis();
  const double a = z.downstream, b = z.upstream;
  if (!z.stick)
    return z.sign * mu_ * fn_.dot(basis.integrals(a, b));
  const ZoneProfile &p = z.u;
  Eigen::VectorXd trig = p.trig;
  trig(0) = 0.0;
  const double int_u = trig.dot(basis.integrals(a, b)) + 0.5 * p.linear * (b * b - a * a) + p.constant * (b - a);
  // F_T = k_x u + v_d d_x u'
  return d_.k_x * int_u + d_.v_d * d_.d_x * (u_value(p, b, 0) - u_value(p, a, 0));
}

const Zone *TangentialContactModel::zone_at(const TangentialSolution &t, const double x) const
{
  for (const Zone &z : t.zones)
    if (x <= z.upstream && x >= z.downstream)
      return &z;
  return nullptr;
}

double TangentialContactModel::tangential_force(const TangentialSolution &t, const double x) const
{
  const Zone *z = zone_at(t, x);
  return z ? zone_force(*z, x) : 0.0;
}

double TangentialContactModel::layer_displacement(const TangentialSolution &t, const double x, const int derivative) const
{
  const Zone *z = zone_at(t, x);
  return z ? u_value(z->u, x, derivative) : 0.0;
}

double TangentialContactModel::relative_velocity(const TangentialSolution &t, const double x) const
{
  const Zone *z = zone_at(t, x);
  if (z)
    return zone_relative_velocity(*z, x);
  return stator_surface_velocity(x) - layer_surface_velocity(t, x);
}

double TangentialContactModel::layer_surface_velocity(const TangentialSolution &t, const double x) const
{
  Eigen::VectorXd phi, d1, d2;
  normal_.basis().values(x, phi, d1, d2);
  const Zone *z = zone_at(t, x);
  return v_r_ + d_.v_d * arm_r_ * wr_.dot(d2) + (z ? d_.v_d * u_value(z->u, x, 1) : 0.0);
}
} // namespace usm::reduced
