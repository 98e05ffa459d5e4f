// The harness's model runs (harness_rooms.h): the reduced model at one point (the audit's and the
// stability suite's unit), and the FE model's studies as the scene names them, with the settings of
// every FE solve the harness makes.
#include "harness_rooms.h"
#include <usm/reduced/studies.hpp>

#ifdef USM_HAVE_FEM_MODAL
#include <usm/fem/modal.hpp>
#endif

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

namespace usm::compare::rooms
{
using nlohmann::json;
using support::Clock;
using support::num;
using support::seconds_since;

Scene with(const Scene &base, const std::function<void(Scene &)> &change)
{
  Scene s = base;
  change(s);
  return s;
}

void SceneRunState::say(const std::string &m) const
{
  if (o.show_progress)
    progress(fmt::format("compare [{}]: {}", scene.name, m));
}

#ifdef USM_HAVE_FEM_PLANAR
fem::SolveOptions SceneRunState::fem_options() const
{
  fem::SolveOptions s = o.fem;
  s.verbose           = false;
  s.vtu_file.clear();
  return s;
}
#endif

ReducedPoint reduced_point(const Scene &scene, const bool speed_force, const int harmonics)
{
  ReducedPoint p;
  const auto   t0 = Clock::now();
  try
  {
    reduced::NormalContactModel   m(scene, harmonics);
    const reduced::NormalSolution s = m.solve();
    p.alpha = s.alpha(scene.motor.wavelength_m);
    p.b = s.b;
    p.c = s.c;
    p.moment = s.moment_amplitude;
    p.iterations = s.iterations;
    p.relaxation = m.relaxation_residual(s);
    if (!s.full_contact)
    {
      Eigen::VectorXd r;
      Eigen::MatrixXd J;
      m.residual(m.pack(s), s.moment_amplitude, 2 * M_PI * scene.operating_point.frequency_hz, r, &J, nullptr);
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
      const auto sv = svd.singularValues();
      p.condition = sv(0) / sv(sv.size() - 1);
      if (speed_force)
      {
        const reduced::SpeedForceCurve c = reduced::speed_force_curve(scene, harmonics, 5, 1.0);
        p.stall   = c.stall_force_n;
        p.no_load = c.no_load_speed_m_s;
        if (scene.reduced && scene.reduced->coupled && std::isfinite(p.no_load))
        {
          // the coupled contact zone depends on v_r: take it at 3/4 of the no-load speed
          const auto op = reduced::solve_operating_point(scene, harmonics, 0.75 * p.no_load, &s);
          p.alpha = op.normal.alpha(scene.motor.wavelength_m);
          p.b     = op.normal.b;
          p.c     = op.normal.c;
        }
      }
    }
    p.converged = true;
  }
  catch (const std::exception &e)
  {
    p.error = e.what();
  }
  p.time = seconds_since(t0);
  return p;
}

json point_json(const ReducedPoint &p)
{
  return json{{"converged", p.converged}, {"error", p.error},        {"alpha", num(p.alpha)},
              {"b_m", num(p.b)},          {"c_m", num(p.c)},         {"newton_iterations", p.iterations},
              {"condition_number", num(p.condition)}, {"stall_force_n", num(p.stall)},
              {"no_load_speed_m_s", num(p.no_load)},  {"wall_time_s", p.time}};
}

#ifdef USM_HAVE_FEM_PLANAR
json fem_normal_json(const Scene &scene, const fem::NormalContactResult &r)
{
  json j = fem::normal_contact_json(scene, r);
  if (!r.converged)
    for (auto &[key, v] : j.items())
      if (key != "iterations" && key != "residual_history" && key != "n_dofs" && key != "n_cells" && key != "settings" &&
          key.find("time_s") == std::string::npos)
        v = nullptr;
  j["converged"] = r.converged;
  j["failure"]   = r.failure;
  return j;
}
#endif

namespace
{
/// The FE normal contact at the operating point, its force samples in fem/normal_force.csv.
void fem_normal_contact(SceneRunState &st, json &f)
{
#ifdef USM_HAVE_FEM_PLANAR
  st.say("FE planar model: normal contact");
  fem::SolveOptions o = st.fem_options();
  o.vtu_file          = st.o.out_dir + "/fem/normal_contact.vtu";
  const auto r        = fem::normal_contact_study(st.fem_scene, o);
  f["normal_contact"] = fem_normal_json(st.fem_scene, r);
  f["converged"] = r.converged;
  if (r.converged)
  {
    Table t({"x_m", "normal_force_n_m", "compression_m", "stator_top_m"});
    for (const auto &s : r.samples)
      t.add({s[0], s[1], s[2], s[3]});
    write_csv(st.o.out_dir + "/fem/normal_force.csv", t);
    st.fem_samples = t;
  }
#else
  (void)st;
  f["normal_contact"] = {{"converged", false}, {"error", "this build has no FE planar model"}};
#endif
}

/// The FE modal analyses (periodic cell, axisymmetric), in fem_modal/.
void fem_modal(SceneRunState &st, json &f)
{
#ifdef USM_HAVE_FEM_MODAL
  st.say("FE modal analyses (periodic cell, axisymmetric)");
  try
  {
    f["modal"] = fem::run_modal_study(st.scene, st.o.out_dir + "/fem_modal", st.o.show_progress, st.o.fem.communicator);
  }
  catch (const std::exception &e)
  {
    f["modal"] = {{"converged", false}, {"error", e.what()}};
    f["converged"] = false;
  }
#else
  (void)st;
  f["modal"] = {{"converged", false}, {"error", "this build has no FE modal model"}};
#endif
}

#ifdef USM_HAVE_FEM_PLANAR
/// App. B reference state (one definition for every model): rigid rotor, elastic layer, f_ref
void fem_reference_state(SceneRunState &st, json &f)
{
  st.say("FE planar model: reference state (App. B)");
  const auto r = fem::reference_state_study(st.fem_scene, st.fem_options());
  f["reference_state"] = {{"converged", r.converged}, {"c_star_m", num(r.converged ? r.c_m : NAN)},
                          {"b_m", num(r.converged ? r.b_m : NAN)},
                          {"w_s_at_c_star_m", num(r.converged ? r.w_s_at_c_m : NAN)}};
}

/// The rotor model switched (rigid <-> flexible strip), measured by the FE itself (assumption 11),
/// against the base curve sf.
json fem_rotor_switched(const SceneRunState &st, const fem::SolveOptions &o, const fem::SpeedForceResult &sf)
{
  Scene sw             = st.fem_scene;
  sw.motor.rotor.rigid = !sw.motor.rotor.rigid;
  st.say(fmt::format("FE planar model: stall and no-load speed with a {} rotor", sw.motor.rotor.rigid ? "rigid" : "flexible"));
  json w{{"rigid", sw.motor.rotor.rigid}};
  try
  {
    const auto d    = fem::speed_force_study(sw, o, 2, 1.0);
    w["converged"] = d.converged;
    if (d.converged)
    {
      const auto &stall        = d.points.front(); // v_r = 0
      w["stall_force_n"]       = d.stall_force_n;
      w["no_load_speed_m_s"]   = num(d.drives_at_stall ? d.no_load_speed_m_s : NAN);
      w["alpha"]               = stall.alpha;
      w["rotor_amplitude_m"]   = stall.rotor_amplitude_m;
      w["base_alpha"]          = sf.points.front().alpha;
      w["base_rotor_amplitude_m"] = sf.points.front().rotor_amplitude_m;
      w["rotor_surface_speed_peak_m_s"]      = stall.tangential.rotor_surface_speed_peak_m_s;
      w["rotor_beam_surface_speed_peak_m_s"] = stall.tangential.rotor_beam_surface_speed_peak_m_s;
    }
    else
      w["error"] = d.failure;
  }
  catch (const std::exception &e)
  {
    w["converged"] = false;
    w["error"]     = e.what();
  }
  return w;
}

/// Stick/slip on the interface nodes, F_T fed back to the stator; continuation in v_r. The curve
/// in fem/speed_force.csv; the paper's decoupling and the rotor switched beside it.
void fem_speed_force(SceneRunState &st, json &f)
{
  st.say(fmt::format("FE planar model: speed-force curve ({} points, stick/slip)", st.fem_scene.fem->speed_force_points));
  const fem::SolveOptions o  = st.fem_options();
  const auto              sf = fem::speed_force_study(st.fem_scene, o);
  json s{{"converged", sf.converged}, {"solves", sf.solves}, {"wall_time_s", sf.wall_time_s},
         {"tangential_coupling", st.fem_scene.fem->tangential_coupling}};
  if (sf.converged)
  {
    s["stall_force_n"]     = sf.stall_force_n;
    s["no_load_speed_m_s"] = num(sf.drives_at_stall ? sf.no_load_speed_m_s : NAN);
    s["drives_at_stall"]   = sf.drives_at_stall;
    json pts               = json::array();
    for (const auto &p : sf.points)
    {
      pts.push_back({{"rotor_speed_m_s", p.tangential.rotor_speed_m_s}, {"motor_force_n", p.tangential.motor_force_n}});
      st.fem_speed_force.add({p.tangential.rotor_speed_m_s, p.tangential.motor_force_n, double(p.tangential.subzones.size())});
    }
    s["points"] = pts;
    if (sf.drives_at_stall)
      s["no_load_subzones"] = sf.no_load.tangential.subzones.size();
    s["stator_surface_speed_peak_m_s"] = sf.points.front().tangential.stator_surface_speed_peak_m_s;
    s["beam_surface_speed_peak_m_s"]   = sf.points.front().tangential.beam_surface_speed_peak_m_s;
    write_csv(st.o.out_dir + "/fem/speed_force.csv", st.fem_speed_force);
    // the paper's decoupling (F_T not fed back to the stator), measured by the FE itself
    if (st.fem_scene.studies.coupling)
    {
      Scene dec = st.fem_scene;
      dec.fem->tangential_coupling = false;
      const auto d = fem::speed_force_study(dec, o, 2, 1.0);
      s["decoupled"] = {{"converged", d.converged}, {"stall_force_n", num(d.converged ? d.stall_force_n : NAN)},
                        {"no_load_speed_m_s", num(d.converged && d.drives_at_stall ? d.no_load_speed_m_s : NAN)}};
    }
    s["rotor_switched"] = fem_rotor_switched(st, o, sf);
  }
  else
  {
    s["error"]     = sf.failure;
    f["converged"] = false;
  }
  f["speed_force"] = s;
}

/// Resonance at fixed M^ by pseudo-arclength, each trace in fem/resonance_trace<i>.csv.
void fem_resonance(SceneRunState &st, json &f)
{
  st.say("FE planar model: resonance at fixed M^ by pseudo-arclength");
  const auto rr = fem::resonance_study(st.fem_scene, st.fem_options());
  json s{{"converged", rr.converged}, {"steps", rr.steps}, {"wall_time_s", rr.wall_time_s},
         {"cells_per_wavelength", rr.cells_per_wavelength}, {"frequency_min_hz", rr.frequency_min_hz},
         {"frequency_max_hz", rr.frequency_max_hz}};
  if (rr.converged)
  {
    s["sweep_up_jump_hz"]   = num(rr.sweep_up_jump_hz);
    s["sweep_down_jump_hz"] = num(rr.sweep_down_jump_hz);
    s["moment_amplitude_n"] = rr.moment_amplitude_n;
    json folds = json::array(), traces = json::array();
    for (const auto &x : rr.folds)
      folds.push_back({{"frequency_hz", x[0]}, {"stator_amplitude_m", x[1]}});
    s["folds"] = folds;
    for (const auto &t : rr.traces)
    {
      traces.push_back({{"name", t.name}, {"ended", t.end}, {"points", t.points.size()}});
      st.fem_resonance.emplace_back(Table({"frequency_hz", "stator_amplitude_m", "alpha"}));
      for (const auto &p : t.points)
        st.fem_resonance.back().add({p[0], p[1], p[2]});
    }
    s["traces"] = traces;
    std::size_t i = 0;
    for (const auto &t : st.fem_resonance)
      write_csv(st.o.out_dir + fmt::format("/fem/resonance_trace{}.csv", i++), t);
  }
  else
  {
    s["error"]     = rr.failure;
    f["converged"] = false;
  }
  f["resonance"] = s;
}
#endif
} // namespace

json run_fem(SceneRunState &st)
{
  json f{{"model", "fem"}, {"converged", true}};
#ifdef USM_HAVE_FEM_PLANAR
  f["solver_settings"] = fem::solver_settings_json(st.o.fem.solver); // the constants the FE results were computed with
#endif
  std::filesystem::create_directories(st.o.out_dir + "/fem");
  if (st.fem_scene.studies.normal_contact)
    fem_normal_contact(st, f);
  if (st.fem_scene.studies.modal)
    fem_modal(st, f);
#ifdef USM_HAVE_FEM_PLANAR
  if (st.fem_scene.studies.reference_state)
    fem_reference_state(st, f);
  if (st.fem_scene.studies.speed_force)
    fem_speed_force(st, f);
  if (st.fem_scene.studies.resonance)
    fem_resonance(st, f);
#endif
  return f;
}
} // namespace usm::compare::rooms
