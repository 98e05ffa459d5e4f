// Planar FE model of the stator-rotor contact in the traveling-wave frame (formulation §5).
// One wavelength x~ in [-lambda/2, lambda/2], periodic; steady state, so material time
// derivatives are convective (-v_w d/dx~ for the stator, v_d d/dx~ for layer and rotor).
// This header is free of deal.II: the heavy templates live in the .cpp files.
#pragma once

#include <usm/scene.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <string>
#include <vector>

namespace usm::fem
{
/// One contact zone [x_begin, x_end] (x_end = where the layer material enters, point C).
struct ContactZone
{
  double x_begin, x_end;
};

/// Result of one steady normal-contact solve (Sec. 3.3 counterpart).
struct NormalContactResult
{
  bool                converged = false;
  int                 iterations = 0;    ///< Newton iterations, all continuation steps together
  std::vector<double> residual_history;  ///< relative residual after each Newton iteration
  std::string         failure;           ///< reason when !converged

  double b_m = 0, c_m = 0, alpha = 0;    ///< contact boundaries -b~, c~ of the main zone; eq. (B4)
  std::vector<ContactZone> zones;
  double stator_amplitude_m = 0;         ///< |first harmonic| of the mid-plane u_z (formulation §2)
  double stator_A1_m = 0, stator_B1_m = 0; ///< cos / sin coefficients of that harmonic
  double stator_peak_m = 0;              ///< max |u_z - mean| on the mid-plane
  double stator_mean_m = 0;              ///< mean mid-plane u_z (moves by -p/k_s)
  double rotor_mean_m = 0;               ///< rigid rotor w_r0 relative to the stator mean
  double moment_amplitude_n = 0;         ///< M^ (given or solved for)
  double normal_force_integral_n = 0;    ///< int F_N dx~ over one wavelength (= p lambda)
  double w_s_at_c_m = 0;                 ///< stator top u_z at x~ = c~ relative to the stator mean

  /// F_N(x~) samples: x, F_N [N/m], layer compression [m], stator top u_z [m]
  std::vector<std::array<double, 4>> samples;

  unsigned int n_dofs = 0, n_cells = 0;
  double       wall_time_s = 0;
  double       assemble_time_s = 0, solve_time_s = 0;
};

struct SolveOptions
{
  std::string vtu_file;      ///< empty: no VTU
  bool        verbose = true; ///< progress and Newton history on stderr
  bool        contact = true; ///< false: free stator (no rotor, no preload), linear solve
};

/// Solves the scene's normal contact problem (rigid rotor; layer as point Kelvin-Voigt
/// foundation or as an elastic continuum with penalty contact).
NormalContactResult solve_normal_contact(const Scene &scene, const SolveOptions &options = {});

/// Manufactured-solution check of the stator strip operator (elasticity + convected inertia +
/// bottom foundation + mean-u_x multiplier + periodicity), exact solution smooth and periodic.
struct ManufacturedErrors
{
  double       l2_error, h1_error;
  unsigned int n_dofs;
};
ManufacturedErrors run_manufactured(int degree, int cells_x, int cells_z, bool plane_stress);

/// Runs the scene's FE studies (normal_contact; the others are reported as not run) and writes
/// summary.json, CSVs and VTU into out_dir. Returns the summary. Throws std::runtime_error when a
/// solve does not converge (nothing that looks converged is written then).
nlohmann::json run_planar_studies(const Scene &scene, const std::string &out_dir);
} // namespace usm::fem
