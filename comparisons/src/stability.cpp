// The stability suite of a scene's run (harness_rooms.h): the reduced model over stiff and
// extreme parameter values (each sweep's roughness flags reversals and failures) and at rotor
// speeds from stall to beyond no load.
#include "harness_rooms.h"
#include <usm/reduced/studies.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace usm::compare::rooms
{
using nlohmann::json;
using support::num;

json stability(const SceneRunState &st)
{
  st.say("stability suite (stiff and extreme cases)");
  const int n = st.scene.reduced ? st.scene.reduced->harmonics : 16;
  json sweeps = json::array();
  auto sweep = [&](const std::string &name, const std::vector<double> &values, const std::function<void(Scene &, double)> &apply,
                   const bool speed_force, const std::string &quantity) {
    json cases = json::array();
    std::vector<double> q;
    for (double v : values)
    {
      const auto p = reduced_point(with(st.scene, [&](Scene &s) { apply(s, v); }), speed_force, n);
      json c = point_json(p);
      c["value"] = v;
      cases.push_back(c);
      q.push_back(quantity == "alpha" ? p.alpha : quantity == "stall" ? p.stall : p.no_load);
    }
    // smoothness: the results should vary monotonically with these parameters; the excess
    // total variation over the net change, relative to the range, measures reversals (0 for a
    // monotone sequence); > 0.1 or a failed case flags the sweep
    double lo = INFINITY, hi = -INFINITY, variation = 0;
    bool   all = true;
    for (std::size_t i = 0; i < q.size(); ++i)
    {
      all = all && std::isfinite(q[i]);
      lo = std::min(lo, q[i]);
      hi = std::max(hi, q[i]);
      if (i > 0)
        variation += std::abs(q[i] - q[i - 1]);
    }
    const double roughness = all && hi > lo ? (variation - std::abs(q.back() - q.front())) / (hi - lo) : all ? 0.0 : NAN;
    sweeps.push_back({{"parameter", name}, {"quantity", quantity}, {"cases", cases}, {"roughness", num(roughness)},
                      {"smooth", all && roughness < 0.1}, {"all_converged", all}});
  };
  sweep("motor.layer.tangential_stiffness_factor", {1, 10, 100, 1000},
        [](Scene &s, double v) { s.motor.layer.tangential_stiffness_factor = v; }, true, "no_load");
  sweep("motor.layer.youngs_modulus_pa (x 1/100 .. 100)", {1e7, 1e8, 1e9, 1e10, 1e11},
        [](Scene &s, double v) { s.motor.layer.youngs_modulus_pa = v; }, true, "alpha");
  sweep("motor.layer.loss_tangent", {0.0, 0.1, 0.25, 0.5}, [](Scene &s, double v) { s.motor.layer.loss_tangent = v; }, true,
        "no_load");
  sweep("motor.axial_force_n (alpha -> 0 .. 1)", {1, 10, 100, 900, 3000, 10000, 30000},
        [](Scene &s, double v) { s.motor.axial_force_n = v; }, false, "alpha");
  sweep("motor.rotor.height_m (flexible rotor)", {0.001, 0.002, 0.0035, 0.007},
        [](Scene &s, double v) { s.motor.rotor.height_m = v; s.motor.rotor.rigid = false; }, true, "alpha");
  sweep("models.reduced.harmonics", {8, 16, 32, 64}, [](Scene &s, double v) { s.reduced->harmonics = int(v); }, true, "alpha");
  // rotor speed at stall and beyond no-load
  json speeds = json::array();
  try
  {
    reduced::NormalContactModel   m(st.scene, n);
    const reduced::NormalSolution s = m.solve();
    const reduced::SpeedForceCurve c = reduced::speed_force_curve(st.scene, n, 3, 1.0);
    for (double f : {0.0, 0.5, 1.0, 1.5, 2.0, 4.0})
    {
      const double v = f * c.no_load_speed_m_s;
      const auto   t = reduced::TangentialContactModel(m, s, v).solve();
      speeds.push_back({{"rotor_speed_m_s", v}, {"multiple_of_no_load", f}, {"motor_force_n", t.motor_force}, {"subzones", t.zones.size()}});
    }
  }
  catch (const std::exception &e)
  {
    speeds.push_back({{"error", e.what()}});
  }
  return json{{"reduced_sweeps", sweeps}, {"rotor_speed", speeds}};
}

} // namespace usm::compare::rooms
