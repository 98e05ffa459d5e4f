// Tangential contact of the annular model (issue 14): at every radial station the layer's tip
// displacement xi = (xi_theta, xi_r) relative to the rotor ring is transported with the layer
// material, which crosses the wave frame at dtheta~/dt = -(Omega / n_w - omega_r) and so enters
// each zone at its upper end. Stick: the tip moves with the stator surface,
//   dxi/dt = v_s - v_r,  v_s = -(Omega / n_w) du/dtheta~ (both components), v_r = (omega_r r, 0);
// the layer's force on the rotor is F_T = k_t xi + d_t dxi/dt (eq. 43 per unit area). Slip:
// |F_T| = mu F_N, projected on the Coulomb circle along the trial force (backward-Euler radial
// return, so the slip velocity is parallel to F_T and the friction power F_T . s is >= 0).
// The march takes the stator's surface as given; feeding F_T back (solve_coupled, coupled.cpp)
// iterates it with the normal solve. Torque T = n_w int int r F_T,theta r dr dtheta~.
// Power, ring total and time average: the stator surface delivers F_N dg/dt + F_T . v_s; the
// layer dissipates d_n (dg/dt)^2, d_t |dxi/dt|^2 and F_T . s in slip, carries the elastic energy
// it still holds at the zone's exit away (convected) and passes F_T . v_r = T omega_r to the rotor.
#include "annular_internal.h"

#include <algorithm>
#include <cmath>

