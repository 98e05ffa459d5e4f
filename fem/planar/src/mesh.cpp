// The mesh (fem/planar): the strip of one wavelength (stator, layer, rotor), the contact pairs
// face to face, and the trace polynomials of the solution on the contact lines.
#include "planar_model.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

namespace usm::fem::planar
{
namespace
{
/// Moves the vertices strictly between xs[i0] and xs[i1] so that they cluster at x_f (between
/// them): x_f becomes vertex i_f (the nearest in the old spacing) and on each side the distance
/// to it goes like ((index distance) / (cells on that side))^power.
void grade_towards(std::vector<double> &xs, const long i0, const long i1, const double x_f, const double power)
{
  const double a = xs[i0], b = xs[i1];
  const long   n   = i1 - i0;
  const long   i_f = std::clamp(std::lround(n * (x_f - a) / (b - a)), 1L, n - 1);
  for (long i = 1; i < n; ++i)
    xs[i0 + i] = i <= i_f ? x_f - (x_f - a) * std::pow(double(i_f - i) / double(i_f), power)
                          : x_f + (b - x_f) * std::pow(double(i - i_f) / double(n - i_f), power);
}
} // namespace

std::vector<double> PlanarModel::vertex_xs(const Scene &scene)
{
  std::vector<double> xs = uniform_or_graded_vertex_xs(scene);
  const auto         &foci = scene.fem->x_focus_m;
  if (foci.empty())
    return xs;
  // each focus grades the vertices of its quarter (-L/4, 0) or (0, L/4), whose ends are vertices
  const double L   = scene.motor.wavelength_m;
  auto         at  = [&](double x) {
    const auto it = std::min_element(xs.begin(), xs.end(), [x](double u, double v) { return std::abs(u - x) < std::abs(v - x); });
    return std::abs(*it - x) < 1e-9 * L ? long(it - xs.begin()) : -1L;
  };
  const long i_mq = at(-0.25 * L), i_0 = at(0.0), i_pq = at(0.25 * L);
  require(i_mq >= 0 && i_0 >= 0 && i_pq >= 0 && i_0 - i_mq >= 2 && i_pq - i_0 >= 2,
          fmt::format("usm-fem: models.fem.x_focus_m needs x = 0 and x = +-lambda/4 as vertices with at least 2 cells in "
                      "each quarter between them; models.fem.cells_per_wavelength = {} does not give that (a multiple of "
                      "4, at least 8, does)",
                      scene.fem->cells_per_wavelength));
  for (const double x_f : foci)
    if (x_f > 0)
      grade_towards(xs, i_0, i_pq, x_f, scene.fem->x_focus_power);
    else
      grade_towards(xs, i_mq, i_0, x_f, scene.fem->x_focus_power);
  return xs;
}

std::vector<double> PlanarModel::uniform_or_graded_vertex_xs(const Scene &scene)
{
  // uniform: N cells of L/N; graded: n_in cells uniform in |x| < L/4 (around the contact zone at the
  // crest x = 0) and (N - n_in)/2 uniform in each outer quarter, so x = 0, +-L/4 and +-L/2 stay vertices
  const int    N = scene.fem->cells_per_wavelength;
  const double L = scene.motor.wavelength_m, f = scene.fem->contact_half_cell_fraction;
  const long   n_in = 2 * std::lround(0.5 * f * N); // even: x = 0 a vertex, as on the uniform mesh
  std::vector<double> xs;
  if (f == 0.5 || 2 * n_in == N) // uniform (the default, any N): the vertices as they always were
  {
    for (int i = 0; i <= N; ++i)
      xs.push_back(-0.5 * L + L * i / N);
    return xs;
  }
  require(N % 2 == 0 && n_in >= 2 && N - n_in >= 4,
          fmt::format("usm-fem: models.fem.contact_half_cell_fraction = {} puts {} of models.fem.cells_per_wavelength "
                      "= {} cells in |x| < L/4; a graded mesh needs an even cell count with at least 2 cells inside "
                      "and 2 in each outer quarter",
                      f, n_in, N));
  const long n_out = (N - n_in) / 2;
  for (long i = 0; i < n_out; ++i)
    xs.push_back(-0.5 * L + 0.25 * L * double(i) / double(n_out));
  for (long i = 0; i < n_in; ++i)
    xs.push_back(-0.25 * L + 0.5 * L * double(i) / double(n_in));
  for (long i = 0; i < n_out; ++i)
    xs.push_back(0.25 * L + 0.25 * L * double(i) / double(n_out));
  xs.push_back(0.5 * L);
  return xs;
}

std::vector<double> PlanarModel::stator_vertex_zs(const Scene &scene)
{
  // uniform, or a geometric progression from the bottom cell to the top (contact) cell whose ratio
  // top / bottom is held for every cell count (as the periodic cell's stator_cell_ratio, fem/modal)
  const int    Ms = scene.fem->stator_cells_through_height;
  const double hs = scene.motor.stator.height_m, r = scene.fem->stator_top_cell_ratio;
  const double z0 = -0.5 * hs, z1 = 0.5 * hs;
  std::vector<double> zs;
  if (r == 1.0 || Ms == 1)
  {
    for (int j = 0; j <= Ms; ++j)
      zs.push_back(z0 + (z1 - z0) * j / Ms);
    return zs;
  }
  const double q = std::pow(r, 1.0 / (Ms - 1.0)), qM = std::pow(q, Ms); // per-cell progression
  for (int j = 0; j < Ms; ++j)
    zs.push_back(z0 + (z1 - z0) * (std::pow(q, j) - 1.0) / (qM - 1.0));
  zs.push_back(z1);
  return zs;
}

void PlanarModel::make_grid()
{
  const auto  &m  = scene.motor;
  const int    Mc = continuum() ? scene.fem->layer_cells_through_height : 0;
  const double L = m.wavelength_m, hs = m.stator.height_m, hc = m.layer.height_m;
  x_vertices        = vertex_xs(scene);
  z_stator_vertices = stator_vertex_zs(scene);
  const int N = int(x_vertices.size()) - 1;

  std::vector<Point<2>>    vertices;
  std::vector<CellData<2>> cells;
  // a block of rows x N cells; on_previous: its bottom row of vertices is the previous block's top
  // (the layer bonded to the flexible rotor), otherwise it has vertices of its own
  auto add_block = [&](const std::vector<double> &zs, types::material_id mat, bool on_previous) {
    const int          rows = int(zs.size()) - 1;
    const unsigned int base = on_previous ? vertices.size() - (N + 1) : vertices.size();
    for (int j = on_previous ? 1 : 0; j <= rows; ++j)
      for (int i = 0; i <= N; ++i)
        vertices.emplace_back(x_vertices[i], zs[j]);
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
  auto uniform = [](double z0, double z1, int rows) {
    std::vector<double> zs;
    for (int j = 0; j <= rows; ++j)
      zs.push_back(z0 + (z1 - z0) * j / rows);
    return zs;
  };
  add_block(z_stator_vertices, stator_id, false);
  if (Mc > 0) // own vertices: no continuity across the contact interface
    add_block(uniform(0.5 * hs, 0.5 * hs + hc, Mc), layer_id, false);
  if (flexible()) // the point layer's height is not meshed: the rotor's bottom sits at h_s/2 + h_c
    add_block(uniform(0.5 * hs + hc, 0.5 * hs + hc + m.rotor.height_m, scene.fem->rotor_cells_through_height),
              rotor_id, Mc > 0);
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
  // contact pairs (stator top cell, layer bottom cell with the same x-range) and mid-plane cells;
  // a cell's column and row are looked up in the vertex x's and z's make_grid used (any grading)
  const int    Ms = scene.fem->stator_cells_through_height;
  const auto  &zs = z_stator_vertices;
  const double hs = scene.motor.stator.height_m;
  int          mid_row;
  if (scene.fem->stator_top_cell_ratio == 1.0 || Ms == 1) // uniform: z = 0 a vertex (Ms even) or a row's middle
  {
    mid_row = Ms % 2 == 0 ? Ms / 2 - 1 : (Ms - 1) / 2;
    eta_mid = Ms % 2 == 0 ? 1.0 : 0.5;
  }
  else // the row holding z = 0 (its top if z = 0 is a vertex), at eta where z = 0 in it
  {
    mid_row = int(std::upper_bound(zs.begin(), zs.end(), 0.0) - zs.begin()) - 1;
    if (mid_row > 0 && std::abs(zs[mid_row]) < 1e-12 * hs)
      --mid_row;
    eta_mid = (0.0 - zs[mid_row]) / (zs[mid_row + 1] - zs[mid_row]);
  }
  auto column = [&](double x) {
    return long(std::upper_bound(x_vertices.begin(), x_vertices.end(), x) - x_vertices.begin()) - 1;
  };
  std::map<long, DoFHandler<2>::active_cell_iterator> top, bottom, rotor_bottom;
  for (const auto &cell : dof_handler.active_cell_iterators())
  {
    const long ix = column(cell->center()[0]);
    if (cell->material_id() == stator_id)
    {
      const int iz = int(std::upper_bound(zs.begin(), zs.end(), cell->center()[1]) - zs.begin()) - 1;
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
  const double tol = 1e-9 * scene.motor.wavelength_m;
  auto same_x_range = [&](const DoFHandler<2>::active_cell_iterator &a, const DoFHandler<2>::active_cell_iterator &b) {
    return std::abs(a->vertex(0)[0] - b->vertex(0)[0]) < tol && std::abs(a->vertex(1)[0] - b->vertex(1)[0]) < tol;
  };
  for (const auto &[ix, cell] : top)
  {
    contact_pairs.emplace_back(cell, upper_mesh() ? bottom.at(ix) : dof_handler.end());
    require(!upper_mesh() || same_x_range(cell, contact_pairs.back().second),
            "usm-fem planar: a contact pair is not face to face");
    if (flexible())
      rotor_bottom_cells.push_back(rotor_bottom.at(ix));
  }

  tr_top    = make_trace(1.0);
  tr_bottom = make_trace(0.0);
  tr_mid    = make_trace(eta_mid);
  trx_top    = make_trace(1.0, 0);
  trx_bottom = make_trace(0.0, 0);
}

std::vector<std::array<double, 4>> PlanarModel::contact_pair_x_ranges() const
{
  std::vector<std::array<double, 4>> r;
  for (const auto &[s, u] : contact_pairs)
    r.push_back({{s->face(3)->vertex(0)[0], s->face(3)->vertex(1)[0], upper_mesh() ? u->face(2)->vertex(0)[0] : NAN,
                  upper_mesh() ? u->face(2)->vertex(1)[0] : NAN}});
  return r;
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
