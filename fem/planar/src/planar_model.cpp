// The planar model's driver (fem/planar): model constants, the staged solve (free stator, normal
// contact with continuation in d_z, stick/slip) and the results; solve_normal_contact.
#include "planar_model.h"

#include <usm/results.hpp>

#include <deal.II/fe/fe_q.h>

#include <fmt/format.h>

#include <cmath>
#include <iostream>

namespace usm::fem
{
namespace planar
{
namespace
{
SolveOptions quiet_unless_writer(SolveOptions o)
{
  o.verbose = o.verbose && is_writer();
  return o;
}
} // namespace

PlanarModel::PlanarModel(const Scene &scene_, const SolveOptions &options)
  : scene(scene_)
  , opts(quiet_unless_writer(options))
  , d(derive(scene_))
  , degree(scene_.fem->degree)
  , plane_stress(scene_.fem->plane_condition == "stress")
  , n_proc(n_processes(options.communicator))
  , rank(process_rank(options.communicator))
  , fe(FE_Q<2>(scene_.fem->degree), 2)
  , linear_solver(options.communicator)
{
  const auto &m = scene.motor;
  if (flexible())
  { // the rotor material flows with v_d: convected inertia -rho_r v_d^2 (dx u, dx w), eq. (37)'s
    // (1 - v_r/v_w)^2 factor; elliptic only below the rotor's shear wave speed
    const double G_r = m.rotor.youngs_modulus_pa / (2 * (1 + m.rotor.poisson_ratio));
    const double c_r = std::sqrt(G_r / m.rotor.density_kg_m3);
    require(std::abs(d.v_d) < c_r,
            fmt::format("usm-fem: flexible rotor refused: |v_d| = {:.1f} m/s exceeds the rotor's shear wave speed "
                        "{:.1f} m/s (the steady problem is hyperbolic there); set motor.rotor.rigid=true",
                        std::abs(d.v_d), c_r));
    require(scene.fem->rotor_cells_through_height > 0,
            "usm-fem: a flexible rotor needs models.fem.rotor_cells_through_height > 0");
    kappa_xr = m.rotor.youngs_modulus_pa * m.rotor.width_m / (m.wavelength_m * m.rotor.height_m);
    kappa_wr = m.rotor.youngs_modulus_pa * m.rotor.width_m / m.wavelength_m;
  }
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
  now.contact = opts.contact;
  now.v_r     = d.v_r;
  now.v_d     = d.v_d;
  now.v_w     = d.v_w;
  mu          = m.friction_coefficient;
  now.coupling_scale = scene.fem->tangential_coupling ? 1.0 : 0.0;
  if (continuum())
  { // eps_T in units of the layer's own shear stiffness s G_c / h_c; the layer's damping is in the bulk
    now.slip_penalty = scene.fem->tangential_penalty_factor * m.contact_width_m * d.shear_modulus_c / m.layer.height_m;
    d_t = 0.0;
  }
  else
  { // the paper's point Kelvin-Voigt layer, eq. (49)
    now.slip_penalty = d.k_x;
    d_t = d.d_x;
  }
  if (opts.tangential)
    require(now.slip_penalty > 0, "usm-fem: tangential contact needs a positive tangential stiffness "
                     "(motor.layer.tangential_stiffness_factor / models.fem.tangential_penalty_factor)");
}

NormalContactResult PlanarModel::run()
{
  t_start = std::chrono::steady_clock::now();
  make_grid();
  setup_system();
  if (opts.verbose)
    std::cerr << fmt::format("usm-fem planar: {} cells, {} unknowns, degree {}, layer {}, plane {}\n",
                             triangulation.n_active_cells(), n_total, degree, scene.fem->layer_model,
                             scene.fem->plane_condition);

  // 1. free stator (linear): the excitation that gives the target A_1, no contact
  bool ok = false;
  {
    const SolveStateScope free_stator(now); // contact back to opts.contact afterwards
    now.contact = false;
    {
      const SolveStateScope linear(now);
      now.amplitude_linear = true;
      ok = newton("free stator");
    }
    if (ok && scene.operating_point.stator_amplitude_m)
      ok = newton("free stator |A1,B1|");
  }
  if (ok && now.contact)
  {
    // 2. start: stator moved by -p/k_s, rotor from the Winkler estimate (initial_contact_state)
    initial_contact_state();
    now.damping_scale = 0.0;
    ok                = newton("contact, elastic layer");
    // 3. continuation in d_z from the symmetric elastic solution (Sec. 3.3)
    if (ok && (continuum() ? have_viscous : d_z_eff > 0))
      ok = continue_damping();
  }
  if (ok && opts.tangential && now.contact)
  {
    // 4. stick/slip on the converged normal state: first decoupled (the recurrences alone),
    //    then with F_T acting on the bodies, by continuation in that coupling if needed
    now.tangential = true;
    const Vector<double> normal_state = solution;
    ok = solve_decoupled_then_coupled("stick/slip, decoupled");
    if (!ok && now.coupling_scale > 0)
      ok = continue_tangential_penalty(normal_state);
  }
  finish(ok);
  return result;
}

bool PlanarModel::continue_damping()
{
  const ContinuationSettings &c = opts.solver.continuation;
  double done_s = 0, ds = 1.0;
  Vector<double> last = solution;
  bool ok = true;
  while (ok && done_s < 1.0)
  {
    now.damping_scale = std::min(1.0, done_s + ds);
    if (newton(fmt::format("contact, d_z x {:.3g}", now.damping_scale)))
      done_s = now.damping_scale, last = solution, ds = std::min(1.0, c.step_growth * ds);
    else if (ds > c.damping_min_step)
      solution = last, ds *= c.step_cut;
    else
      ok = false;
  }
  return ok;
}

void PlanarModel::initial_contact_state()
{
  // 2. start: stator moved by -p/k_s, rotor from the Winkler estimate of a sinusoidal stator
  //    (sin th - th cos th = p lambda k / (2 k_eff w^), Sec. 4 of the brief / reduced model)
  const auto  &m   = scene.motor;
  const double w   = std::max(stator_harmonic().amplitude(), 1e-12);
  const double k_e = continuum() ? d.k_z / (1 + 1 / scene.fem->normal_penalty_factor) : d.k_z;
  const double rhs = preload_total * d.k / (2 * k_e * w);
  const double th = winkler_half_angle(rhs);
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
}

void PlanarModel::finish(const bool ok)
{
  result.converged = ok;
  if (!ok)
  {
    // The failure names its last residuals; the whole history goes to stderr only in verbose runs:
    // a continuation that cuts its step and then converges fails here on the way, and a quiet run
    // (the harness's) would alarm its user for a solve it recovered from. A failure that stays is
    // reported by the caller with this text.
    const std::vector<double> &h = result.residual_history;
    std::string last;
    for (std::size_t i = h.size() > 4 ? h.size() - 4 : 0; i < h.size(); ++i)
      last += fmt::format(" {:.2e}", h[i]);
    result.failure = fmt::format("Newton did not converge in {} iterations per stage (tolerance {}; last relative "
                                 "residuals{})",
                                 scene.fem->max_iterations, scene.fem->tolerance, last.empty() ? " none" : last);
    if (opts.verbose)
    {
      std::cerr << "usm-fem planar: NOT CONVERGED; residual history:";
      for (double r : h)
        std::cerr << fmt::format(" {:.2e}", r);
      std::cerr << "\n";
    }
  }
  else
  {
    postprocess(stator_harmonic());
    if (now.tangential)
      postprocess_tangential(assemble(false)); // node states at the converged solution
    output_results();
  }
  result.n_dofs          = n_total;
  result.n_cells         = triangulation.n_active_cells();
  result.assemble_time_s = t_assemble;
  result.solve_time_s    = t_solve;
  result.wall_time_s     = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
}
} // namespace planar

NormalContactResult solve_normal_contact(const Scene &scene, const SolveOptions &options)
{
  if (!scene.fem)
    throw std::runtime_error(scene.source_file + ": the scene has no models.fem section");
  try
  {
    planar::PlanarModel model(scene, options);
    return model.run();
  }
  catch (const dealii::ExceptionBase &e)
  {
    throw std::runtime_error(e.what());
  }
}
} // namespace usm::fem
