// Periodic cell of one wavelength in the lab frame (formulation.md §6): K phi = omega^2 M phi for
// the plane stator strip, optionally bonded to (or sprung against) the contact layer and rotor.
#include "periodic_cell.h"

#include <usm/derived.hpp>
#include <usm/fem/mesh_cache.hpp>
#include <usm/results.hpp>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <fstream>
#include <map>
#include <sstream>

namespace usm::fem
{
namespace periodic_cell
{

PeriodicCell::PeriodicCell(const PeriodicCellProblem &problem)
  : p(problem)
  , has_layer(problem.partner != PeriodicCellProblem::Partner::none &&
              problem.layer_model == PeriodicCellProblem::LayerModel::continuum)
  , has_rotor(problem.partner == PeriodicCellProblem::Partner::flexible)
  , k(2 * M_PI / problem.wavelength_m)
  , fe(FE_Q<2>(problem.degree), 2)
  , dof_handler(triangulation)
{
  AssertThrow(p.alpha >= 0 && p.alpha <= 1, ExcMessage("contact fraction alpha must lie in [0, 1]"));
  AssertThrow(p.degree >= 1 && p.cells_per_wavelength >= 2 && p.stator_cells >= 1,
              ExcMessage("periodic cell: degree >= 1, >= 2 cells per wavelength, >= 1 through the stator"));
}

const BodyMaterial &PeriodicCell::material(const types::material_id id) const
{
  return id == stator_id ? p.stator : id == layer_id ? p.layer : p.rotor;
}

bool PeriodicCell::in_zone(const double x) const
{
  return p.alpha > 0 && std::abs(x) <= 0.5 * p.alpha * p.wavelength_m * (1 + 1e-9) + 1e-12 * p.wavelength_m;
}

void PeriodicCell::make_grid()
{
  const std::string file = generate_mesh(
    "periodic_cell.geo",
    {{"L", p.wavelength_m}, {"hs", p.stator_height_m}, {"hc", has_layer ? p.layer_height_m : 0.0},
     {"hr", has_rotor ? p.rotor_height_m : 0.0},
     {"nx", double(p.cells_per_wavelength)}, {"ns", double(p.stator_cells)},
     {"nc", double(p.layer_cells)}, {"nr", double(p.rotor_cells)}, {"gs", progression_for_ratio(p.stator_cell_ratio, p.stator_cells)},
     {"layer", has_layer ? 1.0 : 0.0}, {"rotor", has_rotor ? 1.0 : 0.0}});
  if (has_rotor && !has_layer) // foundation model: rotor bottom sits h_c above the stator top
    AssertThrow(p.layer_height_m > 0, ExcMessage("flexible rotor needs the layer height"));
  GridIn<2> grid_in;
  grid_in.attach_triangulation(triangulation);
  std::ifstream in(file);
  grid_in.read_msh(in);
  triangulation.refine_global(p.refinements);
}

void PeriodicCell::setup_system()
{
  dof_handler.distribute_dofs(fe);
  constraints.clear();

  // Rigid rotor, continuum layer: the layer top is clamped (k != 0, so the rotor's rigid-body
  // motion does not enter the operational mode).
  if (has_layer && p.partner == PeriodicCellProblem::Partner::rigid)
    DoFTools::make_zero_boundary_constraints(dof_handler, layer_top_id, constraints);
  // Every body is periodic in x over one wavelength.
  DoFTools::make_periodicity_constraints(dof_handler, left_id, right_id, 0, constraints);

  // Bond: the layer's bottom nodes in the contact zone follow the coincident stator top nodes.
  if (has_layer)
  {
    std::vector<Point<2>> support_points(dof_handler.n_dofs());
    DoFTools::map_dofs_to_support_points(mapping, dof_handler, support_points);
    const double tol = 1e-9 * p.wavelength_m;
    std::map<std::pair<unsigned int, long long>, types::global_dof_index> stator_top;
    std::vector<types::global_dof_index> face_dofs(fe.n_dofs_per_face());
    auto key = [&](const types::global_dof_index dof, const unsigned int i) {
      return std::make_pair(fe.face_system_to_component_index(i).first,
                            static_cast<long long>(std::llround(support_points[dof][0] / tol)));
    };
    for (const auto &cell : dof_handler.active_cell_iterators())
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == stator_top_id)
        {
          cell->face(f)->get_dof_indices(face_dofs);
          for (unsigned int i = 0; i < face_dofs.size(); ++i)
            stator_top[key(face_dofs[i], i)] = face_dofs[i];
        }
    for (const auto &cell : dof_handler.active_cell_iterators())
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == layer_bottom_id)
        {
          cell->face(f)->get_dof_indices(face_dofs);
          for (unsigned int i = 0; i < face_dofs.size(); ++i)
          {
            const auto dof = face_dofs[i];
            if (!in_zone(support_points[dof][0]) || constraints.is_constrained(dof))
              continue;
            const auto partner = stator_top.find(key(dof, i));
            AssertThrow(partner != stator_top.end(),
                        ExcMessage("layer bottom node without a coincident stator top node"));
            constraints.add_line(dof);
            constraints.add_entry(dof, partner->second, 1.0);
          }
        }
  }
  constraints.close();

