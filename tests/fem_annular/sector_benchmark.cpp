// The cost of the 3D sector model that issue 14 asks to be argued on paper "with a measured
// extrapolation": one linear solve of the stator's wave-frame stiffness (K with the inertia
// rho v_w^2 d^2/dx^2 of the steady travelling state) in 3D
// elasticity on a sector of one wavelength, with deal.II's distributed mesh (p4est), PETSc's CG
// with hypre's BoomerAMG, periodic in theta, clamped at r_i, loaded by a travelling pressure on the
// contact strip. A Cartesian box of the sector's size stands in for the curved sector (curvature
// does not change the cost). The benchmark times each phase at growing meshes whose (r, z) cells
// are the annular study's and whose theta cells scale with them, fits time ~ unknowns^a to the
// largest two, and prints the extrapolation to the requested full size. A benchmark, not a test:
// run it by hand, also under mpirun -np 2.
//
//   bench_sector_3d [scene.json] [--levels 1,2,4] [--full-theta-cells 32] [--teeth N]
//                   [--tooth-height-fraction 0.5]
// --teeth N: discrete teeth over the contact strip, N per wavelength, each tooth and each slot
// half a pitch wide and the given fraction of the height deep (Table 1 gives no tooth geometry;
// the cells in the slots are removed, so the mesh resolves every tooth with the theta cells of half
// a pitch).
#include <usm/exit_status.hpp>
#include <usm/results.hpp>
#include <usm/scene.hpp>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/function.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>
#include <deal.II/distributed/tria.h>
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
#include <deal.II/lac/petsc_precondition.h>
#include <deal.II/lac/petsc_solver.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace dealii;

