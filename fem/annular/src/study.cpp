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
  AnnularNormalState     uncoupled; ///< the normal state without F_T (every coupled solve's start)
  AnnularNormalState     normal;    ///< the reported one: at stall under the fed-back F_T, else = uncoupled
  AnnularTangentialState stall;
  double                 no_load_rad_s = 0;
  int                    stall_feedback_iterations = 0;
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

/// The tangential solve at omega_r as the problem asks (F_T fed back or not); a fixed point that
/// does not converge throws (nothing written).
AnnularCoupledState coupled_solve(const AnnularModel &model, const AnnularNormalState &uncoupled, const double omega_r,
                                  const bool keep_maps = false)
{
  AnnularCoupledState c = model.solve_coupled(uncoupled, omega_r, keep_maps);
  if (!c.converged)
    throw usm::NotConvergedError(fmt::format("annular (M = {}, omega_r = {:.6g} rad/s): F_T fed back to the stator: the "
                                             "fixed point did not converge in {} iterations (last change {:.3g}{})",
                                             uncoupled.harmonics, omega_r, c.iterations, c.change,
                                             c.normal.converged ? "" : "; normal Newton not converged"));
  return c;
}

/// No-load speed: the root of T(omega_r), bracketed by doubling from stall towards the side the
/// stall torque drives the rotor (negative: the rotor turns against the wave, eq. 8's v_d < 0).
/// feed_back false: the march on n alone even where the problem feeds F_T back (the one-change row).
double no_load_speed(const AnnularModel &model, const AnnularNormalState &n, const double stall_torque,
                     const bool feed_back = true)
{
  auto T = [&](double w) {
    return feed_back ? coupled_solve(model, n, w).tangential.torque_n_m : model.solve_tangential(n, w).torque_n_m;
  };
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
  h.uncoupled = model.solve_normal(M);
  check(scene, h.uncoupled, nullptr, M);
  AnnularCoupledState stall = coupled_solve(model, h.uncoupled, 0.0);
  h.normal = std::move(stall.normal), h.stall = std::move(stall.tangential);
  h.stall_feedback_iterations = stall.iterations;
  check(scene, h.normal, &h.stall, M);
  h.no_load_rad_s = no_load_speed(model, h.uncoupled, h.stall.torque_n_m);
  return h;
}

/// settings: usm::fe_estimate_settings (formal order 2 for the contact values, 2p for a frequency)
nlohmann::json error_json(const std::vector<double> &values, const double ratio, const unsigned int middle,
                          const usm::ConvergenceEstimateSettings &settings)
{
  const usm::ConvergenceEstimate e = usm::estimate_discretisation_error(values, ratio, settings);
  return {{"value", values[middle]}, {"error", e.error[middle]}, {"behaviour", e.behaviour},
          {"observed_order", std::isfinite(e.observed_order) ? nlohmann::json(e.observed_order) : nlohmann::json()},
          {"family", values}};
}

/// The longest contact segment of station j as arc lengths [-b, c] about the crest phi = 0;
/// b = c = 0: no contact there; b = c = pi r / n_w: contact all round.
std::array<double, 2> zone_at(const AnnularModel &model, const AnnularNormalState &n, const unsigned int j)
{
  std::array<double, 2> best{{0, 0}};
  for (const auto &sg : n.segments[j])
    if (sg[1] - sg[0] > best[1] - best[0])
      best = sg;
  const double r = model.station_radii()[j], nw = model.problem().n_waves;
  return {{-best[0] * r / nw, best[1] * r / nw}};
}

/// The contact values that carry error bars: stall torque, no-load speed, and the zone's arc
/// lengths at the strip's mean radius (the target station) and at r_a (the last station).
struct ContactValues
{
  static constexpr std::array<const char *, 6> keys{{"stall_torque_n_m", "no_load_speed_rad_s", "b_mean_radius_m",
                                                      "c_mean_radius_m", "b_outer_radius_m", "c_outer_radius_m"}};
  std::array<double, 6> v{};
};

ContactValues contact_values(const AnnularModel &model, const Headlines &h)
{
  const auto mean = zone_at(model, h.normal, model.target_station()),
             outer = zone_at(model, h.normal, model.station_radii().size() - 1);
  return {{{h.stall.torque_n_m, h.no_load_rad_s, mean[0], mean[1], outer[0], outer[1]}}};
}

