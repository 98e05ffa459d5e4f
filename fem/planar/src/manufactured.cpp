// Manufactured solution for the stator-strip operator of the planar model: plane elasticity with
// convected inertia -rho v^2 (dx u, dx w), a vertical foundation k_s on the bottom, periodicity in
// x and the mean-u_x multiplier. Exact field (periodic in x, smooth in z):
//   u_x = A sin(kx) g(z), g = 1 + z/H + (z/H)^2;   u_z = B cos(kx) q(z), q = exp(z/H).
// Body force f = -div sigma + rho v^2 dxx u; tractions sigma n (top) and sigma n + k_s u_z e_z
// (bottom). Optimal rates: L2 ~ h^(p+1), H1 ~ h^p. The cell operator is the model's own
// (add_bulk_cell_matrix, materials.h); only the loads and the boundary terms are set up here.
#include "materials.h"

#include <usm/fem/planar.hpp>

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/vector_tools.h>

#include <cmath>

namespace usm::fem
{
namespace
{
using namespace dealii;
using planar::add_bulk_cell_matrix;

struct Data
{
  double L = 1.0, h = 0.25, k = 2 * M_PI, H = 0.2, A = 1.0, B = 0.7;
  double E = 1.0, nu = 0.3, rho_v2 = 0.1, k_s = 2.0;
  double lambda, mu;
  Data(bool plane_stress)
  {
    const LameConstants l = lame_constants(E, nu, plane_stress);
    lambda = l.lambda, mu = l.mu;
  }
  double g(double z) const { return 1 + z / H + z * z / (H * H); }
  double dg(double z) const { return 1 / H + 2 * z / (H * H); }
  double ddg(double) const { return 2 / (H * H); }
  double q(double z) const { return std::exp(z / H); }
  double dq(double z) const { return q(z) / H; }
  double ddq(double z) const { return q(z) / (H * H); }