namespace
{
struct Cost
{
  unsigned int theta_cells = 0, radial_cells = 0, height_cells = 0;
  types::global_cell_index cells = 0; ///< active cells (fewer than the product with teeth)
  types::global_dof_index unknowns = 0;
  double setup_s = 0, assembly_s = 0, amg_setup_s = 0, solve_s = 0, peak_mib = 0;
  unsigned int iterations = 0;
  double total() const { return setup_s + assembly_s + amg_setup_s + solve_s; }
};

/// One solve of the wave-frame operator (K with the inertia -rho v_w^2 (u_x, v_x)) u = f on the sector box
/// [0, lambda_m] x [r_i, r_a] x [0, h].
/// Discrete teeth: per wavelength, the slots' cells are removed over the strip's top.
struct Teeth
{
  unsigned int per_wavelength  = 0; ///< 0: the solid section
  double       height_fraction = 0.5;
};

/// The sector box [0, lambda_m] x [r_i, r_a] x [0, h] with nt x nr x nz cells, the slots between
/// the teeth removed; boundary ids by position: theta faces 0, 1 (periodic), r_i 2 (clamped),
/// top z = h 5 (the tooth tops or the whole top: loaded on the strip), every other face 6.
void sector_mesh(Triangulation<3> &result, const usm::MotorData &m, const double lambda, const unsigned int nt,
                 const unsigned int nr, const unsigned int nz, const Teeth &teeth)
{
  Triangulation<3> box;
  GridGenerator::subdivided_hyper_rectangle(box, {nt, nr, nz}, Point<3>(0, m.inner_radius_m, 0),
                                            Point<3>(lambda, m.outer_radius_m, m.stator.height_m));
  std::set<Triangulation<3>::active_cell_iterator> slots;
  if (teeth.per_wavelength > 0)
  {
    // teeth centred on theta~ = 0, so that the periodic faces see a tooth at both ends: a
    // quarter pitch must be whole cells
    if (nt % (4 * teeth.per_wavelength) != 0)
      throw std::invalid_argument(fmt::format("--teeth {}: {} theta cells do not split into teeth and slots of half a "
                                              "pitch each, centred on the periodic ends (need a multiple of {})",
                                              teeth.per_wavelength, nt, 4 * teeth.per_wavelength));
    const double pitch = lambda / teeth.per_wavelength, strip = m.outer_radius_m - m.contact_width_m,
                 slot_bottom = m.stator.height_m * (1 - teeth.height_fraction);
    for (const auto &cell : box.active_cell_iterators())
    {
      const Point<3> c = cell->center();
      if (c[1] > strip && c[2] > slot_bottom && std::fmod(c[0] + 0.25 * pitch, pitch) > 0.5 * pitch)
        slots.insert(cell);
    }
  }
  if (slots.empty())
    result.copy_triangulation(box);
  else
    GridGenerator::create_triangulation_with_removed_cells(box, slots, result);
  const double eps = 1e-9 * lambda;
  for (const auto &cell : result.active_cell_iterators())
    for (const unsigned int f : cell->face_indices())
      if (cell->face(f)->at_boundary())
      {
        const Point<3> c = cell->face(f)->center();
        types::boundary_id id = 6;
        if (std::abs(c[0]) < eps)
          id = 0;
        else if (std::abs(c[0] - lambda) < eps)
          id = 1;
        else if (std::abs(c[1] - m.inner_radius_m) < eps)
          id = 2;
        else if (std::abs(c[2] - m.stator.height_m) < eps)
          id = 5;
        cell->face(f)->set_boundary_id(id);
      }
}

Cost solve_sector(const usm::Scene &scene, const unsigned int nt, const unsigned int nr, const unsigned int nz,
                  const Teeth &teeth, const MPI_Comm comm)
{
  const auto  &m = scene.motor;
  const double r_m = 0.5 * (m.inner_radius_m + m.outer_radius_m), lambda = 2 * M_PI * r_m / m.n_waves;
  const double E = m.stator.youngs_modulus_pa, nu = m.stator.poisson_ratio, rho = m.stator.density_kg_m3;
  const double mu = E / (2 * (1 + nu)), lame = E * nu / ((1 + nu) * (1 - 2 * nu));
  const double v_w = scene.operating_point.frequency_hz * lambda; // wave speed at r_m
  const double strip = m.outer_radius_m - m.contact_width_m, pressure = 1e6;

  Cost c;
  c.theta_cells = nt, c.radial_cells = nr, c.height_cells = nz;
  Timer timer(comm, true);

  parallel::distributed::Triangulation<3> tria(comm);
  {
    Triangulation<3> coarse;
    sector_mesh(coarse, m, lambda, nt, nr, nz, teeth);
    tria.copy_triangulation(coarse);
  }
  c.cells = tria.n_global_active_cells();
  std::vector<GridTools::PeriodicFacePair<typename parallel::distributed::Triangulation<3>::cell_iterator>> periodic;
  GridTools::collect_periodic_faces(tria, 0, 1, 0, periodic);
  tria.add_periodicity(periodic);

  const FESystem<3> fe(FE_Q<3>(2), 3);
  DoFHandler<3>     dofs(tria);
  dofs.distribute_dofs(fe);
  c.unknowns = dofs.n_dofs();
  const IndexSet owned = dofs.locally_owned_dofs();
  IndexSet       relevant;
  DoFTools::extract_locally_relevant_dofs(dofs, relevant);
  AffineConstraints<double> constraints(relevant);
  DoFTools::make_periodicity_constraints(dofs, 0, 1, 0, constraints);
  VectorTools::interpolate_boundary_values(dofs, 2, Functions::ZeroFunction<3>(3), constraints);
  constraints.close();
  DynamicSparsityPattern dsp(relevant);
  DoFTools::make_sparsity_pattern(dofs, dsp, constraints, false);
  SparsityTools::distribute_sparsity_pattern(dsp, owned, comm, relevant);
  PETScWrappers::MPI::SparseMatrix A;
  A.reinit(owned, owned, dsp, comm);
  PETScWrappers::MPI::Vector f(owned, comm), u(owned, comm);
  c.setup_s = timer.wall_time();

  timer.restart();
  const QGauss<3>     q(3);
  const QGauss<2>     qf(3);
  FEValues<3>         fv(fe, q, update_values | update_gradients | update_JxW_values);
  FEFaceValues<3>     ff(fe, qf, update_values | update_quadrature_points | update_JxW_values);
  const unsigned int  nd = fe.n_dofs_per_cell();
  FullMatrix<double>  Ac(nd, nd);
  Vector<double>      fc(nd);
  std::vector<types::global_dof_index> ids(nd);
  for (const auto &cell : dofs.active_cell_iterators())
    if (cell->is_locally_owned())
    {
      fv.reinit(cell);
      Ac = 0, fc = 0;
      for (unsigned int k = 0; k < q.size(); ++k)
        for (unsigned int i = 0; i < nd; ++i)
        {
          const unsigned int ci = fe.system_to_component_index(i).first;
          for (unsigned int j = 0; j < nd; ++j)
          {
            const unsigned int cj = fe.system_to_component_index(j).first;
            const auto gi = fv.shape_grad(i, k), gj = fv.shape_grad(j, k);
            double a = lame * gi[ci] * gj[cj] + mu * gi[cj] * gj[ci];
            // the wave frame's inertia: rho u_tt = rho v_w^2 u_xx (x = r_m theta~, v_w = Omega lambda / 2 pi),
            // weakly -rho v_w^2 (u_x, v_x); harmonic m sees -(m Omega)^2 rho, as in the harmonic model
            if (ci == cj)
              a += mu * (gi * gj) - rho * v_w * v_w * gi[0] * gj[0];
            Ac(i, j) += a * fv.JxW(k);
          }
        }
      for (const unsigned int face : cell->face_indices())
        if (cell->face(face)->at_boundary() && cell->face(face)->boundary_id() == 5 && cell->face(face)->center()[1] > strip)
        {
          ff.reinit(cell, face);
          for (unsigned int k = 0; k < qf.size(); ++k)
            for (unsigned int i = 0; i < nd; ++i)
              if (fe.system_to_component_index(i).first == 2)
                fc(i) -= pressure * std::cos(2 * M_PI * ff.quadrature_point(k)[0] / lambda) * ff.shape_value(i, k) * ff.JxW(k);
        }
      cell->get_dof_indices(ids);
      constraints.distribute_local_to_global(Ac, fc, ids, A, f);
    }
  A.compress(VectorOperation::add);
  f.compress(VectorOperation::add);
  c.assembly_s = timer.wall_time();

  timer.restart();
  PETScWrappers::PreconditionBoomerAMG::AdditionalData amg_data;
  amg_data.symmetric_operator = true;
  amg_data.strong_threshold   = 0.5; // hypre's advice for 3D
  PETScWrappers::PreconditionBoomerAMG amg(A, amg_data);
  c.amg_setup_s = timer.wall_time();

  timer.restart();
  SolverControl               control(5000, 1e-8 * f.l2_norm());
  PETScWrappers::SolverCG     cg(control, comm);
  cg.solve(A, u, f, amg);
  c.iterations = control.last_step();
  c.solve_s = timer.wall_time();
  c.peak_mib = usm::peak_memory_mib();
  return c;
}

std::vector<unsigned int> parse_levels(const std::string &text)
{
  std::vector<unsigned int> v;
  std::stringstream         in(text);
  std::string               item;
  while (std::getline(in, item, ','))
    v.push_back(static_cast<unsigned int>(std::stoul(item)));
  return v;
}
} // namespace

