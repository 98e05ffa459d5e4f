// Planar FE model of the stator-rotor contact in the traveling-wave frame (formulation §5).
// One wavelength x~ in [-lambda/2, lambda/2], periodic; steady state, so material time
// derivatives are convective (-v_w d/dx~ for the stator, v_d d/dx~ for layer and rotor).
// This header is free of deal.II: the heavy templates live in the .cpp files.
#pragma once

#include <usm/scene.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace usm::fem
{
/// One contact zone [x_begin, x_end] (x_end = where the layer material enters, point C).
struct ContactZone
{
  double x_begin, x_end;
};

/// A stick or slip subzone of the contact zone, in material order (from C towards B).
struct Subzone
{
  double x_upstream, x_downstream; ///< where the layer material enters / leaves the subzone
  int    state;                    ///< 0 stick, +1 slip with F_T > 0, -1 slip with F_T < 0
};

/// Tangential contact (Sec. 3.4 counterpart) on the interface nodes.
struct TangentialResult
{
  bool   solved = false;
  double rotor_speed_m_s = 0;
  double tangential_force_integral_n = 0; ///< int F_T dx over one wavelength, exact on sub-segments [N]
  double nodal_force_integral_n = 0;      ///< the same by Gauss-Lobatto quadrature of the nodal F_T
  double motor_force_n = 0;               ///< driving force on the rotor, -n_w int F_T dx (eq. 45)
  double stator_reaction_n = 0;           ///< x-reaction of the stator's mean-u_x constraint
  double rotor_reaction_n = 0;            ///< x-reaction of the flexible rotor's mean-u_x constraint (the load)
  double friction_power_w = 0;            ///< n_w int F_T v_rel dx (slip and layer-tip work) [W]
  double stator_surface_speed_peak_m_s = 0; ///< max of -v_w du_x/dx on the stator top (2D continuum)
  double beam_surface_speed_peak_m_s = 0;   ///< (h_s/2) v_w k^2 w^ of the beam with the same amplitude
  /// flexible rotor: max of |v_d du_x/dx| on its bottom (2D), and the beam's (h_r/2 + h_c) |v_d| k^2 w_r^
  /// (eq. 47's rotor arm) at the FE's first-harmonic rotor amplitude
  double rotor_surface_speed_peak_m_s = 0, rotor_beam_surface_speed_peak_m_s = 0;
  std::vector<Subzone> subzones;
  std::vector<double>  transition_points_m; ///< p_1 = c~ ... p_{Nc+1} = -b~ (eq. 57), sub-node
  /// per interface node: x, F_N [N/m], F_T [N/m], g (u_c for the point layer) [m], v_rel [m/s], state
  std::vector<std::array<double, 6>> samples;
};

/// Power balance over one wavelength [W], lab frame. The stator's terms for every layer model and
/// rotor; the layer's (dashpot, relaxation, friction) for the point layer on a rigid rotor (NaN otherwise).
/// Stator: excitation = stator_to_layer_normal + stator_to_layer_tangential (no stator loss).
/// Layer (normal): stator_to_layer_normal = normal_damping + normal_relaxation, the elastic energy
/// k_z c^2 / 2 the layer carries across the zone ends. Layer (tangential): stator_to_layer_tangential
/// = output + friction + tangential_damping + tangential_relaxation (the reduced model's balance).
struct PowerBalance
{
  double excitation = NAN, stator_to_layer_normal = NAN, stator_to_layer_tangential = NAN;
  double normal_damping = NAN, normal_relaxation = NAN;
  double output = NAN;       ///< v_r int F_T: the power the layer delivers to the rotor
  double friction = NAN, tangential_damping = NAN, tangential_relaxation = NAN; ///< nodal quadrature
};

/// Result of one steady contact solve (Sec. 3.3 counterpart; with tangential contact, Sec. 3.4).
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
  double rotor_mean_m = 0;               ///< rotor w_r0 (flexible: mean top u_z) relative to the stator mean
  double rotor_amplitude_m = 0;          ///< flexible rotor: |first harmonic| of its bottom surface u_z
  double moment_amplitude_n = 0;         ///< M^ (given or solved for)
  double normal_force_integral_n = 0;    ///< int F_N dx~ over one wavelength (= p lambda)
  double w_s_at_c_m = 0;                 ///< stator mid-plane u_z at x~ = c~ relative to its mean (the beam's w~_s(c~), App. B)

  /// F_N(x~) samples: x, F_N [N/m], layer compression [m], stator top u_z [m]
  std::vector<std::array<double, 4>> samples;

  TangentialResult tangential;           ///< solved only with SolveOptions::tangential
  PowerBalance     power;

  unsigned int n_dofs = 0, n_cells = 0;
  double       wall_time_s = 0;
  double       assemble_time_s = 0, solve_time_s = 0;
};

