// The reduced model's studies (Sec. 4 of the paper): operating points, speed-force curves,
// resonance curves by pseudo-arclength continuation, the reference state of Appendix B and the
// parameter studies of Figs. 5-15. Each returns its numbers; `run_reduced_studies` also writes
// CSV + PNG files and the summary.
#pragma once

#include <usm/reduced/normal_contact.hpp>
#include <usm/reduced/tangential_contact.hpp>
#include <usm/results.hpp>

#include <nlohmann/json.hpp>

#include <functional>
#include <optional>

namespace usm::reduced
{
/// Normal + tangential state at one rotor speed.
struct OperatingPointResult
{
  NormalSolution     normal;
  TangentialSolution tangential;
  double             rotor_speed_m_s = 0;
  int                coupling_iterations = 0; ///< > 0 in the coupled mode
};

/// Solves the operating point of the scene at rotor speed v_r: decoupled as in the paper
/// (normal at v_r = 0, then tangential), or coupled (models.reduced.coupled), where F_T is fed
/// back into the beam equations and the two problems are iterated to a fixed point.
OperatingPointResult solve_operating_point(const Scene &scene, int harmonics, double rotor_speed,
                                           const NormalSolution *guess = nullptr);

struct SpeedForceCurve
{
  double stall_force_n = 0, no_load_speed_m_s = 0;
  bool   drives_at_stall = true; ///< false: F_motor(0) <= 0, no no-load speed (NaN)
  Table  points{{"rotor_speed_m_s", "motor_force_n", "subzones"}};
};

/// F_motor(v_r) from stall (v_r = 0) to `beyond` times the no-load speed. The normal state is
/// solved once at v_r = 0 (the paper's Sec. 3.3) unless the scene asks for
/// models.reduced.normal_at_rotor_speed or the coupled mode.
SpeedForceCurve speed_force_curve(const Scene &scene, int harmonics, int points, double beyond);

/// No-load speed: the root of F_motor(v_r) (bracketed, TOMS 748).
double no_load_speed(const std::function<double(double)> &force_at_speed, double speed_estimate);

struct ResonanceCurve
{
  double moment_amplitude = 0;
  Table  partial{{"trace", "frequency_hz", "stator_amplitude_m", "alpha", "stator_peak_m", "b_m", "c_m",
                  "exit_penetration_rel"}};
  Table  full{{"frequency_hz", "stator_amplitude_m"}}; ///< the linear alpha = 1 branch, where F_N >= 0
  std::vector<double> folds_hz;
  std::optional<double> sweep_down_jump_hz, sweep_up_jump_hz;
  std::string sweep_down_end, sweep_up_end; ///< "turning point" or why the branch ended there
  std::vector<std::string> trace_names, trace_ends;
  int steps = 0;
};

/// Resonance curve in Omega at fixed M_hat (the M_hat that gives the scene's stator amplitude at
/// the scene's frequency), by pseudo-arclength continuation through the turning points.
ResonanceCurve resonance_curve(const Scene &scene, int harmonics, double f_min_hz, double f_max_hz,
                               int max_steps, double step, bool show_progress);

/// Appendix B: rigid rotor, d_x = d_z = 0, the scene's stator amplitude at the reference frequency.
struct ReferenceState
{
  double c_star_m, w_s_at_c_star_m;
  double v_r_ref_eq_b1;       ///< eq. (B1) with the computed c*, w_s(c*)
  double v_r_pure_stick;      ///< no-load speed of the pure-stick state, derived (see README)
  double no_load_speed_m_s;   ///< of the full stick/slip model at the reference state
  double stall_force_n;
  double f_free_hz;           ///< beam, alpha = 0: sqrt((E I k^4 + k_s) / rho A) / 2 pi
  double f_full_rigid_hz;     ///< beam on k_s + k_z, rigid rotor, alpha = 1
  double f_full_flexible_low_hz, f_full_flexible_high_hz; ///< stator + layer + flexible rotor
};
ReferenceState reference_state(const Scene &scene, int harmonics);

/// Linearised first-harmonic frequency with contact over a fraction alpha of the wavelength
/// (rigid rotor): the layer adds k_z (alpha + sin(2 pi alpha) / 2 pi) (the paper's Fig. 5 reading).
double linearised_frequency_hz(const Scene &scene, double alpha);

/// Runs every reduced-model study that the scene names, writes CSV/PNG into out_dir and returns
/// the summary (contracts: summary.json).
nlohmann::json run_reduced_studies(const Scene &scene, const std::string &out_dir, bool show_progress);

/// The studies that run_reduced_studies computes (the others of a scene belong to other programs).
std::vector<std::string> studies_run();
} // namespace usm::reduced