int main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm     comm = MPI_COMM_WORLD;
  ConditionalOStream out(std::cout, Utilities::MPI::this_mpi_process(comm) == 0);
  std::string        scene_file = std::string(USM_SCENE_DIR) + "/reference.json";
  std::vector<unsigned int> levels{1, 2, 4};
  unsigned int              full_theta_cells = 32;
  Teeth                     teeth;
  try
  {
    for (int i = 1; i < argc; ++i)
    {
      const std::string a = argv[i];
      if (a == "--levels" && i + 1 < argc)
        levels = parse_levels(argv[++i]);
      else if (a == "--full-theta-cells" && i + 1 < argc)
        full_theta_cells = static_cast<unsigned int>(std::stoul(argv[++i]));
      else if (a == "--teeth" && i + 1 < argc)
        teeth.per_wavelength = static_cast<unsigned int>(std::stoul(argv[++i]));
      else if (a == "--tooth-height-fraction" && i + 1 < argc)
      {
        teeth.height_fraction = std::stod(argv[++i]);
        if (!(teeth.height_fraction > 0 && teeth.height_fraction < 1))
          throw std::invalid_argument("--tooth-height-fraction must lie in (0, 1)");
      }
      else if (!a.empty() && a[0] != '-')
        scene_file = a;
      else
        throw std::invalid_argument("unknown argument '" + a + "' (usage: bench_sector_3d [scene.json] [--levels 1,2,4] "
                                    "[--full-theta-cells 32] [--teeth N] [--tooth-height-fraction 0.5])");
    }
    const usm::Scene scene = usm::load_scene(scene_file);
    // the annular study's (r, z) mesh of this scene: (40 + 16) x 16 cells for the reference scene;
    // level l has (56 x 16) / (4 / l) cells in (r, z) and theta cells in the same proportion
    const unsigned int full_r = 56, full_z = 16;
    out << fmt::format("3D sector of one wavelength (Q2 elasticity, periodic, clamped at r_i, wave-frame inertia{}), "
                       "{} MPI process(es), BoomerAMG + CG to 1e-8\n",
                       teeth.per_wavelength ? fmt::format(", {} teeth per wavelength {:.2g} of the height deep",
                                                          teeth.per_wavelength, teeth.height_fraction)
                                            : std::string(),
                       Utilities::MPI::n_mpi_processes(comm))
        << "| cells (theta x r x z; active) | unknowns | set-up [s] | assembly [s] | AMG set-up [s] | CG [s] | iterations | "
           "total [s] | peak memory rank 0 [MiB] |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
    std::vector<Cost> costs;
    for (const unsigned int l : levels)
    {
      const Cost c = solve_sector(scene, full_theta_cells * l / 4, full_r * l / 4, full_z * l / 4, teeth, comm);
      costs.push_back(c);
      out << fmt::format("| {} x {} x {} ({}) | {} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {} | {:.2f} | {:.0f} |\n", c.theta_cells,
                         c.radial_cells, c.height_cells, c.cells, c.unknowns, c.setup_s, c.assembly_s, c.amg_setup_s, c.solve_s,
                         c.iterations, c.total(), c.peak_mib)
          << std::flush;
    }
    if (costs.size() >= 2)
    {
      const Cost  &a = costs[costs.size() - 2], &b = costs.back();
      const double exponent = std::log(b.total() / a.total()) / std::log(double(b.unknowns) / a.unknowns);
      // as DoFHandler counts them: Q2 nodes of every cell layer, the periodic copies included
      // with teeth: the largest mesh's count scaled with the cells (every direction refines alike)
      const double full_unknowns = teeth.per_wavelength ? b.unknowns * std::pow(double(full_theta_cells) / b.theta_cells, 3)
                                                        : 3.0 * (2 * full_theta_cells + 1) * (2 * full_r + 1) * (2 * full_z + 1);
      out << fmt::format("\ntime ~ unknowns^{:.2f} between the two largest; one solve at the full sector ({} x {} x {} "
                         "cells, {:.0f} unknowns): ",
                         exponent, full_theta_cells, full_r, full_z, full_unknowns);
      if (b.unknowns >= full_unknowns)
        out << fmt::format("{:.3g} s measured\n", b.total());
      else
        out << fmt::format("{:.3g} s extrapolated\n", b.total() * std::pow(full_unknowns / b.unknowns, exponent));
    }
  }
  catch (const std::invalid_argument &e)
  {
    std::cerr << "bench_sector_3d: " << e.what() << "\n";
    return usm::exit_bad_input;
  }
  catch (const usm::SceneError &e)
  {
    std::cerr << "bench_sector_3d: " << e.what() << "\n";
    return usm::exit_bad_input;
  }
  catch (const std::exception &e)
  {
    std::cerr << "bench_sector_3d: " << e.what() << "\n";
    return usm::exit_other;
  }
  return usm::exit_success;
}