  DynamicSparsityPattern dsp(dof_handler.n_dofs());
  DoFTools::make_sparsity_pattern(dof_handler, dsp, constraints, false);
  add_face_springs(&dsp);
  sparsity_pattern.copy_from(dsp);
  stiffness_matrix.reinit(sparsity_pattern);
  mass_matrix.reinit(sparsity_pattern);
}

// Boundary springs per unit length acting on u_z: k_s on the stator bottom (eq. 24), k_r on the
// rotor top, and with the point layer the Winkler springs k_z over the zone (to ground for a rigid
// rotor, between stator top and rotor bottom otherwise), integrated exactly on the zone's part of
// each face. With dsp given, only the sparsity is built; otherwise the terms are assembled.
void PeriodicCell::add_face_springs(DynamicSparsityPattern *dsp)
{
  const unsigned int n_q = p.degree + 2;
  const unsigned int dofs_per_cell = fe.n_dofs_per_cell();
  const FEValuesExtractors::Scalar uz(1);
  const bool point_layer = p.partner != PeriodicCellProblem::Partner::none &&
                           p.layer_model == PeriodicCellProblem::LayerModel::foundation;
  const double half_zone = 0.5 * p.alpha * p.wavelength_m;

  std::map<long long, std::pair<DoFHandler<2>::active_cell_iterator, unsigned int>> rotor_bottom;
  const double tol = 1e-9 * p.wavelength_m;
  for (const auto &cell : dof_handler.active_cell_iterators())
    for (const unsigned int f : cell->face_indices())
      if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == rotor_bottom_id)
        rotor_bottom[std::llround(cell->face(f)->center()[0] / tol)] = {cell, f};

  std::vector<types::global_dof_index> dofs(dofs_per_cell), pair_dofs(2 * dofs_per_cell);
  FullMatrix<double> local(dofs_per_cell, dofs_per_cell), pair_local(2 * dofs_per_cell, 2 * dofs_per_cell);

  for (const auto &cell : dof_handler.active_cell_iterators())
    for (const unsigned int f : cell->face_indices())
    {
      if (!cell->face(f)->at_boundary())
        continue;
      const auto id = cell->face(f)->boundary_id();
      const double xa = std::min(cell->face(f)->vertex(0)[0], cell->face(f)->vertex(1)[0]);
      const double xb = std::max(cell->face(f)->vertex(0)[0], cell->face(f)->vertex(1)[0]);
      double stiffness = 0, lo = xa, hi = xb;
      if (id == stator_bottom_id)
        stiffness = p.stator_foundation_n_m2;
      else if (id == rotor_top_id)
        stiffness = p.rotor_foundation_n_m2;
      else if (id == stator_top_id && point_layer)
      {
        stiffness = p.layer_normal_stiffness_n_m2;
        lo = std::max(xa, -half_zone);
        hi = std::min(xb, half_zone);
      }
      if (stiffness == 0 || hi - lo <= tol)
        continue;

      const Quadrature<1> quad = face_interval_quadrature(cell, f, lo, hi, n_q);
      FEFaceValues<2> fv(mapping, fe, quad, update_values | update_quadrature_points | update_JxW_values);
      fv.reinit(cell, f);
      for (unsigned int q = 0; q < quad.size(); ++q)
        AssertThrow(std::abs(fv.quadrature_point(q)[0] - (lo + QGauss<1>(n_q).point(q)[0] * (hi - lo))) < tol,
                    ExcInternalError());
      cell->get_dof_indices(dofs);

      const bool to_rotor = id == stator_top_id && has_rotor;
      if (!to_rotor)
      {
        if (dsp)
          continue; // cell-local: already in the pattern
        local = 0;
        for (unsigned int q = 0; q < quad.size(); ++q)
          for (unsigned int i = 0; i < dofs_per_cell; ++i)
            for (unsigned int j = 0; j < dofs_per_cell; ++j)
              local(i, j) += stiffness * fv[uz].value(i, q) * fv[uz].value(j, q) * fv.JxW(q);
        constraints.distribute_local_to_global(local, dofs, stiffness_matrix);
        continue;
      }

      // Spring between the stator top and the rotor bottom face at the same x.
      const auto it = rotor_bottom.find(std::llround(cell->face(f)->center()[0] / tol));
      AssertThrow(it != rotor_bottom.end(), ExcMessage("stator top face without a rotor bottom face"));
      const auto &[rcell, rf] = it->second;
      const Quadrature<1> rquad = face_interval_quadrature(rcell, rf, lo, hi, n_q);
      FEFaceValues<2> rfv(mapping, fe, rquad, update_values | update_quadrature_points);
      rfv.reinit(rcell, rf);
      std::vector<types::global_dof_index> rdofs(dofs_per_cell);
      rcell->get_dof_indices(rdofs);
      std::copy(dofs.begin(), dofs.end(), pair_dofs.begin());
      std::copy(rdofs.begin(), rdofs.end(), pair_dofs.begin() + dofs_per_cell);
      if (dsp)
      {
        constraints.add_entries_local_to_global(pair_dofs, *dsp, false);
        continue;
      }
      pair_local = 0;
      for (unsigned int q = 0; q < quad.size(); ++q)
      {
        AssertThrow(std::abs(rfv.quadrature_point(q)[0] - fv.quadrature_point(q)[0]) < tol, ExcInternalError());
        std::vector<double> jump(2 * dofs_per_cell); // [u_z] = u_z(stator) - u_z(rotor)
        for (unsigned int i = 0; i < dofs_per_cell; ++i)
        {
          jump[i]                 = fv[uz].value(i, q);
          jump[i + dofs_per_cell] = -rfv[uz].value(i, q);
        }
        for (unsigned int i = 0; i < 2 * dofs_per_cell; ++i)
          for (unsigned int j = 0; j < 2 * dofs_per_cell; ++j)
            pair_local(i, j) += stiffness * jump[i] * jump[j] * fv.JxW(q);
      }
      constraints.distribute_local_to_global(pair_local, pair_dofs, stiffness_matrix);
    }
}

