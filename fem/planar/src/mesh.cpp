// The mesh (fem/planar): the strip of one wavelength (stator, layer, rotor), the contact pairs
// face to face, and the trace polynomials of the solution on the contact lines.
#include "planar_model.h"

#include <map>

namespace usm::fem::planar
{
void PlanarModel::make_grid()
{
  const auto  &m  = scene.motor;
  const int    N  = scene.fem->cells_per_wavelength;
  const int    Ms = scene.fem->stator_cells_through_height;
  const int    Mc = continuum() ? scene.fem->layer_cells_through_height : 0;
  const double L = m.wavelength_m, hs = m.stator.height_m, hc = m.layer.height_m;

  std::vector<Point<2>>    vertices;
  std::vector<CellData<2>> cells;
  // a block of rows x N cells; on_previous: its bottom row of vertices is the previous block's top
  // (the layer bonded to the flexible rotor), otherwise it has vertices of its own
  auto add_block = [&](double z0, double z1, int rows, types::material_id mat, bool on_previous) {
    const unsigned int base = on_previous ? vertices.size() - (N + 1) : vertices.size();
    for (int j = on_previous ? 1 : 0; j <= rows; ++j)
      for (int i = 0; i <= N; ++i)
        vertices.emplace_back(-0.5 * L + L * i / N, z0 + (z1 - z0) * j / rows);
    for (int j = 0; j < rows; ++j)
      for (int i = 0; i < N; ++i)
      {
        CellData<2> c;
        c.vertices[0] = base + j * (N + 1) + i;
        c.vertices[1] = c.vertices[0] + 1;
        c.vertices[2] = c.vertices[0] + N + 1;
        c.vertices[3] = c.vertices[2] + 1;
        c.material_id = mat;
        cells.push_back(c);
      }
  };
  add_block(-0.5 * hs, 0.5 * hs, Ms, stator_id, false);
  if (Mc > 0) // own vertices: no continuity across the contact interface
    add_block(0.5 * hs, 0.5 * hs + hc, Mc, layer_id, false);
  if (flexible()) // the point layer's height is not meshed: the rotor's bottom sits at h_s/2 + h_c
    add_block(0.5 * hs + hc, 0.5 * hs + hc + m.rotor.height_m, scene.fem->rotor_cells_through_height, rotor_id,
              Mc > 0);
  triangulation.create_triangulation(vertices, cells, SubCellData());

  const double tol = 1e-9 * L;
  for (const auto &cell : triangulation.active_cell_iterators())
    for (unsigned int f = 0; f < 4; ++f)
      if (cell->face(f)->at_boundary())
      {
        const bool s = cell->material_id() == stator_id;
        const auto c = cell->face(f)->center();
        types::boundary_id b;
        if (std::abs(c[0] + 0.5 * L) < tol)
          b = s ? s_left : l_left;
        else if (std::abs(c[0] - 0.5 * L) < tol)
          b = s ? s_right : l_right;
        else if (f == 2)
          b = s ? s_bottom : l_bottom;
        else
          b = s ? s_top : l_top;
        cell->face(f)->set_boundary_id(b);
      }
}

void PlanarModel::find_contact_pairs()
{
  // contact pairs (stator top cell, layer bottom cell with the same x-range) and mid-plane cells
  const int    Ms = scene.fem->stator_cells_through_height;
  const double dz = scene.motor.stator.height_m / Ms;
  const int    mid_row = Ms % 2 == 0 ? Ms / 2 - 1 : (Ms - 1) / 2;
  eta_mid              = Ms % 2 == 0 ? 1.0 : 0.5;
  std::map<long, DoFHandler<2>::active_cell_iterator> top, bottom, rotor_bottom;
  const double dx = scene.motor.wavelength_m / scene.fem->cells_per_wavelength;
  for (const auto &cell : dof_handler.active_cell_iterators())
  {
    const long ix = std::lround((cell->center()[0] + 0.5 * scene.motor.wavelength_m) / dx - 0.5);
    if (cell->material_id() == stator_id)
    {
      const int iz = int(std::floor((cell->center()[1] + 0.5 * scene.motor.stator.height_m) / dz));
      if (iz == mid_row)
        mid_cells.push_back(cell);
      if (cell->face(3)->at_boundary())
        top[ix] = cell;
    }
    else if (cell->face(2)->at_boundary())
      bottom[ix] = cell;
    if (cell->material_id() == rotor_id &&
        (cell->face(2)->at_boundary() || cell->neighbor(2)->material_id() == layer_id))
      rotor_bottom[ix] = cell;
  }
  for (const auto &[ix, cell] : top)
  {
    contact_pairs.emplace_back(cell, upper_mesh() ? bottom.at(ix) : dof_handler.end());
    if (flexible())
      rotor_bottom_cells.push_back(rotor_bottom.at(ix));
  }

  tr_top    = make_trace(1.0);
  tr_bottom = make_trace(0.0);
  tr_mid    = make_trace(eta_mid);
  trx_top    = make_trace(1.0, 0);
  trx_bottom = make_trace(0.0, 0);
}

PlanarModel::Trace PlanarModel::make_trace(const double eta, const unsigned int component) const
{
  // u_z (or u_x) trace on the line eta = const of the reference cell, as monomials in xi; exact, since
  // the trace of FE_Q(p) is a polynomial of degree p in xi.
  const unsigned int n = degree + 1, nd = fe.n_dofs_per_cell();
  FullMatrix<double> V(n, n), T(n, nd);
  for (unsigned int k = 0; k < n; ++k)
  {
    const double t = double(k) / degree;
    for (unsigned int m = 0; m < n; ++m)
      V(k, m) = std::pow(t, m);
    for (unsigned int j = 0; j < nd; ++j)
      T(k, j) = fe.shape_value_component(j, Point<2>(t, eta), component);
  }
  FullMatrix<double> Vi(n, n);
  Vi.invert(V);
  Trace tr;
  tr.P.reinit(n, nd);
  Vi.mmult(tr.P, T);
  return tr;
}

std::vector<double> PlanarModel::coefficients(const Trace &tr, const Vector<double> &u) const
{
  std::vector<double> c(tr.P.m(), 0.0);
  for (unsigned int m = 0; m < tr.P.m(); ++m)
    for (unsigned int j = 0; j < tr.P.n(); ++j)
      c[m] += tr.P(m, j) * u[j];
  return c;
}

void PlanarModel::basis_at(const Trace &tr, const double t, std::vector<double> &val,
                           std::vector<double> &dval) const
{
  val.assign(tr.P.n(), 0.0);
  dval.assign(tr.P.n(), 0.0);
  for (unsigned int j = 0; j < tr.P.n(); ++j)
  {
    double v = 0, dv = 0;
    for (unsigned int m = tr.P.m(); m-- > 0;)
    {
      v = v * t + tr.P(m, j);
      if (m > 0)
        dv = dv * t + m * tr.P(m, j);
    }
    val[j] = v, dval[j] = dv;
  }
}

std::vector<double> PlanarModel::cell_trace(const DoFHandler<2>::active_cell_iterator &cell, const Trace &tr) const
{
  std::vector<types::global_dof_index> idx(fe.n_dofs_per_cell());
  cell->get_dof_indices(idx);
  Vector<double> u_cell(idx.size());
  for (unsigned int j = 0; j < idx.size(); ++j)
    u_cell[j] = solution(idx[j]);
  return coefficients(tr, u_cell);
}

std::vector<double> PlanarModel::rotor_bottom_trace(const std::size_t p, const unsigned int component) const
{
  return cell_trace(rotor_bottom_cells[p], component == 1 ? tr_bottom : trx_bottom);
}
} // namespace usm::fem::planar
