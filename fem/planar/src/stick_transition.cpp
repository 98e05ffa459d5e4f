// The upstream end of an interface node's segment and the stick/slip transition inside it
// (fem/planar, stage 3, formulation §5): where the stick recurrence starts from (the next node
// upstream, or the entry C), and, where the material arrives there still slipping, the slip path
// followed to the point where its stick trial meets mu F_N (resume_stick), so that the transition
// is not snapped to a node (docs/noload_mesh_order.md).
#include "planar_model.h"
#include "polynomials.h"

#include <usm/roots.hpp>

#include <algorithm>
#include <cmath>

namespace usm::fem::planar
{
PlanarModel::UpstreamEnd PlanarModel::upstream_end(const PairState &ps, const InterfaceNode &node) const
{
  UpstreamEnd ue;
  ue.t = node.t_up;
  if (poly(ps.cc, node.t_up) <= 0) // the compression's root C inside the segment (not a touch)
    for (double t : simple_roots_in_unit_interval(ps.cc))
      if (t > node.t + 1e-12 && t < node.t_up)
      {
        ue.t = t, ue.entry = true;
        break;
      }
  std::vector<double> dq;
  kinematic_rows(ps, ue.t, ue.dA, dq);
  ue.A = pair_dot(ps, ue.dA) - now.v_r * (ps.x0 + ue.t * ps.dx);
  if (ue.entry) // dx_e/dU = -dx (dc/dU) / c'(t_e), and dA/dx_e = v_rel of stick at x_e
  {
    std::vector<double> phi, dphi;
    compression_rows(ps, ue.t, phi, dphi);
    const double slope = dpoly(ps.cc, ue.t), vrel_e = pair_dot(ps, dq) - now.v_r;
    for (unsigned int k = 0; k < ps.l.size(); ++k)
      ue.dA[k] += vrel_e * (-ps.dx * phi[k] / slope);
  }
  return ue;
}

RelaxedSlip relaxed_slip(const double Delta, const double ell, const double f0, const double f1, const double g0)
{
  RelaxedSlip r;
  if (!(ell > 0)) // no dashpot: F_T = k_t g at once (E = beta = 0)
  {
    r.g = f1;
    return r;
  }
  const double x = Delta / ell;
  double       dbeta_dx; // beta = (1 - e^-x) / x
  r.E = std::exp(-x);
  if (x < 1e-4) // series: 1 - E and E - beta cancel
  {
    r.beta   = 1 - x / 2 + x * x / 6 - x * x * x / 24;
    dbeta_dx = -0.5 + x / 3 - x * x / 8;
  }
  else
  {
    r.beta   = -std::expm1(-x) / x;
    dbeta_dx = (r.E - r.beta) / x;
  }
  r.g = f1 * (1 - r.beta) + f0 * (r.beta - r.E) + g0 * r.E;
  const double dbeta = dbeta_dx / ell, dE = -r.E / ell;
  r.dg_dDelta = -f1 * dbeta + f0 * (dbeta - dE) + g0 * dE;
  return r;
}

double PlanarModel::stick_relative_velocity(const PairState &ps, const double t, std::vector<double> &q,
                                            std::vector<double> &dq) const
{
  kinematic_rows(ps, t, q, dq);
  return pair_dot(ps, dq) - now.v_r;
}

double PlanarModel::stick_relative_velocity_slope(const PairState &ps, const double t) const
{
  std::vector<double> q, dq;
  const double        h = 1e-7, t1 = std::min(t + h, 1.0), t0 = std::max(t - h, 0.0);
  return (stick_relative_velocity(ps, t1, q, dq) - stick_relative_velocity(ps, t0, q, dq)) / (t1 - t0);
}

bool PlanarModel::resume_stick(const PairState &ps, const InterfaceNode &node, const double g_e, UpstreamEnd &ue) const
{
  // The material arrives at the upstream end t_e slipping when its stick trial there, with the g it
  // carries, exceeds mu F_N. It slips on, g relaxing along the path s = x_e - x as in the slip
  // node equation (k_t g + d_t v_d g' = sign mu F_N, F linear between x_e and x), until the stick
  // trial T_s(t) = k_t g_s(t) + d_t v_rel0(t) meets the bound at t_r; from there it sticks. The
  // node equation and F_T then carry stick from t_r with g = g_s(t_r) instead of from t_e (which
  // snapped the transition to the node: an error in g of the order of the distance from t_r to
  // t_e, carried through the whole stick zone). At t_r the slip and stick rates agree, so g is
  // continuous in U when t_r reaches either end. Needs a damped layer (ell > 0).
  if (!(d_t > 0) || ue.resumed)
    return false;
  const double k_t = now.slip_penalty, v_d_now = now.v_d;
  const double ell = std::abs(v_d_now) * d_t / k_t;
  const double t_e = ue.t, v_r = now.v_r, dx = ps.dx;
  const unsigned int n = ps.l.size();
  std::vector<double> q, dq, dFN, phi, dphi;
  auto vrel0_at = [&](double t) { return stick_relative_velocity(ps, t, q, dq); }; // leaves q, dq at t
  double F0 = 0;
  normal_force_at(ps, t_e, F0, dFN);
  if (ue.entry) // F_N at C (eq. 41), the element's polynomial there
    F0 = std::max(0.0, poly(ps.ff, t_e));
  const double T_e = k_t * g_e + d_t * vrel0_at(t_e);
  if (!(std::abs(T_e) > mu * F0))
    return false;
  const int    sg = T_e > 0 ? 1 : -1;
  const double f0 = sg * mu * F0 / k_t;
  // the slip path from t_e to t < t_e, and F_N at t
  auto slip_to = [&](double t, double &F1) {
    F1 = std::max(0.0, poly(ps.ff, t));
    return relaxed_slip(std::max(0.0, (t_e - t) * dx), ell, f0, sg * mu * F1 / k_t, g_e);
  };
  auto phi_at = [&](double t) {
    double       F1;
    const double g = slip_to(t, F1).g;
    return sg * (k_t * g + d_t * vrel0_at(t)) - mu * F1;
  };
  const double phi_j = phi_at(node.t);
  double       t_r   = node.t; // slip through the segment: the slip path to the node itself
  if (phi_j < 0)
  {
    const double phi_e = sg * T_e - mu * F0;
    t_r = bracketed_root(phi_at, node.t, phi_j, t_e, phi_e, 1e-13, 200);
  }
  // the slip path at t_r and its derivatives
  double            F1;
  const RelaxedSlip path = slip_to(t_r, F1);
  const double      g = path.g, E = path.E, beta = path.beta, dg_dDelta = path.dg_dDelta;
  // rows of F_N at t_r and at t_e (with the motion of C, as the slip node equation)
  std::vector<double> dF1(n, 0.0), dF0(n, 0.0), dte(n, 0.0);
  {
    double F;
    normal_force_at(ps, t_r, F, dF1);
  }
  if (ue.entry)
  {
    compression_rows(ps, t_e, phi, dphi);
    const double slope_e = dpoly(ps.cc, t_e);
    for (unsigned int k = 0; k < n; ++k)
      dte[k] = slope_e != 0 ? -phi[k] / slope_e : 0.0;
  }
  if (F0 > 0)
  {
    compression_rows(ps, t_e, phi, dphi);
    const double dF0_dt = ue.entry ? dpoly(ps.ff, t_e) : 0.0;
    for (unsigned int k = 0; k < n; ++k)
      dF0[k] = force_row(ps, k, phi, dphi) + dF0_dt * dte[k];
  }
  // partials of g at fixed t_r: U (through F_N at both ends and, at C, the path length), g_e
  std::vector<double> dg(n);
  for (unsigned int k = 0; k < n; ++k)
    dg[k] = (1 - beta) * sg * mu * dF1[k] / k_t + (beta - E) * sg * mu * dF0[k] / k_t + dg_dDelta * dx * dte[k];
  const double dg_dge = E;
  const double dg_dt  = (1 - beta) * sg * mu * (F1 > 0 ? dpoly(ps.ff, t_r) : 0.0) / k_t - dg_dDelta * dx;
  // A = Q(t_r) - v_r x_r and G = g - A / v_d, the stick trial's constant from t_r on
  const double vr0 = vrel0_at(t_r); // leaves q, dq at t_r
  std::vector<double> qr = q, dqr = dq;
  const double A_r = pair_dot(ps, qr) - v_r * (ps.x0 + t_r * dx);
  const double dG_dt = dg_dt - dx * vr0 / v_d_now;
  // the motion of t_r (a root of phi inside the segment): dt_r = -(dphi/dU) / (dphi/dt)
  std::vector<double> dtr(n, 0.0);
  double              dtr_dge = 0;
  if (t_r > node.t && t_r < t_e)
  {
    const double dvrel_dt = stick_relative_velocity_slope(ps, t_r);
    const double phi_t    = sg * (k_t * dg_dt + d_t * dvrel_dt) - mu * (F1 > 0 ? dpoly(ps.ff, t_r) : 0.0);
    if (phi_t != 0)
    {
      for (unsigned int k = 0; k < n; ++k)
        dtr[k] = -(sg * (k_t * dg[k] + d_t * dqr[k]) - mu * dF1[k]) / phi_t;
      dtr_dge = -sg * k_t * dg_dge / phi_t;
    }
  }
  ue.resumed   = true;
  ue.t_slip    = t_e;
  ue.slip_sign = sg;
  ue.t         = t_r;
  ue.g         = g;
  ue.A         = A_r;
  ue.dg_up     = ue.entry ? 0.0 : dg_dge + dG_dt * dtr_dge;
  ue.dA.assign(n, 0.0);
  for (unsigned int k = 0; k < n; ++k) // dA_eff = -v_d dG/dU: the stick trial k_t (G + (Q - v_r x) / v_d)
    ue.dA[k] = -v_d_now * (dg[k] - qr[k] / v_d_now + dG_dt * dtr[k]);
  return true;
}

bool PlanarModel::stick_then_slip(const PairState &ps, const InterfaceNode &node, const UpstreamEnd &ue, const double g_up,
                                  const int s, StickThenSlip &out) const
{
  // The node's stick trial exceeds mu F_N, but at the upstream end t_e the material still sticks
  // (|T(t_e)| <= mu F_N there). It sticks down to t_s, the root of h(t) = s T(t) - mu F_N(t) in
  // (t_j, t_e), with g = G(t) = g_up + (Q(t) - v_r x(t) - A_e) / v_d, and slips from t_s to the node:
  // g_j = f1 (1 - beta) + f_s (beta - E) + G(t_s) E, f = s mu F_N / k_t, over Delta = x_s - x_j. As
  // the margin at the node passes through zero, t_s reaches t_j and g_j the stick value; as the
  // margin at t_e does, t_s reaches t_e and g_j the whole-segment slip value: no jump in R.
  if (!(d_t > 0) || ue.resumed)
    return false;
  const double k_t = now.slip_penalty, v_d = now.v_d, v_r = now.v_r, dx = ps.dx, t_e = ue.t;
  const double ell = std::abs(v_d) * d_t / k_t;
  const unsigned int n = ps.l.size();
  std::vector<double> q, dq, F_rows;
  auto F_at = [&](double t) { // F_N as the slip node equation takes it (at C: the element's value, eq. 41)
    double F = 0;
    normal_force_at(ps, t, F, F_rows);
    if (ue.entry && t == t_e)
      F = std::max(0.0, poly(ps.ff, t_e));
    return F;
  };
  auto h = [&](double t) { return s * stick_trial(ps, ue, g_up, t, q, dq) - mu * F_at(t); };
  const double h_e = h(t_e), h_j = h(node.t);
  if (!(h_e <= 0 && h_j > 0)) // arrives slipping (or a trial of the other sign): the whole segment slips
    return false;
  const double t_s = bracketed_root(h, node.t, h_j, t_e, h_e, 1e-13, 200);
  // values at t_s and at the node
  const double              Delta = (t_s - node.t) * dx;
  const double              F_s   = F_at(t_s);
  const std::vector<double> dF_s  = F_rows; // normal_force_at's rows at t_s
  const double              vr_s  = stick_relative_velocity(ps, t_s, q, dq); // leaves q, dq at t_s
  const std::vector<double> q_s = q, dq_s = dq;
  const double G_s = g_up + (pair_dot(ps, q_s) - v_r * (ps.x0 + t_s * dx) - ue.A) / v_d;
  double              F_1 = 0;
  std::vector<double> dF_1;
  normal_force_at(ps, node.t, F_1, dF_1);
  const RelaxedSlip path = relaxed_slip(Delta, ell, s * mu * F_s / k_t, s * mu * F_1 / k_t, G_s);
  const double      E = path.E, beta = path.beta, dg_dDelta = path.dg_dDelta;
  out.t = t_s;
  out.g = path.g;
  // partials at fixed t_s, then the motion of t_s (a root of h): dt_s = -(dh/dU) / (dh/dt)
  const double dF_s_dt   = F_s > 0 ? dpoly(ps.ff, t_s) : 0.0;
  const double dG_dt     = dx * vr_s / v_d;
  const double dg_dt     = (beta - E) * s * mu * dF_s_dt / k_t + E * dG_dt + dg_dDelta * dx;
  double       dh_dt     = 0;
  dh_dt = s * (k_t * dG_dt + d_t * stick_relative_velocity_slope(ps, t_s)) - mu * dF_s_dt;
  out.dg.assign(n, 0.0);
  const double dts_dgup = dh_dt != 0 ? -s * k_t / dh_dt : 0.0;
  for (unsigned int k = 0; k < n; ++k)
  {
    const double dG_dU  = (q_s[k] - ue.dA[k]) / v_d;
    const double dh_dU  = s * (k_t * dG_dU + d_t * dq_s[k]) - mu * dF_s[k];
    const double dts_dU = dh_dt != 0 ? -dh_dU / dh_dt : 0.0;
    out.dg[k] = (1 - beta) * s * mu * dF_1[k] / k_t + (beta - E) * s * mu * dF_s[k] / k_t + E * dG_dU + dg_dt * dts_dU;
  }
  out.dg_up = E + dg_dt * dts_dgup;
  return true;
}
} // namespace usm::fem::planar