void PeriodicCell::assemble_system()
{
  const QGauss<2> quadrature(p.degree + 1);
  FEValues<2> fe_values(mapping, fe, quadrature, update_values | update_gradients | update_JxW_values);
  const unsigned int dofs_per_cell = fe.n_dofs_per_cell();
  const FEValuesExtractors::Vector u(0);
  FullMatrix<double> cell_K(dofs_per_cell, dofs_per_cell), cell_M(dofs_per_cell, dofs_per_cell);
  std::vector<types::global_dof_index> dofs(dofs_per_cell);
  std::vector<SymmetricTensor<2, 2>> eps(dofs_per_cell);
  std::vector<double> div(dofs_per_cell);
  std::vector<Tensor<1, 2>> val(dofs_per_cell);

  for (const auto &cell : dof_handler.active_cell_iterators())
  {
    const BodyMaterial &m = material(cell->material_id());
    const LameConstants l = lame(m, p.plane_stress);
    fe_values.reinit(cell);
    cell_K = 0;
    cell_M = 0;
    for (unsigned int q = 0; q < quadrature.size(); ++q)
    {
      const double w = m.width_m * fe_values.JxW(q);
      for (unsigned int i = 0; i < dofs_per_cell; ++i)
      {
        eps[i] = fe_values[u].symmetric_gradient(i, q);
        div[i] = trace(eps[i]);
        val[i] = fe_values[u].value(i, q);
      }
      for (unsigned int i = 0; i < dofs_per_cell; ++i)
        for (unsigned int j = 0; j <= i; ++j)
        {
          cell_K(i, j) += (l.lambda * div[i] * div[j] + 2 * l.mu * (eps[i] * eps[j])) * w;
          cell_M(i, j) += m.density_kg_m3 * (val[i] * val[j]) * w;
        }
    }
    for (unsigned int i = 0; i < dofs_per_cell; ++i)
      for (unsigned int j = i + 1; j < dofs_per_cell; ++j)
      {
        cell_K(i, j) = cell_K(j, i);
        cell_M(i, j) = cell_M(j, i);
      }
    cell->get_dof_indices(dofs);
    constraints.distribute_local_to_global(cell_K, dofs, stiffness_matrix);
    constraints.distribute_local_to_global(cell_M, dofs, mass_matrix);
  }
  add_face_springs(nullptr);
  stiffness_matrix.compress(VectorOperation::add);
  mass_matrix.compress(VectorOperation::add);
}

