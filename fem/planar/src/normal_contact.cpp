// Normal contact (fem/planar): the compression of a contact pair, the normal force (penalty for
// the continuum layer, the point Kelvin-Voigt layer of eq. (40) otherwise) and its exact
// integration on the sub-segments between the roots.
#include "planar_model.h"
#include "polynomials.h"

#include <deal.II/base/quadrature_lib.h>

#include <algorithm>

namespace usm::fem::planar
{
PlanarModel::PairState PlanarModel::pair_state(const std::size_t p) const
{
  const auto &sc = contact_pairs[p].first;
  const unsigned int nd = fe.n_dofs_per_cell();
  PairState ps;
  ps.pair = p;
  ps.x0   = sc->vertex(0)[0];
  ps.dx   = sc->vertex(1)[0] - ps.x0;
  ps.l = pair_dofs(p);
  Vector<double> u_cell(nd);
  for (unsigned int j = 0; j < nd; ++j)
    u_cell[j] = solution(ps.l[j]);
  ps.cs = coefficients(tr_top, u_cell);
  ps.cu.assign(degree + 1, 0.0);
  if (upper_mesh())
  {
    for (unsigned int j = 0; j < nd; ++j)
      u_cell[j] = solution(ps.l[nd + j]);
    ps.cu = coefficients(tr_bottom, u_cell);
  }
  else
    ps.cu[0] = solution(i_wr);
  ps.cc.resize(degree + 1);
  ps.ff.resize(degree + 1);
  const double dz_coef = now.damping_scale * d_z_eff;
  for (int k = 0; k <= degree; ++k)
  {
    ps.cc[k] = ps.cs[k] - ps.cu[k];
    // layer material derivative of the compression, eqs. (15), (47): -v_w w_s' - v_d w_u'
    const double ds = k < degree ? (k + 1) * ps.cs[k + 1] / ps.dx : 0.0;
    const double du = k < degree ? (k + 1) * ps.cu[k + 1] / ps.dx : 0.0;
    ps.ff[k] = continuum() ? penalty * ps.cc[k] : k_z_eff * ps.cc[k] + dz_coef * (-now.v_w * ds - now.v_d * du);
  }
  return ps;
}

void PlanarModel::compression_rows(const PairState &ps, const double t, std::vector<double> &phi,
                                   std::vector<double> &dphi) const
{
  const unsigned int nd = fe.n_dofs_per_cell(), n = ps.l.size();
  std::vector<double> v, dv;
  basis_at(tr_top, t, v, dv);
  phi.assign(n, 0.0), dphi.assign(n, 0.0);
  for (unsigned int j = 0; j < nd; ++j)
    phi[j] = v[j], dphi[j] = dv[j] / ps.dx;
  if (upper_mesh())
  {
    basis_at(tr_bottom, t, v, dv);
    for (unsigned int j = 0; j < nd; ++j)
      phi[nd + j] = -v[j], dphi[nd + j] = -dv[j] / ps.dx;
  }
  else
    phi[nd] = -1.0, dphi[nd] = 0.0;
}

double PlanarModel::force_row(const PairState &, const unsigned int j, const std::vector<double> &phi,
                              const std::vector<double> &dphi) const
{
  if (continuum())
    return penalty * phi[j];
  // eq. (40): k_z c + d_z (-v_w w_s' - v_d w_u'); the upper trace's derivative enters with v_d
  const double dz_coef = now.damping_scale * d_z_eff;
  return k_z_eff * phi[j] + dz_coef * (j < fe.n_dofs_per_cell() ? -now.v_w * dphi[j] : -now.v_d * dphi[j]);
}

bool PlanarModel::normal_force_at(const PairState &ps, const double t, double &F, std::vector<double> &dF) const
{
  const double c = poly(ps.cc, t);
  F = poly(ps.ff, t);
  dF.assign(ps.l.size(), 0.0);
  if (!(c > 0 && F > 0))
  {
    F = 0;
    return false;
  }
  std::vector<double> phi, dphi;
  compression_rows(ps, t, phi, dphi);
  for (unsigned int j = 0; j < ps.l.size(); ++j)
    dF[j] = force_row(ps, j, phi, dphi);
  return true;
}

void PlanarModel::assemble_normal_contact(const bool with_jacobian)
{
  const QGauss<1> seg_quad(degree + 2);
  std::vector<double> phi, dphi;
  for (std::size_t p = 0; p < contact_pairs.size(); ++p)
  {
    if (!mine(p, contact_pairs.size()))
      continue;
    const PairState ps = pair_state(p);
    const unsigned int n = ps.l.size();
    std::vector<double> cuts = {0.0, 1.0};
    std::vector<char>   c_root = {0, 0};
    for (const Root &x : classified_roots_in_unit_interval(ps.cc)) // a multiple root: a cut, no zone end
      cuts.push_back(x.t), c_root.push_back(!x.multiple);
    if (!continuum())
      for (double t : roots_in_unit_interval(ps.ff))
        cuts.push_back(t), c_root.push_back(0);
    std::vector<std::size_t> order(cuts.size());
    for (std::size_t i = 0; i < order.size(); ++i)
      order[i] = i;
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return cuts[a] < cuts[b]; });

    FullMatrix<double> A(n, n);
    Vector<double>     r(n);
    for (std::size_t s = 0; s + 1 < order.size(); ++s)
    {
      const double ta = cuts[order[s]], tb = cuts[order[s + 1]];
      if (tb - ta < 1e-14)
        continue;
      const double tm = 0.5 * (ta + tb);
      if (!(poly(ps.cc, tm) > 0 && poly(ps.ff, tm) > 0))
        continue;
      for (unsigned int q = 0; q < seg_quad.size(); ++q)
      {
        const double t = ta + (tb - ta) * seg_quad.point(q)[0];
        const double w = (tb - ta) * seg_quad.weight(q) * ps.dx;
        compression_rows(ps, t, phi, dphi);
        const double F = poly(ps.ff, t);
        for (unsigned int i = 0; i < n; ++i)
        {
          r(i) += F * phi[i] * w;
          if (with_jacobian)
            for (unsigned int j = 0; j < n; ++j)
              A(i, j) += phi[i] * force_row(ps, j, phi, dphi) * w;
        }
      }
      // Leibniz terms: an end of the active segment at a root of c moves with U, and F jumps
      // there when the layer is damped (the contact starts with F = d_z dc/dt > 0, eq. 41)
      if (with_jacobian && !continuum())
        for (int side = 0; side < 2; ++side)
        {
          const std::size_t ci = order[s + side];
          if (!c_root[ci])
            continue;
          const double t = cuts[ci], F = poly(ps.ff, t), slope = dpoly(ps.cc, t);
          if (F == 0 || slope == 0)
            continue;
          compression_rows(ps, t, phi, dphi);
          const double sign = side == 1 ? 1.0 : -1.0; // d/dt_b int^{t_b} = +f, d/dt_a = -f
          for (unsigned int i = 0; i < n; ++i)
            for (unsigned int j = 0; j < n; ++j)
              A(i, j) += sign * ps.dx * F * phi[i] * (-phi[j] / slope);
        }
    }
    if (with_jacobian)
      constraints.distribute_local_to_global(A, r, ps.l, jacobian_matrix, residual);
    else
      constraints.distribute_local_to_global(r, ps.l, residual);
  }
}
} // namespace usm::fem::planar
