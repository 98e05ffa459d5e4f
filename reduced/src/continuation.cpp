// Pseudo-arclength continuation of the normal contact problem in the excitation frequency at a
// fixed moment amplitude: the nonlinear resonance curve of Fig. 5 with its turning points.
#include <usm/reduced/studies.hpp>

#include <fmt/format.h>

#include <cmath>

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

ResonanceCurve resonance_curve(const Scene &scene, const int harmonics, const double f_min_hz, const double f_max_hz,
                               const int max_steps, const double step, const bool show_progress)
{
  NormalContactModel   model(scene, harmonics);
  const NormalSolution start = model.solve();
  ResonanceCurve       curve;
  curve.moment_amplitude = start.moment_amplitude;
  const double omega_ref = 2.0 * M_PI * scene.operating_point.frequency_hz;
  const double lambda    = scene.motor.wavelength_m;

  std::vector<PathPoint> path;
  if (!start.full_contact)
  {
    const Continuation cont(model, start.moment_amplitude, omega_ref);
    const int          ny = cont.unknowns();
    Eigen::VectorXd    z0(ny + 1);
    z0 << model.pack(start).cwiseQuotient(model.column_scales()), 1.0;

    std::vector<PathPoint> branches[2];
    for (int dir = 0; dir < 2; ++dir)
    {
      // first tangent: in the direction of decreasing (dir 0) or increasing (dir 1) frequency
      Eigen::VectorXd e = Eigen::VectorXd::Zero(ny + 1);
      e(ny) = dir == 0 ? -1.0 : 1.0;
      PathPoint p{z0, cont.tangent(z0, e)};
      if (p.t(ny) * e(ny) < 0)
        p.t = -p.t;
      double ds = step;
      for (int n = 0; n < max_steps / 2; ++n)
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
          break;
        PathPoint q{z, cont.tangent(z, p.t)};
        if (q.t.dot(p.t) < 0)
          q.t = -q.t;
        branches[dir].push_back(q);
        p = q;
        ++curve.steps;
        if (its <= 3)
          ds = std::min(ds * 1.5, 10 * step);
        const double f = z(ny) * omega_ref / (2 * M_PI);
        const NormalSolution s = cont.solution(z);
        const double alpha = s.alpha(lambda);
        if (f < f_min_hz || f > f_max_hz || alpha > 0.999 || alpha < 1e-4)
          break;
        if (show_progress && curve.steps % 50 == 0)
          progress(fmt::format("resonance: {} steps, f = {:.1f} Hz, alpha = {:.3f}", curve.steps, f, alpha));
      }
    }
    for (auto it = branches[0].rbegin(); it != branches[0].rend(); ++it)
      path.push_back(*it);
    path.push_back(PathPoint{z0, Eigen::VectorXd()});
    for (const auto &q : branches[1])
      path.push_back(q);

    std::vector<double> f, s_len{0.0};
    for (std::size_t i = 0; i < path.size(); ++i)
    {
      const NormalSolution s = cont.solution(path[i].z);
      f.push_back(s.frequency_hz);
      if (i > 0)
        s_len.push_back(s_len.back() + (path[i].z - path[i - 1].z).norm());
      curve.partial.add({s.frequency_hz, s.stator_amplitude(), s.alpha(lambda), stator_peak(model, s), s.b, s.c});
    }
    // turning points: extrema of Omega along the path, refined by a parabola in arclength
    for (std::size_t i = 1; i + 1 < f.size(); ++i)
      if ((f[i] - f[i - 1]) * (f[i + 1] - f[i]) < 0)
      {
        const double s0 = s_len[i - 1], s1 = s_len[i], s2 = s_len[i + 1];
        const double d1 = (f[i] - f[i - 1]) / (s1 - s0), d2 = (f[i + 1] - f[i]) / (s2 - s1);
        const double a  = (d2 - d1) / (s2 - s0);
        const double sv = 0.5 * (s0 + s1) - d1 / (2 * a);
        curve.folds_hz.push_back(f[i - 1] + d1 * (sv - s0) + a * (sv - s0) * (sv - s1));
      }
    if (!curve.folds_hz.empty())
    {
      // sweep down follows the resonant branch to its lowest turning point and drops;
      // sweep up follows the lower branch to the highest turning point and jumps up
      curve.sweep_down_jump_hz = *std::min_element(curve.folds_hz.begin(), curve.folds_hz.end());
      curve.sweep_up_jump_hz   = *std::max_element(curve.folds_hz.begin(), curve.folds_hz.end());
    }
  }

  // the linear full-contact branch (alpha = 1), where it is consistent (F_N >= 0 everywhere)
  const int n_full = 200;
  for (int i = 0; i <= n_full; ++i)
  {
    const double f = f_min_hz + (f_max_hz - f_min_hz) * i / n_full;
    model.set_operating_point(f, scene.operating_point.rotor_speed_m_s);
    const NormalSolution s = model.solve_full_contact(false, 0.0, curve.moment_amplitude);
    curve.full.add({f, model.consistency_violation(s) < 1e-9 ? s.stator_amplitude() : NAN});
  }
  return curve;
}
} // namespace usm::reduced