namespace usm::fem
{
AnnularTangentialState AnnularModel::solve_tangential(const AnnularNormalState &s, const double omega_r,
                                                      const bool keep_maps) const
{
  const Impl &I = *impl;
  const AnnularProblem &p = I.problem;
  const unsigned int S = I.radii.size(), M = s.harmonics, B = 2 * M + 1;
  const double Om = p.omega, nw = p.n_waves, mu = p.friction_coefficient;
  const double kt = p.tangential_stiffness_pa_m, dt_ = p.tangential_damping_pa_s_m;
  const double kn = p.normal_stiffness_pa_m, dn = p.normal_damping_pa_s_m;
  const double beta = Om / nw - omega_r; // the layer's angular speed through the wave frame (backwards)
  if (!(beta > 0))
    throw std::invalid_argument("annular model: the rotor is faster than the wave (omega_r >= Omega / n_w)");

  AnnularTangentialState out;
  out.rotor_speed_rad_s = omega_r;
  double F_N_max = 0, slip_w = 0, all_w = 0, Fr_abs = 0, F_abs = 0;
  std::vector<double> gx, gw;
  gauss_legendre(2 * M + 24, gx, gw);
  if (keep_maps)
    out.slip_map.assign(S, {});
  // F_T's projections are what solve_coupled feeds back; nothing reads them otherwise
  const bool project = p.tangential_feedback;
  if (project)
  {
    out.traction.theta.assign(S, std::vector<double>(B, 0.0));
    out.traction.r = out.traction.theta;
  }
  for (unsigned int j = 0; j < S; ++j)
  {
    const double r = I.radii[j], W = I.weights[j], vr = omega_r * r;
    const Eigen::Map<const Eigen::VectorXd> uz(s.u_z[j].data(), B), ur(s.u_r[j].data(), B),
      ut(s.u_theta[j].data(), B);
    Eigen::VectorXd v, d;
    for (const auto &[a, b] : s.segments[j])
    {
      // normal part, exactly on the segment: F_N dg/dt and d_n (dg/dt)^2, dg/dt = -Omega dg/dphi
      double FN_int = 0;
      for (unsigned int q = 0; q < gx.size(); ++q)
      {
        const double phi = 0.5 * (a + b) + 0.5 * (b - a) * gx[q], wq = 0.5 * (b - a) * gw[q];
        trig_values(M, phi, v, d);
        const double g = uz.dot(v) - s.rotor_position_m, gdot = -Om * uz.dot(d);
        const double FN = kn * g + dn * gdot;
        FN_int += wq * FN;
        out.input_w += W * wq * FN * gdot;
        out.normal_dissipation_w += W * wq * dn * gdot * gdot;
      }
      // the elastic normal energy k g^2 / 2 is carried in at the upper end and out at the lower
      // one by the layer at its wave-frame speed Omega / n_w (the normal problem's, rotor at rest)
      auto gap = [&](double phi) { trig_values(M, phi, v, d); return uz.dot(v) - s.rotor_position_m; };
      if (b - a < 2 * M_PI)
        out.convected_w += W * Om * 0.5 * kn * (std::pow(gap(a), 2) - std::pow(gap(b), 2));
      out.coulomb_torque_n_m += mu * W * r * FN_int;

      // stick/slip march from the entry phi = b down to the exit phi = a
      const unsigned int N = p.theta_steps;
      const double dphi = (b - a) / N, dt = dphi / (nw * beta);
      double xt = 0, xr = 0, T_int = 0;
      for (unsigned int i = 1; i <= N; ++i)
      {
        const double phi = b - i * dphi;
        trig_values(M, phi, v, d);
        const double FN = std::max(0.0, kn * (uz.dot(v) - s.rotor_position_m) - dn * Om * uz.dot(d));
        F_N_max = std::max(F_N_max, FN);
        const double vst = -Om * ut.dot(d), vsr = -Om * ur.dot(d); // -(Omega/n_w) du/dtheta~
        // stick trial
        const double yt = xt + dt * (vst - vr), yr = xr + dt * vsr;
        double Ft = kt * yt + dt_ * (yt - xt) / dt, Fr = kt * yr + dt_ * (yr - xr) / dt;
        const double Fmag = std::hypot(Ft, Fr);
        double nt = yt, nr = yr;
        bool slip = false;
        if (Fmag > mu * FN)
        {
          slip = true;
          const double scale = Fmag > 0 ? mu * FN / Fmag : 0.0;
          Ft *= scale, Fr *= scale;
          nt = (Ft + dt_ * xt / dt) / (kt + dt_ / dt);
          nr = (Fr + dt_ * xr / dt) / (kt + dt_ / dt);
        }
        const double xdt = (nt - xt) / dt, xdr = (nr - xr) / dt;
        const double st = vst - vr - xdt, sr = vsr - xdr; // slip velocity, 0 in stick
        out.input_w += W * dphi * (Ft * vst + Fr * vsr);
        out.output_w += W * dphi * Ft * vr;
        out.slip_dissipation_w += W * dphi * (Ft * st + Fr * sr);
        out.tangential_dissipation_w += W * dphi * dt_ * (xdt * xdt + xdr * xdr);
        // backward Euler's own loss k_t |dxi|^2 / 2 per step: counted as the scheme's, O(dphi)
        T_int += dphi * Ft;
        for (unsigned int k = 0; project && k < B; ++k) // projections on 1 / (2 pi), cos / pi, sin / pi
        {
          const double c = dphi * v(k) / (k == 0 ? 2 * M_PI : M_PI);
          out.traction.theta[j][k] += c * Ft, out.traction.r[j][k] += c * Fr;
        }
        out.coulomb_violation = std::max(out.coulomb_violation, Fmag > 0 ? std::hypot(Ft, Fr) - mu * FN : 0.0);
        slip_w += slip ? W * dphi : 0.0;
        all_w += W * dphi;
        Fr_abs += W * dphi * std::abs(Fr);
        F_abs += W * dphi * std::hypot(Ft, Fr);
        if (keep_maps)
          out.slip_map[j].push_back(slip ? 1.0 : 0.0);
        xt = nt, xr = nr;
      }
      // elastic tangential energy still in the layer at the exit, carried away with it
      out.convected_w += W * nw * beta * 0.5 * kt * (xt * xt + xr * xr);
      out.torque_n_m += W * r * T_int;
    }
  }
  out.coulomb_violation /= std::max(mu * F_N_max, 1e-300);
  out.slip_fraction      = all_w > 0 ? slip_w / all_w : 0.0;
  out.radial_force_share = F_abs > 0 ? Fr_abs / F_abs : 0.0;
  const double sinks = out.normal_dissipation_w + out.tangential_dissipation_w + out.slip_dissipation_w +
                       out.convected_w + out.output_w;
  out.balance_relative = std::abs(out.input_w - sinks) / std::max(std::abs(out.input_w), 1e-300);
  return out;
}
} // namespace usm::fem