/// The contact's share of k_z over the zone, as a foundation of the whole wavelength (0 for a free
/// stator): <cos^2 kx> over |x| < alpha lambda / 2, relative to the whole wavelength.
double PeriodicCell::contact_foundation_n_m2() const
{
  if (p.partner == PeriodicCellProblem::Partner::none)
    return 0;
  const double k_z = p.layer_model == PeriodicCellProblem::LayerModel::foundation
                       ? p.layer_normal_stiffness_n_m2
                       : p.layer.width_m * p.layer.youngs_modulus_pa / p.layer_height_m;
  return k_z * (p.alpha + std::sin(2 * M_PI * p.alpha) / (2 * M_PI));
}

/// The Bernoulli-Euler beam's omega^2 at k on its foundation (and the contact's share of k_z over
/// the zone): the eigen-solver's default shift.
double PeriodicCell::beam_estimate_omega2() const
{
  const BodyMaterial &s = p.stator;
  const double A = s.width_m * p.stator_height_m;
  const double EI = s.youngs_modulus_pa * s.width_m * std::pow(p.stator_height_m, 3) / 12;
  return (EI * std::pow(k, 4) + p.stator_foundation_n_m2 + contact_foundation_n_m2()) / (s.density_kg_m3 * A);
}

/// The Timoshenko beam's lower omega^2 at k (shear with Cowper's coefficient and rotary inertia),
/// with the beam estimate's foundation and contact terms: the shift tried again where the
/// Bernoulli-Euler one finds no bending pair. For a thick strip (k h_s = 2.6: the planar strip of
/// the annular scene at its mean radius) the Bernoulli-Euler omega^2 is 3 times the bending
/// branch's, and the eigenpairs nearest it were other branches.
double PeriodicCell::timoshenko_estimate_omega2() const
{
  const BodyMaterial &s = p.stator;
  const usm::BeamSection section{s.youngs_modulus_pa, s.youngs_modulus_pa / (2 * (1 + s.poisson_ratio)),
                                 usm::cowper_shear_coefficient(s.poisson_ratio), s.density_kg_m3, s.width_m, p.stator_height_m,
                                 p.stator_foundation_n_m2 + contact_foundation_n_m2()};
  return usm::flexural_branch_omega2(section, k, usm::BeamTheory::timoshenko);
}