/// Member `level` of the (r, z) mesh family: level -1 has half the cells in every direction (one
/// global refinement less where the scene refines), +1 one global refinement more.
AxisymmetricProblem mesh_member(AxisymmetricProblem q, const int level)
{
  if (level > 0)
    q.refinements += level;
  for (int l = level; l < 0; ++l)
  {
    if (q.refinements > 0)
      --q.refinements;
    else
    {
      q.radial_cells = std::max(1u, q.radial_cells / 2), q.strip_cells = std::max(1u, q.strip_cells / 2);
      q.height_cells = std::max(1u, q.height_cells / 2);
    }
  }
  return q;
}

/// Every contact value of the model as given (from its headlines h at M harmonics) and of its
/// uniform-drive copy (the target station's drive at every station), solved here at M.
std::array<ContactValues, 2> both_drives(const usm::Scene &scene, const AnnularModel &model, const Headlines &h,
                                         const AnnularModel &uniform, const unsigned int M)
{
  return {{contact_values(model, h), contact_values(uniform, headlines(scene, uniform, M))}};
}

/// The mesh family of the contact values: the scene's (r, z) mesh coarsened by 4 and by 2 in
/// every direction (the scene's is the finest and reported) where the coarsest member keeps at least
/// 4 cells across the strip and through the height; else {coarsened by 2, the scene's, refined by
/// 2} (a pre-asymptotic coarsest member gave bars that were too small in the planar model, issue 11).
struct MeshFamily
{
  std::vector<int> levels;
  unsigned int     reported = 0;
  unsigned int     degree   = 2; ///< of the elements (the formal order of the family's estimates)
  std::string      description;
};

MeshFamily mesh_family(const AxisymmetricProblem &q)
{
  MeshFamily f;
  f.degree = q.degree;
  const bool coarse_enough = q.refinements >= 2 || (q.strip_cells >= 16 && q.height_cells >= 16);
  if (coarse_enough)
    f.levels = {-2, -1, 0}, f.reported = 2;
  else
    f.levels = {-1, 0, 1}, f.reported = 1;
  for (std::size_t i = 0; i < f.levels.size(); ++i)
  {
    const AxisymmetricProblem m = mesh_member(q, f.levels[i]);
    f.description += fmt::format("{}({} + {}) x {} cells, {} refinement(s){}", i ? "; " : "", m.radial_cells,
                                 m.strip_cells, m.height_cells, m.refinements, i == f.reported ? " (the study's)" : "");
  }
  return f;
}

/// values[level][drive]: the families of every contact value as JSON estimates, with the bar the
/// harmonics' family gives (same drive) added: `error` = harmonics' + mesh's (conservative).
nlohmann::json contact_estimates(const std::vector<std::array<ContactValues, 2>> &harmonic_family, const unsigned int h_middle,
                                 const std::vector<std::array<ContactValues, 2>> &mesh_values, const MeshFamily &mf,
                                 const unsigned int drive)
{
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t k = 0; k < ContactValues::keys.size(); ++k)
  {
    std::vector<double> by_m, by_mesh;
    for (const auto &c : harmonic_family)
      by_m.push_back(c[drive].v[k]);
    for (const auto &c : mesh_values)
      by_mesh.push_back(c[drive].v[k]);
    // the harmonics' family (M doubled) with the default formal order 2, the mesh family with the FE contact values'
    const nlohmann::json em = error_json(by_m, 2, h_middle, usm::ConvergenceEstimateSettings{}),
                         eh = error_json(by_mesh, 2, mf.reported, usm::fe_estimate_settings(usm::FeQuantity::contact, mf.degree));
    const double total = em["error"].get<double>() + eh["error"].get<double>();
    out[ContactValues::keys[k]] = {{"value", em["value"]}, {"error", std::isfinite(total) ? nlohmann::json(total) : nlohmann::json()},
                                   {"harmonics", em}, {"mesh", eh}};
  }
  return out;
}

