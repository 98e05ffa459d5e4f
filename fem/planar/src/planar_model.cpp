// Planar steady contact model in the wave-fixed frame (formulation §5).
//
// Bodies: the stator strip z in [-h_s/2, h_s/2] (plane strain/stress, out-of-plane width b_s) and,
// for layer_model = "continuum", the contact layer z in [h_s/2, h_s/2 + h_c] (width s) bonded on
// its top to a rigid rotor (u_x = 0, u_z = w_r0). The two bodies share no vertices, so one
// DoFHandler with FE_Q^2 carries both without continuity across the contact interface (this
// avoids the hp/FE_Nothing pitfalls of deal.II 9.4); the x-nodes of both sides coincide, so
// contact is paired face to face. For layer_model = "foundation" there is no layer mesh: the
// paper's point Kelvin-Voigt layer, eq. (40), acts between the stator top and w_r0.
//
// Unknowns beyond the DoFHandler's: w_r0 (rigid rotor), lambda_x (multiplier of the stator's
// mean-u_x constraint), M^ (moment amplitude; its row is the target amplitude or M^ = given).
#include <usm/derived.hpp>
#include <usm/fem/planar.hpp>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <stdexcept>

namespace usm::fem
{
namespace
{
using namespace dealii;

void require(bool condition, const std::string &message)
{
  if (!condition)
    throw std::runtime_error(message);
}

constexpr types::material_id stator_id = 0, layer_id = 1;
// boundary ids: stator left/right/bottom/top, layer left/right/bottom/top
constexpr types::boundary_id s_left = 0, s_right = 1, s_bottom = 2, s_top = 3;
constexpr types::boundary_id l_left = 10, l_right = 11, l_bottom = 12, l_top = 13;

struct Elastic
{
  double lambda, mu, width, rho_v2; ///< Lame constants (plane condition applied), b, rho v^2
};

Elastic elastic(double E, double nu, double width, double rho, double v, bool plane_stress)
{
  const double mu  = E / (2 * (1 + nu));
  double       lam = E * nu / ((1 + nu) * (1 - 2 * nu));
  if (plane_stress)
    lam = 2 * lam * mu / (lam + 2 * mu);
  return {lam, mu, width, rho * v * v};
}

/// Real roots of a polynomial (monomial coefficients) in the open interval (0, 1).
std::vector<double> roots_in_unit_interval(const std::vector<double> &c)
{
  auto eval = [&](double t) {
    double v = 0;
    for (std::size_t m = c.size(); m-- > 0;)
      v = v * t + c[m];
    return v;
  };
  double scale = 0;
  for (double x : c)
    scale = std::max(scale, std::abs(x));
  std::vector<double> r;
  if (scale == 0)
    return r;
  constexpr int n = 64;
  double        t0 = 0, f0 = eval(0);
  for (int i = 1; i <= n; ++i)
  {
    const double t1 = double(i) / n, f1 = eval(t1);
    if ((f0 < 0 && f1 > 0) || (f0 > 0 && f1 < 0))
    {
      double a = t0, b = t1, fa = f0;
      for (int it = 0; it < 100 && b - a > 1e-15; ++it)
      {
        const double m = 0.5 * (a + b), fm = eval(m);
        if ((fm < 0) == (fa < 0))
          a = m, fa = fm;
        else
          b = m;
      }
      const double root = 0.5 * (a + b);
      if (root > 1e-13 && root < 1 - 1e-13)
        r.push_back(root);
    }
    else if (f1 == 0 && i < n)
      r.push_back(t1);
    t0 = t1, f0 = f1;
  }
  return r;
}

double poly(const std::vector<double> &c, double t)
{
  double v = 0;
  for (std::size_t m = c.size(); m-- > 0;)
    v = v * t + c[m];
  return v;
}
double dpoly(const std::vector<double> &c, double t)
{
  double v = 0;
  for (std::size_t m = c.size(); m-- > 1;)
    v = v * t + m * c[m];
  return v;
}

class PlanarModel
{
public:
  PlanarModel(const Scene &scene, const SolveOptions &options);
  NormalContactResult run();

private:
  void make_grid();
  void setup_system();
  /// Residual R(U) and, if jacobian, J = dR/dU (semi-smooth where the contact set changes).
  void assemble(bool jacobian);
  bool newton(const std::string &stage);
  void postprocess();
  void output_results() const;

  // model switches
  bool continuum() const { return scene.fem->layer_model == "continuum"; }
  double moment_shape(double x) const; ///< M~(x)/M^

  /// Trace polynomials of u_z on the stator top (eta = 1) and the upper cell's bottom (eta = 0).
  struct Trace
  {
    FullMatrix<double> P; ///< monomial coefficient m of u_z trace, per cell dof
  };
  Trace make_trace(double eta) const;
  std::vector<double> coefficients(const Trace &tr, const Vector<double> &u_cell) const;
  void basis_at(const Trace &tr, double t, std::vector<double> &val, std::vector<double> &dval) const;

  const Scene      &scene;
  const SolveOptions opts;
  const Derived      d;
  const int          degree;
  const bool         plane_stress;

  Triangulation<2>          triangulation;
  FESystem<2>               fe;
  DoFHandler<2>             dof_handler;
  AffineConstraints<double> constraints;
  SparsityPattern           sparsity;
  SparseMatrix<double>      jacobian_matrix;
  Vector<double>            solution, residual;

  types::global_dof_index n_dofs = 0, i_wr = 0, i_lx = 0, i_M = 0, n_total = 0;

  std::vector<std::pair<DoFHandler<2>::active_cell_iterator, DoFHandler<2>::active_cell_iterator>>
                                                   contact_pairs; ///< stator cell, upper cell (continuum)
  std::vector<DoFHandler<2>::active_cell_iterator> mid_cells;
  double                                           eta_mid = 1;

  Trace tr_top, tr_bottom, tr_mid;

  // current physical switches (continuation)
  double damping_scale = 1.0; ///< d_z multiplier during continuation from the elastic state
  bool   contact_on = true;
  bool   amplitude_linear = false; ///< first solve: target on A_1 (linear) instead of |A_1, B_1|

