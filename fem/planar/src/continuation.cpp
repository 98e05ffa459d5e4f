// Continuation (fem/planar): in the coupling of F_T to the bodies, in the continuum layer's
// tangential penalty eps_T and in the rotor speed v_r; the speed-force curve F_motor(v_r).
#include <usm/roots.hpp>
#include "planar_model.h"

#include <usm/results.hpp>

#include <fmt/format.h>

#include <cmath>
#include <iostream>

namespace usm::fem
{
namespace planar
{
bool PlanarModel::continue_coupling(const double target)
{
  const ContinuationSettings &c = opts.solver.continuation;
  double done_s = now.coupling_scale, ds = target - now.coupling_scale;
  Vector<double> last = solution;
  bool ok = true;
  while (ok && done_s < target)
  {
    now.coupling_scale = std::min(target, done_s + ds);
    if (newton(fmt::format("stick/slip, F_T on the bodies x {:.3g}", now.coupling_scale)))
      done_s = now.coupling_scale, last = solution, ds = std::min(target, c.step_growth * ds);
    else if (ds > target * (continuum() ? c.coupling_min_step_continuum // the continuum has the eps_T
                                        : c.coupling_min_step_point))   // continuation to fall back on
      solution = last, ds *= c.step_cut;
    else
      ok = false;
  }
  return ok;
}

bool PlanarModel::solve_decoupled_then_coupled(const std::string &stage)
{
  const SolveStateScope decoupled(now); // the coupling back to its value
  const double          target = now.coupling_scale;
  now.coupling_scale           = 0.0;
  return newton(stage) && continue_coupling(target);
}

bool PlanarModel::restart_decoupled(const Vector<double> &start)
{
  // With F_T fed back the stick/slip problem need not have a unique solution, and the node states
  // followed from the last speed may belong to a branch that has ended (Newton then stagnates
  // with the states frozen). The decoupled problem's states follow from the upwind sweep alone:
  // restart there from the last converged state and continue in the coupling, as a cold start does.
  if (!now.tangential || now.coupling_scale == 0)
    return false;
  solution = start;
  if (opts.verbose)
    std::cerr << fmt::format("  [v_r = {:.5g} m/s] restart from the decoupled problem\n", now.v_r);
  bool ok = solve_decoupled_then_coupled("stick/slip, decoupled");
  if (!ok)
    ok = continue_tangential_penalty(start);
  return ok;
}

bool PlanarModel::continue_tangential_penalty(const Vector<double> &start)
{
  // The continuum layer's tangential penalty eps_T is a numerical parameter (F_motor converges as
  // eps_T grows, see the tests); the coupled problem is much better conditioned for a soft one.
  // Solve there (decoupled, then coupled) and raise eps_T to its value from converged states,
  // rescaling g = F_T / eps_T with it.
  if (!continuum() || !now.tangential || now.coupling_scale == 0)
    return false;
  const ContinuationSettings &c = opts.solver.continuation;
  // eps_T back to its value on return (reached when converged; the caller restores the solution)
  const SolveStateScope soft(now);
  double &k_t = now.slip_penalty;
  const double k_target = k_t;
  auto set_penalty = [&](double k) { // and rescale the current g to the same F_T
    for (std::size_t j = 0; j < nodes.size(); ++j)
      solution(i_g0 + j) *= k_t / k;
    k_t = k;
  };
  solution = start; // its g belong to the target penalty
  set_penalty(k_target * c.eps_t_start);
  if (opts.verbose)
    std::cerr << fmt::format("  [v_r = {:.5g} m/s] continuation in eps_T from {:g} of its value\n", now.v_r, c.eps_t_start);
  bool ok = solve_decoupled_then_coupled("stick/slip, soft eps_T, decoupled");
  double growth = c.eps_t_growth_max, k_last = k_t;
  Vector<double> last = solution;
  while (ok && k_t < k_target)
  {
    set_penalty(std::min(k_target, k_t * growth));
    if (newton(fmt::format("stick/slip, eps_T x {:.3g}", k_t / k_target)))
      last = solution, k_last = k_t, growth = std::min(c.eps_t_growth_max, growth * growth);
    else if (growth > c.eps_t_growth_min)
      k_t = k_last, solution = last, growth = std::sqrt(growth);
    else
      ok = false;
  }
  return ok;
}

bool PlanarModel::solve_at_speed(const double v_r)
{
  t_start = std::chrono::steady_clock::now();
  result  = NormalContactResult{};
  t_assemble = t_solve = 0;
  // continuation in v_r: on failure, cut the step from the last converged speed
  const ContinuationSettings &c = opts.solver.continuation;
  const Vector<double> start = solution;
  double v_done = now.v_r, step = v_r - now.v_r;
  Vector<double> last = solution;
  bool ok = true;
  while (ok && v_done != v_r)
  {
    const double v = std::abs(v_r - v_done) <= std::abs(step) ? v_r : v_done + step;
    now.set_rotor_speed(v);
    if (newton(fmt::format("v_r = {:.5g} m/s", v)) || restart_decoupled(last))
      v_done = v, last = solution, step *= c.step_growth; // grow the step again after a retaken one
    else if (std::abs(step) > c.speed_min_step_relative * std::abs(v_r - v_done) + c.speed_min_step_m_s)
      solution = last, step *= c.speed_step_cut;
    else
      ok = false;
  }
  if (!ok)
    solution = start, now.set_rotor_speed(v_done); // at the last converged speed
  finish(ok);
  return ok;
}
} // namespace planar

SpeedForceResult solve_speed_force(const Scene &scene_in, const int points, const double beyond,
                                   const SolveOptions &options)
{
  if (!scene_in.fem)
    throw std::runtime_error(scene_in.source_file + ": the scene has no models.fem section");
  const auto t0 = std::chrono::steady_clock::now();
  SpeedForceResult out;
  Scene scene = scene_in;
  scene.operating_point.rotor_speed_m_s = 0.0; // stall
  SolveOptions o = options;
  o.tangential   = true;
  o.vtu_file.clear();
  try
  {
    planar::PlanarModel model(scene, o);
    auto fail = [&](const std::string &what) {
      out.converged = false;
      out.failure   = what + ": " + model.last_result().failure;
      out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return out;
    };
    const NormalContactResult stall = model.run();
    ++out.solves;
    if (!stall.converged)
      return fail("stall (v_r = 0)");
    const auto stall_state = model.checkpoint();
    out.stall_force_n      = stall.tangential.motor_force_n;
    out.drives_at_stall    = out.stall_force_n > 0;
    double v_nl            = NAN;
    if (out.drives_at_stall)
    {
      // coarse march towards negative v_r (the rotor runs against the wave, Sec. 2) until the
      // motor force changes sign; then TOMS 748 on the bracket
      const SpeedForceSettings &sfs = options.solver.speed_force;
      const double step = -sfs.march_step * std::max(model.surface_speed_estimate(), sfs.march_floor_m_s);
      double va = 0, fa = out.stall_force_n, vb = NAN, fb = NAN;
      auto   ca = stall_state;
      decltype(ca) cb;
      for (int i = 1; i <= sfs.march_steps && std::isnan(vb); ++i)
      {
        const double v = i * step;
        if (!model.solve_at_speed(v))
          return fail(fmt::format("v_r = {:.4g} m/s", v));
        ++out.solves;
        const double f = model.last_result().tangential.motor_force_n;
        if (f > 0)
          va = v, fa = f, ca = model.checkpoint();
        else
          vb = v, fb = f, cb = model.checkpoint();
        if (options.verbose)
          progress(fmt::format("fem speed-force: bracketing the no-load speed, v_r = {:.4f} m/s, F = {:.3f} N", v, f));
      }
      if (std::isnan(vb))
        return fail(fmt::format("no sign change of F_motor down to {:g}x the stator surface speed",
                                sfs.march_steps * sfs.march_step));
      // the root by TOMS 748 (usm/roots.hpp, as the reduced model), every solve started from the
      // converged state nearest in v_r; the state at the root is solved once more for out.no_load
      std::vector<std::pair<double, decltype(ca)>> states{{va, ca}, {vb, cb}};
      struct SolveFailed
      {
        double v;
      };
      auto force_at = [&](double v) {
        const auto nearest = std::min_element(states.begin(), states.end(), [v](const auto &x, const auto &y) {
          return std::abs(x.first - v) < std::abs(y.first - v);
        });
        model.restore(nearest->second);
        if (!model.solve_at_speed(v))
          throw SolveFailed{v};
        ++out.solves;
        states.emplace_back(v, model.checkpoint());
        return model.last_result().tangential.motor_force_n;
      };
      try
      {
        v_nl = bracketed_root(force_at, vb, fb, va, fa, sfs.root_tolerance * std::abs(vb), sfs.root_iterations);
        force_at(v_nl);
        out.no_load = model.last_result();
      }
      catch (const SolveFailed &e)
      {
        return fail(fmt::format("no-load search, v_r = {:.6g} m/s", e.v));
      }
      catch (const std::runtime_error &e)
      {
        out.converged   = false;
        out.failure     = std::string("no-load search: ") + e.what();
        out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return out;
      }
    }
    out.no_load_speed_m_s = v_nl;
    // the curve: from stall to `beyond` times the no-load speed (or the surface speed estimate)
    const double v_end = beyond * (std::isnan(v_nl) ? -model.surface_speed_estimate() : v_nl);
    model.restore(stall_state);
    out.points.push_back(stall);
    for (int i = 1; i < points; ++i)
    {
      const double v = v_end * i / (points - 1);
      if (!model.solve_at_speed(v))
        return fail(fmt::format("speed-force point v_r = {:.4g} m/s", v));
      ++out.solves;
      out.points.push_back(model.last_result());
      if (options.verbose)
        progress(fmt::format("fem speed-force: point {}/{}: v_r = {:.4f} m/s, F_motor = {:.3f} N", i + 1, points, v,
                             model.last_result().tangential.motor_force_n));
    }
    out.converged = true;
  }
  catch (const dealii::ExceptionBase &e)
  {
    throw std::runtime_error(e.what());
  }
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}
} // namespace usm::fem
