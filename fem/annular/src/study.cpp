// The `annular` study of usm-fem (issue 14): compliance set-up, the operating point (zone per
// radius, torque, power balance), the torque-speed curve from stall to beyond no-load, and the
// error estimates of the headline values: contact values from the harmonic family M/2, M, 2M
// (the scene's M is the middle member), the free frequency from the mesh family {coarsened by 2,
// the scene's mesh, refined by 2} of the modal model's operator (usm/convergence.hpp).
#include "annular_internal.h"

#include <usm/convergence.hpp>
#include <usm/exit_status.hpp>
#include <usm/results.hpp>
#include <usm/roots.hpp>

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>

namespace usm::fem
{
namespace
{
using clock_type = std::chrono::steady_clock;
double seconds_since(const clock_type::time_point t0)
{
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

struct Headlines
{
  AnnularNormalState     normal;
  AnnularTangentialState stall;
  double                 no_load_rad_s = 0;
};

/// Admissibility (README "What converged means"): Newton converged, amplitude target met, axial
/// force balance, layer compression below its height, Coulomb bound.
void check(const usm::Scene &scene, const AnnularNormalState &n, const AnnularTangentialState *t, unsigned int M)
{
  const AdmissibilityLimits &c = scene.checks;
  std::vector<std::string> bad;
  if (!n.converged)
    bad.push_back(fmt::format("normal Newton did not converge in {} iterations", n.iterations));
  if (n.amplitude_error_relative > c.amplitude_relative)
    bad.push_back(fmt::format("amplitude target missed by {:.3g}", n.amplitude_error_relative));
  if (n.force_balance_relative > c.force_balance_relative)
    bad.push_back(fmt::format("axial force balance off by {:.3g}", n.force_balance_relative));
  if (n.peak_compression_m > c.layer_strain_max * scene.motor.layer.height_m)
    bad.push_back(fmt::format("layer compressed {:.3g} m, above its height", n.peak_compression_m));
  if (t && t->coulomb_violation > c.coulomb_relative)
    bad.push_back(fmt::format("Coulomb bound exceeded by {:.3g} mu max F_N", t->coulomb_violation));
  if (!bad.empty())
    throw usm::NotConvergedError(fmt::format("annular (M = {}): {}", M, fmt::join(bad, "; ")));
}

/// No-load speed: the root of T(omega_r), bracketed by doubling from stall towards the side the
/// stall torque drives the rotor (negative: the rotor turns against the wave, eq. 8's v_d < 0).
double no_load_speed(const AnnularModel &model, const AnnularNormalState &n, const double stall_torque)
{
  auto T = [&](double w) { return model.solve_tangential(n, w).torque_n_m; };
  const double r = model.problem().stator.outer_radius_m, sign = stall_torque < 0 ? -1.0 : 1.0;
  double lo = 0, flo = stall_torque, hi = sign * 0.05 / r, fhi = T(hi); // from 5 cm/s at r_a on
  for (int i = 0; i < 40 && (fhi > 0) == (flo > 0); ++i)
    lo = hi, flo = fhi, hi *= 2, fhi = T(hi);
  if ((fhi > 0) == (flo > 0))
    throw usm::NotConvergedError("annular: no rotor speed with zero torque found (no-load speed)");
  if (lo > hi)
    std::swap(lo, hi), std::swap(flo, fhi);
  return usm::bracketed_root(T, lo, flo, hi, fhi, 1e-12 * std::abs(hi - lo) + 1e-14);
}

Headlines headlines(const usm::Scene &scene, const AnnularModel &model, const unsigned int M)
{
  Headlines h;
  h.normal = model.solve_normal(M);
  check(scene, h.normal, nullptr, M);
  h.stall = model.solve_tangential(h.normal, 0.0);
  check(scene, h.normal, &h.stall, M);
  h.no_load_rad_s = no_load_speed(model, h.normal, h.stall.torque_n_m);
  return h;
}

nlohmann::json error_json(const std::vector<double> &values, const double ratio, const unsigned int middle)
{
  const usm::ConvergenceEstimate e = usm::estimate_discretisation_error(values, ratio);
  return {{"value", values[middle]}, {"error", e.error[middle]}, {"behaviour", e.behaviour},
          {"observed_order", std::isfinite(e.observed_order) ? nlohmann::json(e.observed_order) : nlohmann::json()},
          {"family", values}};
}
} // namespace

nlohmann::json run_annular_study(const usm::Scene &scene, const std::string &out_dir, const bool verbose)
{
  using nlohmann::json;
  auto say = [&](const std::string &m) { if (verbose && usm::is_writer()) usm::progress(m); };
  const auto t0 = clock_type::now();
  AnnularProblem p = annular_problem(scene);
  const unsigned int M = p.harmonics, M_lo = M / 2;
  p.harmonics = 2 * M; // the family M/2, M, 2M shares the compliances of 0..2M
  p.nearest_free_frequencies = false; // the test's check; the study needs the lowest of order n_w
  say(fmt::format("annular: compliances of harmonics 0..{} (order m n_w = 0..{})", 2 * M, 2 * M * p.n_waves));
  const AnnularModel model(p);
  const double setup_s = model.setup_time_s();

  say("annular: operating point and no-load speed, M/2, M, 2M");
  std::vector<Headlines> family;
  std::vector<unsigned int> Ms;
  if (M_lo >= 1 && 2 * M_lo == M)
    Ms.push_back(M_lo);
  Ms.push_back(M);
  Ms.push_back(2 * M);
  const unsigned int middle = Ms.size() == 3 ? 1 : 0;
  double op_s = 0;
  for (const unsigned int m : Ms)
  {
    const auto t = clock_type::now();
    family.push_back(headlines(scene, model, m));
    if (m == M)
      op_s = seconds_since(t);
  }
  const Headlines &H = family[middle];

  say("annular: torque-speed curve");
  const auto t_curve = clock_type::now();
  const int points = scene.fem->speed_force_points;
  const double beyond = scene.studies.speed_force ? scene.studies.speed_force->beyond_no_load : 1.2;
  usm::Table curve({"rotor_speed_rad_s", "torque_n_m", "slip_fraction", "power_balance_relative"});
  json torque_speed = json::array();
  for (int i = 0; i < points; ++i)
  {
    const double w = beyond * H.no_load_rad_s * i / (points - 1);
    const AnnularTangentialState t = model.solve_tangential(H.normal, w);
    check(scene, H.normal, &t, M);
    curve.add({w, t.torque_n_m, t.slip_fraction, t.balance_relative});
    torque_speed.push_back({{"rotor_speed_rad_s", w}, {"torque_n_m", t.torque_n_m}});
  }
  const double curve_s = seconds_since(t_curve);

  // The free frequency's mesh family: the same operator (harmonic n_w, lowest mode) on the scene's
  // mesh coarsened by 2 (half the cell counts), the scene's mesh and one global refinement.
  say("annular: free frequency on the mesh family");
  std::vector<double> f_free;
  {
    AxisymmetricProblem q = p.stator;
    q.harmonic = p.n_waves;
    q.solver.n_eigenpairs = 4;
    AxisymmetricProblem coarse = q;
    coarse.radial_cells = std::max(1u, q.radial_cells / 2), coarse.strip_cells = std::max(1u, q.strip_cells / 2);
    coarse.height_cells = std::max(1u, q.height_cells / 2);
    AxisymmetricProblem fine = q;
    fine.refinements += 1;
    if (q.refinements > 0)
      coarse = q, coarse.refinements -= 1;
    f_free.push_back(solve_axisymmetric(coarse).modes[0].frequency_hz);
    f_free.push_back(model.harmonics()[1].lowest_free_hz);
    f_free.push_back(solve_axisymmetric(fine).modes[0].frequency_hz);
  }

  std::vector<double> stall, no_load;
  for (const auto &h : family)
    stall.push_back(h.stall.torque_n_m), no_load.push_back(h.no_load_rad_s);
  const json e_stall = error_json(stall, 2, middle), e_speed = error_json(no_load, 2, middle),
             e_free = error_json(f_free, 2, 1);

  // zone per radius: the longest contact segment, as arc lengths [-b, c] about the crest phi = 0;
  // b = c = 0: no contact at that station; b = c = pi r / n_w: contact all round
  json zone = json::array();
  usm::Table zone_table({"radius_m", "b_m", "c_m", "segments", "mean_force_pa"});
  const auto &radii = model.station_radii();
  for (unsigned int j = 0; j < radii.size(); ++j)
  {
    const auto &seg = H.normal.segments[j];
    std::array<double, 2> best{{0, 0}};
    for (const auto &sg : seg)
      if (sg[1] - sg[0] > best[1] - best[0])
        best = sg;
    const double b = -best[0] * radii[j] / p.n_waves, c = best[1] * radii[j] / p.n_waves;
    zone.push_back({{"radius_m", radii[j]}, {"b_m", b}, {"c_m", c}});
    zone_table.add({radii[j], b, c, double(seg.size()), H.normal.force[j][0]});
  }
  json harmonics = json::array();
  for (const auto &h : model.harmonics())
    harmonics.push_back({{"m", h.m}, {"order", h.order}, {"frequency_hz", h.frequency_hz},
                         {"nearest_free_hz", std::isfinite(h.nearest_free_hz) ? json(h.nearest_free_hz) : json()},
                         {"lowest_free_hz", std::isfinite(h.lowest_free_hz) ? json(h.lowest_free_hz) : json()},
                         {"eigen_residual", std::isfinite(h.eigen_residual) ? json(h.eigen_residual) : json()}, {"setup_time_s", h.setup_time_s}, {"rank", h.rank}});
  const AnnularTangentialState &st = H.stall;
  json summary = {
    {"model", "stator annulus in 3D elasticity by circumferential harmonics in the wave frame, clamped at r_i; rigid "
              "rotor ring with the point Kelvin-Voigt layer; normal zone per radial station (layer at the rotor at "
              "rest, Sec. 3.3); stick/slip with the Coulomb circle, F_T not fed back to the stator"},
    {"harmonics", M},
    {"harmonic_family", Ms},
    {"harmonic_compliances", harmonics},
    {"n_dofs", model.n_dofs()},
    {"stations", radii.size()},
    {"target_radius_m", radii[model.target_station()]},
    {"excitation", "in-plane piezo eigenstrain eps_rr = eps_tt = a cos(n_w theta~) in the bottom quarter of the base"},
    {"excitation_eigenstrain", std::hypot(H.normal.excitation_cos, H.normal.excitation_sin)},
    {"f_free_hz", e_free["value"]},
    {"f_free_hz_error_estimate", e_free["error"]},
    {"stall_torque_n_m", e_stall["value"]},
    {"stall_torque_n_m_error_estimate", e_stall["error"]},
    {"coulomb_torque_n_m", st.coulomb_torque_n_m},
    {"stall_slip_fraction", st.slip_fraction},
    {"no_load_speed_rad_s", e_speed["value"]},
    {"no_load_speed_rad_s_error_estimate", e_speed["error"]},
    {"no_load_speed_rpm", H.no_load_rad_s * 60 / (2 * M_PI)},
    {"rotor_position_m", H.normal.rotor_position_m},
    {"axial_force_n", H.normal.axial_force_n},
    {"force_balance_relative", H.normal.force_balance_relative},
    {"newton_iterations", H.normal.iterations},
    {"zone", zone},
    {"torque_speed", torque_speed},
    {"stall_power_w", {{"input", st.input_w}, {"normal_dissipation", st.normal_dissipation_w},
                       {"tangential_dissipation", st.tangential_dissipation_w}, {"slip", st.slip_dissipation_w},
                       {"convected", st.convected_w}, {"output", st.output_w}, {"balance_relative", st.balance_relative}}},
    {"error_estimates", {{"f_free_hz", e_free}, {"stall_torque_n_m", e_stall}, {"no_load_speed_rad_s", e_speed}}},
    {"timings_s", {{"compliance_setup", setup_s}, {"operating_point", op_s}, {"torque_speed_curve", curve_s},
                   {"total", seconds_since(t0)}}},
    {"left_out", {"F_T fed back to the stator", "stator loss (eta_s) and the scene's foundation k_s (the clamp at r_i "
                  "supports the annulus, as in the modal model)", "normal layer rate at the rotor's speed (the slope "
                  "work F_N omega_r du_z/dtheta~)", "flexible rotor", "layer relaxation outside the zone",
                  "contact values' mesh-family error (their estimates are from M only)"}}};
  // F_N and stick/slip over (r, theta~) at stall: the march's steps, arc length r theta~ about the crest
  usm::Table map({"radius_m", "arc_m", "normal_force_pa", "slip"});
  {
    const AnnularTangentialState maps = model.solve_tangential(H.normal, 0.0, true);
    for (unsigned int j = 0; j < radii.size(); ++j)
    {
      std::size_t step = 0;
      for (const auto &[a, b] : H.normal.segments[j])
        for (unsigned int i = 1; i <= p.theta_steps && step < maps.slip_map[j].size(); ++i, ++step)
        {
          const double phi = b - i * (b - a) / p.theta_steps;
          map.add({radii[j], phi * radii[j] / p.n_waves, std::max(0.0, model.normal_force(H.normal, j, phi)),
                   maps.slip_map[j][step]});
        }
    }
  }
  if (usm::is_writer())
  {
    std::filesystem::create_directories(out_dir);
    usm::write_csv(out_dir + "/annular_stall_map.csv", map);
    usm::write_csv(out_dir + "/annular_zone.csv", zone_table);
    usm::write_csv(out_dir + "/annular_torque_speed.csv", curve);
    usm::Plot plot{"annular model: torque-speed", "rotor speed [rad/s]", "torque [N m]",
                   {{&curve, "rotor_speed_rad_s", "torque_n_m", "annular", 1.0, 1.0, "linespoints"}}, ""};
    usm::write_plot(out_dir + "/annular_torque_speed.png", plot);
  }
  say(fmt::format("annular: f_free {:.1f} Hz, stall torque {:.4g} N m, no-load {:.4g} rad/s ({:.1f} s)",
                  f_free[1], H.stall.torque_n_m, H.no_load_rad_s, seconds_since(t0)));
  return summary;
}
} // namespace usm::fem