/// F_N and stick/slip over (r, r theta~) for the normal state n (with F_T fed back, the one under
/// it) and the march on it that kept its slip map: the march's steps, arc length about the crest.
usm::Table contact_map(const AnnularModel &model, const AnnularNormalState &n, const AnnularTangentialState &maps)
{
  usm::Table map({"radius_m", "arc_m", "normal_force_pa", "slip"});
  const auto &radii = model.station_radii();
  const unsigned int steps = model.problem().theta_steps, nw = model.problem().n_waves;
  for (unsigned int j = 0; j < radii.size(); ++j)
  {
    std::size_t step = 0;
    for (const auto &[a, b] : n.segments[j])
      for (unsigned int i = 1; i <= steps && step < maps.slip_map[j].size(); ++i, ++step)
      {
        const double phi = b - i * (b - a) / steps;
        map.add({radii[j], phi * radii[j] / nw, std::max(0.0, model.normal_force(n, j, phi)), maps.slip_map[j][step]});
      }
  }
  return map;
}

/// A heat map over (arc length, radius) as PNG: scattered points coloured by the value (every
/// station has its own zone, so the samples lie on no common grid).
void write_contact_map(const std::string &png, const std::string &title, const usm::Table &map, const std::string &column)
{
  const bool force = column == "normal_force_pa";
  const std::string label = force ? "F_N [MPa]" : "0 stick, 1 slip";
  usm::HeatMap h{title + ": " + label, "arc length r theta~ about the crest [mm]", "radius [mm]", label,
                 &map, "arc_m", "radius_m", column, 1e3, 1e3, force ? 1e-6 : 1.0};
  usm::write_heat_map(png, h);
}
/// The harmonics' family M/2, M, 2M (M alone where M is odd) on the model's mesh: headlines and
/// the contact values of both drives per member; `middle` is M's index.
struct HarmonicFamily
{
  std::vector<unsigned int>                 Ms;
  unsigned int                              middle = 0;
  std::vector<Headlines>                    headlines;
  std::vector<std::array<ContactValues, 2>> values;
  double                                    operating_point_s = 0; ///< M's headlines, wall
};

HarmonicFamily harmonic_family(const usm::Scene &scene, const AnnularModel &model, const unsigned int M)
{
  HarmonicFamily f;
  if (M / 2 >= 1 && 2 * (M / 2) == M)
    f.Ms.push_back(M / 2);
  f.Ms.push_back(M);
  f.Ms.push_back(2 * M);
  f.middle = f.Ms.size() == 3 ? 1 : 0;
  const auto uniform = model.with_drive_of_station(model.target_station());
  for (const unsigned int m : f.Ms)
  {
    const auto t = clock_type::now();
    f.headlines.push_back(headlines(scene, model, m));
    if (m == M)
      f.operating_point_s = seconds_since(t);
    f.values.push_back(both_drives(scene, model, f.headlines.back(), *uniform, m));
  }
  return f;
}

/// The contact values of both drives on the mesh family (M harmonics); the reported member's are
/// `reported_values` (from the harmonics' family), the other members' compliances are built here.
std::vector<std::array<ContactValues, 2>> mesh_family_values(const usm::Scene &scene, const AnnularProblem &p,
                                                             const unsigned int M, const MeshFamily &mf,
                                                             const std::array<ContactValues, 2> &reported_values)
{
  std::vector<std::array<ContactValues, 2>> mesh_values;
  for (std::size_t i = 0; i < mf.levels.size(); ++i)
  {
    if (i == mf.reported)
    {
      mesh_values.push_back(reported_values);
      continue;
    }
    AnnularProblem q = p;
    q.harmonics = M;
    q.stator    = mesh_member(p.stator, mf.levels[i]);
    const AnnularModel member(q);
    mesh_values.push_back(both_drives(scene, member, headlines(scene, member, M),
                                      *member.with_drive_of_station(member.target_station()), M));
  }
  return mesh_values;
}

/// The torque-speed curve from stall to `beyond` times the no-load speed (annular_torque_speed.csv
/// and the summary's points), every point admissible.
std::pair<usm::Table, nlohmann::json> torque_speed_curve(const usm::Scene &scene, const AnnularModel &model,
                                                         const Headlines &H, const unsigned int M)
{
  const int points = scene.fem->speed_force_points;
  const double beyond = scene.studies.speed_force ? scene.studies.speed_force->beyond_no_load : 1.2;
  usm::Table curve({"rotor_speed_rad_s", "torque_n_m", "slip_fraction", "power_balance_relative"});
  nlohmann::json torque_speed = nlohmann::json::array();
  for (int i = 0; i < points; ++i)
  {
    const double w = beyond * H.no_load_rad_s * i / (points - 1);
    // the stall point is the headlines' (with F_T fed back, a fixed point not to solve again)
    const AnnularCoupledState c = i == 0 ? AnnularCoupledState{H.normal, H.stall} : coupled_solve(model, H.uncoupled, w);
    const AnnularTangentialState &t = c.tangential;
    check(scene, c.normal, &t, M);
    curve.add({w, t.torque_n_m, t.slip_fraction, t.balance_relative});
    torque_speed.push_back({{"rotor_speed_rad_s", w}, {"torque_n_m", t.torque_n_m}});
  }
  return {curve, torque_speed};
}