struct SolveOptions
{
  std::string vtu_file;      ///< empty: no VTU
  bool        verbose = true; ///< progress and Newton history on stderr
  bool        contact = true; ///< false: free stator (no rotor, no preload), linear solve
  bool        tangential = false; ///< stick/slip contact at the scene's rotor speed (stage 3)
};

/// F_motor(v_r) by continuation in v_r from stall (v_r = 0): a coarse march to the sign change,
/// the no-load speed by a bracketed root search, then `points` speeds from 0 to `beyond` times
/// the no-load speed, each solve started from the nearest converged state.
struct SpeedForceResult
{
  bool        converged = false;
  std::string failure;
  double      stall_force_n = 0, no_load_speed_m_s = 0;
  bool        drives_at_stall = true;
  std::vector<NormalContactResult> points; ///< in the order of increasing |v_r|
  NormalContactResult              no_load; ///< the state at the no-load speed
  int          solves = 0;
  double       wall_time_s = 0;
};
/// Resonance curve in the excitation frequency at fixed M^ (the M^ that gives the scene's target
/// amplitude at its frequency), by pseudo-arclength continuation through the turning points, in
/// both directions from the operating point (normal contact, as the paper's Fig. 5).
struct ResonanceResult
{
  bool        converged = false;
  std::string failure;
  double      moment_amplitude_n = 0;
  /// along the branch from its low-frequency end to its high-frequency end:
  /// frequency [Hz], first-harmonic stator amplitude [m], alpha, peak stator deflection [m]
  std::vector<std::array<double, 4>> points;
  std::vector<std::array<double, 2>> folds; ///< turning points: frequency [Hz], amplitude [m]
  double      sweep_up_jump_hz = NAN;       ///< first fold (local maximum of f) of the sweep up from f_min
  double      sweep_down_jump_hz = NAN;     ///< first fold (local minimum of f) of the sweep down from f_max
  std::string low_end, high_end;            ///< why each end of the trace from the operating point stopped
  struct Trace
  {
    std::string                        name, end;
    std::vector<std::array<double, 4>> points;
  };
  std::vector<Trace> traces; ///< from the operating point (down, up), sweep up from f_min, sweep down from f_max
  int         steps = 0;
  double      wall_time_s = 0;
};
ResonanceResult solve_resonance(const Scene &scene, double frequency_min_hz, double frequency_max_hz, int max_steps,
                                double step, const SolveOptions &options = {});

SpeedForceResult solve_speed_force(const Scene &scene, int points, double beyond, const SolveOptions &options = {});

/// Solves the scene's normal contact problem (rigid or flexible rotor strip; layer as point Kelvin-Voigt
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

/// Dissipation per cycle of the Kelvin-Voigt continuum layer (formulation §5), through the model's
/// own discrete operators: the layer bonded to the rigid rotor carries the traveling field
/// u = a (z_top - z)/h_c (cos k x, sin k x) (interpolated); its material flows with v_d, so each
/// material point goes through one cycle at omega = k |v_d| in lambda / |v_d|. KV gives
/// D_cycle = 4 pi theta omega <U>, with <U> the wavelength's stored energy; loss_factor is the
/// discrete D_cycle / (4 pi <U>), to be compared with theta omega = tan(delta) omega / omega_ref.
struct LayerDissipation
{
  double loss_factor = 0, expected = 0;
  double power_w = 0, stored_energy_j = 0; ///< viscous power and stored energy over one wavelength
  unsigned int n_dofs = 0;
};
LayerDissipation layer_dissipation_per_cycle(const Scene &scene);

/// What a converged solution must satisfy before it is reported (usm::AdmissibilityCheck): the
/// target first-harmonic amplitude, the axial force balance n_w int F_N = F_axial, a layer
/// compression below the layer height, bending strains of linear theory and, with stick/slip,
/// |F_motor| <= mu F_axial. A violation marks the result not converged, with the reason in `failure`.
void check_admissibility(const Scene &scene, NormalContactResult &result);
void check_admissibility(const Scene &scene, SpeedForceResult &result);

/// The studies run_planar_studies (and usm-fem's modal part) compute.
std::vector<std::string> studies_run();

/// Runs the scene's FE studies (normal_contact; the others are reported as not run) and writes
/// summary.json, CSVs and VTU into out_dir. Returns the summary. Throws usm::NotConvergedError when a
/// solve does not converge or fails its admissibility check (nothing that looks converged is written then).
nlohmann::json run_planar_studies(const Scene &scene, const std::string &out_dir, bool verbose = true);
} // namespace usm::fem
