// Resonance (fem/planar): pseudo-arclength continuation of the normal contact problem in the
// excitation frequency at fixed M^ through the turning points; the resonance curve and its folds.
#include "planar_model.h"
#include "turning_points.h"
#include <usm/fem/independent_solves.hpp>
#include <usm/fem/jump_frequencies.hpp>

#include <fmt/format.h>

#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>

namespace usm::fem
{
namespace planar
{
/// A branch point in full contact (alpha = 1): there the problem at fixed M^ is linear (F_N = k_z g
/// + d_z v_d g' on the whole wavelength), so f has no turning point; a reversal of f there is the
/// continuation's noise (seen on a strip stiffened 512 times, docs/jump_cause.md §3), not a fold.
namespace
{
bool in_full_contact(const std::array<double, 4> &point) { return point[2] >= 1.0 - 1e-12; }

/// f reverses at `mid` between its neighbours along a trace, outside full contact: a turning
/// point (the one rule of trace_frequency's first-fold end and of find_turning_points)
bool turns_at(const std::array<double, 4> &before, const std::array<double, 4> &mid, const std::array<double, 4> &after)
{
  return (mid[0] - before[0]) * (after[0] - mid[0]) < 0 && !in_full_contact(mid);
}
} // namespace

double PlanarModel::ArclengthNorm::dot(const Vector<double> &a, const double af, const Vector<double> &b,
                                       const double bf) const
{
  double s = 0;
  for (types::global_dof_index i = 0; i < a.size(); ++i)
    if (i != i_M)
      s += a(i) * b(i);
  return s / u_ref2 + af * bf * w_f;
}

void PlanarModel::frequency_derivative(const double f, Vector<double> &Rf)
{
  const double h = opts.solver.resonance.derivative_step * f;
  set_frequency(f + h);
  assemble(false);
  Rf = residual;
  set_frequency(f - h);
  assemble(false);
  Rf -= residual;
  Rf /= 2 * h;
  set_frequency(f);
}

bool PlanarModel::correct_on_arclength(const ArclengthNorm &norm, const Vector<double> &Xp, const double fp,
                                       const Vector<double> &tU, const double tf, double &fc, StatorHarmonic &last)
{
  const ResonanceSettings &rs = opts.solver.resonance;
  const double   tol = std::max(scene.fem->tolerance, rs.tolerance_floor);
  Vector<double> Rf(n_total), z1(n_total), z2(n_total);
  for (int it = 0; it < rs.corrector_iterations; ++it)
  {
    frequency_derivative(fc, Rf);
    last = assemble(true).harmonic;
    const double rel = residual_measure();
    Vector<double> dX = solution;
    dX -= Xp;
    const double N = norm.dot(tU, tf, dX, fc - fp);
    if (rel < tol && std::abs(N) < rs.arclength_tolerance)
      return true;
    linear_solver.factorize(jacobian_matrix);
    z1 = residual;
    z1 *= -1.0;
    linear_solver.solve(z1);
    constraints.distribute(z1);
    z2 = Rf;
    z2 *= -1.0;
    linear_solver.solve(z2);
    constraints.distribute(z2);
    const double df = (-N - norm.dot(tU, 0.0, z1, 0.0)) / (norm.dot(tU, 0.0, z2, 0.0) + tf * norm.w_f);
    solution.add(1.0, z1);
    solution.add(df, z2);
    fc += df;
    set_frequency(fc);
  }
  return false;
}

void PlanarModel::trace_frequency(const int direction, const StatorHarmonic &scale, const double f_min,
                                  const double f_max, const int max_steps, const double step,
                                  std::vector<std::array<double, 4>> &points, std::string &end, int &steps,
                                  const bool stop_at_first_fold)
{
  // weighted norm: the unknowns relative to the start's stator amplitude (the mean shift -p/k_s
  // does not move with f; M^ is held), the frequency relative to the start frequency
  const ResonanceSettings &rs = opts.solver.resonance;
  const double        f0 = frequency_hz();
  const ArclengthNorm norm{double(n_dofs) * std::max(1e-30, scale.A1 * scale.A1 + scale.B1 * scale.B1), 1.0 / (f0 * f0),
                           i_M};
  // first tangent from J dU/df = -dR/df at the start
  Vector<double> tU(n_total), Rf(n_total);
  double         tf = 1.0;
  StatorHarmonic last; // of the last assembly
  {
    frequency_derivative(f0, Rf);
    last = assemble(true).harmonic;
    linear_solver.factorize(jacobian_matrix);
    tU = Rf;
    tU *= -1.0;
    linear_solver.solve(tU);
    constraints.distribute(tU);
    const double nrm = std::sqrt(norm.dot(tU, tf, tU, tf));
    tU *= direction / nrm;
    tf = direction / nrm;
  }
  double         ds = step, f = f0;
  Vector<double> U = solution;
  const double   amp0 = last.amplitude();
  const double   peak0 = branch_point()[3]; // the start's peak deflection (every harmonic)
  end = "maximum number of steps";
  for (int k = 0; k < max_steps; ++k)
  {
    // predictor
    Vector<double> Xp = U;
    Xp.add(ds, tU);
    const double fp = f + ds * tf;
    solution        = Xp;
    set_frequency(fp);
    double fc = fp;
    if (!correct_on_arclength(norm, Xp, fp, tU, tf, fc, last))
    {
      solution = U;
      set_frequency(f);
      ds *= rs.step_cut;
      if (ds < rs.min_step * step)
      {
        end = "step size underflow (corrector did not converge)";
        break;
      }
      --k;
      continue;
    }
    // secant tangent, orientation kept
    Vector<double> dU = solution;
    dU -= U;
    const double dfs = fc - f, nrm = std::sqrt(norm.dot(dU, dfs, dU, dfs));
    // a turning point inside the step (f reverses): retake it with smaller steps, so that the
    // points are dense around every fold and its refinement is accurate
    const double amp_new = last.amplitude(), amp_old = points.empty() ? amp0 : points.back()[1];
    if ((dfs * tf < 0 || std::abs(amp_new - amp_old) > rs.amplitude_change * amp_old) && ds > step * rs.fold_min_step)
    {
      solution = U;
      set_frequency(f);
      ds *= rs.fold_step_cut;
      --k;
      continue;
    }
    tU = dU;
    tU /= nrm;
    tf = dfs / nrm;
    U  = solution;
    f  = fc;
    ++steps;
    const auto pt = branch_point();
    points.push_back(pt);
    if (opts.verbose && steps % 10 == 0)
      std::cerr << fmt::format("  [resonance] step {}: f = {:.1f} Hz, amplitude {:.4g} um, alpha {:.4f}\n", steps, f,
                               1e6 * pt[1], pt[2]);
    if (f < f_min || f > f_max)
    {
      end = "frequency range";
      break;
    }
    if (pt[2] < rs.alpha_end)
    {
      end = fmt::format("contact shrinks to a line (alpha < {:g} %)", 100 * rs.alpha_end);
      break;
    }
    if (pt[1] > rs.amplitude_end * amp0)
    {
      end = "amplitude diverges (contact damping vanishes as alpha -> 0; undamped stator)";
      break;
    }
    // M^ holds the first harmonic; a higher harmonic of the contact force near a branch of the
    // strip (n Omega on it at n k) can grow while the first stays: the trace then creeps at almost
    // fixed f and first-harmonic amplitude (reference scene: to a 119 um peak at 43.35 kHz)
    if (pt[3] > rs.amplitude_end * peak0)
    {
      end = "peak deflection diverges while the first harmonic does not (a higher harmonic at resonance; undamped stator)";
      break;
    }
    // the first turning point: f moved in `direction` and now reverses (find_turning_points' rule,
    // applied to the last three points)
    if (stop_at_first_fold && points.size() >= 3)
    {
      const std::size_t n = points.size();
      if (turns_at(points[n - 3], points[n - 2], points[n - 1]) && (points[n - 2][0] - points[n - 3][0]) * direction > 0)
      {
        end = "first turning point";
        break;
      }
    }
    ds = std::min(rs.max_step * step, rs.step_growth * ds);
  }
}

/// The turning points of the traces (local extrema of f, refined by a parabola in arclength) and
/// the sweeps' jump frequencies: the first fold the sweep up from f_min meets going up, and the
/// sweep down's going down. Trace 0 stands for the whole branch through the operating point.
void find_turning_points(ResonanceResult &out)
{
  for (std::size_t ti = 0; ti < out.traces.size(); ++ti)
  {
    const auto &P = ti == 0 ? out.points : out.traces[ti].points; // trace 0: the whole branch
    if (ti == 1)
      continue;
    for (std::size_t i = 1; i + 1 < P.size(); ++i)
    {
      if (!turns_at(P[i - 1], P[i], P[i + 1]))
        continue;
      const double a = P[i][0] - P[i - 1][0];
      auto dist = [&](std::size_t u, std::size_t v) {
        return std::hypot((P[v][0] - P[u][0]) / P[i][0], (P[v][1] - P[u][1]) / P[i][1]);
      };
      const double s0 = -dist(i - 1, i), s2 = dist(i, i + 1);
      const double f0 = P[i - 1][0], f1 = P[i][0], f2 = P[i + 1][0];
      const double A0 = P[i - 1][1], A1v = P[i][1], A2 = P[i + 1][1];
      // f(s) = f1 + c1 s + c2 s^2 through (s0, f0), (0, f1), (s2, f2)
      const double c2 = ((f2 - f1) / s2 - (f0 - f1) / s0) / (s2 - s0);
      const double c1 = (f2 - f1) / s2 - c2 * s2;
      const double s_star = c2 != 0 ? -c1 / (2 * c2) : 0.0;
      const double f_star = f1 + c1 * s_star + c2 * s_star * s_star;
      const double d2     = ((A2 - A1v) / s2 - (A0 - A1v) / s0) / (s2 - s0);
      const double d1     = (A2 - A1v) / s2 - d2 * s2;
      out.folds.push_back({{f_star, A1v + d1 * s_star + d2 * s_star * s_star}});
      if (ti == 2 && a > 0 && std::isnan(out.sweep_up_jump_hz))
        out.sweep_up_jump_hz = f_star;
      if (ti == 3 && a < 0 && std::isnan(out.sweep_down_jump_hz))
        out.sweep_down_jump_hz = f_star;
    }
  }
}

/// A sweep at fixed M^ from an end of the range (up from f_min: direction +1; down from f_max: -1),
/// on a model of its own: the jump frequencies' trace (the branch through the operating point need
/// not be the one a sweep follows). Its first point is the start.
void sweep_from_range_end(const Scene &scene, const SolveOptions &o, const double moment_amplitude_n, const int direction,
                          const double f_min, const double f_max, const int max_steps, const double step,
                          const bool stop_at_first_fold, ResonanceResult::Trace &trace, int &steps)
{
  Scene s                              = scene;
  s.operating_point.frequency_hz       = direction > 0 ? f_min : f_max;
  s.operating_point.stator_amplitude_m = std::nullopt;
  s.operating_point.moment_amplitude_n = moment_amplitude_n;
  PlanarModel               model(s, o);
  const NormalContactResult sweep_start = model.run();
  if (!sweep_start.converged)
  {
    trace.end = "no converged start: " + sweep_start.failure;
    return;
  }
  model.hold_moment();
  trace.points.push_back(model.branch_point());
  const double m = o.solver.resonance.range_margin;
  model.trace_frequency(direction, model.stator_harmonic(), f_min * (1 - m), f_max * (1 + m), max_steps, step,
                        trace.points, trace.end, steps, stop_at_first_fold);
}

/// The options of the traces' models: normal contact, no VTU; `concurrent` (the scene's
/// resonance settings allow it and the solves' communicator has one process): each trace on its
/// own model in a thread of its own, the models solving alone (MPI_COMM_SELF: no MPI call leaves
/// a thread).
SolveOptions trace_options(const SolveOptions &options, bool &concurrent)
{
  SolveOptions o = options;
  o.tangential   = false;
  o.vtu_file.clear();
  concurrent = options.solver.resonance.concurrent_traces && solves_may_run_concurrently(options);
  if (concurrent)
    o.communicator = MPI_COMM_SELF;
  return o;
}
} // namespace planar

ResonanceResult solve_resonance(const Scene &scene, const double f_min, const double f_max, const int max_steps,
                                const double step, const SolveOptions &options)
{
  using planar::PlanarModel;
  if (!scene.fem)
    throw std::runtime_error(scene.source_file + ": the scene has no models.fem section");
  const auto      t0 = std::chrono::steady_clock::now();
  ResonanceResult out;
  out.frequency_min_hz     = f_min;
  out.frequency_max_hz     = f_max;
  out.cells_per_wavelength = scene.fem->cells_per_wavelength;
  // each trace on its own model, so that they can run at once
  bool               concurrent = false;
  const SolveOptions o          = planar::trace_options(options, concurrent);
  try
  {
    // the operating point: M^ for the sweeps and the start of the traces through it
    PlanarModel first(scene, o);
    const NormalContactResult start = first.run();
    if (!start.converged)
    {
      out.failure = "operating point: " + start.failure;
      return out;
    }
    out.moment_amplitude_n = start.moment_amplitude_n;
    const auto p0 = first.branch_point();

    struct Job
    {
      ResonanceResult::Trace trace;
      int                    steps = 0;
    };
    std::array<Job, 4> jobs;
    jobs[0].trace.name = "from operating point, down";
    jobs[1].trace.name = "from operating point, up";
    jobs[2].trace.name = "sweep up from f_min";
    jobs[3].trace.name = "sweep down from f_max";
    // down and up from the operating point (the up trace on a model of its own that solves the
    // operating point again: the same state)
    auto from_operating_point = [&](PlanarModel &model, const int dir, Job &job) {
      model.hold_moment();
      model.trace_frequency(dir, model.stator_harmonic(), f_min, f_max, max_steps, step, job.trace.points, job.trace.end,
                            job.steps);
    };
    // the jump frequencies: sweeps at fixed M^ from the ends of the range
    auto sweep = [&](const int dir, Job &job) {
      planar::sweep_from_range_end(scene, o, out.moment_amplitude_n, dir, f_min, f_max, max_steps, step, false,
                                   job.trace, job.steps);
    };
    // the traces' models are built with o (its communicator chosen above), so the options the
    // helper hands each task are not needed
    const std::vector<IndependentSolve> traces{
      [&](const SolveOptions &) { from_operating_point(first, -1, jobs[0]); },
      [&](const SolveOptions &) {
        PlanarModel model(scene, o);
        const NormalContactResult again = model.run();
        if (!again.converged)
          throw std::runtime_error("resonance: the operating point did not converge a second time: " + again.failure);
        from_operating_point(model, +1, jobs[1]);
      },
      [&](const SolveOptions &) { sweep(+1, jobs[2]); }, [&](const SolveOptions &) { sweep(-1, jobs[3]); }};
    run_independent_solves(traces, o, concurrent);
    for (const auto &j : jobs)
      out.steps += j.steps;
    out.low_end  = jobs[0].trace.end;
    out.high_end = jobs[1].trace.end;
    out.points.assign(jobs[0].trace.points.rbegin(), jobs[0].trace.points.rend());
    out.points.push_back(p0);
    out.points.insert(out.points.end(), jobs[1].trace.points.begin(), jobs[1].trace.points.end());
    for (auto &j : jobs)
      out.traces.push_back(std::move(j.trace));
    planar::find_turning_points(out);
    out.converged = true;
  }
  catch (const dealii::ExceptionBase &e)
  {
    throw std::runtime_error(e.what());
  }
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

JumpFrequencyResult solve_jump_frequencies(const Scene &scene, const double f_min, const double f_max, const int max_steps,
                                           const double step, const bool sweep_up, const bool sweep_down,
                                           const SolveOptions &options)
{
  if (!scene.fem)
    throw std::runtime_error(scene.source_file + ": the scene has no models.fem section");
  const auto          t0 = std::chrono::steady_clock::now();
  JumpFrequencyResult out;
  bool                concurrent = false;
  const SolveOptions  o          = planar::trace_options(options, concurrent);
  try
  {
    // M^ of the operating point, as solve_resonance holds it
    const NormalContactResult start = planar::PlanarModel(scene, o).run();
    if (!start.converged)
    {
      out.failure = "operating point: " + start.failure;
      return out;
    }
    out.moment_amplitude_n = start.moment_amplitude_n;
    // solve_resonance's trace slots (2: sweep up, 3: sweep down), so that its turning-point
    // search reads them as it reads the whole sweeps
    ResonanceResult r;
    r.traces.resize(4);
    std::array<int, 4>            steps{};
    std::vector<IndependentSolve> sweeps;
    for (const int dir : {+1, -1})
      if (dir > 0 ? sweep_up : sweep_down)
        sweeps.push_back([&, dir](const SolveOptions &) {
          const std::size_t slot = dir > 0 ? 2 : 3;
          planar::sweep_from_range_end(scene, o, out.moment_amplitude_n, dir, f_min, f_max, max_steps, step, true,
                                       r.traces[slot], steps[slot]);
        });
    run_independent_solves(sweeps, o, concurrent);
    planar::find_turning_points(r);
    out.sweep_up_jump_hz   = r.sweep_up_jump_hz;
    out.sweep_down_jump_hz = r.sweep_down_jump_hz;
    out.sweep_up_end       = r.traces[2].end;
    out.sweep_down_end     = r.traces[3].end;
    out.steps              = steps[2] + steps[3];
    out.converged          = true;
  }
  catch (const dealii::ExceptionBase &e)
  {
    throw std::runtime_error(e.what());
  }
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}
} // namespace usm::fem