  double k_z_eff = 0, d_z_eff = 0, penalty = 0, kappa_x = 0, kappa_A = 0, kappa_amp = 0, preload_total = 0;
  double A1 = 0, B1 = 0;
  double residual_scale = 1;
  std::vector<bool> stator_dof; ///< dof belongs to the stator (per-body convergence measure)
  /// Kelvin-Voigt layer (continuum): V = theta K_l P with the discrete material velocity
  /// u_dot = P u, P = v_d M_L^-1 C_x (formulation §5); linear and constant, so built once
  SparsityPattern      viscous_sparsity;
  SparseMatrix<double> viscous_matrix;
  bool                 have_viscous = false;
  void make_viscous_operator(DynamicSparsityPattern &dsp);

  NormalContactResult result;
  double t_assemble = 0, t_solve = 0;
};

PlanarModel::PlanarModel(const Scene &scene_, const SolveOptions &options)
  : scene(scene_)
  , opts(options)
  , d(derive(scene_))
  , degree(scene_.fem->degree)
  , plane_stress(scene_.fem->plane_condition == "stress")
  , fe(FE_Q<2>(scene_.fem->degree), 2)
{
  const auto &m = scene.motor;
  require(m.rotor.rigid, ("usm-fem: a flexible rotor (motor.rotor.rigid = false) is not "
                                        "implemented in the planar FE model; set motor.rotor.rigid=true"));
  require(m.stator.loss_factor == 0, ("usm-fem: stator loss factor eta_s > 0 (eq. 24) is not implemented; set "
                         "motor.stator.loss_factor=0"));
  if (scene.fem->layer_inertia)
  {
    require(continuum(), "usm-fem: models.fem.layer_inertia needs models.fem.layer_model=continuum");
    // steady convected inertia -rho v_d^2 (dx u, dx w) makes the layer equations hyperbolic when
    // |v_d| exceeds the shear wave speed: no steady solution of this elliptic formulation then
    const double c_s = std::sqrt(d.shear_modulus_c / m.layer.density_kg_m3);
    require(std::abs(d.v_d) < c_s,
            fmt::format("usm-fem: layer inertia refused: |v_d| = {:.1f} m/s exceeds the layer's shear wave speed "
                        "sqrt(G_c/rho_c) = {:.1f} m/s (the steady problem is hyperbolic there); set "
                        "models.fem.layer_inertia=false (massless layer, T_c = 0 as in the paper)",
                        std::abs(d.v_d), c_s));
  }
  const int N = scene.fem->cells_per_wavelength;
  if (scene.operating_point.excitation == Excitation::square_wave)
    require(N % 4 == 0, ("usm-fem: the square-wave moment (eq. 22) jumps at x = +-lambda/4; "
                                       "models.fem.cells_per_wavelength must be a multiple of 4"));
  k_z_eff = d.k_z;
  d_z_eff = d.d_z;
  penalty = scene.fem->normal_penalty_factor * d.k_z; // eps_N in units of s E_c / h_c
  preload_total = d.p * m.wavelength_m;
  kappa_x = m.stator.effective_modulus_pa() * m.stator.width_m / (m.wavelength_m * m.stator.height_m);
  kappa_A = m.stator.effective_modulus_pa() * m.stator.width_m;
  // amplitude row weight: the contact stiffness over a wavelength (N/m), so that the curvature
  // of |A1, B1| at B1 = 0 does not dominate the line search merit for very stiff stators
  kappa_amp = std::min(kappa_A, d.k_z * m.wavelength_m);
  contact_on = opts.contact;
}

double PlanarModel::moment_shape(const double x) const
{
  if (scene.operating_point.excitation == Excitation::first_harmonic)
    return std::cos(d.k * x);
  // eq. (22) on one wavelength: +M^ for |x~| < lambda/4, -M^ elsewhere
  return std::abs(x) < 0.25 * scene.motor.wavelength_m ? 1.0 : -1.0;
}

void PlanarModel::make_grid()
{
  const auto  &m  = scene.motor;
  const int    N  = scene.fem->cells_per_wavelength;
  const int    Ms = scene.fem->stator_cells_through_height;
  const int    Mc = continuum() ? scene.fem->layer_cells_through_height : 0;
  const double L = m.wavelength_m, hs = m.stator.height_m, hc = m.layer.height_m;

  std::vector<Point<2>>    vertices;
  std::vector<CellData<2>> cells;
  auto add_block = [&](double z0, double z1, int rows, types::material_id mat) {
    const unsigned int base = vertices.size();
    for (int j = 0; j <= rows; ++j)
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
  add_block(-0.5 * hs, 0.5 * hs, Ms, stator_id);
  if (Mc > 0) // own vertices: no continuity across the contact interface
    add_block(0.5 * hs, 0.5 * hs + hc, Mc, layer_id);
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

PlanarModel::Trace PlanarModel::make_trace(const double eta) const
{
  // u_z trace on the line eta = const of the reference cell, as monomials in xi; exact, since
  // the trace of FE_Q(p) is a polynomial of degree p in xi.
  const unsigned int n = degree + 1, nd = fe.n_dofs_per_cell();
  FullMatrix<double> V(n, n), T(n, nd);
  for (unsigned int k = 0; k < n; ++k)
  {
    const double t = double(k) / degree;
    for (unsigned int m = 0; m < n; ++m)
      V(k, m) = std::pow(t, m);
    for (unsigned int j = 0; j < nd; ++j)
      T(k, j) = fe.shape_value_component(j, Point<2>(t, eta), 1);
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

void PlanarModel::setup_system()
{
  dof_handler.reinit(triangulation);
  dof_handler.distribute_dofs(fe);
  n_dofs  = dof_handler.n_dofs();
  i_wr    = n_dofs;
  i_lx    = n_dofs + 1;
  i_M     = n_dofs + 2;
  n_total = n_dofs + 3;

  stator_dof.assign(n_dofs, false);
  {
    std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->material_id() == stator_id)
      {
        cell->get_dof_indices(dofs);
        for (auto i : dofs)
          stator_dof[i] = true;
      }
  }
  constraints.clear();
  {
    std::vector<GridTools::PeriodicFacePair<DoFHandler<2>::cell_iterator>> pairs;
    GridTools::collect_periodic_faces(dof_handler, s_left, s_right, 0, pairs);
    if (continuum())
      GridTools::collect_periodic_faces(dof_handler, l_left, l_right, 0, pairs);
    DoFTools::make_periodicity_constraints<2, 2, double>(pairs, constraints);
  }
  if (continuum()) // layer bonded to the rigid rotor: u_x = 0, u_z = w_r0
  {
    std::vector<types::global_dof_index> face_dofs(fe.n_dofs_per_face());
    for (const auto &cell : dof_handler.active_cell_iterators())
      for (unsigned int f = 0; f < 4; ++f)
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == l_top)
        {
          cell->face(f)->get_dof_indices(face_dofs);
          for (unsigned int i = 0; i < face_dofs.size(); ++i)
          {
            if (constraints.is_constrained(face_dofs[i]))
              continue;
            constraints.add_line(face_dofs[i]);
            if (fe.face_system_to_component_index(i).first == 1)
              constraints.add_entry(face_dofs[i], i_wr, 1.0);
          }
        }
  }
  constraints.close();

  // contact pairs (stator top cell, layer bottom cell with the same x-range) and mid-plane cells
  const int    Ms = scene.fem->stator_cells_through_height;
  const double dz = scene.motor.stator.height_m / Ms;
  const int    mid_row = Ms % 2 == 0 ? Ms / 2 - 1 : (Ms - 1) / 2;
  eta_mid              = Ms % 2 == 0 ? 1.0 : 0.5;
  std::map<long, DoFHandler<2>::active_cell_iterator> top, bottom;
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
  }
  for (const auto &[ix, cell] : top)
    contact_pairs.emplace_back(cell, continuum() ? bottom.at(ix) : dof_handler.end());

  tr_top    = make_trace(1.0);
  tr_bottom = make_trace(0.0);
  tr_mid    = make_trace(eta_mid);

  DynamicSparsityPattern dsp(n_total);
  const unsigned int nd = fe.n_dofs_per_cell();
  std::vector<types::global_dof_index> idx(nd);
  for (const auto &cell : dof_handler.active_cell_iterators())
  {
    cell->get_dof_indices(idx);
    auto l = idx;
    if (cell->material_id() == stator_id)
      l.insert(l.end(), {i_lx, i_M});
    constraints.add_entries_local_to_global(l, dsp, false);
  }
  for (const auto &[s, u] : contact_pairs)
  {
    s->get_dof_indices(idx);
    auto l = idx;
    if (continuum())
    {
      u->get_dof_indices(idx);
      l.insert(l.end(), idx.begin(), idx.end());
    }
    else
      l.push_back(i_wr);
    constraints.add_entries_local_to_global(l, dsp, false);
  }
  for (auto i : {i_wr, i_lx, i_M})
    dsp.add(i, i);
  if (continuum() && d.theta_c * scene.motor.layer.normal_damping_factor > 0)
    make_viscous_operator(dsp);
  sparsity.copy_from(dsp);
  jacobian_matrix.reinit(sparsity);
  solution.reinit(n_total);
  residual.reinit(n_total);
}

void PlanarModel::make_viscous_operator(DynamicSparsityPattern &dsp)
{
  // The strain of C0 elements jumps across faces, so an element-local dx eps is not a consistent
  // strain rate. Instead the nodal material velocity u_dot = v_d M_L^-1 C_x u (lumped mass, FE_Q
  // on Gauss-Lobatto points: positive row sums) is interpolated and sigma_visc = theta C:eps(u_dot).
  const auto &m = scene.motor;
  const Elastic el = elastic(m.layer.youngs_modulus_pa, m.layer.poisson_ratio, m.contact_width_m, 0.0, 0.0, plane_stress);
  const double theta = d.theta_c * m.layer.normal_damping_factor; // eq. (28)
  const unsigned int nd = fe.n_dofs_per_cell();
  DynamicSparsityPattern dl(n_total);
  std::vector<types::global_dof_index> idx(nd);
  for (const auto &cell : dof_handler.active_cell_iterators())
    if (cell->material_id() == layer_id)
    {
      cell->get_dof_indices(idx);
      constraints.add_entries_local_to_global(idx, dl, false);
    }
  SparsityPattern sp_l;
  sp_l.copy_from(dl);
  SparseMatrix<double> K(sp_l), P(sp_l);
  Vector<double>       lumped(n_total);
  QGauss<2>            quad(degree + 1);
  FEValues<2>          fv(fe, quad, update_values | update_gradients | update_JxW_values);
  const FEValuesExtractors::Vector disp(0);
  for (const auto &cell : dof_handler.active_cell_iterators())
    if (cell->material_id() == layer_id)
    {
      FullMatrix<double> Kc(nd, nd), Cc(nd, nd);
      Vector<double>     mc(nd);
      fv.reinit(cell);
      for (unsigned int q = 0; q < quad.size(); ++q)
        for (unsigned int i = 0; i < nd; ++i)
        {
          const auto ei = fv[disp].symmetric_gradient(i, q);
          const auto vi = fv[disp].value(i, q);
          mc(i) += (vi[0] + vi[1]) * fv.JxW(q);
          for (unsigned int j = 0; j < nd; ++j)
          {
            const auto ej = fv[disp].symmetric_gradient(j, q);
            const auto gj = fv[disp].gradient(j, q);
            Kc(i, j) += el.width * (el.lambda * trace(ei) * trace(ej) + 2 * el.mu * (ei * ej)) * fv.JxW(q);
            Cc(i, j) += (vi[0] * gj[0][0] + vi[1] * gj[1][0]) * fv.JxW(q);
          }
        }
      cell->get_dof_indices(idx);
      constraints.distribute_local_to_global(Kc, idx, K);
      constraints.distribute_local_to_global(Cc, idx, P);
      constraints.distribute_local_to_global(mc, idx, lumped);
    }
  // P = v_d M_L^-1 C_x on the free layer dofs; zero rows for constrained dofs and w_r0 (rigid)
  for (types::global_dof_index i = 0; i < n_total; ++i)
    for (auto it = P.begin(i); it != P.end(i); ++it)
      it->value() = (i < n_dofs && !stator_dof[i] && !constraints.is_constrained(i) && lumped(i) > 0)
                      ? d.v_d * it->value() / lumped(i) : 0.0;
  viscous_sparsity.copy_from(dl);
  viscous_matrix.reinit(viscous_sparsity); // mmult rebuilds this pattern to that of K P
  K.mmult(viscous_matrix, P, Vector<double>(), true);
  viscous_matrix *= theta;
  have_viscous = true;
  for (types::global_dof_index i = 0; i < n_total; ++i)
    for (auto it = viscous_matrix.begin(i); it != viscous_matrix.end(i); ++it)
      dsp.add(i, it->column());
}

void PlanarModel::assemble(const bool with_jacobian)
{
  const auto t0 = std::chrono::steady_clock::now();
  const auto &m = scene.motor;
  if (with_jacobian)
    jacobian_matrix = 0;
  residual = 0;

  const unsigned int nd = fe.n_dofs_per_cell();
  QGauss<2>          quad(degree + 1);
  QGauss<1>          fquad(degree + 1);
  FEValues<2>        fv(fe, quad, update_values | update_gradients | update_quadrature_points | update_JxW_values);
  FEFaceValues<2>    ffv(fe, fquad, update_values | update_JxW_values);
  const FEValuesExtractors::Vector disp(0);

  const Elastic es = elastic(m.stator.effective_modulus_pa(), m.stator.poisson_ratio, m.stator.width_m,
                             m.stator.density_kg_m3, d.v_w, plane_stress);
  // massless layer by default (T_c = 0, Sec. 2.2.1); optional convected inertia with v_d
  const Elastic el = elastic(m.layer.youngs_modulus_pa, m.layer.poisson_ratio, m.contact_width_m,
                             scene.fem->layer_inertia ? m.layer.density_kg_m3 : 0.0, d.v_d, plane_stress);
  const double hs = m.stator.height_m;

  std::vector<types::global_dof_index> idx(nd);
  Vector<double>                       u_cell(nd);
  std::vector<SymmetricTensor<2, 2>>   eps(nd);
  std::vector<Tensor<1, 2>>            dxu(nd);

  // bulk: both bodies
  for (const auto &cell : dof_handler.active_cell_iterators())
  {
    const bool   stator = cell->material_id() == stator_id;
    const auto  &e      = stator ? es : el;
    const unsigned int n = stator ? nd + 2 : nd;
    FullMatrix<double> A(n, n);
    Vector<double>     r(n);
    fv.reinit(cell);
    cell->get_dof_indices(idx);
    auto l = idx;
    if (stator)
      l.insert(l.end(), {i_lx, i_M});
    for (unsigned int q = 0; q < quad.size(); ++q)
    {
      const double JxW = fv.JxW(q);
      const double x = fv.quadrature_point(q)[0], z = fv.quadrature_point(q)[1];
      for (unsigned int i = 0; i < nd; ++i)
      {
        eps[i] = fv[disp].symmetric_gradient(i, q);
        const auto g = fv[disp].gradient(i, q);
        dxu[i]       = Tensor<1, 2>({g[0][0], g[1][0]});
      }
      for (unsigned int i = 0; i < nd; ++i)
      {
        for (unsigned int j = 0; j < nd; ++j)
          A(i, j) += e.width *
                     (e.lambda * trace(eps[i]) * trace(eps[j]) + 2 * e.mu * (eps[i] * eps[j]) -
                      e.rho_v2 * (dxu[i] * dxu[j])) * JxW; // convected inertia -rho v^2 (dx u, dx w)
        if (stator)
        {
          A(i, nd) += kappa_x * fv[disp].value(i, q)[0] * JxW; // mean u_x multiplier
          A(nd, i) += kappa_x * fv[disp].value(i, q)[0] * JxW;
          // eigenstress sigma0_xx = M~ z / I_s, zero axial resultant (beam: -int M dw''), eq. (21)
          A(i, nd + 1) += 12.0 * moment_shape(x) * z / (hs * hs * hs) * eps[i][0][0] * JxW;
        }
      }
    }
    if (stator && cell->face(2)->at_boundary() && cell->face(2)->boundary_id() == s_bottom)
    { // stator foundation k_s (per unit length, vertical)
      ffv.reinit(cell, 2);
      for (unsigned int q = 0; q < fquad.size(); ++q)
        for (unsigned int i = 0; i < nd; ++i)
          for (unsigned int j = 0; j < nd; ++j)
            A(i, j) += m.stator.foundation_n_m2 * ffv[disp].value(i, q)[1] * ffv[disp].value(j, q)[1] *
                       ffv.JxW(q);
    }
    // the operator is linear in (u, lambda_x, M^): r = A U
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < n; ++j)
        r(i) += A(i, j) * solution(l[j]);
    if (with_jacobian)
      constraints.distribute_local_to_global(A, r, l, jacobian_matrix, residual);
    else
      constraints.distribute_local_to_global(r, l, residual);
  }

  if (have_viscous && damping_scale > 0) // Kelvin-Voigt layer, linear in U
  {
    Vector<double> r(n_total);
    viscous_matrix.vmult(r, solution);
    residual.add(damping_scale, r);
    if (with_jacobian)
      for (types::global_dof_index i = 0; i < n_total; ++i)
        for (auto it = viscous_matrix.begin(i); it != viscous_matrix.end(i); ++it)
          jacobian_matrix.add(i, it->column(), damping_scale * it->value());
  }

  // contact: integrate exactly on the sub-segments between the roots of the compression c(x)
  // and (foundation) of the Kelvin-Voigt force, eq. (40); F_N = H(c) <k_z c + d_z dc/dt>_+
  if (contact_on)
  {
    const QGauss<1> seg_quad(degree + 2);
    const double    dz_coef = damping_scale * d_z_eff;
    std::vector<double> vs, dvs, vu, dvu;
    for (const auto &[sc, uc] : contact_pairs)
    {
      const double x0 = sc->vertex(0)[0], dx = sc->vertex(1)[0] - x0;
      sc->get_dof_indices(idx);
      std::vector<types::global_dof_index> l = idx;
      for (unsigned int j = 0; j < nd; ++j)
        u_cell[j] = solution(idx[j]);
      const auto cs = coefficients(tr_top, u_cell);
      std::vector<double> cu(degree + 1, 0.0);
      if (continuum())
      {
        uc->get_dof_indices(idx);
        l.insert(l.end(), idx.begin(), idx.end());
        for (unsigned int j = 0; j < nd; ++j)
          u_cell[j] = solution(idx[j]);
        cu = coefficients(tr_bottom, u_cell);
      }
      else
      {
        l.push_back(i_wr);
        cu[0] = solution(i_wr);
      }
      const unsigned int n = l.size();
      // compression c = u_z(stator top) - u_z(upper) and force polynomial f
      std::vector<double> cc(degree + 1), ff(degree + 1);
      for (int k = 0; k <= degree; ++k)
        cc[k] = cs[k] - cu[k];
      for (int k = 0; k <= degree; ++k)
      {
        if (continuum())
          ff[k] = penalty * cc[k];
        else
        {
          // layer material derivative of the compression, eqs. (15), (47): -v_w w_s' - v_d w_u'
          const double ds = k < degree ? (k + 1) * cs[k + 1] / dx : 0.0;
          const double du = k < degree ? (k + 1) * cu[k + 1] / dx : 0.0;
          ff[k] = k_z_eff * cc[k] + dz_coef * (-d.v_w * ds - d.v_d * du);
        }
      }
      std::vector<double> cuts = {0.0, 1.0};
      std::vector<char>   c_root = {0, 0};
      for (double t : roots_in_unit_interval(cc))
        cuts.push_back(t), c_root.push_back(1);
      if (!continuum())
        for (double t : roots_in_unit_interval(ff))
          cuts.push_back(t), c_root.push_back(0);
      std::vector<std::size_t> order(cuts.size());
      for (std::size_t i = 0; i < order.size(); ++i)
        order[i] = i;
      std::sort(order.begin(), order.end(), [&](auto a, auto b) { return cuts[a] < cuts[b]; });

      FullMatrix<double> A(n, n);
      Vector<double>     r(n);
      // d c / d U_j and d f / d U_j at t
      auto basis = [&](double t, std::vector<double> &phi, std::vector<double> &dphi) {
        basis_at(tr_top, t, vs, dvs);
        phi.assign(n, 0.0), dphi.assign(n, 0.0);
        for (unsigned int j = 0; j < nd; ++j)
          phi[j] = vs[j], dphi[j] = dvs[j] / dx;
        if (continuum())
        {
          basis_at(tr_bottom, t, vu, dvu);
          for (unsigned int j = 0; j < nd; ++j)
            phi[nd + j] = -vu[j], dphi[nd + j] = -dvu[j] / dx;
        }
        else
          phi[nd] = -1.0, dphi[nd] = 0.0;
      };
      std::vector<double> phi, dphi;
      for (std::size_t s = 0; s + 1 < order.size(); ++s)
      {
        const double ta = cuts[order[s]], tb = cuts[order[s + 1]];
        if (tb - ta < 1e-14)
          continue;
        const double tm = 0.5 * (ta + tb);
        if (!(poly(cc, tm) > 0 && poly(ff, tm) > 0))
          continue;
        for (unsigned int q = 0; q < seg_quad.size(); ++q)
        {
          const double t = ta + (tb - ta) * seg_quad.point(q)[0];
          const double w = (tb - ta) * seg_quad.weight(q) * dx;
          basis(t, phi, dphi);
          const double F = poly(ff, t);
          for (unsigned int i = 0; i < n; ++i)
          {
            r(i) += F * phi[i] * w;
            if (with_jacobian)
              for (unsigned int j = 0; j < n; ++j)
              {
                // for the foundation, the upper trace's derivative enters through -v_d w_u'
                const double dF = continuum() ? penalty * phi[j]
                                              : k_z_eff * phi[j] +
                                                  dz_coef * (j < nd ? -d.v_w * dphi[j] : -d.v_d * dphi[j]);
                A(i, j) += phi[i] * dF * w;
              }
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
            const double t = cuts[ci], F = poly(ff, t), slope = dpoly(cc, t);
            if (F == 0 || slope == 0)
              continue;
            basis(t, phi, dphi);
            const double sign = side == 1 ? 1.0 : -1.0; // d/dt_b int^{t_b} = +f, d/dt_a = -f
            for (unsigned int i = 0; i < n; ++i)
              for (unsigned int j = 0; j < n; ++j)
                A(i, j) += sign * dx * F * phi[i] * (-phi[j] / slope);
          }
      }
      if (with_jacobian)
        constraints.distribute_local_to_global(A, r, l, jacobian_matrix, residual);
      else
        constraints.distribute_local_to_global(r, l, residual);
    }
    residual(i_wr) += preload_total; // eq. (26): the preload p over one wavelength
    if (with_jacobian && !continuum())
      jacobian_matrix.add(i_wr, i_wr, 1e-9 * k_z_eff * m.wavelength_m); // guards an empty contact set
  }
  else if (!continuum())
  {
    residual(i_wr) += solution(i_wr); // no contact: w_r0 = 0, decoupled
    if (with_jacobian)
      jacobian_matrix.add(i_wr, i_wr, 1.0);
  }
  else
  {
    // no contact, continuum layer: the layer hangs on the rotor; hold w_r0 = 0
    residual(i_wr) += kappa_A * solution(i_wr);
    if (with_jacobian)
      jacobian_matrix.add(i_wr, i_wr, kappa_A);
  }

  // amplitude row: first harmonic of the mid-plane u_z (formulation §2)
  {
    const QGauss<1> aq(std::max(8, 2 * degree + 4));
    std::vector<double> a_val, a_d;
    A1 = B1 = 0;
    std::vector<std::vector<double>> ca(mid_cells.size()), sa(mid_cells.size());
    for (std::size_t c = 0; c < mid_cells.size(); ++c)
    {
      const auto  &cell = mid_cells[c];
      const double x0 = cell->vertex(0)[0], dx = cell->vertex(1)[0] - x0;
      cell->get_dof_indices(idx);
      ca[c].assign(nd, 0.0), sa[c].assign(nd, 0.0);
      for (unsigned int q = 0; q < aq.size(); ++q)
      {
        const double t = aq.point(q)[0], x = x0 + t * dx, w = aq.weight(q) * dx * 2.0 / m.wavelength_m;
        basis_at(tr_mid, t, a_val, a_d);
        for (unsigned int j = 0; j < nd; ++j)
        {
          ca[c][j] += a_val[j] * std::cos(d.k * x) * w;
          sa[c][j] += a_val[j] * std::sin(d.k * x) * w;
        }
      }
      for (unsigned int j = 0; j < nd; ++j)
        A1 += ca[c][j] * solution(idx[j]), B1 += sa[c][j] * solution(idx[j]);
    }
    const auto &op = scene.operating_point;
    if (op.stator_amplitude_m)
    {
      const double amp = std::hypot(A1, B1);
      const bool   lin = amplitude_linear || amp == 0;
      residual(i_M) += kappa_amp * ((lin ? A1 : amp) - *op.stator_amplitude_m);
      if (with_jacobian)
        for (std::size_t c = 0; c < mid_cells.size(); ++c)
        {
          mid_cells[c]->get_dof_indices(idx);
          auto l = idx;
          l.push_back(i_M);
          FullMatrix<double> A(nd + 1, nd + 1);
          for (unsigned int j = 0; j < nd; ++j)
            A(nd, j) = kappa_amp * (lin ? ca[c][j] : (A1 * ca[c][j] + B1 * sa[c][j]) / amp);
          constraints.distribute_local_to_global(A, l, jacobian_matrix);
        }
    }
    else
    {
      residual(i_M) += kappa_A * (solution(i_M) - *op.moment_amplitude_n);
      if (with_jacobian)
        jacobian_matrix.add(i_M, i_M, kappa_A);
    }
  }
  t_assemble += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool PlanarModel::newton(const std::string &stage)
{
  const int    max_it = scene.fem->max_iterations;
  const double tol    = scene.fem->tolerance;
  assemble(true);
  double r0 = residual.l2_norm();
  // Convergence measure: the residual of each body relative to its own force scale, the preload
  // over a wavelength plus a round-off floor 1e-3 (E b) |u|_max of that body (so the tolerance
  // asks for ~1e-13 of its internal forces; this matters for very stiff stators). The rotor's
  // equilibrium, eq. (26), is checked on its own against p lambda.
  auto measure = [&]() {
    double r2[2] = {0, 0}, u_max[2] = {0, 0};
    for (types::global_dof_index i = 0; i < n_total; ++i)
    {
      const int b = i < n_dofs ? (stator_dof[i] ? 0 : 1) : (i == i_wr ? 1 : 0);
      r2[b] += residual(i) * residual(i);
      if (i < n_dofs)
        u_max[b] = std::max(u_max[b], std::abs(solution(i)));
    }
    const double es = kappa_A, el = scene.motor.layer.youngs_modulus_pa * scene.motor.contact_width_m;
    residual_scale = preload_total + 1e-3 * es * u_max[0];
    double rel = std::max(std::sqrt(r2[0]) / residual_scale, std::sqrt(r2[1]) / (preload_total + 1e-3 * el * u_max[1]));
    if (contact_on)
      rel = std::max(rel, std::abs(residual(i_wr)) / preload_total);
    return rel;
  };
  for (int it = 0; it < max_it; ++it)
  {
    const double rel = measure();
    result.residual_history.push_back(rel);
    if (opts.verbose)
      std::cerr << fmt::format("  [{}] Newton {:2d}: |R|/R_ref = {:.3e}\n", stage, it, rel);
    if (rel < tol)
      return true;
    ++result.iterations;
    Vector<double> delta(residual);
    delta *= -1.0;
    const auto t0 = std::chrono::steady_clock::now();
    SparseDirectUMFPACK lu;
    lu.initialize(jacobian_matrix);
    lu.solve(delta);
    t_solve += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    constraints.distribute(delta);
    // a step at round-off level with a small residual: the floor of double precision
    double du = 0, u_max = 1e-300;
    for (types::global_dof_index i = 0; i < n_dofs; ++i)
      du = std::max(du, std::abs(delta(i))), u_max = std::max(u_max, std::abs(solution(i)));
    if (du <= 1e-13 * u_max && rel < 1e-6)
    {
      if (opts.verbose)
        std::cerr << fmt::format("  [{}] step at round-off level; accepted at |R|/R_ref = {:.3e}\n", stage, rel);
      return true;
    }
    if (std::getenv("USM_FD_CHECK")) // debugging aid: directional derivative of R vs J delta
    {
      Vector<double> Jd(n_total), R0(residual), Rp(n_total);
      jacobian_matrix.vmult(Jd, delta);
      constraints.set_zero(Jd); // constrained rows carry only a diagonal
      const Vector<double> u0 = solution;
      for (double e : {1e-3, 1e-5, 1e-7})
      {
        solution = u0;
        solution.add(e, delta);
        assemble(false);
        Rp = residual;
        Rp -= R0;
        Rp /= e;
        Rp -= Jd;
        types::global_dof_index imax = 0;
        for (types::global_dof_index i = 0; i < n_total; ++i)
          if (std::abs(Rp(i)) > std::abs(Rp(imax)))
            imax = i;
        std::cerr << fmt::format("    FD check eps {:.0e}: |dR - J d| / |J d| = {:.3e}, worst row {} of {} ({}), {:.3e} vs Jd {:.3e}\n", e,
                                 Rp.l2_norm() / Jd.l2_norm(), imax, n_total, imax < n_dofs ? (stator_dof[imax] ? "stator" : "layer") : "extra", Rp(imax), Jd(imax));
      }
      solution = u0;
      assemble(true);
    }
    // backtracking line search on |R|
    const Vector<double> u_old = solution;
    double               step = 1.0, r_new = 0;
    for (int ls = 0; ls < 12; ++ls)
    {
      solution = u_old;
      solution.add(step, delta);
      assemble(false);
      r_new = residual.l2_norm();
      if (r_new < (1 - 1e-4 * step) * r0 || measure() < tol)
        break;
      step *= 0.5;
    }
    if (step < 1 && opts.verbose)
      std::cerr << fmt::format("  [{}]   line search: step {:.3g}\n", stage, step);
    assemble(true);
    r0 = residual.l2_norm();
  }
  const double rel = measure();
  result.residual_history.push_back(rel);
  return rel < tol;
}

void PlanarModel::postprocess()
{
  const auto &m = scene.motor;
  const double L = m.wavelength_m;
  const unsigned int nd = fe.n_dofs_per_cell();
  std::vector<types::global_dof_index> idx(nd);
  Vector<double> u_cell(nd);

  // mid-plane: mean, harmonic, peak
  double mean = 0, peak = 0;
  std::vector<double> xs, ws;
  for (const auto &cell : mid_cells)
  {
    const double x0 = cell->vertex(0)[0], dx = cell->vertex(1)[0] - x0;
    cell->get_dof_indices(idx);
    for (unsigned int j = 0; j < nd; ++j)
      u_cell[j] = solution(idx[j]);
    const auto c = coefficients(tr_mid, u_cell);
    for (int k = 0; k < 16; ++k)
    {
      const double t = (k + 0.5) / 16;
      xs.push_back(x0 + t * dx), ws.push_back(poly(c, t));
    }
    for (int k = 0; k <= degree; ++k)
      mean += c[k] / (k + 1) * dx / L;
  }
  for (double w : ws)
    peak = std::max(peak, std::abs(w - mean));
  result.stator_mean_m      = mean;
  result.stator_peak_m      = peak;
  result.stator_A1_m        = A1;
  result.stator_B1_m        = B1;
  result.stator_amplitude_m = std::hypot(A1, B1);
  result.moment_amplitude_n = solution(i_M);
  result.rotor_mean_m       = solution(i_wr) - mean;

  // contact zones, F_N samples
  if (contact_on)
  {
    std::vector<ContactZone> segs;
    double total = 0, force_integral = 0;
    for (const auto &[sc, uc] : contact_pairs)
    {
      const double x0 = sc->vertex(0)[0], dx = sc->vertex(1)[0] - x0;
      sc->get_dof_indices(idx);
      for (unsigned int j = 0; j < nd; ++j)
        u_cell[j] = solution(idx[j]);
      const auto cs = coefficients(tr_top, u_cell);
      std::vector<double> cu(degree + 1, 0.0);
      if (continuum())
      {
        uc->get_dof_indices(idx);
        for (unsigned int j = 0; j < nd; ++j)
          u_cell[j] = solution(idx[j]);
        cu = coefficients(tr_bottom, u_cell);
      }
      else
        cu[0] = solution(i_wr);
      std::vector<double> cc(degree + 1), ff(degree + 1);
      for (int k = 0; k <= degree; ++k)
      {
        cc[k] = cs[k] - cu[k];
        const double ds = k < degree ? (k + 1) * cs[k + 1] / dx : 0.0;
        const double du = k < degree ? (k + 1) * cu[k + 1] / dx : 0.0;
        ff[k] = continuum() ? penalty * cc[k]
                            : k_z_eff * cc[k] + damping_scale * d_z_eff * (-d.v_w * ds - d.v_d * du);
      }
      std::vector<double> cuts = {0.0, 1.0};
      for (double t : roots_in_unit_interval(cc))
        cuts.push_back(t);
      if (!continuum())
        for (double t : roots_in_unit_interval(ff))
          cuts.push_back(t);
      std::sort(cuts.begin(), cuts.end());
      for (std::size_t s = 0; s + 1 < cuts.size(); ++s)
      {
        const double tm = 0.5 * (cuts[s] + cuts[s + 1]);
        if (poly(cc, tm) > 0 && poly(ff, tm) > 0)
        {
          const double a = x0 + cuts[s] * dx, b = x0 + cuts[s + 1] * dx;
          if (!segs.empty() && std::abs(segs.back().x_end - a) < 1e-12 * L)
            segs.back().x_end = b;
          else
            segs.push_back({a, b});
          total += b - a;
          for (int k = 0; k <= degree; ++k) // exact: F is a polynomial on the sub-segment
            force_integral += ff[k] * (std::pow(cuts[s + 1], k + 1) - std::pow(cuts[s], k + 1)) / (k + 1) * dx;
        }
      }
      for (int k = 0; k <= 8; ++k)
      {
        const double t = k / 8.0;
        const double c = poly(cc, t), f = poly(ff, t);
        bool active = c > 0 && f > 0;
        result.samples.push_back({{x0 + t * dx, active ? f : 0.0, c, poly(cs, t)}});
      }
    }
    // periodic wrap: a zone through x~ = +-lambda/2
    if (segs.size() > 1 && std::abs(segs.front().x_begin + 0.5 * L) < 1e-12 * L &&
        std::abs(segs.back().x_end - 0.5 * L) < 1e-12 * L)
    {
      segs.front().x_begin = segs.back().x_begin - L;
      segs.pop_back();
    }
    result.zones = segs;
    result.alpha = total / L;
    if (!segs.empty())
    {
      const auto main = *std::max_element(segs.begin(), segs.end(), [](auto &a, auto &b) {
        return a.x_end - a.x_begin < b.x_end - b.x_begin;
      });
      result.b_m = -main.x_begin;
      result.c_m = main.x_end;
      // stator mid-plane u_z at c~, relative to its mean (App. B: w~_s(c~*))
      for (const auto &cell : mid_cells)
      {
        const double x0 = cell->vertex(0)[0], dx = cell->vertex(1)[0] - x0;
        if (main.x_end >= x0 && main.x_end <= x0 + dx)
        {
          cell->get_dof_indices(idx);
          for (unsigned int j = 0; j < nd; ++j)
            u_cell[j] = solution(idx[j]);
          result.w_s_at_c_m = poly(coefficients(tr_mid, u_cell), (main.x_end - x0) / dx) - mean;
          break;
        }
      }
    }
    result.normal_force_integral_n = force_integral;
  }
  result.n_dofs  = n_total;
  result.n_cells = triangulation.n_active_cells();
}

void PlanarModel::output_results() const
{
  if (opts.vtu_file.empty())
    return;
  Vector<double> u(n_dofs);
  for (types::global_dof_index i = 0; i < n_dofs; ++i)
    u(i) = solution(i);
  Vector<float> material(triangulation.n_active_cells());
  for (const auto &cell : triangulation.active_cell_iterators())
    material(cell->active_cell_index()) = cell->material_id();
  DataOut<2> data_out;
  data_out.attach_dof_handler(dof_handler);
  std::vector<DataComponentInterpretation::DataComponentInterpretation> interp(
    2, DataComponentInterpretation::component_is_part_of_vector);
  data_out.add_data_vector(u, std::vector<std::string>(2, "displacement"), DataOut<2>::type_dof_data, interp);
  data_out.add_data_vector(material, "material");
  data_out.build_patches(degree);
  const std::string tmp = opts.vtu_file + ".tmp";
  {
    std::ofstream out(tmp);
    data_out.write_vtu(out);
    require(out.good(), ("cannot write " + tmp));
  }
  std::rename(tmp.c_str(), opts.vtu_file.c_str());
}

NormalContactResult PlanarModel::run()
{
  const auto t0 = std::chrono::steady_clock::now();
  make_grid();
  setup_system();
  if (opts.verbose)
    std::cerr << fmt::format("usm-fem planar: {} cells, {} unknowns, degree {}, layer {}, plane {}\n",
                             triangulation.n_active_cells(), n_total, degree, scene.fem->layer_model,
                             scene.fem->plane_condition);

  // 1. free stator (linear): the excitation that gives the target A_1, no contact
  const bool want_contact = contact_on;
  contact_on       = false;
  amplitude_linear = true;
  bool ok          = newton("free stator");
  amplitude_linear = false;
  if (ok && scene.operating_point.stator_amplitude_m)
    ok = newton("free stator |A1,B1|");
  if (ok && want_contact)
  {
    // 2. start: stator moved by -p/k_s, rotor from the Winkler estimate of a sinusoidal stator
    //    (sin th - th cos th = p lambda k / (2 k_eff w^), Sec. 4 of the brief / reduced model)
    const auto  &m   = scene.motor;
    const double w   = std::max(std::hypot(A1, B1), 1e-12);
    const double k_e = continuum() ? d.k_z / (1 + 1 / scene.fem->normal_penalty_factor) : d.k_z;
    const double rhs = preload_total * d.k / (2 * k_e * w);
    double th = M_PI;
    if (rhs < M_PI)
    {
      double a = 0, b = M_PI;
      for (int i = 0; i < 200; ++i)
      {
        const double mth = 0.5 * (a + b);
        (std::sin(mth) - mth * std::cos(mth) < rhs ? a : b) = mth;
      }
      th = 0.5 * (a + b);
    }
    const double shift = m.stator.foundation_n_m2 > 0 ? -d.p / m.stator.foundation_n_m2 : 0.0;
    const unsigned int nd = fe.n_dofs_per_cell();
    std::vector<types::global_dof_index> idx(nd);
    std::vector<bool> done(n_dofs, false);
    solution(i_wr) = shift + w * std::cos(th) - (rhs >= M_PI ? d.p / k_e : 0.0);
    for (const auto &cell : dof_handler.active_cell_iterators())
    {
      cell->get_dof_indices(idx);
      for (unsigned int j = 0; j < nd; ++j)
        if (!done[idx[j]] && fe.system_to_component_index(j).first == 1)
        {
          done[idx[j]] = true;
          solution(idx[j]) = cell->material_id() == stator_id ? solution(idx[j]) + shift : solution(i_wr);
        }
    }
    constraints.distribute(solution);
    contact_on    = true;
    damping_scale = 0.0;
    ok            = newton("contact, elastic layer");
    // 3. continuation in d_z from the symmetric elastic solution (Sec. 3.3)
    if (ok && (continuum() ? have_viscous : d_z_eff > 0))
    {
      double done_s = 0, ds = 1.0;
      Vector<double> last = solution;
      while (ok && done_s < 1.0)
      {
        damping_scale = std::min(1.0, done_s + ds);
        if (newton(fmt::format("contact, d_z x {:.3g}", damping_scale)))
          done_s = damping_scale, last = solution, ds = std::min(1.0, 2 * ds);
        else if (ds > 1.0 / 64)
          solution = last, ds *= 0.5;
        else
          ok = false;
      }
    }
  }
  result.converged = ok;
  if (!ok)
  {
    result.failure = fmt::format("Newton did not converge in {} iterations per stage (relative residual "
                                 "history on stderr, tolerance {})",
                                 scene.fem->max_iterations, scene.fem->tolerance);
    std::cerr << "usm-fem planar: NOT CONVERGED; residual history:";
    for (double r : result.residual_history)
      std::cerr << fmt::format(" {:.2e}", r);
    std::cerr << "\n";
  }
  else
  {
    postprocess();
    output_results();
  }
  result.n_dofs          = n_total;
  result.n_cells         = triangulation.n_active_cells();
  result.assemble_time_s = t_assemble;
  result.solve_time_s    = t_solve;
  result.wall_time_s     = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}
} // namespace

NormalContactResult solve_normal_contact(const Scene &scene, const SolveOptions &options)
{
  if (!scene.fem)
    throw std::runtime_error(scene.source_file + ": the scene has no models.fem section");
  try
  {
    PlanarModel model(scene, options);
    return model.run();
  }
  catch (const dealii::ExceptionBase &e)
  {
    throw std::runtime_error(e.what());
  }
}
} // namespace usm::fem