/// Eigenpair m (phi with its constraints distributed) classified: first-harmonic content of u_z in
/// the stator (uniform through the height: bending), times the stator's share of the kinetic energy.
/// fe_values: one for all modes of the solve (its cell-similarity cache carries over from mode to
/// mode, as it always did: a new one per mode moves the shares by 1e-13).
ModeInfo PeriodicCell::classify_mode(const Vector<double> &phi, const unsigned int m, FEValues<2> &fe_values) const
{
  const Quadrature<2> &quadrature = fe_values.get_quadrature();
  const FEValuesExtractors::Vector u(0);
  std::vector<Tensor<1, 2>> u_q(quadrature.size());
  double a_c = 0, a_s = 0, e_s = 0, t_s = 0, t = 0;
  // Fundamental x-harmonic of both components on every line z = const of quadrature points
  // (the mesh is structured: each row of cells shares its points' z), by Bessel's inequality
  // over the lines: share = sum_z (2/L) (|<u, cos kx>_z|^2 + |<u, sin kx>_z|^2) / |u|^2.
  struct Line
  {
    Tensor<1, 2> c, s; // sum of u cos(kx) JxW and u sin(kx) JxW on the line
    double       weight = 0; // sum of JxW
    unsigned int points = 0;
  };
  std::map<long long, Line> lines;
  for (const auto &cell : dof_handler.active_cell_iterators())
  {
    fe_values.reinit(cell);
    fe_values[u].get_function_values(phi, u_q);
    const BodyMaterial &mat = material(cell->material_id());
    for (unsigned int q = 0; q < quadrature.size(); ++q)
    {
      const double dA = fe_values.JxW(q), x = fe_values.quadrature_point(q)[0];
      const double kin = mat.density_kg_m3 * mat.width_m * u_q[q].norm_square() * dA;
      t += kin;
      if (cell->material_id() != stator_id)
        continue;
      t_s += kin;
      a_c += u_q[q][1] * std::cos(k * x) * dA;
      a_s += u_q[q][1] * std::sin(k * x) * dA;
      e_s += u_q[q].norm_square() * dA;
      Line &line = lines[std::llround(fe_values.quadrature_point(q)[1] / (1e-9 * p.wavelength_m))];
      line.c += u_q[q] * (std::cos(k * x) * dA);
      line.s += u_q[q] * (std::sin(k * x) * dA);
      line.weight += dA;
      ++line.points;
    }
  }
  double fundamental = 0;
  for (const auto &[z, line] : lines)
  {
    AssertThrow(line.points == lines.begin()->second.points,
                ExcMessage("periodic cell: quadrature points not on common lines z = const (unstructured mesh)"));
    // (2/L) |sum u cos JxW|^2 / alpha_z with alpha_z = weight / L
    fundamental += 2 * (line.c.norm_square() + line.s.norm_square()) / line.weight;
  }
  ModeInfo info;
  info.omega2        = eigenpairs.omega2[m];
  info.frequency_hz  = std::sqrt(std::max(info.omega2, 0.0)) / (2 * M_PI);
  const double purity = (a_c * a_c + a_s * a_s) / (0.5 * p.wavelength_m * p.stator_height_m * e_s);
  info.bending_score = purity * t_s / t;
  info.cos_share     = a_c * a_c / (a_c * a_c + a_s * a_s);
  info.residual      = eigenpairs.residuals[m];
  info.fundamental_share = fundamental / e_s;
  return info;
}

/// Whether the solve found an operational pair: two converged modes of bending score above 0.25.
bool PeriodicCell::has_operational_pair(const PeriodicCellResult &result) const
{
  unsigned int bending = 0;
  for (const auto &m : result.modes)
    bending += m.residual < 1e-4 && m.bending_score > 0.25;
  return bending >= 2;
}

/// The operational pair: the two best-scoring converged modes; the symmetric one has its crest at
/// x = 0. (Shift-invert may return pairs far from the target whose residual in the original
/// problem is poor; they take no part.) Their M-orthogonality is reported.
void PeriodicCell::choose_operational_pair(PeriodicCellResult &result) const
{
  std::vector<unsigned int> order;
  for (unsigned int m = 0; m < result.modes.size(); ++m)
    if (result.modes[m].residual < 1e-4)
      order.push_back(m);
  std::sort(order.begin(), order.end(), [&](unsigned a, unsigned b) {
    return result.modes[a].bending_score > result.modes[b].bending_score;
  });
  AssertThrow(has_operational_pair(result),
              ExcMessage(fmt::format("periodic cell: no bending pair with wave number k among the {} "
                                     "eigenpairs nearest omega^2 = {:.4g}",
                                     order.size(), result.target_omega2)));
  const bool first_symmetric = result.modes[order[0]].cos_share >= result.modes[order[1]].cos_share;
  result.symmetric     = first_symmetric ? order[0] : order[1];
  result.antisymmetric = first_symmetric ? order[1] : order[0];

  PETScWrappers::MPI::Vector Mx(eigenpairs.vectors[0]);
  const auto &xa = eigenpairs.vectors[result.symmetric], &xb = eigenpairs.vectors[result.antisymmetric];
  mass_matrix.vmult(Mx, xb);
  const double ab = xa * Mx, bb = xb * Mx;
  mass_matrix.vmult(Mx, xa);
  const double aa = xa * Mx;
  result.m_orthogonality = std::abs(ab) / std::sqrt(aa * bb);
}

