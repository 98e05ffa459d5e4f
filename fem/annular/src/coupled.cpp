// F_T fed back to the stator in the annular model (issue 14; the planar FE's
// models.fem.tangential_coupling): the layer's tangential force on the rotor, F_T, acts with the
// opposite sign on the stator's surface, so it changes the surface's u_z (and through it F_N and
// the zone) and its u_theta, u_r (and through them the stator's surface velocity that the stick/slip
// march follows). The harmonic compliances are linear, so a given F_T is one more fixed load of
// the normal solve; the march then gives a new F_T. The fixed point of
//   F_T -> normal solve under -F_T on the stator -> march -> F_T
// is iterated (Picard, optionally relaxed) until the projections of F_T stop changing. Reported:
// the last normal state and the march on it (their F_T agrees with the one fed back to the
// tolerance), the iterations and the last change; not converged is said (converged = false).
#include "annular_internal.h"

#include <algorithm>
#include <cmath>

namespace usm::fem
{
namespace
{
/// max |a - b| / max |a| over every coefficient of both components
double relative_change(const AnnularSurfaceTraction &a, const AnnularSurfaceTraction &b)
{
  double diff = 0, size = 0;
  for (const auto &[x, y] : {std::pair{&a.theta, &b.theta}, std::pair{&a.r, &b.r}})
    for (std::size_t j = 0; j < x->size(); ++j)
      for (std::size_t k = 0; k < (*x)[j].size(); ++k)
        diff = std::max(diff, std::abs((*x)[j][k] - (*y)[j][k])), size = std::max(size, std::abs((*x)[j][k]));
  return size > 0 ? diff / size : diff;
}

/// a + w (b - a), coefficient-wise
AnnularSurfaceTraction relaxed(const AnnularSurfaceTraction &a, const AnnularSurfaceTraction &b, const double w)
{
  AnnularSurfaceTraction out = a;
  for (auto [o, y] : {std::pair{&out.theta, &b.theta}, std::pair{&out.r, &b.r}})
    for (std::size_t j = 0; j < o->size(); ++j)
      for (std::size_t k = 0; k < (*o)[j].size(); ++k)
        (*o)[j][k] += w * ((*y)[j][k] - (*o)[j][k]);
  return out;
}
} // namespace

AnnularCoupledState AnnularModel::solve_coupled(const AnnularNormalState &uncoupled, const double omega_r,
                                                const bool keep_maps) const
{
  const AnnularProblem &p = impl->problem;
  AnnularCoupledState out;
  out.normal = uncoupled;
  if (!p.tangential_feedback)
  {
    out.tangential = solve_tangential(uncoupled, omega_r, keep_maps);
    return out;
  }
  if (!uncoupled.fed_back.empty())
    throw std::invalid_argument("annular model: solve_coupled starts from the normal state without F_T");
  const AnnularProblem::FeedbackSettings &fs = p.feedback;
  AnnularSurfaceTraction F = solve_tangential(uncoupled, omega_r).traction;
  out.converged = false;
  for (int it = 1; it <= fs.max_iterations; ++it)
  {
    out.iterations = it;
    out.normal     = solve_normal(uncoupled.harmonics, &F, &out.normal);
    if (!out.normal.converged)
      break; // the caller's admissibility check names the normal Newton
    out.tangential = solve_tangential(out.normal, omega_r);
    out.change     = relative_change(out.tangential.traction, F);
    if (!std::isfinite(out.change))
      break;
    if (out.change <= fs.tolerance)
    {
      out.converged = true;
      break;
    }
    F = relaxed(F, out.tangential.traction, fs.relaxation);
  }
  if (keep_maps)
    out.tangential = solve_tangential(out.normal, omega_r, true);
  return out;
}
} // namespace usm::fem
