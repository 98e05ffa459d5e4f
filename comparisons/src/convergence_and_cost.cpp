// Convergence and cost of a scene's run (harness_rooms.h): the reduced model's own convergence
// study, the FE convergence in h and p (fem_convergence.cpp) and the FE penalty study.
#include "harness_rooms.h"
#include <usm/compare/fem_convergence.hpp>
#ifdef USM_HAVE_FEM_PLANAR
#include <usm/fem/independent_solves.hpp>
#endif

#include <algorithm>
#include <cmath>
#include <vector>

namespace usm::compare::rooms
{
using nlohmann::json;
using support::Clock;
using support::num;
using support::seconds_since;

json convergence_and_cost(const SceneRunState &st)
{
  json out;
  const auto &q = *st.scene.studies.fem_convergence;
  // reduced: from its own convergence study (error of c against N = reference)
  if (st.reduced.contains("convergence") && st.reduced["convergence"].contains("c_m"))
    out["reduced"] = st.reduced["convergence"];
#ifdef USM_HAVE_FEM_PLANAR
  if (st.scene.fem)
  {
    st.say("FE convergence in h and p, every direction refined together");
    // F_motor is probed at half the FE no-load speed (at stall it is mu F_axial on every mesh)
    const double nl    = get(st.fem, "/speed_force/no_load_speed_m_s");
    const double probe = !st.scene.studies.speed_force ? NAN : std::isfinite(nl) ? 0.5 * nl : -0.2;
    out["fem"] = fem_convergence_study(st.fem_scene, q, probe, st.o.out_dir, [&](const std::string &m) { st.say(m); }, st.fem_options());

    // penalty study (continuum layer: the penalty enforces contact; foundation: no penalty)
    st.say("FE penalty study (continuum layer, elastic)");
    // the runs are independent: at once where the program runs as one process
    json                               pen = json::array();
    std::vector<json>                  rows(q.penalty_factors.size());
    std::vector<fem::IndependentSolve> solves;
    for (std::size_t i = 0; i < q.penalty_factors.size(); ++i)
      solves.push_back([&, i](const fem::SolveOptions &o) {
        const double pf = q.penalty_factors[i];
        Scene s = st.fem_scene;
        s.fem->layer_model = "continuum";
        s.motor.layer.loss_tangent = 0.0; // no Kelvin-Voigt damping in the FE continuum layer yet
        s.fem->normal_penalty_factor = pf;
        s.fem->cells_per_wavelength = std::min(128, s.fem->cells_per_wavelength);
        try
        {
          const auto t0 = Clock::now();
          const auto r  = fem::normal_contact_study(s, o);
          rows[i] = {{"penalty_factor", pf}, {"converged", r.converged}, {"alpha", num(r.converged ? r.alpha : NAN)},
                     {"iterations", r.iterations}, {"wall_time_s", seconds_since(t0)}, {"failure", r.failure}};
        }
        catch (const std::exception &e)
        {
          rows[i] = {{"penalty_factor", pf}, {"converged", false}, {"failure", e.what()}};
        }
      });
    fem::run_independent_solves(solves, st.fem_options());
    for (auto &r : rows)
      pen.push_back(std::move(r));
    out["fem_penalty"] = pen;
  }
#endif
  (void)q;
  return out;
}

} // namespace usm::compare::rooms