PeriodicCellResult PeriodicCell::solve()
{
  PeriodicCellResult result;
  result.beam_estimate_omega2 = beam_estimate_omega2();
  const bool own_shift = !std::isfinite(p.solver.target_omega2);
  result.target_omega2 = own_shift ? result.beam_estimate_omega2 : p.solver.target_omega2;
  result.n_dofs = dof_handler.n_dofs();

  internal::isolate_constrained_dofs(constraints, stiffness_matrix, mass_matrix,
                                     1e4 * std::max(result.target_omega2, result.beam_estimate_omega2));
  solve_eigenpairs_and_classify(result);
  if (p.operational_pair && own_shift && !has_operational_pair(result))
  {
    // thick strip: no bending pair near the Bernoulli-Euler shift; once more about the Timoshenko
    // beam's (where the first shift finds the pair, nothing changes)
    const double first_solve_s = result.solve_time_s;
    result.target_omega2       = timoshenko_estimate_omega2();
    solve_eigenpairs_and_classify(result);
    result.solve_time_s += first_solve_s;
  }
  if (p.operational_pair)
    choose_operational_pair(result);
  else
    result.m_orthogonality = std::numeric_limits<double>::quiet_NaN();
  return result;
}

/// The eigenpairs nearest result.target_omega2, each classified (result.modes, this->modes).
void PeriodicCell::solve_eigenpairs_and_classify(PeriodicCellResult &result)
{
  eigenpairs = internal::solve_generalized(stiffness_matrix, mass_matrix, p.solver, result.target_omega2);
  result.solve_time_s = eigenpairs.solve_time_s;

  result.modes.clear();
  modes.clear();
  FEValues<2> fe_values(mapping, fe, QGauss<2>(p.degree + 2), update_values | update_quadrature_points | update_JxW_values);
  for (unsigned int m = 0; m < eigenpairs.omega2.size(); ++m)
  {
    Vector<double> phi(dof_handler.n_dofs());
    for (unsigned int i = 0; i < phi.size(); ++i)
      phi[i] = eigenpairs.vectors[m][i];
    constraints.distribute(phi);
    result.modes.push_back(classify_mode(phi, m, fe_values));
    modes.push_back(std::move(phi));
  }
}


void PeriodicCell::output_results(const PeriodicCellResult &result, const std::string &vtu_file) const
{
  DataOut<2> data_out;
  data_out.attach_dof_handler(dof_handler);
  const std::vector<DataComponentInterpretation::DataComponentInterpretation> vector(
    2, DataComponentInterpretation::component_is_part_of_vector);
  data_out.add_data_vector(modes[result.symmetric], std::vector<std::string>(2, "mode_symmetric"),
                           DataOut<2>::type_dof_data, vector);
  data_out.add_data_vector(modes[result.antisymmetric], std::vector<std::string>(2, "mode_antisymmetric"),
                           DataOut<2>::type_dof_data, vector);
  Vector<float> body(triangulation.n_active_cells());
  for (const auto &cell : triangulation.active_cell_iterators())
    body[cell->active_cell_index()] = cell->material_id();
  data_out.add_data_vector(body, "body");
  data_out.build_patches(mapping, p.degree);
  std::ostringstream out;
  data_out.write_vtu(out);
  usm::write_atomically(vtu_file, out.str());
}

PeriodicCellResult PeriodicCell::run(const std::string &vtu_file)
{
  Timer timer;
  make_grid();
  setup_system();
  assemble_system();
  PeriodicCellResult result = solve();
  compute_receptances(result);
  if (!vtu_file.empty())
    output_results(result, vtu_file);
  result.wall_time_s = timer.wall_time();
  return result;
}
} // namespace periodic_cell

PeriodicCellResult solve_periodic_cell(const PeriodicCellProblem &problem, const std::string &vtu_file)
{
  return periodic_cell::PeriodicCell(problem).run(vtu_file);
}
} // namespace usm::fem
