// Tangential contact (fem/planar, stage 3, formulation §5): the interface nodes, the stick/slip
// recurrence of the slip g from the entry C towards the exit B, F_T on the bodies integrated on
// sub-segments, and the tangential results (F_motor, surface speeds, subzones).
#include "planar_model.h"
#include "polynomials.h"

#include <usm/roots.hpp>

#include <deal.II/base/quadrature_lib.h>

#include <algorithm>
#include <functional>

namespace usm::fem::planar
{
void PlanarModel::kinematic_rows(const PairState &ps, const double t, std::vector<double> &q,
                                 std::vector<double> &dq) const
{
  // Q = -v_w u_x(stator top) - v_d u_x(layer bottom): int (dQ/dx - v_r) dx is the relative
  // tangential travel of stator surface and layer surface (formulation §2)
  const unsigned int nd = fe.n_dofs_per_cell(), n = ps.l.size();
  std::vector<double> v, dv;
  q.assign(n, 0.0), dq.assign(n, 0.0);
  basis_at(trx_top, t, v, dv);
  for (unsigned int k = 0; k < nd; ++k)
    q[k] = -now.v_w * v[k], dq[k] = -now.v_w * dv[k] / ps.dx;
  if (upper_mesh())
  {
    basis_at(trx_bottom, t, v, dv);
    for (unsigned int k = 0; k < nd; ++k)
      q[nd + k] = -now.v_d * v[k], dq[nd + k] = -now.v_d * dv[k] / ps.dx;
  }
}

double PlanarModel::pair_dot(const PairState &ps, const std::vector<double> &row) const
{
  double s = 0;
  for (unsigned int k = 0; k < ps.l.size(); ++k)
    s += row[k] * solution(ps.l[k]);
  return s;
}

void PlanarModel::make_interface_nodes()
{
  // Gauss-Lobatto points are FE_Q's support points for every degree (equidistant for p <= 2)
  const QGaussLobatto<1> gl(degree + 1);
  std::vector<std::pair<double, double>> tw;
  for (unsigned int q = 0; q < gl.size(); ++q)
    tw.emplace_back(gl.point(q)[0], gl.weight(q));
  std::sort(tw.begin(), tw.end());
  const unsigned int nd = fe.n_dofs_per_cell();
  auto local_ux = [&](double t, double eta) {
    for (unsigned int k = 0; k < nd; ++k)
      if (fe.system_to_component_index(k).first == 0 &&
          fe.unit_support_point(k).distance(Point<2>(t, eta)) < 1e-10)
        return k;
    throw std::logic_error("usm-fem planar: no u_x support point at an interface node");
  };
  const std::size_t np = contact_pairs.size();
  for (std::size_t p = 0; p < np; ++p)
  {
    const auto  &sc = contact_pairs[p].first;
    const double x0 = sc->vertex(0)[0], dx = sc->vertex(1)[0] - x0;
    const auto  &prev = contact_pairs[(p + np - 1) % np].first;
    const double dx_prev = prev->vertex(1)[0] - prev->vertex(0)[0];
    for (std::size_t q = 0; q + 1 < tw.size(); ++q)
    {
      InterfaceNode node;
      node.pair      = p;
      node.t         = tw[q].first;
      node.t_up      = tw[q + 1].first;
      node.x         = x0 + node.t * dx;
      node.weight    = tw[q].second * dx + (q == 0 ? tw.back().second * dx_prev : 0.0);
      node.ux_stator = local_ux(node.t, 1.0);
      node.ux_layer  = upper_mesh() ? local_ux(node.t, 0.0) : 0;
      nodes.push_back(node);
    }
  }
}

void PlanarModel::assemble_tangential(const bool with_jacobian, AssemblyResults &out)
{
  // replicated terms: with_jacobian on the first process only
  out.node_states.assign(nodes.size(), NodeState{});
  assemble_node_equations(with_jacobian, out.node_states);
  assemble_tangential_force(with_jacobian, out);
}

void PlanarModel::free_relaxation_row(const PairState &ps, const InterfaceNode &node, const std::size_t j,
                                      FullMatrix<double> &A, Vector<double> &r) const
{
  // Out of contact F_T = 0, and the layer's tip relaxes freely, k_t g + d_t v_d g' = 0, from the
  // upstream node, or, where the exit B lies inside the segment, from B, where the slip path
  // (eq. 50, F_N falling linearly to 0 at B) ends. As B crosses the node this is the slip node
  // equation with F_N(x_j) = 0, so R has no jump there and Newton can move the exit across a node
  // (g = 0 outside made R jump by g_j). Round the free part of the wavelength g falls to
  // exp(-(free length) / ell) g_B, zero to round-off, so the layer still enters undeformed (eq.
  // 41): the contact nodes do not read these g. Undamped (ell = 0): g = 0, as before.
  const std::size_t  up = (j + 1) % nodes.size();
  const unsigned int n = ps.l.size(), ig = n, iu = n + 1;
  const double       k_t = now.slip_penalty, v_d = now.v_d, w_g = slip_weight(), dx = ps.dx;
  const double       ell = std::abs(v_d) * d_t / k_t, g_j = solution(i_g0 + j), g_up = solution(i_g0 + up);
  double              F0 = 0, g = 0, dg_up = 0;
  std::vector<double> dF0, dg(n, 0.0);
  if (ell > 0 && now.contact && normal_force_at(ps, node.t_up, F0, dF0))
  { // B: the zone end nearest below the upstream node (a root of F_N, or of c where F_N = k_z c)
    double t_B = node.t, slope = 0;
    bool   of_force = false;
    for (const bool force : {false, true})
      if (!force || !continuum())
        for (double t : roots_in_unit_interval(force ? ps.ff : ps.cc))
          if (t > t_B && t < node.t_up)
            t_B = t, of_force = force;
    // the slip sign the node equation would take with the node in contact (its stick trial)
    std::vector<double> qj, dqj;
    const int s = stick_trial(ps, upstream_end(ps, node), g_up, node.t, qj, dqj) > 0 ? 1 : -1;
    const RelaxedSlip to_B = relaxed_slip((node.t_up - t_B) * dx, ell, s * mu * F0 / k_t, 0.0, g_up);
    const double      E2   = std::exp(-(t_B - node.t) * dx / ell);
    g     = E2 * to_B.g;
    dg_up = E2 * to_B.E;
    // B moves with U: dt_B/dU = -(d(poly)/dU) / poly'(t_B)
    std::vector<double> phi, dphi;
    double              dg_dtB = 0;
    if (t_B > node.t)
    {
      compression_rows(ps, t_B, phi, dphi);
      slope  = dpoly(of_force ? ps.ff : ps.cc, t_B);
      dg_dtB = -dx * E2 * (to_B.dg_dDelta + to_B.g / ell);
    }
    for (unsigned int k = 0; k < n; ++k)
    {
      const double row  = of_force ? force_row(ps, k, phi, dphi) : (phi.empty() ? 0.0 : phi[k]);
      const double dt_B = slope != 0 ? -row / slope : 0.0;
      dg[k] = E2 * (to_B.beta - to_B.E) * s * mu * dF0[k] / k_t + dg_dtB * dt_B;
    }
  }
  else if (ell > 0)
  { // free from the upstream node
    dg_up = std::exp(-(node.t_up - node.t) * dx / ell);
    g     = dg_up * g_up;
  }
  r(ig)     = w_g * (g_j - g);
  A(ig, ig) = w_g;
  A(ig, iu) = -w_g * dg_up;
  for (unsigned int k = 0; k < n; ++k)
    A(ig, k) = -w_g * dg[k];
}

void PlanarModel::assemble_node_equations(const bool with_jacobian, std::vector<NodeState> &node_states)
{
  const std::size_t  nn = nodes.size();
  const double       v_r = now.v_r, v_d = now.v_d, k_t = now.slip_penalty, w_g = slip_weight();
  std::vector<double> dFN, phi, dphi;
  for (std::size_t j = 0; j < nn; ++j)
  {
    const InterfaceNode &node = nodes[j];
    const std::size_t    up   = (j + 1) % nn;
    const PairState      ps   = pair_state(node.pair);
    const unsigned int   n = ps.l.size(), ig = n, iu = n + 1;
    std::vector<types::global_dof_index> l = ps.l;
    l.push_back(i_g0 + j);
    l.push_back(i_g0 + up);
    FullMatrix<double> A(n + 2, n + 2);
    Vector<double>     r(n + 2);
    NodeState         &st = node_states[j];
    st = NodeState{};
    const double g_j = solution(i_g0 + j);
    double       F_N = 0;
    const bool   in_contact = now.contact && normal_force_at(ps, node.t, F_N, dFN);
    st.F_N = F_N;
    if (!now.tangential)
    {
      r(ig)     = w_g * g_j;
      A(ig, ig) = w_g;
    }
    else if (!in_contact)
      free_relaxation_row(ps, node, j, A, r);
    else
    {
      auto dot = [&](const std::vector<double> &row) { return pair_dot(ps, row); };
      const UpstreamEnd ue = upstream_end(ps, node);
      const double      t_e = ue.t;
      const bool        entry = ue.entry;
      const double      g_up = entry ? 0.0 : solution(i_g0 + up);
      std::vector<double> qj, dqj;
      const double F_tr = stick_trial(ps, ue, g_up, node.t, qj, dqj); // leaves the rows at the node in qj, dqj
      // v_d (g_up - g_j) = int_{x_j}^{x_e} v_rel dx in stick: K = Q(x_e) - Q(x_j) - v_r (x_e - x_j)
      const double x_e = ps.x0 + t_e * ps.dx, Delta = x_e - node.x;
      const double K = ue.A - (dot(qj) - v_r * node.x);
      std::vector<double> dK(n);
      for (unsigned int k = 0; k < n; ++k)
        dK[k] = ue.dA[k] - qj[k];
      const double vrel0 = dot(dqj) - v_r; // v_rel with the layer tip at rest relative to the rotor
      st.margin = mu * F_N - std::abs(F_tr);
      UpstreamEnd rs = ue;
      if (st.margin >= 0 && resume_stick(ps, node, g_up, rs))
      { // stick from the point where the material arriving in slip sticks again (not from the
        // upstream end: that put an O(h) error into g at the slip -> stick transition, carried
        // through the whole stick zone)
        st.state  = 1;
        const double Kr = rs.A - (dot(qj) - v_r * node.x);
        r(ig)     = w_g * (g_j - rs.g + Kr / v_d);
        A(ig, ig) = w_g;
        if (!entry)
          A(ig, iu) = -w_g * rs.dg_up;
        for (unsigned int k = 0; k < n; ++k)
          A(ig, k) = w_g * (rs.dA[k] - qj[k]) / v_d;
        st.F_T = k_t * g_j + d_t * vrel0;
      }
      else if (st.margin >= 0)
      { // stick: v_rel = 0, eq. (48)
        st.state  = 1;
        r(ig)     = w_g * (g_j - g_up + K / v_d);
        A(ig, ig) = w_g;
        if (!entry)
          A(ig, iu) = -w_g;
        for (unsigned int k = 0; k < n; ++k)
          A(ig, k) = w_g * dK[k] / v_d;
        st.F_T = k_t * g_j + d_t * vrel0;
      }
      else
      { // slip, F_T = sign mu F_N (eq. 50); g from k_t g + d_t v_d g' = F_T along the material
        // path s = x_e - x: dg/ds = (F/k_t - g)/ell, ell = |v_d| d_t / k_t (the relaxation length
        // of eq. 53), integrated exactly with F linear between x_e and x_j, or, where the material
        // still sticks at x_e, from the point where its stick trial meets the bound (stick_then_slip)
        const int    s = F_tr > 0 ? 1 : -1;
        st.state       = s > 0 ? 2 : 3;
        StickThenSlip sts;
        if (stick_then_slip(ps, node, ue, g_up, s, sts))
        { // the material still sticks at the upstream end: stick down to sts.t, slip from there
          r(ig)     = w_g * (g_j - sts.g);
          A(ig, ig) = w_g;
          if (!entry)
            A(ig, iu) = -w_g * sts.dg_up;
          for (unsigned int k = 0; k < n; ++k)
            A(ig, k) = -w_g * sts.dg[k];
        }
        else
        { // the whole segment slips
          // slip force at the upstream end (F_N of this element there; at the entry point C the
          // damped layer starts with F_N = d_z dc/dt > 0, eq. 41)
          compression_rows(ps, t_e, phi, dphi);
          const double F0 = std::max(0.0, poly(ps.ff, t_e));
          const RelaxedSlip path = relaxed_slip(Delta, std::abs(v_d) * d_t / k_t, s * mu * F0 / k_t, s * mu * F_N / k_t, g_up);
          const double      E = path.E, beta = path.beta;
          r(ig)     = w_g * (g_j - path.g);
          A(ig, ig) = w_g;
          if (!entry)
            A(ig, iu) = -w_g * E;
          // at the entry point C the upstream end moves with U (dt_e/dU = -(dc/dU) / c'(t_e)): F0 is
          // F_N there (eq. 41) and the path length Delta enters E and beta
          const double slope_e = entry ? dpoly(ps.cc, t_e) : 0.0;
          const double dF0_dt  = entry && F0 > 0 ? dpoly(ps.ff, t_e) : 0.0;
          for (unsigned int k = 0; k < n; ++k)
          {
            const double dt_e = entry && slope_e != 0 ? -phi[k] / slope_e : 0.0;
            const double df1  = s * mu * dFN[k] / k_t;
            const double df0  = F0 > 0 ? s * mu * (force_row(ps, k, phi, dphi) + dF0_dt * dt_e) / k_t : 0.0;
            A(ig, k) = -w_g * (df1 * (1 - beta) + df0 * (beta - E) + path.dg_dDelta * ps.dx * dt_e);
          }
        }
        st.F_T = s * mu * F_N;
      }
      // v_rel on the segment, mean value: zero in stick by construction
      st.v_rel = (K - v_d * (g_up - g_j)) / Delta;
      st.sign  = st.state == 2 ? 1 : st.state == 3 ? -1 : 0;
    }
    if (with_jacobian)
      constraints.distribute_local_to_global(A, r, l, jacobian_matrix, residual);
    else
      constraints.distribute_local_to_global(r, l, residual);
  }
}

double PlanarModel::stick_trial(const PairState &ps, const UpstreamEnd &ue, const double g_e, const double t,
                               std::vector<double> &q, std::vector<double> &dq) const
{
  kinematic_rows(ps, t, q, dq);
  return now.slip_penalty * (g_e + (pair_dot(ps, q) - now.v_r * (ps.x0 + t * ps.dx) - ue.A) / now.v_d) +
         d_t * (pair_dot(ps, dq) - now.v_r);
}

std::vector<double> PlanarModel::tangential_cuts(const std::size_t j, const PairState &ps, const UpstreamEnd &ue,
                                                 const double g_e, std::vector<NodeState> &node_states) const
{
  const InterfaceNode &node = nodes[j];
  const std::size_t    up   = (j + 1) % nodes.size();
  NodeState           &sj   = node_states[j];
  std::vector<double>  cuts = {node.t, node.t_up};
  for (double t : roots_in_unit_interval(ps.cc))
    if (t > node.t && t < node.t_up)
      cuts.push_back(t);
  if (!continuum())
    for (double t : roots_in_unit_interval(ps.ff))
      if (t > node.t && t < node.t_up)
        cuts.push_back(t);
  // the kinks of F_T are the roots of T -+ mu F_N, polynomials of degree <= p in the cell's
  // coordinate: T's coefficients by interpolation at p + 1 points
  const unsigned int m = degree + 1;
  Vector<double>     Tc(m);
  {
    FullMatrix<double>  V(m, m);
    Vector<double>      Tv(m);
    std::vector<double> q, dq;
    for (unsigned int i = 0; i < m; ++i)
    {
      const double t = (i + 0.5) / m;
      for (unsigned int k = 0; k < m; ++k)
        V(i, k) = std::pow(t, k);
      Tv(i) = stick_trial(ps, ue, g_e, t, q, dq);
    }
    V.gauss_jordan();
    V.vmult(Tc, Tv);
  }
  if (ue.resumed)
  {
    cuts.push_back(ue.t);
    sj.x_transition = ps.x0 + ue.t * ps.dx;
  }
  for (int sign : {1, -1})
  {
    std::vector<double> c(std::max<std::size_t>(m, ps.ff.size()), 0.0);
    for (unsigned int k = 0; k < m; ++k)
      c[k] += Tc(k);
    for (std::size_t k = 0; k < ps.ff.size(); ++k)
      c[k] -= sign * mu * ps.ff[k];
    for (double t : roots_in_unit_interval(c))
      if (t > node.t && t < (ue.resumed ? ue.t : node.t_up)) // upstream of a resume point: slip
      {
        cuts.push_back(t);
        if (sj.state != 0 && node_states[up].state != 0 && sj.state != node_states[up].state)
          sj.x_transition = ps.x0 + t * ps.dx;
      }
  }
  std::sort(cuts.begin(), cuts.end());
  return cuts;
}

void PlanarModel::add_zone_end_terms(const PairState &ps, const std::array<double, 2> &ends, const std::vector<double> &c_roots,
                                     const std::function<double(double)> &force_at, FullMatrix<double> &A) const
{
  // Leibniz terms: an end of the sub-segment at a root of the compression (the zone end, the
  // entry C) moves with U, dt/dU = -(dc/dU) / c'(t); F_T does not vanish there when the layer
  // is damped (F_N = d_z dc/dt > 0 at C, eq. 41; stick: T = d_x v_rel, eq. 49). At the roots
  // of F_N and at the kinks of the projection F_T is continuous: no term.
  const unsigned int  nd = fe.n_dofs_per_cell(), n = ps.l.size();
  std::vector<double> phi, dphi, ux_s, dux_s, ux_l, dux_l;
  for (int side = 0; side < 2; ++side)
  {
    const double t_end = ends[side];
    if (std::find(c_roots.begin(), c_roots.end(), t_end) == c_roots.end())
      continue;
    const double slope = dpoly(ps.cc, t_end);
    if (slope == 0)
      continue;
    const double F_end = force_at(t_end);
    if (F_end == 0)
      continue;
    compression_rows(ps, t_end, phi, dphi);
    basis_at(trx_top, t_end, ux_s, dux_s);
    if (upper_mesh())
      basis_at(trx_bottom, t_end, ux_l, dux_l);
    const double c = now.coupling_scale * (side == 1 ? 1.0 : -1.0) * ps.dx * F_end; // d/dt_b int^{t_b} = +f
    for (unsigned int i = 0; i < nd; ++i)
      for (unsigned int k = 0; k < n; ++k)
      {
        A(i, k) += c * ux_s[i] * (-phi[k] / slope);
        if (upper_mesh())
          A(nd + i, k) -= c * ux_l[i] * (-phi[k] / slope);
      }
  }
}

void PlanarModel::assemble_tangential_force(const bool with_jacobian, AssemblyResults &out)
{
  // F_T(x) on each segment [x_j, x_up], integrated exactly on the sub-segments where F_N > 0 (the
  // zone boundaries inside an element, as for F_N). F_T is the Coulomb projection of the stick
  // trial carried from the segment's upstream end, F_T = proj_[-mu F_N, mu F_N] T(x) with
  // T(x) = k_t (g_e + (Q(x) - v_r x - A_e) / v_d) + d_t (Q'(x) - v_r): in stick the layer tip
  // follows the stator, in slip F_T = sign mu F_N. The projection agrees with the node equations
  // at both ends and puts a stick/slip change inside the segment where T meets the bound; so F_T
  // is continuous in x and in the unknowns (a segment switching state as a whole would make the
  // discrete Coulomb problem discontinuous; with the continuum layer's stiff tangential penalty the
  // states would cycle). The kinks are integration cuts; F_T is continuous there, so their motion
  // adds no Leibniz term to the Jacobian. The stator top receives -F_T e_x, the layer bottom
  // +F_T e_x (eq. 23).
  const unsigned int nd = fe.n_dofs_per_cell();
  const std::size_t  nn = nodes.size();
  const double       v_d = now.v_d, k_t = now.slip_penalty, coupling_scale = now.coupling_scale;
  const QGauss<1> seg_quad(degree + 2);
  std::vector<NodeState> &node_states = out.node_states;
  double &tangential_integral = out.tangential_integral, &tangential_stator_power = out.tangential_stator_power;
  tangential_integral = tangential_stator_power = 0;
  std::vector<double> dFN, ux_s, dux_s, ux_l, dux_l, qv, dqv;
  for (std::size_t j = 0; now.tangential && j < nn; ++j)
  {
    const InterfaceNode &node = nodes[j];
    const std::size_t    up   = (j + 1) % nn;
    NodeState           &sj   = node_states[j];
    sj.x_transition           = NAN;
    if (sj.state == 0 && node_states[up].state == 0)
      continue;
    const PairState    ps = pair_state(node.pair);
    const unsigned int n = ps.l.size(), iu = n + 1;
    std::vector<types::global_dof_index> l = ps.l;
    l.push_back(i_g0 + j);
    l.push_back(i_g0 + up);
    FullMatrix<double> A(n + 2, n + 2);
    Vector<double>     r(n + 2);
    UpstreamEnd ue  = upstream_end(ps, node);
    double      g_e = ue.entry ? 0.0 : solution(i_g0 + up);
    if (sj.state == 1 && resume_stick(ps, node, g_e, ue)) // as the node equation: slip, then stick
      g_e = ue.g;
    auto trial = [&](double t) { return stick_trial(ps, ue, g_e, t, qv, dqv); }; // leaves the rows at t in qv, dqv
    const std::vector<double> cuts    = tangential_cuts(j, ps, ue, g_e, node_states);
    const std::vector<double> c_roots = roots_in_unit_interval(ps.cc); // the same values as in the cuts
    std::vector<double> dFT(n + 2);
    for (std::size_t s = 0; s + 1 < cuts.size(); ++s)
    {
      const double ta = cuts[s], tb = cuts[s + 1], tm = 0.5 * (ta + tb);
      if (tb - ta < 1e-14 || !(poly(ps.cc, tm) > 0 && poly(ps.ff, tm) > 0))
        continue;
      double F_N_mid = 0;
      normal_force_at(ps, tm, F_N_mid, dFN);
      const double T_mid  = trial(tm);
      const bool   sliding = ue.resumed && tm > ue.t; // the slip part of a resumed segment
      const bool   stick = !sliding && std::abs(T_mid) <= mu * F_N_mid;
      const int    sign  = sliding ? ue.slip_sign : T_mid > 0 ? 1 : -1;
      for (unsigned int q = 0; q < seg_quad.size(); ++q)
      {
        const double t = ta + (tb - ta) * seg_quad.point(q)[0], w = (tb - ta) * seg_quad.weight(q) * ps.dx;
        double       F_T;
        std::fill(dFT.begin(), dFT.end(), 0.0);
        if (stick)
        {
          F_T = trial(t);
          if (!ue.entry)
            dFT[iu] = k_t * (ue.resumed ? ue.dg_up : 1.0);
          for (unsigned int k = 0; k < n; ++k)
            dFT[k] = k_t * (qv[k] - ue.dA[k]) / v_d + d_t * dqv[k];
        }
        else
        {
          double F_N;
          normal_force_at(ps, t, F_N, dFN);
          F_T = sign * mu * F_N;
          for (unsigned int k = 0; k < n; ++k)
            dFT[k] = sign * mu * dFN[k];
        }
        tangential_integral += F_T * w;
        basis_at(trx_top, t, ux_s, dux_s);
        {
          double v_sx = 0; // stator top's lab-frame x velocity -v_w du_x/dx
          for (unsigned int i = 0; i < nd; ++i)
            v_sx += -now.v_w * dux_s[i] / ps.dx * solution(ps.l[i]);
          tangential_stator_power += F_T * v_sx * w;
        }
        if (coupling_scale == 0)
          continue;
        if (upper_mesh())
          basis_at(trx_bottom, t, ux_l, dux_l);
        const double c = coupling_scale * w;
        for (unsigned int i = 0; i < nd; ++i)
        {
          r(i) += c * F_T * ux_s[i];
          if (upper_mesh())
            r(nd + i) -= c * F_T * ux_l[i];
          if (with_jacobian)
            for (unsigned int k = 0; k < n + 2; ++k)
            {
              A(i, k) += c * ux_s[i] * dFT[k];
              if (upper_mesh())
                A(nd + i, k) -= c * ux_l[i] * dFT[k];
            }
        }
      }
      if (with_jacobian && coupling_scale > 0)
        add_zone_end_terms(ps, {{ta, tb}}, c_roots,
                           [&](double t) { return stick ? trial(t) : sign * mu * std::max(0.0, poly(ps.ff, t)); }, A);
    }
    if (coupling_scale == 0)
      continue;
    if (with_jacobian)
      constraints.distribute_local_to_global(A, r, l, jacobian_matrix, residual);
    else
      constraints.distribute_local_to_global(r, l, residual);
  }
}

void PlanarModel::postprocess_tangential(const AssemblyResults &at)
{
  const std::vector<NodeState> &node_states = at.node_states;
  const double v_r = now.v_r, v_w = now.v_w, v_d = now.v_d, k_t = now.slip_penalty;
  const auto  &m = scene.motor;
  const double L = m.wavelength_m;
  TangentialResult &t = result.tangential;
  t.solved          = true;
  t.rotor_speed_m_s = v_r;
  double integral = 0, power = 0;
  for (std::size_t j = 0; j < nodes.size(); ++j)
  {
    const NodeState &s = node_states[j];
    integral += nodes[j].weight * s.F_T;
    power += nodes[j].weight * s.F_T * s.v_rel;
    const double state = s.state == 0 ? NAN : s.state == 1 ? 0.0 : s.state == 2 ? 1.0 : -1.0;
    t.samples.push_back({{nodes[j].x, s.F_N, s.F_T, solution(i_g0 + j), s.v_rel, state}});
  }
  // stator top surface speed -v_w du_x/dx at the nodes, against the beam's (h_s/2) v_w w'' (eq. 12)
  std::vector<double> v_s(nodes.size());
  {
    for (std::size_t j = 0; j < nodes.size(); ++j)
    {
      const auto  &node = nodes[j];
      const double dx   = contact_pairs[node.pair].first->vertex(1)[0] - contact_pairs[node.pair].first->vertex(0)[0];
      v_s[j] = -v_w * dpoly(cell_trace(contact_pairs[node.pair].first, trx_top), node.t) / dx;
      t.stator_surface_speed_peak_m_s = std::max(t.stator_surface_speed_peak_m_s, v_s[j]);
      if (flexible())
      {
        const double sr = v_d * dpoly(rotor_bottom_trace(node.pair, 0), node.t) / dx;
        t.rotor_surface_speed_peak_m_s = std::max(t.rotor_surface_speed_peak_m_s, std::abs(sr));
      }
    }
    t.beam_surface_speed_peak_m_s = surface_speed_estimate(at.harmonic);
    if (flexible())
      t.rotor_beam_surface_speed_peak_m_s = (0.5 * m.rotor.height_m + m.layer.height_m) * std::abs(v_d) * d.k * d.k *
                                            result.rotor_amplitude_m;
  }
  const double tangential_integral = at.tangential_integral;
  t.tangential_force_integral_n = tangential_integral;
  result.power.stator_to_layer_tangential = at.tangential_stator_power;
  result.power.output                     = v_r * tangential_integral;
  if (!upper_mesh() && d_t > 0)
  { // the layer tip's balance, node by node: v_d g' from the tip's force balance
    // F_T = k_t g + d_t v_d g' (stick: v_d g' = v_s - v_r), v_rel = v_s - v_r - v_d g'
    PowerBalance &pb = result.power;
    pb.friction = pb.tangential_damping = pb.tangential_relaxation = 0;
    for (std::size_t j = 0; j < nodes.size(); ++j)
    {
      const NodeState &s = node_states[j];
      if (s.state == 0)
        continue;
      const double g = solution(i_g0 + j), vg = (s.F_T - k_t * g) / d_t, v_rel = v_s[j] - v_r - vg;
      pb.friction += nodes[j].weight * s.F_T * v_rel;
      pb.tangential_damping += nodes[j].weight * d_t * vg * vg;
      if (node_states[(j + nodes.size() - 1) % nodes.size()].state == 0) // the material leaves the zone here
        pb.tangential_relaxation += 0.5 * std::abs(v_d) * k_t * g * g;
    }
  }
  t.nodal_force_integral_n      = integral;
  t.motor_force_n               = -m.n_waves * tangential_integral; // eq. (45), driving force positive
  t.friction_power_w            = m.n_waves * power;
  // the mount's x-force on the stator through the mean-u_x multiplier (= int F_T when coupled)
  t.stator_reaction_n = -kappa_x * solution(i_lx) * m.stator.height_m * L;
  // the load on the flexible rotor through its mean-u_x multiplier (= -int F_T when coupled)
  t.rotor_reaction_n = flexible() ? -kappa_xr * solution(i_rx) * m.rotor.height_m * L : 0.0;
  postprocess_subzones(node_states);
}

void PlanarModel::postprocess_subzones(const std::vector<NodeState> &node_states)
{
  // subzones of the main zone [-b~, c~] in material order (decreasing x~), transitions where F_T's
  // projection changes branch inside the segment, else by linear interpolation of the stick margin
  // mu F_N - |F_T|
  if (result.zones.empty())
    return;
  TangentialResult &t = result.tangential;
  const double      L = scene.motor.wavelength_m;
  const double c = result.c_m, b = result.b_m;
  std::vector<std::size_t> order;
  for (std::size_t j = 0; j < nodes.size(); ++j)
  {
    double x = nodes[j].x;
    if (x > c)
      x -= L;
    if (x >= -b && node_states[j].state != 0)
      order.push_back(j);
  }
  auto xs = [&](std::size_t j) { return nodes[j].x > c ? nodes[j].x - L : nodes[j].x; };
  std::sort(order.begin(), order.end(), [&](auto a, auto b2) { return xs(a) > xs(b2); });
  if (order.empty())
    return;
  auto state_of = [&](std::size_t j) { return node_states[j].state == 1 ? 0 : node_states[j].state == 2 ? 1 : -1; };
  t.transition_points_m.push_back(c);
  {
    // the material entering at C slips and sticks again inside the first node's segment
    // (resume_stick): a slip subzone from C to that point
    const std::size_t j0 = order[0];
    const PairState   ps = pair_state(nodes[j0].pair);
    UpstreamEnd       ue = upstream_end(ps, nodes[j0]);
    if (node_states[j0].state == 1 && ue.entry && resume_stick(ps, nodes[j0], 0.0, ue))
    {
      const double x = ps.x0 + ue.t * ps.dx;
      const double xr = x > c ? x - L : x;
      t.subzones.push_back(Subzone{c, xr, ue.slip_sign});
      t.transition_points_m.push_back(xr);
    }
  }
  Subzone z{t.subzones.empty() ? c : t.transition_points_m.back(), -b, state_of(order[0])};
  for (std::size_t k = 1; k < order.size(); ++k)
  {
    const std::size_t a = order[k - 1], bb = order[k];
    if (state_of(a) == state_of(bb))
      continue;
    const double ma = node_states[a].margin, mb = node_states[bb].margin;
    const bool   across_stick = (ma >= 0) != (mb >= 0);
    const double w = across_stick ? ma / (ma - mb) : 0.5;
    double       x = xs(a) + (xs(bb) - xs(a)) * w;
    if (std::isfinite(node_states[bb].x_transition) && (bb + 1) % nodes.size() == a) // found inside the segment
      x = node_states[bb].x_transition > c ? node_states[bb].x_transition - L : node_states[bb].x_transition;
    z.x_downstream = x;
    t.subzones.push_back(z);
    t.transition_points_m.push_back(x);
    z = Subzone{x, -b, state_of(bb)};
  }
  t.subzones.push_back(z);
  t.transition_points_m.push_back(-b);
}
} // namespace usm::fem::planar