/// The free frequency's mesh family: the same operator (harmonic n_w, lowest mode) on the scene's
/// mesh coarsened by 2 (half the cell counts), the scene's mesh and one global refinement.
nlohmann::json free_frequency_estimate(const AnnularProblem &p, const AnnularModel &model)
{
  std::vector<double> f_free;
  AxisymmetricProblem q = p.stator;
  q.harmonic = p.n_waves;
  q.solver.n_eigenpairs = 4;
  f_free.push_back(solve_axisymmetric(mesh_member(q, -1)).modes[0].frequency_hz);
  f_free.push_back(model.harmonics()[1].lowest_free_hz);
  f_free.push_back(solve_axisymmetric(mesh_member(q, 1)).modes[0].frequency_hz);
  return error_json(f_free, 2, 1, usm::fe_estimate_settings(usm::FeQuantity::eigenvalue, p.stator.degree));
}

/// Every harmonic's record (the summary's harmonic_compliances).
nlohmann::json harmonics_json(const AnnularModel &model)
{
  using nlohmann::json;
  json harmonics = json::array();
  for (const auto &h : model.harmonics())
    harmonics.push_back({{"m", h.m}, {"order", h.order}, {"frequency_hz", h.frequency_hz},
                         {"nearest_free_hz", std::isfinite(h.nearest_free_hz) ? json(h.nearest_free_hz) : json()},
                         {"lowest_free_hz", std::isfinite(h.lowest_free_hz) ? json(h.lowest_free_hz) : json()},
                         {"eigen_residual", std::isfinite(h.eigen_residual) ? json(h.eigen_residual) : json()}, {"setup_time_s", h.setup_time_s}, {"rank", h.rank}});
  return harmonics;
}

/// The rows "as_computed" and "uniform_drive" of the contact values with their bars and alpha at
/// the mean and outer radius.
nlohmann::json radial_variation_rows(const nlohmann::json &e_contact, const nlohmann::json &e_uniform, const double r_mean,
                                     const double r_outer, const int n_waves)
{
  using nlohmann::json;
  json radial_variation = json::object();
  for (const auto &[name, e] : {std::pair<std::string, const json &>{"as_computed", e_contact}, {"uniform_drive", e_uniform}})
  {
    json row = json::object();
    for (const auto *k : ContactValues::keys)
      row[k] = e[k]["value"], row[std::string(k) + "_error_estimate"] = e[k]["error"];
    row["alpha_mean_radius"] = (e["b_mean_radius_m"]["value"].get<double>() + e["c_mean_radius_m"]["value"].get<double>()) /
                               (2 * M_PI * r_mean / n_waves);
    row["alpha_outer_radius"] = (e["b_outer_radius_m"]["value"].get<double>() + e["c_outer_radius_m"]["value"].get<double>()) /
                                (2 * M_PI * r_outer / n_waves);
    radial_variation[name] = row;
  }
  return radial_variation;
}

/// The study's files (rank 0): maps, zone, curve and their PNGs.
void write_annular_outputs(const std::string &out_dir, const usm::Table &map, const usm::Table &half_map,
                           const usm::Table &zone_table, const usm::Table &curve, const double half_no_load_rad_s)
{
  if (!usm::is_writer())
    return;
  std::filesystem::create_directories(out_dir);
  usm::write_csv(out_dir + "/annular_stall_map.csv", map);
  usm::write_csv(out_dir + "/annular_zone.csv", zone_table);
  usm::write_csv(out_dir + "/annular_torque_speed.csv", curve);
  usm::Plot plot{"annular model: torque-speed", "rotor speed [rad/s]", "torque [N m]",
                 {{&curve, "rotor_speed_rad_s", "torque_n_m", "annular", 1.0, 1.0, "linespoints"}}, ""};
  usm::write_plot(out_dir + "/annular_torque_speed.png", plot);
  write_contact_map(out_dir + "/annular_normal_force_map.png", "annular model", map, "normal_force_pa");
  write_contact_map(out_dir + "/annular_stall_slip_map.png", "annular model at stall", map, "slip");
  usm::write_csv(out_dir + "/annular_half_no_load_map.csv", half_map);
  write_contact_map(out_dir + "/annular_half_no_load_slip_map.png",
                    fmt::format("annular model at omega_r = {:.3g} rad/s (half no-load)", half_no_load_rad_s), half_map, "slip");
}
} // namespace

