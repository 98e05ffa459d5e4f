// Pseudo-arclength continuation of the normal contact problem in the excitation frequency at a
// fixed moment amplitude: the nonlinear resonance curve of Fig. 5 with its turning points.
#include <usm/reduced/studies.hpp>

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace usm::reduced
{
namespace
{
struct PathPoint
{
  Eigen::VectorXd z; ///< [y / column scales, Omega / Omega_ref]
  Eigen::VectorXd t; ///< unit tangent
};

double stator_peak(const NormalContactModel &m, const NormalSolution &s)
{
  const int n = 8 * s.harmonics() + 64;
  double    peak = 0.0;
  for (int i = 0; i < n; ++i)
    peak = std::max(peak, std::abs(m.stator(s, m.wavelength() * (i / double(n) - 0.5))));
  return peak;
}

class Continuation
{
public:
  Continuation(const NormalContactModel &m, double moment, double omega_ref)
    : m_(m), moment_(moment), omega_ref_(omega_ref), cs_(m.column_scales()), ny_(m.unknowns())
  {}

  /// G(z) and its Jacobian [G_y G_Omega] in z-space.
  void evaluate(const Eigen::VectorXd &z, Eigen::VectorXd &g, Eigen::MatrixXd *jac) const
  {
    const Eigen::VectorXd y = cs_.cwiseProduct(z.head(ny_));
    Eigen::MatrixXd       jy;
    Eigen::VectorXd       jw;
    m_.residual(y, moment_, z(ny_) * omega_ref_, g, jac ? &jy : nullptr, jac ? &jw : nullptr);
    if (jac)
    {
      jac->resize(ny_, ny_ + 1);
      jac->leftCols(ny_) = jy;
      jac->col(ny_)      = jw * omega_ref_;
    }
  }

  Eigen::VectorXd tangent(const Eigen::VectorXd &z, const Eigen::VectorXd &previous) const
  {
    Eigen::VectorXd g;
    Eigen::MatrixXd j;
    evaluate(z, g, &j);
    Eigen::MatrixXd a(ny_ + 1, ny_ + 1);
    a.topRows(ny_) = j;
    a.row(ny_)     = previous.transpose();
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(ny_ + 1);
    rhs(ny_) = 1.0;
    Eigen::VectorXd t = a.partialPivLu().solve(rhs);
    return t / t.norm();
  }

  /// Corrector: Newton on [G(z); t.(z - z_pred)] = 0. Returns the iteration count or -1.
  int correct(Eigen::VectorXd &z, const Eigen::VectorXd &z_pred, const Eigen::VectorXd &t) const
  {
    const double lambda = m_.wavelength();
    z = z_pred;
    for (int it = 0; it < 12; ++it)
    {
      Eigen::VectorXd g;
      Eigen::MatrixXd j;
      evaluate(z, g, &j);
      Eigen::VectorXd f(ny_ + 1);
      f << g, t.dot(z - z_pred);
      if (!f.allFinite())
        return -1;
      if (f.norm() < 1e-10)
        return it;
      Eigen::MatrixXd a(ny_ + 1, ny_ + 1);
      a.topRows(ny_) = j;
      a.row(ny_)     = t.transpose();
      z -= a.partialPivLu().solve(f);
      const double b = z(ny_ - 2) * cs_(ny_ - 2), c = z(ny_ - 1) * cs_(ny_ - 1);
      if (!(b + c > 0 && b + c < lambda) || !z.allFinite())
        return -1;
    }
    return -1;
  }

  NormalSolution solution(const Eigen::VectorXd &z) const
  {
    NormalSolution s = m_.unpack(cs_.cwiseProduct(z.head(ny_)), moment_);
    s.frequency_hz = z(ny_) * omega_ref_ / (2 * M_PI);
    return s;
  }

  int unknowns() const { return ny_; }

private:
  const NormalContactModel &m_;
  double                    moment_, omega_ref_;
  Eigen::VectorXd           cs_;
  int                       ny_;
};
} // namespace

namespace
{
/// One continuation run from a start state in one initial frequency direction; it goes on
/// through turning points until the frequency leaves the range, the state stops being a single
/// consistent contact zone (tension, penetration, alpha -> 0 or 1), or the amplitude diverges.
struct Trace
{
  std::vector<NormalSolution> points;
  std::vector<double>         penetration; ///< per point, relative to the static compression
  int                         first_fold = -1; ///< index of the first turning point
  double                      fold_hz    = NAN;
  std::string                 end;
};

Trace trace(NormalContactModel &model, const NormalSolution &start, const double rotor_speed, const double direction,
            const double f_min,
            const double f_max, const int max_steps, const double step, const double amplitude_limit, int &steps)
{
  const double lambda = model.wavelength(), omega_ref = 2.0 * M_PI * start.frequency_hz;
  const Continuation cont(model, start.moment_amplitude, omega_ref);
  const int          ny = cont.unknowns();
  Trace              tr;
  Eigen::VectorXd    z0(ny + 1);
  z0 << model.pack(start).cwiseQuotient(model.column_scales()), 1.0;
  Eigen::VectorXd e = Eigen::VectorXd::Zero(ny + 1);
  e(ny) = direction;
  PathPoint p{z0, cont.tangent(z0, e)};
  if (p.t(ny) * direction < 0)
    p.t = -p.t;
  tr.points.push_back(start);
  tr.penetration.push_back(model.check_contact(start).penetration);
  std::vector<double>    s_len{0.0};
  std::vector<PathPoint> history{p};
  // Turning point: march again from an earlier point with a small fixed step, then take the
  // vertex of the parabola through the three points around the extremum of Omega.
  auto refine_fold = [&](PathPoint q, const double length) {
    const double h = length / 40.0;
    std::vector<double> f{q.z(ny) * omega_ref / (2 * M_PI)};
    for (int k = 0; k < 80; ++k)
    {
      Eigen::VectorXd z;
      if (cont.correct(z, q.z + h * q.t, q.t) < 0)
        break;
      PathPoint r{z, cont.tangent(z, q.t)};
      if (r.t.dot(q.t) < 0)
        r.t = -r.t;
      q = r;
      f.push_back(z(ny) * omega_ref / (2 * M_PI));
      const std::size_t j = f.size() - 1;
      if (j >= 2 && (f[j - 1] - f[j - 2]) * (f[j] - f[j - 1]) < 0)
        return f[j - 1] - (f[j] - f[j - 2]) * (f[j] - f[j - 2]) / (8.0 * (f[j] - 2 * f[j - 1] + f[j - 2]));
    }
    return std::numeric_limits<double>::quiet_NaN();
  };
  double ds = step;
  tr.end = "step limit";
  for (int n = 0; n < max_steps; ++n)
  {
    Eigen::VectorXd z;
    int             its = -1;
    while (ds > 1e-7)
    {
      its = cont.correct(z, p.z + ds * p.t, p.t);
      if (its >= 0)
        break;
      ds *= 0.5;
    }
    if (its < 0)
    {
      tr.end = "corrector failed";
      break;
    }
    PathPoint q{z, cont.tangent(z, p.t)};
    if (q.t.dot(p.t) < 0)
      q.t = -q.t;
    const NormalSolution s = cont.solution(z);
    ++steps;
    if (its <= 3)
      ds = std::min(ds * 1.5, 50 * step);
    const double alpha = s.alpha(lambda);
    // Tension inside the zone ends the branch. Penetration of the relaxing layer just behind B
    // (a second-order effect of the exit condition (43)) is recorded, and ends the branch only
    // once it exceeds a quarter of the static compression.
    model.set_operating_point(s.frequency_hz, rotor_speed); // the checks use v_w, v_d of this point
    const auto check = model.check_contact(s);
    if (check.tension > 1e-6 || check.penetration > 0.25)
    {
      tr.end = check.tension > 1e-6 ? "tension in the contact zone (the single-zone state ends)"
                                    : "stator penetrates the relaxing layer behind B (exit condition 43 fails)";
      break;
    }
    tr.penetration.push_back(check.penetration);
    history.push_back(q);
    tr.points.push_back(s);
    s_len.push_back(s_len.back() + (q.z - p.z).norm());
    const std::size_t i = tr.points.size() - 1;
    if (tr.first_fold < 0 && i >= 2)
    {
      const double f0 = tr.points[i - 2].frequency_hz, f1 = tr.points[i - 1].frequency_hz, f2 = s.frequency_hz;
      if ((f1 - f0) * (f2 - f1) < 0)
      {
        // turning point: vertex of the parabola through the last three points (in arclength)
        const double s0 = s_len[i - 2], s1 = s_len[i - 1], s2 = s_len[i];
        const double d1 = (f1 - f0) / (s1 - s0), d2 = (f2 - f1) / (s2 - s1), a = (d2 - d1) / (s2 - s0);
        const double sv = 0.5 * (s0 + s1) - d1 / (2 * a);
        tr.first_fold = static_cast<int>(i - 1);
        tr.fold_hz    = f0 + d1 * (sv - s0) + a * (sv - s0) * (sv - s1);
        const double refined = refine_fold(history[i - 2], s2 - s0);
        if (std::isfinite(refined))
          tr.fold_hz = refined;
      }
    }
    p = q;
    if (s.frequency_hz < f_min || s.frequency_hz > f_max)
    {
      tr.end = "frequency range";
      break;
    }
    if (alpha > 0.999 || alpha < 1e-3)
    {
      tr.end = alpha > 0.5 ? "full contact reached" : "contact vanishes";
      break;
    }
    if (s.stator_amplitude() > amplitude_limit)
    {
      tr.end = "amplitude diverges";
      break;
    }
  }
  return tr;
}
} // namespace

ResonanceCurve resonance_curve(const Scene &scene, const int harmonics, const double f_min_hz, const double f_max_hz,
                               const int max_steps, const double step, const bool show_progress)
{
  NormalContactModel   model(scene, harmonics);
  const NormalSolution start = model.solve();
  ResonanceCurve       curve;
  curve.moment_amplitude = start.moment_amplitude;
  const double lambda = scene.motor.wavelength_m, v_r = scene.operating_point.rotor_speed_m_s;
  const double amplitude_limit = 50.0 * std::max(start.stator_amplitude(), 10 * derive(scene).static_compression);
  const double M = curve.moment_amplitude;

  // the linear full-contact branch (alpha = 1), where it is consistent (F_N >= 0 everywhere)
  const int           n_full = 280;
  std::vector<double> full_f, full_ok;
  for (int i = 0; i <= n_full; ++i)
  {
    const double f = f_min_hz + (f_max_hz - f_min_hz) * i / n_full;
    model.set_operating_point(f, v_r);
    const NormalSolution s = model.solve_full_contact(false, 0.0, M);
    const bool ok = model.consistency_violation(s) < 1e-9;
    full_f.push_back(f);
    full_ok.push_back(ok);
    curve.full.add({f, ok ? s.stator_amplitude() : NAN});
  }

  // A sweep from one end of the range: on the full-contact branch while it is consistent, then
  // on the partial-contact branch found there by the first-harmonic root search.
  auto sweep_start = [&](const bool from_top) -> std::optional<NormalSolution> {
    int tried = 0;
    for (int k = 0; k <= n_full && tried < 40; ++k)
    {
      const int i = from_top ? n_full - k : k;
      if (full_ok[i])
        continue;
      ++tried; // the first frequencies past the end of full contact may still be marginal
      model.set_operating_point(full_f[i], v_r);
      try
      {
        NormalSolution s = model.solve_for_moment(M);
        if (!s.full_contact && model.check_contact(s).tension < 1e-6)
          return s;
      }
      catch (const NotConverged &)
      {}
    }
    return std::nullopt;
  };

  struct Run
  {
    std::string name;
    Trace       t;
  };
  std::vector<Run> runs;
  int              steps = 0;
  auto run = [&](const std::string &name, const NormalSolution &s0, const double dir) {
    model.set_operating_point(s0.frequency_hz, v_r);
    runs.push_back({name, trace(model, s0, v_r, dir, f_min_hz, f_max_hz, max_steps, step, amplitude_limit, steps)});
    if (show_progress)
      progress(fmt::format("resonance: trace '{}' {} points, ended: {}", name, runs.back().t.points.size(), runs.back().t.end));
  };
  if (!start.full_contact)
  {
    run("from operating point, down", start, -1.0);
    run("from operating point, up", start, +1.0);
  }
  if (auto s = sweep_start(true))
  {
    run("sweep down", *s, -1.0);
    const Trace &t = runs.back().t;
    curve.sweep_down_jump_hz = t.first_fold >= 0 ? t.fold_hz : t.points.back().frequency_hz;
    curve.sweep_down_end     = t.first_fold >= 0 ? "turning point" : t.end;
  }
  if (auto s = sweep_start(false))
  {
    run("sweep up", *s, +1.0);
    const Trace &t = runs.back().t;
    curve.sweep_up_jump_hz = t.first_fold >= 0 ? t.fold_hz : t.points.back().frequency_hz;
    curve.sweep_up_end     = t.first_fold >= 0 ? "turning point" : t.end;
  }
  for (std::size_t r = 0; r < runs.size(); ++r)
  {
    const Trace &t = runs[r].t;
    if (t.first_fold >= 0)
      curve.folds_hz.push_back(t.fold_hz);
    curve.trace_names.push_back(runs[r].name);
    curve.trace_ends.push_back(t.end);
    model.set_operating_point(t.points.front().frequency_hz, v_r);
    for (std::size_t i = 0; i < t.points.size(); ++i)
    {
      const NormalSolution &s = t.points[i];
      curve.partial.add({double(r), s.frequency_hz, s.stator_amplitude(), s.alpha(lambda), stator_peak(model, s), s.b,
                         s.c, t.penetration[i]});
    }
  }
  curve.steps = steps;
  return curve;
}
} // namespace usm::reduced
