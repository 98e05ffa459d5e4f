// Dispersion diagnostics (issue 11; formulation.md §3, §8). In the wave frame every field depends on
// x - v_w t only, so the contact force's harmonic n loads the stator at wave number n k and circular
// frequency n Omega (phase speed v_w for every n). A harmonic near a branch of the stator's
// dispersion relation is nearly resonant: its response, and with it the contact shape, is then
// hypersensitive to every parameter. The beam of the reduced model and the FE strip have very
// different branches at n k (k h_s = 1.76 at n = 1): both are reported.
#include <usm/derived.hpp>
#include <usm/fem/modal.hpp>
#include <usm/roots.hpp>

#include <deal.II/base/timer.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace usm::fem
{
namespace
{
/// |Fourier coefficient| of the moment's shape at harmonic n: M sign(cos kx) (eq. 22 as the code
/// reads it, README) has (4 / (n pi)) sin(n pi / 2) for odd n; the first-harmonic moment only n = 1.
double excitation_weight(const Excitation excitation, const unsigned int n)
{
  if (excitation == Excitation::first_harmonic)
    return n == 1 ? 1.0 : 0.0;
  return n % 2 == 1 ? 4 / (n * M_PI) : 0.0;
}

struct StripBranch
{
  double omega = std::numeric_limits<double>::quiet_NaN();
  double share = 0;
  PeriodicCellResult cell;
};

/// The strip's branch at the cell's fundamental wave number nearest omega_n, from the cell's modes
/// nearest omega_n^2 (shift-invert). The returned modes cover |omega^2 - omega_n^2| <= D; any mode
/// outside lies farther than 1 - omega_n / sqrt(omega_n^2 + D) in relative distance, so a candidate
/// within that is the nearest branch for certain. Otherwise more eigenpairs are asked for.
StripBranch nearest_strip_branch(PeriodicCellProblem p, const double omega_n, const DispersionSettings &settings)
{
  const double sigma = omega_n * omega_n;
  for (;;)
  {
    StripBranch b;
    b.cell = solve_periodic_cell(p);
    double covered = 0, best = std::numeric_limits<double>::infinity();
    for (const ModeInfo &m : b.cell.modes)
    {
      covered = std::max(covered, std::abs(m.omega2 - sigma));
      if (m.residual > 1e-6 || m.omega2 <= 0 || !(m.fundamental_share > settings.branch_share))
        continue;
      const double distance = std::abs(omega_n / std::sqrt(m.omega2) - 1);
      if (distance < best)
      {
        best    = distance;
        b.omega = std::sqrt(m.omega2);
        b.share = m.fundamental_share;
      }
    }
    if (best <= 1 - omega_n / std::sqrt(sigma + covered))
      return b;
    const unsigned int more = 2 * p.solver.n_eigenpairs;
    if (more > 256 || more >= b.cell.n_dofs / 2)
      throw EigenSolverError(fmt::format(
        "dispersion: no branch at wave number {:.6g} 1/m certainly nearest {:.6g} Hz among {} eigenpairs of the "
        "cell of length {:.6g} m (best relative distance {:.3g})",
        2 * M_PI / p.wavelength_m, omega_n / (2 * M_PI), p.solver.n_eigenpairs, p.wavelength_m, best));
    p.solver.n_eigenpairs = more;
  }
}
} // namespace

namespace
{
/// The body-wave speeds c_1 (P: plane stress the plate's, plane strain the bulk one) and c_2
/// (shear) of a material, checked.
std::pair<double, double> body_wave_speeds(const BodyMaterial &m, const bool plane_stress)
{
  const double E = m.youngs_modulus_pa, nu = m.poisson_ratio, rho = m.density_kg_m3;
  if (!(E > 0 && rho > 0 && nu > -1 && nu < 0.5))
    throw std::invalid_argument("elastic wave speeds: E > 0, rho > 0, -1 < nu < 1/2");
  const double c2 = std::sqrt(E / (2 * (1 + nu)) / rho);
  const double c1 = plane_stress ? std::sqrt(E / (rho * (1 - nu * nu))) : std::sqrt(E * (1 - nu) / (rho * (1 + nu) * (1 - 2 * nu)));
  return {c1, c2};
}

/// Rayleigh's function R(v) = 4 alpha_1 alpha_2 - (1 + alpha_2^2)^2, alpha_i = sqrt(1 - v^2 / c_i^2),
/// for |v| < c_2: R(0) = 0, R < 0 as v -> c_2, one root (the Rayleigh speed) in (0.5 c_2, c_2) for
/// every nu (c_R / c_2 lies in 0.87 ... 0.96).
double rayleigh_function(const double v, const double c1, const double c2)
{
  const double a1 = std::sqrt(1 - v * v / (c1 * c1)), a2 = std::sqrt(1 - v * v / (c2 * c2));
  return 4 * a1 * a2 - (1 + a2 * a2) * (1 + a2 * a2);
}
} // namespace

ElasticWaveSpeeds elastic_wave_speeds(const BodyMaterial &m, const bool plane_stress)
{
  ElasticWaveSpeeds w;
  std::tie(w.p_m_s, w.shear_m_s) = body_wave_speeds(m, plane_stress);
  const double c1 = w.p_m_s, c2 = w.shear_m_s;
  auto         R  = [&](const double v) { return rayleigh_function(v, c1, c2); };
  const double a = 0.5 * c2, b = c2;
  w.rayleigh_m_s = bracketed_root(R, a, R(a), b, R(b), 1e-14 * c2);
  return w;
}

double moving_load_compliance_factor(const BodyMaterial &m, const bool plane_stress, const double v)
{
  const auto [c1, c2] = body_wave_speeds(m, plane_stress);
  if (!(std::abs(v) < c2))
    return std::numeric_limits<double>::quiet_NaN();
  const double K0 = 1 / (2 * (1 - c2 * c2 / (c1 * c1))); // times 1/G, as K(v)
  const double m2 = v * v / (c2 * c2);
  if (m2 < 1e-8) // R ~ 2 v^2 (1/c_2^2 - 1/c_1^2): the series' first term is the static value
    return 1.0;
  return m2 * std::sqrt(1 - v * v / (c1 * c1)) / rayleigh_function(v, c1, c2) / K0;
}

PeriodicCellProblem dispersion_cell_problem(const usm::Scene &scene, const unsigned int n,
                                            const DispersionSettings &settings)
{
  if (n == 0 || settings.cells_per_wavelength < 2 || settings.degree < 1 || settings.n_eigenpairs < 2)
    throw std::invalid_argument("dispersion cell: n >= 1, degree >= 1, >= 2 cells per wavelength, >= 2 eigenpairs");
  PeriodicCellProblem p = periodic_cell_problem(scene, PeriodicCellProblem::Partner::none);
  if (std::isfinite(settings.strip_modulus_factor))
    p.stator.youngs_modulus_pa = settings.strip_modulus_factor * scene.motor.stator.youngs_modulus_pa;
  // The cell's periodicity admits the wave numbers m n k (m = 0, 1, 2, ...): its fundamental
  // harmonic is the contact force's harmonic n.
  p.wavelength_m         = scene.motor.wavelength_m / n;
  p.degree               = settings.degree;
  p.cells_per_wavelength = settings.cells_per_wavelength;
  // Harmonic n decays into the stator like exp(-n k z) (formulation §8): square cells, uniform
  // through the height, resolve it as well as the wavelength lambda / n.
  const double cell_width = p.wavelength_m / p.cells_per_wavelength;
  p.stator_cells   = std::max<unsigned int>(settings.min_cells_through_height,
                                          static_cast<unsigned int>(std::lround(p.stator_height_m / cell_width)));
  p.stator_cell_ratio = 1;
  p.refinements    = 0;
  p.operational_pair = false; // short cells: the modes near n Omega are not beam-like
  const double omega_n = 2 * M_PI * n * scene.operating_point.frequency_hz;
  p.solver              = EigenSolverSettings{};
  p.solver.n_eigenpairs = settings.n_eigenpairs;
  p.solver.target_omega2 = omega_n * omega_n;
  p.receptance_omegas    = {0.0, omega_n};
  return p;
}

DispersionDiagnostics dispersion_diagnostics(const usm::Scene &scene, const unsigned int harmonics,
                                             const DispersionSettings &settings)
{
  if (harmonics == 0)
    throw std::invalid_argument("dispersion diagnostics: at least one harmonic");
  dealii::Timer timer;
  DispersionDiagnostics d;
  d.settings            = settings;
  d.modulus_calibration = scene.fem ? scene.fem->modulus_calibration : std::string("none");
  if (!std::isfinite(d.settings.strip_modulus_factor))
    d.settings.strip_modulus_factor = d.modulus_calibration == "free_frequency"
                                        ? calibrate_modulus_factor(scene, beam_free_frequency_hz(scene)).factor
                                        : scene.motor.stator.modulus_factor;
  d.beam_modulus_factor = scene.motor.stator.modulus_factor;
  d.plane_stress        = periodic_cell_problem(scene, PeriodicCellProblem::Partner::none).plane_stress;
  d.excitation = scene.operating_point.excitation == Excitation::square_wave ? "square_wave" : "first_harmonic";
  usm::BeamSection strip_beam{};
  {
    const PeriodicCellProblem strip = dispersion_cell_problem(scene, 1, d.settings); // the strip's material
    d.wave_speed_m_s                = scene.motor.wavelength_m * scene.operating_point.frequency_hz;
    d.strip_waves                   = elastic_wave_speeds(strip.stator, strip.plane_stress);
    d.rayleigh_limit_distance       = d.wave_speed_m_s / d.strip_waves.rayleigh_m_s - 1;
    d.moving_load_compliance_factor = moving_load_compliance_factor(strip.stator, strip.plane_stress, d.wave_speed_m_s);
    // a beam of the strip's material and section, for strip_material_beam_hz
    const BodyMaterial &m = strip.stator;
    d.shear_coefficient   = usm::cowper_shear_coefficient(m.poisson_ratio);
    strip_beam = usm::BeamSection{strip.plane_stress ? m.youngs_modulus_pa : m.youngs_modulus_pa / (1 - m.poisson_ratio * m.poisson_ratio),
                                  m.youngs_modulus_pa / (2 * (1 + m.poisson_ratio)), d.shear_coefficient, m.density_kg_m3,
                                  m.width_m, strip.stator_height_m, strip.stator_foundation_n_m2};
  }

  const Derived der   = derive(scene); // the reduced model's beam: scene modulus factor
  const double  Omega = 2 * M_PI * scene.operating_point.frequency_hz;
  for (unsigned int n = 1; n <= harmonics; ++n)
  {
    DispersionHarmonic h{};
    const double kn = n * der.k, omega_n = n * Omega;
    h.n                 = n;
    h.wavenumber_1_m    = kn;
    h.wavenumber_times_height = kn * scene.motor.stator.height_m;
    h.frequency_hz      = n * scene.operating_point.frequency_hz;
    h.excitation_weight = excitation_weight(scene.operating_point.excitation, n);

    // Beam, eq. (24) unloaded at wave number n k: omega_b^2 rho A = f E I (n k)^4 + k_s; its
    // dynamic stiffness f E I (n k)^4 + k_s - rho A (n Omega)^2 relative to the static one.
    const double beam_omega2 = (der.EI_s * std::pow(kn, 4) + scene.motor.stator.foundation_n_m2) / der.rhoA_s;
    h.beam_branch_hz               = std::sqrt(beam_omega2) / (2 * M_PI);
    h.beam_distance                = omega_n / std::sqrt(beam_omega2) - 1;
    h.beam_dynamic_stiffness_ratio = 1 - omega_n * omega_n / beam_omega2;

    // Strip: the periodic cell of length lambda / n.
    const PeriodicCellProblem p      = dispersion_cell_problem(scene, n, d.settings);
    const StripBranch         branch = nearest_strip_branch(p, omega_n, d.settings);
    const SurfaceReceptance  &r0 = branch.cell.receptances.at(0), &rw = branch.cell.receptances.at(1);
    h.strip_branch_hz                   = branch.omega / (2 * M_PI);
    h.strip_distance                    = omega_n / branch.omega - 1;
    h.strip_branch_share                = branch.share;
    h.strip_static_receptance_m_per_pa  = 0.5 * (r0.cos_load + r0.sin_load);
    h.strip_dynamic_receptance_m_per_pa = 0.5 * (rw.cos_load + rw.sin_load);
    h.strip_dynamic_stiffness_ratio     = h.strip_static_receptance_m_per_pa / h.strip_dynamic_receptance_m_per_pa;
    h.strip_receptance_asymmetry        = std::abs(rw.sin_load / rw.cos_load - 1);
    h.strip_cells_x                     = p.cells_per_wavelength;
    h.strip_cells_z                     = p.stator_cells;
    h.strip_dofs                        = branch.cell.n_dofs;

    for (const usm::BeamTheory t : {usm::BeamTheory::bernoulli_euler, usm::BeamTheory::rotary_inertia, usm::BeamTheory::shear,
                                    usm::BeamTheory::timoshenko})
      h.strip_material_beam_hz[static_cast<std::size_t>(t)] = std::sqrt(usm::flexural_branch_omega2(strip_beam, kn, t)) / (2 * M_PI);

    h.beam_flagged  = std::abs(h.beam_distance) <= d.settings.flag_distance;
    h.strip_flagged = std::abs(h.strip_distance) <= d.settings.flag_distance;
    h.flagged       = h.beam_flagged || h.strip_flagged;
    if (h.flagged)
      d.flagged.push_back(n);
    d.harmonics.push_back(h);
  }
  d.wall_time_s = timer.wall_time();
  return d;
}

namespace
{
/// A harmonic's strip_material_beam_hz, each with its relative distance from the strip's branch.
nlohmann::json beams(const DispersionHarmonic &h)
{
  nlohmann::json j = nlohmann::json::object();
  const char *names[] = {"bernoulli_euler", "rotary_inertia", "shear", "timoshenko"};
  for (std::size_t t = 0; t < 4; ++t)
  {
    const double f = h.strip_material_beam_hz[t], r = f / h.strip_branch_hz - 1;
    j[std::string(names[t]) + "_hz"]       = std::isfinite(f) ? nlohmann::json(f) : nlohmann::json(nullptr);
    j[std::string(names[t]) + "_vs_strip"] = std::isfinite(r) ? nlohmann::json(r) : nlohmann::json(nullptr);
  }
  return j;
}
} // namespace

nlohmann::json dispersion_json(const DispersionDiagnostics &d)
{
  using nlohmann::json;
  json harmonics = json::array();
  for (const DispersionHarmonic &h : d.harmonics)
    harmonics.push_back({{"n", h.n},
                         {"wavenumber_1_m", h.wavenumber_1_m},
                         {"wavenumber_times_height", h.wavenumber_times_height},
                         {"frequency_hz", h.frequency_hz},
                         {"excitation_weight", h.excitation_weight},
                         {"beam_branch_hz", h.beam_branch_hz},
                         {"beam_distance", h.beam_distance},
                         {"beam_dynamic_stiffness_ratio", h.beam_dynamic_stiffness_ratio},
                         {"strip_branch_hz", h.strip_branch_hz},
                         {"strip_distance", h.strip_distance},
                         {"strip_dynamic_stiffness_ratio", h.strip_dynamic_stiffness_ratio},
                         {"strip_static_receptance_m_per_pa", h.strip_static_receptance_m_per_pa},
                         {"strip_dynamic_receptance_m_per_pa", h.strip_dynamic_receptance_m_per_pa},
                         {"strip_branch_fundamental_share", h.strip_branch_share},
                         {"strip_receptance_asymmetry", h.strip_receptance_asymmetry},
                         {"strip_cells", {h.strip_cells_x, h.strip_cells_z}},
                         {"strip_dofs", h.strip_dofs},
                         {"strip_material_beams", beams(h)},
                         {"beam_flagged", h.beam_flagged},
                         {"strip_flagged", h.strip_flagged},
                         {"flagged", h.flagged}});
  const DispersionSettings &s = d.settings;
  return {{"harmonics", harmonics},
          {"flagged", d.flagged},
          {"flag_distance", s.flag_distance},
          {"distance", "(n Omega - omega_branch) / omega_branch"},
          {"strip_dynamic_stiffness_ratio",
           "C(0) / C(n Omega), C = top deflection per unit travelling pressure; sign kept (negative: antiphase, "
           "above the branch)"},
          {"parameters",
           {{"beam_modulus_factor", d.beam_modulus_factor},
            {"strip_modulus_factor", s.strip_modulus_factor},
            {"modulus_calibration", d.modulus_calibration},
            {"plane_condition", d.plane_stress ? "stress" : "strain"},
            {"excitation", d.excitation},
            {"strip_cell", "length lambda / n, free stator, periodic"},
            {"degree", s.degree},
            {"cells_per_wavelength", s.cells_per_wavelength},
            {"cells_through_height", "round(h_s n cells_per_wavelength / lambda), at least " +
                                       std::to_string(s.min_cells_through_height) + ", uniform"},
            {"branch_share", s.branch_share},
            {"strip_material_beams",
             "the flexural branch at n k of a beam of the strip's material and section (plane strain: E / (1 - nu^2)), "
             "one thickness effect at a time: Bernoulli-Euler, rotary inertia alone, shear alone, both (Timoshenko); "
             "<theory>_vs_strip = f_beam / f_strip - 1"},
            {"shear_coefficient", d.shear_coefficient}}},
          {"surface_waves",
           {{"wave_speed_m_s", d.wave_speed_m_s},
            {"strip_p_wave_speed_m_s", d.strip_waves.p_m_s},
            {"strip_shear_wave_speed_m_s", d.strip_waves.shear_m_s},
            {"strip_rayleigh_speed_m_s", d.strip_waves.rayleigh_m_s},
            {"rayleigh_limit_distance", d.rayleigh_limit_distance},
            {"moving_load_compliance_factor", d.moving_load_compliance_factor}}},
          {"wall_time_s", d.wall_time_s}};
}
} // namespace usm::fem