  SymmetricTensor<2, 2> stress(const Point<2> &p) const
  {
    const double x = p[0], z = p[1], c = std::cos(k * x), s = std::sin(k * x);
    const double exx = A * k * c * g(z), ezz = B * c * dq(z), exz = 0.5 * (A * s * dg(z) - B * k * s * q(z));
    SymmetricTensor<2, 2> t;
    t[0][0] = (lambda + 2 * mu) * exx + lambda * ezz;
    t[1][1] = lambda * exx + (lambda + 2 * mu) * ezz;
    t[0][1] = 2 * mu * exz;
    return t;
  }
  Tensor<1, 2> body_force(const Point<2> &p) const
  {
    const double x = p[0], z = p[1], c = std::cos(k * x), s = std::sin(k * x);
    const double div_x = -k * s * ((lambda + 2 * mu) * A * k * g(z) + lambda * B * dq(z)) +
                         mu * s * (A * ddg(z) - B * k * dq(z));
    const double div_z = mu * k * c * (A * dg(z) - B * k * q(z)) +
                         c * (lambda * A * k * dg(z) + (lambda + 2 * mu) * B * ddq(z));
    Tensor<1, 2> f;
    f[0] = -div_x + rho_v2 * (-k * k * A * s * g(z));
    f[1] = -div_z + rho_v2 * (-k * k * B * c * q(z));
    return f;
  }
};

class Exact : public Function<2>
{
public:
  explicit Exact(const Data &d) : Function<2>(2), d(d) {}
  double value(const Point<2> &p, unsigned int c) const override
  {
    return c == 0 ? d.A * std::sin(d.k * p[0]) * d.g(p[1]) : d.B * std::cos(d.k * p[0]) * d.q(p[1]);
  }
  Tensor<1, 2> gradient(const Point<2> &p, unsigned int c) const override
  {
    Tensor<1, 2> t;
    if (c == 0)
      t[0] = d.A * d.k * std::cos(d.k * p[0]) * d.g(p[1]), t[1] = d.A * std::sin(d.k * p[0]) * d.dg(p[1]);
    else
      t[0] = -d.B * d.k * std::sin(d.k * p[0]) * d.q(p[1]), t[1] = d.B * std::cos(d.k * p[0]) * d.dq(p[1]);
    return t;
  }

private:
  const Data &d;
};
} // namespace

ManufacturedErrors run_manufactured(const int degree, const int cells_x, const int cells_z, const bool plane_stress)
{
  const Data d(plane_stress);
  // unit width: the model's Elastic with the manufactured solution's constants
  const planar::Elastic material{d.lambda, d.mu, 1.0, d.rho_v2};
  Triangulation<2> tria;
  GridGenerator::subdivided_hyper_rectangle(tria, {unsigned(cells_x), unsigned(cells_z)},
                                            Point<2>(-0.5 * d.L, -0.5 * d.h), Point<2>(0.5 * d.L, 0.5 * d.h),
                                            true); // ids: 0 left, 1 right, 2 bottom, 3 top
  FESystem<2>   fe(FE_Q<2>(degree), 2);
  DoFHandler<2> dof(tria);
  dof.distribute_dofs(fe);
  const auto n = dof.n_dofs(), i_lx = n;

  AffineConstraints<double> constraints;
  std::vector<GridTools::PeriodicFacePair<DoFHandler<2>::cell_iterator>> pairs;
  GridTools::collect_periodic_faces(dof, 0, 1, 0, pairs);
  DoFTools::make_periodicity_constraints<2, 2, double>(pairs, constraints);
  constraints.close();

  const unsigned int nd = fe.n_dofs_per_cell();
  DynamicSparsityPattern dsp(n + 1);
  std::vector<types::global_dof_index> idx(nd);
  for (const auto &cell : dof.active_cell_iterators())
  {
    cell->get_dof_indices(idx);
    idx.push_back(i_lx);
    constraints.add_entries_local_to_global(idx, dsp, false);
    idx.pop_back();
  }
  SparsityPattern sp;
  sp.copy_from(dsp);
  SparseMatrix<double> K(sp);
  Vector<double>       rhs(n + 1), u(n + 1);

  QGauss<2>       quad(degree + 2);
  QGauss<1>       fquad(degree + 2);
  FEValues<2>     fv(fe, quad, update_values | update_gradients | update_quadrature_points | update_JxW_values);
  FEFaceValues<2> ffv(fe, fquad, update_values | update_quadrature_points | update_normal_vectors | update_JxW_values);
  const FEValuesExtractors::Vector disp(0);
  for (const auto &cell : dof.active_cell_iterators())
  {
    FullMatrix<double> A(nd + 1, nd + 1);
    Vector<double>     r(nd + 1);
    fv.reinit(cell);
    add_bulk_cell_matrix(material, fv, A); // the model's own bulk operator
    for (unsigned int q = 0; q < quad.size(); ++q)
    {
      const auto f = d.body_force(fv.quadrature_point(q));
      for (unsigned int i = 0; i < nd; ++i)
      {
        A(i, nd) += fv[disp].value(i, q)[0] * fv.JxW(q);
        A(nd, i) += fv[disp].value(i, q)[0] * fv.JxW(q);
        r(i) += f * fv[disp].value(i, q) * fv.JxW(q);
      }
    }
    for (unsigned int fi = 2; fi < 4; ++fi)
      if (cell->face(fi)->at_boundary())
      {
        ffv.reinit(cell, fi);
        for (unsigned int q = 0; q < fquad.size(); ++q)
        {
          const auto   p = ffv.quadrature_point(q);
          Tensor<1, 2> t = d.stress(p) * ffv.normal_vector(q);
          if (fi == 2)
            t[1] += d.k_s * d.B * std::cos(d.k * p[0]) * d.q(p[1]);
          for (unsigned int i = 0; i < nd; ++i)
          {
            r(i) += t * ffv[disp].value(i, q) * ffv.JxW(q);
            if (fi == 2)
              for (unsigned int j = 0; j < nd; ++j)
                A(i, j) += d.k_s * ffv[disp].value(i, q)[1] * ffv[disp].value(j, q)[1] * ffv.JxW(q);
          }
        }
      }
    cell->get_dof_indices(idx);
    idx.push_back(i_lx);
    constraints.distribute_local_to_global(A, r, idx, K, rhs);
    idx.pop_back();
  }
  SparseDirectUMFPACK lu;
  lu.initialize(K);
  u = rhs;
  lu.solve(u);
  constraints.distribute(u);

  Vector<double> uh(n);
  for (types::global_dof_index i = 0; i < n; ++i)
    uh(i) = u(i);
  const Exact    exact(d);
  Vector<float>  diff(tria.n_active_cells());
  const QGauss<2> eq(degree + 3);
  VectorTools::integrate_difference(dof, uh, exact, diff, eq, VectorTools::L2_norm);
  const double l2 = VectorTools::compute_global_error(tria, diff, VectorTools::L2_norm);
  VectorTools::integrate_difference(dof, uh, exact, diff, eq, VectorTools::H1_seminorm);
  const double h1 = VectorTools::compute_global_error(tria, diff, VectorTools::H1_seminorm);
  return {l2, h1, static_cast<unsigned int>(n)};
}
} // namespace usm::fem