nlohmann::json run_annular_study(const usm::Scene &scene, const std::string &out_dir, const bool verbose,
                                 const MPI_Comm communicator)
{
  using nlohmann::json;
  auto say = [&](const std::string &m) { if (verbose && usm::is_writer()) usm::progress(m); };
  const auto t0 = clock_type::now();
  AnnularProblem p = annular_problem(scene);
  p.communicator   = communicator;
  const unsigned int M = p.harmonics;
  p.harmonics = 2 * M; // the family M/2, M, 2M shares the compliances of 0..2M
  p.nearest_free_frequencies = false; // the test's check; the study needs the lowest of order n_w
  say(fmt::format("annular: compliances of harmonics 0..{} (order m n_w = 0..{})", 2 * M, 2 * M * p.n_waves));
  const AnnularModel model(p);
  const double setup_s = model.setup_time_s();

  say("annular: operating point and no-load speed, M/2, M, 2M, drive as computed and uniform across the strip");
  const HarmonicFamily hf = harmonic_family(scene, model, M);
  const std::vector<unsigned int> &Ms = hf.Ms;
  const unsigned int middle = hf.middle;
  const double op_s = hf.operating_point_s;
  const std::vector<std::array<ContactValues, 2>> &harmonic_values = hf.values;
  const Headlines &H = hf.headlines[middle];

  // The contact values' mesh family (M harmonics): the other members' compliances are built here.
  const MeshFamily mf = mesh_family(p.stator);
  say("annular: contact values on the mesh family " + mf.description);
  const std::vector<std::array<ContactValues, 2>> mesh_values = mesh_family_values(scene, p, M, mf, harmonic_values[middle]);
  const json e_contact = contact_estimates(harmonic_values, middle, mesh_values, mf, 0),
             e_uniform = contact_estimates(harmonic_values, middle, mesh_values, mf, 1);

  say("annular: torque-speed curve");
  const auto t_curve = clock_type::now();
  const auto [curve, torque_speed] = torque_speed_curve(scene, model, H, M);
  const double curve_s = seconds_since(t_curve);

  say("annular: free frequency on the mesh family");
  const json e_free = free_frequency_estimate(p, model);

  json zone = json::array();
  usm::Table zone_table({"radius_m", "b_m", "c_m", "segments", "mean_force_pa"});
  const auto &radii = model.station_radii();
  for (unsigned int j = 0; j < radii.size(); ++j)
  {
    const auto bc = zone_at(model, H.normal, j);
    zone.push_back({{"radius_m", radii[j]}, {"b_m", bc[0]}, {"c_m", bc[1]}});
    zone_table.add({radii[j], bc[0], bc[1], double(H.normal.segments[j].size()), H.normal.force[j][0]});
  }
  const json harmonics = harmonics_json(model);
  const AnnularTangentialState &st = H.stall;
  const double r_mean = radii[model.target_station()], r_outer = radii.back();
  // the uniform-drive row: one change against the model as given (its values and bars)
  json uniform_drive = {{"change", "the drive's surface wave of the mean-radius station copied to every station "
                                   "(compliances to the contact force unchanged)"}};
  json radial_variation = radial_variation_rows(e_contact, e_uniform, r_mean, r_outer, p.n_waves);
  uniform_drive.update(radial_variation["uniform_drive"]);
  json summary = {
    {"model", std::string("stator annulus in 3D elasticity by circumferential harmonics in the wave frame, clamped at r_i; rigid "
              "rotor ring with the point Kelvin-Voigt layer; normal zone per radial station (layer at the rotor at "
              "rest, Sec. 3.3; F_N = H(g) <k g + d dg/dt>_+, eqs. 40-41)") + (p.compression_cut ? "" : " [without H(g)]") +
              (p.tangential_feedback ? "; stick/slip with the Coulomb circle, F_T fed back to the stator (fixed point with the normal solve)"
                                     : "; stick/slip with the Coulomb circle, F_T not fed back to the stator")},
    {"harmonics", M},
    {"n_waves", p.n_waves},
    {"harmonic_family", Ms},
    {"harmonic_compliances", harmonics},
    {"n_dofs", model.n_dofs()},
    {"stations", radii.size()},
    {"target_radius_m", r_mean},
    {"mean_radius_m", r_mean},
    {"outer_radius_m", r_outer},
    {"excitation", "in-plane piezo eigenstrain eps_rr = eps_tt = a cos(n_w theta~) in the bottom quarter of the base"},
    {"excitation_eigenstrain", std::hypot(H.normal.excitation_cos, H.normal.excitation_sin)},
    {"f_free_hz", e_free["value"]},
    {"f_free_hz_error_estimate", e_free["error"]},
    {"coulomb_torque_n_m", st.coulomb_torque_n_m},
    {"stall_slip_fraction", st.slip_fraction},
    {"no_load_speed_rpm", H.no_load_rad_s * 60 / (2 * M_PI)},
    {"rotor_position_m", H.normal.rotor_position_m},
    {"axial_force_n", H.normal.axial_force_n},
    {"force_balance_relative", H.normal.force_balance_relative},
    {"newton_iterations", H.normal.iterations},
    {"zone", zone},
    {"torque_speed", torque_speed},
    {"uniform_drive", uniform_drive},
    {"stall_power_w", {{"input", st.input_w}, {"normal_dissipation", st.normal_dissipation_w},
                       {"tangential_dissipation", st.tangential_dissipation_w}, {"slip", st.slip_dissipation_w},
                       {"convected", st.convected_w}, {"output", st.output_w}, {"balance_relative", st.balance_relative}}},
    {"mesh_family", mf.description},
    {"timings_s", {{"compliance_setup", setup_s}, {"operating_point", op_s}, {"torque_speed_curve", curve_s},
                   {"total", seconds_since(t0)}}},
    {"left_out", {p.tangential_feedback ? "nothing of F_T (fed back; models.fem.annular.tangential_feedback)"
                                        : "F_T fed back to the stator (models.fem.annular.tangential_feedback = true adds it)",
                  p.stator.foundation_n_m3 > 0
                    ? "stator loss (eta_s)"
                    : "stator loss (eta_s) and the scene's foundation k_s (the clamp at r_i supports the annulus, as in "
                      "the modal model; models.fem.annular.stator_foundation = scene adds it)",
                  "normal layer rate at the rotor's speed (the slope "
                  "work F_N omega_r du_z/dtheta~)", "flexible rotor", "layer relaxation outside the zone"}}};
  // headline contact values with their bars (harmonics' + mesh's), as computed
  summary.update(radial_variation["as_computed"]);
  json estimates = e_contact;
  estimates["f_free_hz"] = e_free;
  summary["error_estimates"] = estimates;
  // F_N and stick/slip over (r, theta~): at stall (all slip there) and at half the no-load speed
  if (p.tangential_feedback)
  {
    // one change: the same model and M with F_T not fed back (the march on the normal state without it)
    const AnnularTangentialState s0 = model.solve_tangential(H.uncoupled, 0.0);
    const double w0 = no_load_speed(model, H.uncoupled, s0.torque_n_m, false);
    summary["tangential_feedback"] = {{"stall_iterations", H.stall_feedback_iterations},
                                      {"tolerance", p.feedback.tolerance},
                                      {"relaxation", p.feedback.relaxation},
                                      {"without_feedback", {{"stall_torque_n_m", s0.torque_n_m}, {"no_load_speed_rad_s", w0}}}};
  }
  // the stall map from the headlines' fixed point (its march again, keeping the slip map)
  const usm::Table map = contact_map(model, H.normal, model.solve_tangential(H.normal, 0.0, true));
  const AnnularCoupledState half = coupled_solve(model, H.uncoupled, 0.5 * H.no_load_rad_s, true);
  const usm::Table half_map = contact_map(model, half.normal, half.tangential);
  write_annular_outputs(out_dir, map, half_map, zone_table, curve, 0.5 * H.no_load_rad_s);
  say(fmt::format("annular: f_free {:.1f} Hz, stall torque {:.4g} N m, no-load {:.4g} rad/s ({:.1f} s)",
                  model.harmonics()[1].lowest_free_hz, H.stall.torque_n_m, H.no_load_rad_s, seconds_since(t0)));
  return summary;
}
} // namespace usm::fem
