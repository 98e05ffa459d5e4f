// The modal study of a scene (formulation.md §3, §6; contracts: summary.json `modal`).
#include <usm/derived.hpp>
#include <usm/fem/modal.hpp>
#include <usm/results.hpp>

#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <optional>
#include <stdexcept>

namespace usm::fem
{
namespace
{
// The scenes' gradings toward the contact: the reference scene's meshes (16 stator cells, 40 radial
// cells of the inner block) as they were graded by 0.85 and 0.9 per cell, now as ratios of the whole
// height and width, the same for every cell count (a per-cell progression left the bottom and inner
// cells almost as large when the count doubled: the error estimates' families did not refine them).
const double reference_stator_cell_ratio = std::pow(0.85, 15);
const double reference_radial_cell_ratio = std::pow(0.9, 39);

std::string path_in(const std::string &dir, const std::string &file)
{
  return (std::filesystem::path(dir) / file).string();
}
} // namespace

PeriodicCellProblem periodic_cell_problem(const usm::Scene &scene, const PeriodicCellProblem::Partner partner)
{
  const MotorData &m = scene.motor;
  const Derived    d = derive(scene);
  PeriodicCellProblem p;
  p.wavelength_m    = m.wavelength_m;
  p.stator_height_m = m.stator.height_m;
  p.stator = {m.stator.effective_modulus_pa(), m.stator.poisson_ratio, m.stator.density_kg_m3, m.stator.width_m};
  // k_s is per unit length of beam [N/m^2]. The plane model weights every term by the body's
  // width, so the bottom spring per unit area is k_s / b_s [N/m^3]; times b_s it is k_s again.
  p.stator_foundation_n_m2 = m.stator.foundation_n_m2;
  p.partner        = partner;
  p.layer_height_m = m.layer.height_m;
  p.layer = {m.layer.youngs_modulus_pa, m.layer.poisson_ratio, m.layer.density_kg_m3, m.contact_width_m};
  p.layer_normal_stiffness_n_m2 = d.k_z; // s E_c / h_c, eq. (31)
  p.rotor_height_m = m.rotor.height_m;
  p.rotor = {m.rotor.youngs_modulus_pa, m.rotor.poisson_ratio, m.rotor.density_kg_m3, m.rotor.width_m};
  p.rotor_foundation_n_m2 = m.rotor.foundation_n_m2;
  p.stator_cell_ratio     = reference_stator_cell_ratio;
  if (scene.fem)
  {
    const FemModelSettings &f = *scene.fem;
    p.plane_stress         = f.plane_condition == "stress";
    p.layer_model          = f.layer_model == "foundation" ? PeriodicCellProblem::LayerModel::foundation
                                                           : PeriodicCellProblem::LayerModel::continuum;
    p.degree               = f.degree;
    p.cells_per_wavelength = f.cells_per_wavelength;
    p.stator_cells         = f.stator_cells_through_height;
    p.layer_cells          = f.layer_cells_through_height;
    p.rotor_cells          = f.rotor_cells_through_height;
  }
  if (scene.studies.modal)
    p.solver.n_eigenpairs = std::max(8, scene.studies.modal->n_eigenvalues);
  return p;
}

AxisymmetricProblem axisymmetric_problem(const usm::Scene &scene)
{
  const MotorData &m = scene.motor;
  AxisymmetricProblem p;
  p.inner_radius_m    = m.inner_radius_m;
  p.outer_radius_m    = m.outer_radius_m;
  p.height_m          = m.stator.height_m;
  // The real stator: its material modulus, not the beam's modulus factor.
  p.youngs_modulus_pa = m.stator.youngs_modulus_pa;
  p.poisson_ratio     = m.stator.poisson_ratio;
  p.density_kg_m3     = m.stator.density_kg_m3;
  p.harmonic          = m.n_waves;
  p.contact_width_m   = m.contact_width_m;
  p.radial_cell_ratio = reference_radial_cell_ratio;
  if (scene.fem)
  {
    p.degree = scene.fem->degree;
    // about the periodic cell's resolution per unit length (at least 4 cells across the strip)
    const double h = m.wavelength_m / scene.fem->cells_per_wavelength;
    p.strip_cells  = std::max(4u, static_cast<unsigned int>(std::ceil(m.contact_width_m / h)));
    p.radial_cells = std::max(8u, static_cast<unsigned int>(
                                    std::ceil((m.outer_radius_m - m.inner_radius_m - m.contact_width_m) / h)));
    p.height_cells = scene.fem->stator_cells_through_height;
  }
  return p;
}

double beam_modulus_factor(const usm::Scene &scene, const double omega)
{
  // omega^2 rho A = f E I k^4 + k_s (Bernoulli-Euler on the foundation, eq. 24 without load)
  const StatorData &s = scene.motor.stator;
  const double k  = 2 * M_PI / scene.motor.wavelength_m;
  const double A  = s.width_m * s.height_m, I = s.width_m * std::pow(s.height_m, 3) / 12;
  return (omega * omega * s.density_kg_m3 * A - s.foundation_n_m2) / (s.youngs_modulus_pa * I * std::pow(k, 4));
}

double beam_free_frequency_hz(const usm::Scene &scene)
{
  // eq. (24) without load, with the beam section both models share (derive)
  const Derived d = derive(scene);
  return std::sqrt((d.EI_s * std::pow(d.k, 4) + scene.motor.stator.foundation_n_m2) / d.rhoA_s) / (2 * M_PI);
}

ModulusCalibration calibrate_modulus_factor(const usm::Scene &scene, const double target_hz)
{
  const StatorData &s = scene.motor.stator;
  const double target2 = std::pow(2 * M_PI * target_hz, 2);
  // The foundation's own omega^2 (the beam's at f = 0): no positive factor reaches below it.
  const double ws2 = s.foundation_n_m2 / (s.density_kg_m3 * s.width_m * s.height_m);
  if (!(std::isfinite(target_hz) && target2 > ws2))
    throw std::runtime_error(fmt::format("modulus calibration: target {} Hz is not above the stator foundation's "
                                         "frequency {:.6g} Hz", target_hz, std::sqrt(ws2) / (2 * M_PI)));
  constexpr double tolerance = 1e-7; // relative, in frequency
  constexpr std::size_t max_solves = 20;

  ModulusCalibration c{};
  c.target_hz = target_hz;
  PeriodicCellProblem p = periodic_cell_problem(scene, PeriodicCellProblem::Partner::none);
  // omega^2(f) - target^2; the shift follows the beam estimate at f (solver.target_omega2 unset)
  auto residual = [&](const double f) {
    p.stator.youngs_modulus_pa = f * s.youngs_modulus_pa;
    const double hz = solve_periodic_cell(p).frequency_symmetric_hz();
    c.history.push_back({{f, hz}});
    return std::pow(2 * M_PI * hz, 2) - target2;
  };
  auto converged = [&] { return std::abs(c.history.back()[1] / target_hz - 1) < tolerance; };

  double f0 = s.modulus_factor, g0 = residual(f0);
  double f1 = f0;
  if (!converged())
  {
    // First step as if omega^2 = f a + omega_s^2 (the beam's split of the stiffness); secant
    // steps after it (K = f K_e + K_s: omega^2 is affine in f up to the foundation's share).
    f1 = f0 * (target2 - ws2) / (g0 + target2 - ws2);
    if (!(f1 > 0 && std::isfinite(f1)))
      f1 = f0 * target2 / (g0 + target2);
    for (;;)
    {
      const double g1 = residual(f1);
      if (converged())
        break;
      if (c.history.size() >= max_solves)
        throw std::runtime_error(fmt::format("modulus calibration: no convergence to {} Hz in {} solves "
                                             "(last factor {:.9g} gives {:.9g} Hz)",
                                             target_hz, max_solves, f1, c.history.back()[1]));
      const double slope = (g1 - g0) / (f1 - f0);
      double next = f1 - g1 / slope;
      if (!(next > 0 && std::isfinite(next))) // keep the factor positive
        next = 0.5 * f1;
      f0 = f1;
      g0 = g1;
      f1 = next;
    }
  }
  c.factor      = f1;
  c.achieved_hz = c.history.back()[1];
  c.iterations  = static_cast<int>(c.history.size());
  return c;
}

usm::Scene with_calibrated_modulus(const usm::Scene &scene, const double target_hz, ModulusCalibration *out)
{
  const ModulusCalibration c = calibrate_modulus_factor(scene, target_hz);
  usm::Scene calibrated = scene;
  calibrated.motor.stator.modulus_factor = c.factor;
  if (calibrated.fem)
    calibrated.fem->modulus_calibration = "none"; // calibrated already
  if (out)
    *out = c;
  return calibrated;
}

namespace
{
/// Convergence in h and p of the free stator and the axisymmetric stator: uniform refinements of
/// coarse meshes (whatever the scene's resolution, so that the cost stays bounded) for degrees
/// 1..3, errors against the finest degree-3 solution. One table per model into `tables`.
nlohmann::json convergence_in_h_and_p(const usm::Scene &scene, const AxisymmetricProblem &axi_problem,
                                      std::vector<usm::Table> &tables)
{
  using Partner = PeriodicCellProblem::Partner;
  using nlohmann::json;
  json convergence = json::array();
  for (const int model : {0, 1})
  {
    usm::Table conv({"degree", "refinements", "dofs", "frequency_hz", "relative_error", "wall_time_s"});
    std::vector<std::array<double, 4>> rows; // degree, refinements, dofs, frequency
    std::vector<double> times;
    for (unsigned int degree = 1; degree <= 3; ++degree)
      for (unsigned int ref = 0; ref <= 3; ++ref)
      {
        // the frequency, unknowns and wall time of one member: the free periodic cell or the annulus
        double frequency = 0, dofs = 0, seconds = 0;
        if (model == 0)
        {
          PeriodicCellProblem q = periodic_cell_problem(scene, Partner::none);
          q.cells_per_wavelength = 8, q.stator_cells = 2, q.stator_cell_ratio = 1;
          q.degree = degree, q.refinements = ref;
          const PeriodicCellResult r = solve_periodic_cell(q);
          frequency = r.frequency_symmetric_hz(), dofs = r.n_dofs, seconds = r.wall_time_s;
        }
        else
        {
          AxisymmetricProblem q = axi_problem;
          q.radial_cells = 6, q.strip_cells = 2, q.height_cells = 2, q.radial_cell_ratio = 1;
          q.degree = degree, q.refinements = ref;
          const AxisymmetricResult r = solve_axisymmetric(q);
          frequency = r.frequency_hz(), dofs = r.n_dofs, seconds = r.wall_time_s;
        }
        rows.push_back({{double(degree), double(ref), dofs, frequency}});
        times.push_back(seconds);
      }
    const double reference = rows.back()[3];
    json entries = json::array();
    for (std::size_t i = 0; i < rows.size(); ++i)
    {
      const double error = std::abs(rows[i][3] / reference - 1);
      conv.add({rows[i][0], rows[i][1], rows[i][2], rows[i][3], error, times[i]});
      json e = {{"degree", int(rows[i][0])}, {"refinements", int(rows[i][1])}, {"dofs", int(rows[i][2])},
                {"frequency_hz", rows[i][3]}, {"wall_time_s", times[i]}};
      if (i + 1 < rows.size())
        e["relative_error"] = error;
      // observed order in h of the frequency error (degree 3, refinement 1: against its own
      // refinement, an estimate only)
      if (rows[i][1] >= 1 && i + 1 < rows.size())
        e["observed_rate"] = std::log2(std::abs(rows[i - 1][3] / reference - 1) / error);
      entries.push_back(e);
    }
    convergence.push_back({{"model", model == 0 ? "free_stator" : "axisymmetric"}, {"resolutions", entries}});
    tables.push_back(conv);
  }
  return convergence;
}

/// Tooth ring (Table 1 gives no tooth geometry): teeth over the contact strip, slotted, without
/// hoop stiffness, full volume fraction; frequency versus tooth height at the same total height,
/// and the tooth height that brings the operational frequency to the reference frequency f_target
/// (f_solid: the solid section's).
nlohmann::json tooth_ring_study(const AxisymmetricProblem &axi_problem, const double f_solid, const double f_target)
{
  using nlohmann::json;
  auto with_teeth = [&](const double tooth_height) {
    AxisymmetricProblem q = axi_problem;
    q.tooth_height_m = tooth_height;
    return solve_axisymmetric(q);
  };
  json teeth = json::array();
  for (const double fraction : {0.25, 0.5, 0.75})
  {
    const AxisymmetricResult r = with_teeth(fraction * axi_problem.height_m);
    teeth.push_back({{"tooth_height_m", fraction * axi_problem.height_m}, {"frequency_hz", r.frequency_hz()},
                     {"radial_profile_ratio", r.radial_profile_ratio}});
  }
  json tooth_height_for_reference = nullptr;
  {
    double lo = 0, hi = 0.9 * axi_problem.height_m;
    if (f_solid > f_target && with_teeth(hi).frequency_hz() < f_target)
    {
      while (hi - lo > 1e-4 * axi_problem.height_m)
      {
        const double mid = 0.5 * (lo + hi);
        (with_teeth(mid).frequency_hz() > f_target ? lo : hi) = mid;
      }
      tooth_height_for_reference = 0.5 * (lo + hi);
    }
  }
  return {{"model", "teeth over [r_a - s, r_a], slotted (sigma_theta = 0), fill 1"},
          {"samples", teeth},
          {"reference_frequency_hz", f_target},
          {"tooth_height_for_reference_frequency_m", tooth_height_for_reference}};
}

/// f(alpha): contact linearised about a zone |x| <= alpha lambda / 2 at the crest, for both layer
/// models; frequency_hz follows the scene's layer model. The bonded continuum acts node by node:
/// alpha is sampled on the node grid so that the zone ends on nodes. The Winkler springs are
/// integrated exactly on the zone. The table (f_alpha.csv) and the summary's array.
std::pair<usm::Table, nlohmann::json> frequency_over_contact_length(const usm::Scene &scene,
                                                                    const PeriodicCellProblem::Partner partner)
{
  using nlohmann::json;
  PeriodicCellProblem cont = periodic_cell_problem(scene, partner);
  const bool scene_point_layer = cont.layer_model == PeriodicCellProblem::LayerModel::foundation;
  cont.layer_model          = PeriodicCellProblem::LayerModel::continuum;
  PeriodicCellProblem point = cont;
  point.layer_model         = PeriodicCellProblem::LayerModel::foundation;
  const unsigned int node_intervals = (cont.cells_per_wavelength * cont.degree) << cont.refinements;
  const unsigned int steps = std::max(1u, node_intervals / 2 / 16); // node pairs per alpha step
  const double d_alpha = 2.0 * steps / node_intervals;
  usm::Table curve({"alpha", "frequency_hz", "frequency_antisymmetric_hz", "frequency_continuum_hz",
                    "frequency_continuum_antisymmetric_hz", "frequency_point_layer_hz",
                    "frequency_point_layer_antisymmetric_hz", "beam_estimate_hz"});
  json f_alpha = json::array();
  for (double alpha = 0; alpha <= 1 + 1e-12; alpha += d_alpha)
  {
    cont.alpha = point.alpha = std::min(alpha, 1.0);
    const PeriodicCellResult rc = solve_periodic_cell(cont);
    const PeriodicCellResult rp = solve_periodic_cell(point);
    const PeriodicCellResult &rs = scene_point_layer ? rp : rc;
    const double beam_hz = std::sqrt(rp.beam_estimate_omega2) / (2 * M_PI);
    curve.add({cont.alpha, rs.frequency_symmetric_hz(), rs.frequency_antisymmetric_hz(), rc.frequency_symmetric_hz(),
               rc.frequency_antisymmetric_hz(), rp.frequency_symmetric_hz(), rp.frequency_antisymmetric_hz(), beam_hz});
    f_alpha.push_back({{"alpha", cont.alpha},
                       {"frequency_hz", rs.frequency_symmetric_hz()},
                       {"frequency_antisymmetric_hz", rs.frequency_antisymmetric_hz()},
                       {"frequency_continuum_hz", rc.frequency_symmetric_hz()},
                       {"frequency_continuum_antisymmetric_hz", rc.frequency_antisymmetric_hz()},
                       {"frequency_point_layer_hz", rp.frequency_symmetric_hz()},
                       {"frequency_point_layer_antisymmetric_hz", rp.frequency_antisymmetric_hz()},
                       {"beam_estimate_hz", beam_hz}});
  }

  return {curve, f_alpha};
}

/// The modulus factor that makes the 2D continuum cell (not the beam) match the axisymmetric
/// frequency: omega^2 scales with E up to the foundation, so two fixed-point steps suffice.
double continuum_modulus_factor(const usm::Scene &scene, const double f_free_hz, const double f_axisymmetric_hz)
{
  PeriodicCellProblem calibrated = periodic_cell_problem(scene, PeriodicCellProblem::Partner::none);
  double factor = scene.motor.stator.modulus_factor, f_calibrated = f_free_hz;
  for (int it = 0; it < 2; ++it)
  {
    factor *= std::pow(f_axisymmetric_hz / f_calibrated, 2);
    calibrated.stator.youngs_modulus_pa = factor * scene.motor.stator.youngs_modulus_pa;
    f_calibrated = solve_periodic_cell(calibrated).frequency_symmetric_hz();
  }
  return factor;
}

/// The modal summary's frequencies, factors, mode checks and parameters (contracts.md `modal`).
nlohmann::json modal_summary(const usm::Scene &scene, const PeriodicCellResult &free, const PeriodicCellResult &rigid,
                             const PeriodicCellResult &flexible, const AxisymmetricProblem &axi_problem,
                             const AxisymmetricResult &axi, const double factor,
                             const std::optional<ModulusCalibration> &calibration)
{
  using nlohmann::json;
  using Partner = PeriodicCellProblem::Partner;
  const double omega_axi = 2 * M_PI * axi.frequency_hz();
  const PeriodicCellProblem used = periodic_cell_problem(scene, Partner::none);
  const double f_rigid = rigid.frequency_symmetric_hz(), f_flex = flexible.frequency_symmetric_hz();
  json modal;
  modal["f_free_hz"]                   = free.frequency_symmetric_hz();
  modal["f_full_contact_hz"]           = scene.motor.rotor.rigid ? f_rigid : f_flex;
  modal["f_axisymmetric_hz"]           = axi.frequency_hz();
  modal["f_full_contact_rigid_hz"]     = f_rigid;
  modal["f_full_contact_flexible_hz"]  = f_flex;
  modal["f_free_beam_hz"]              = std::sqrt(free.beam_estimate_omega2) / (2 * M_PI);
  modal["f_full_contact_beam_hz"]      = std::sqrt(rigid.beam_estimate_omega2) / (2 * M_PI);
  modal["modulus_factor_equivalent"]   = beam_modulus_factor(scene, omega_axi);
  // Table 1's lambda (23.4 mm) is not 2 pi r_a / n_w (17.1 mm at r_a = 30 mm): the same factor
  // for a beam with the outer circumference's wavelength.
  usm::Scene at_outer_radius = scene;
  at_outer_radius.motor.wavelength_m = 2 * M_PI * scene.motor.outer_radius_m / scene.motor.n_waves;
  modal["modulus_factor_equivalent_outer_wavelength"] = beam_modulus_factor(at_outer_radius, omega_axi);
  modal["continuum_modulus_factor_equivalent"] = factor;
  modal["radial_profile_ratio"]        = axi.radial_profile_ratio;
  modal["pair_m_orthogonality"]        = free.m_orthogonality;
  modal["pair_splitting_free_hz"]      = std::abs(free.frequency_symmetric_hz() - free.frequency_antisymmetric_hz());
  modal["dofs"] = {{"free", free.n_dofs}, {"full_contact_rigid", rigid.n_dofs},
                   {"full_contact_flexible", flexible.n_dofs}, {"axisymmetric", axi.n_dofs}};
  modal["parameters"] = {
    {"degree", used.degree}, {"cells_per_wavelength", used.cells_per_wavelength},
    {"stator_cells_through_height", used.stator_cells}, {"plane_condition", used.plane_stress ? "stress" : "strain"},
    {"layer_model_full_contact", used.layer_model == PeriodicCellProblem::LayerModel::foundation ? "foundation" : "continuum"},
    {"stator_foundation_per_area_n_m3", used.stator_foundation_n_m2 / used.stator.width_m},
    {"axisymmetric_harmonic", axi_problem.harmonic}, {"axisymmetric_degree", axi_problem.degree},
    {"axisymmetric_cells", {axi_problem.radial_cells, axi_problem.strip_cells, axi_problem.height_cells}},
    {"axisymmetric_clamped_at_inner_radius", axi_problem.clamp_inner}};
  if (calibration)
  {
    modal["calibrated_modulus_factor"] = calibration->factor;
    modal["calibration_target_hz"]     = calibration->target_hz;
    modal["calibration_achieved_hz"]   = calibration->achieved_hz;
    modal["calibration_iterations"]    = calibration->iterations;
    json history = json::array(); // the first entry is the uncalibrated cell
    for (const auto &[factor, hz] : calibration->history)
      history.push_back({{"modulus_factor", factor}, {"frequency_hz", hz}});
    modal["calibration_history"] = history;
  }
  return modal;
}

} // namespace

nlohmann::json run_modal_study(const usm::Scene &given_scene, const std::string &out_dir, const bool verbose,
                               const MPI_Comm communicator)
{
  auto say = [verbose](const std::string &m) { if (verbose) usm::progress(m); };
  using Partner = PeriodicCellProblem::Partner;
  using nlohmann::json;
  dealii::Timer timer;

  // Issue 11: the paper's factor tunes the beam, not the 2D strip; "free_frequency" runs the whole
  // study with the factor that puts the strip's free mode on the beam's free frequency.
  std::optional<ModulusCalibration> calibration;
  const usm::Scene scene = [&] {
    if (!given_scene.fem || given_scene.fem->modulus_calibration != "free_frequency")
      return given_scene;
    say("modal: modulus calibration to the beam's free frequency");
    ModulusCalibration c;
    usm::Scene calibrated = with_calibrated_modulus(given_scene, beam_free_frequency_hz(given_scene), &c);
    calibration = c;
    return calibrated;
  }();
  const bool writer = dealii::Utilities::MPI::this_mpi_process(communicator) == 0;
  auto file = [&](const std::string &name) { return writer ? path_in(out_dir, name) : std::string(); };

  const Partner scene_partner = scene.motor.rotor.rigid ? Partner::rigid : Partner::flexible;

  say("modal: free stator");
  const PeriodicCellResult free = solve_periodic_cell(periodic_cell_problem(scene, Partner::none),
                                                      file("mode_free.vtu"));
  say("modal: full contact, rigid rotor");
  const PeriodicCellResult rigid = solve_periodic_cell(periodic_cell_problem(scene, Partner::rigid),
                                                       file("mode_full_contact_rigid.vtu"));
  say("modal: full contact, flexible rotor");
  const PeriodicCellResult flexible = solve_periodic_cell(periodic_cell_problem(scene, Partner::flexible),
                                                          file("mode_full_contact_flexible.vtu"));

  say("modal: f(alpha)");
  const auto [curve, f_alpha] = frequency_over_contact_length(scene, scene_partner);

  // Issue 11: distance of every contact-force harmonic from the dispersion branches of the
  // reduced model's beam (the scene's modulus factor) and of this study's strip (its factor,
  // calibrated or not). The cell of harmonic n has ~n h_s / lambda times as many cells through the
  // height as along it, so the cost grows like N^2: at most 32 harmonics here.
  say("modal: dispersion diagnostics");
  const unsigned int harmonics_requested = given_scene.reduced ? given_scene.reduced->harmonics : 16;
  DispersionSettings dispersion_settings;
  dispersion_settings.strip_modulus_factor = scene.motor.stator.modulus_factor;
  json dispersion =
    dispersion_json(dispersion_diagnostics(given_scene, std::min(harmonics_requested, 32u), dispersion_settings));
  dispersion["harmonics_requested"] = harmonics_requested;

  say("modal: axisymmetric stator");
  const AxisymmetricProblem axi_problem = axisymmetric_problem(scene);
  const AxisymmetricResult  axi = solve_axisymmetric(axi_problem, file("mode_axisymmetric.vtu"));

  say("modal: tooth ring");
  const json tooth_ring = tooth_ring_study(axi_problem, axi.frequency_hz(), scene.motor.reference_frequency_hz);

  const double factor = continuum_modulus_factor(scene, free.frequency_symmetric_hz(), axi.frequency_hz());

  say("modal: convergence in h and p");
  std::vector<usm::Table> conv_tables;
  const json convergence = convergence_in_h_and_p(scene, axi_problem, conv_tables);

  if (writer)
  {
    usm::write_csv(path_in(out_dir, "modal_convergence_free_stator.csv"), conv_tables[0]);
    usm::write_csv(path_in(out_dir, "modal_convergence_axisymmetric.csv"), conv_tables[1]);
    usm::write_csv(path_in(out_dir, "f_alpha.csv"), curve);
    usm::Table profile({"r_m", "u_z"});
    for (std::size_t i = 0; i < axi.profile_r_m.size(); ++i)
      profile.add({axi.profile_r_m[i], axi.profile_uz[i]});
    usm::write_csv(path_in(out_dir, "radial_profile.csv"), profile);
  }

  json modal = modal_summary(scene, free, rigid, flexible, axi_problem, axi, factor, calibration);
  modal["f_alpha"]     = f_alpha;
  modal["tooth_ring"]  = tooth_ring;
  modal["dispersion"]  = dispersion;
  modal["convergence"] = convergence;
  modal["wall_time_s"] = timer.wall_time();
  return modal;
}
} // namespace usm::fem
