// Planar FE model of the stator-rotor contact in the traveling-wave frame (formulation §5).
// One wavelength x~ in [-lambda/2, lambda/2], periodic; steady state, so material time
// derivatives are convective (-v_w d/dx~ for the stator, v_d d/dx~ for layer and rotor).
// This header is free of deal.II: the heavy templates live in the .cpp files.
#pragma once

#include <usm/scene.hpp>

#include <mpi.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <optional>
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
  /// |first harmonic| of the stator top's u_z, where the layer meets it. A bent plane-stress strip
  /// thins by Poisson's effect: to first order in (k h_s)^2 the top's harmonic is 1 - nu (k h_s)^2 / 8
  /// of the mid-plane's (the beam has no such offset; docs/jump_cause.md §2d)
  double stator_top_amplitude_m = 0;
  /// F_N where the layer enters the main zone (x~ = c~) [N/m]: the damped point layer's jump to
  /// d_z dc/dt (eq. 41); zero with an undamped layer
  double entry_normal_force_n_m = 0;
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

/// The algorithmic constants of the planar solver, one struct per algorithm, defaulted to the values
/// every baseline was computed with; written into summary.json (`solver_settings`, usm-compare:
/// `models.fem.solver_settings`) beside the results they produced.
///
/// Newton's method (newton.cpp): semi-smooth Newton, backtracking line search, per-body measure.
struct NewtonSettings
{
  double residual_floor     = 1e-3;  ///< each body's force scale: p lambda + this x (E b) |u|_max (round-off floor)
  int    stagnation_from    = 10;    ///< with F_T fed back, from this iteration on Newton gives up (the caller
  int    stagnation_window  = 8;     ///< restarts) when |R| fell by less than 1/stagnation_ratio in this many
  double stagnation_ratio   = 0.5;   ///< iterations
  double round_off_step     = 1e-13; ///< a step below this x |u|_max at a relative residual below
  double round_off_residual = 1e-6;  ///< this is accepted (the floor of double precision)
  double round_off_row      = 1e-14; ///< at a relative residual below round_off_residual, a residual whose every
                                     ///< row is below this x the magnitude of its terms, sum_j |J_ij u_j|, is
                                     ///< round-off and accepted (strongly graded meshes lift that floor above
                                     ///< the tolerance)
  int    line_search_steps  = 12;    ///< at most this many step lengths 1, f, f^2, ... (f: line_search_factor)
  double line_search_factor = 0.5;
  double armijo             = 1e-4;  ///< sufficient decrease |R_new| < (1 - armijo x step) |R|
  bool   state_trace        = false; ///< debugging aid: the interface node states per iteration on stderr
};

/// Step control of the continuations (planar_model.cpp: in d_z; continuation.cpp: in the coupling of
/// F_T, in eps_T and in v_r). A step grows by step_growth after a success and is cut after a failure
/// until it falls below its floor, then the continuation fails.
struct ContinuationSettings
{
  double step_growth                 = 2.0;      ///< d_z, coupling and v_r steps after a success
  double step_cut                    = 0.5;      ///< d_z and coupling steps after a failure
  double damping_min_step            = 1.0 / 64; ///< d_z factor: smallest step
  double coupling_min_step_continuum = 1.0 / 8;  ///< coupling: smallest step / target (continuum: eps_T follows)
  double coupling_min_step_point     = 1.0 / 64; ///< coupling: smallest step / target (point layer)
  double eps_t_start                 = 1.0 / 16; ///< eps_T continuation: from this fraction of eps_T up,
  double eps_t_growth_max            = 2.0;      ///< growth factor squared after a success up to this,
  double eps_t_growth_min            = 1.05;     ///< square-rooted after a failure; below this it fails
  double speed_step_cut              = 0.25;     ///< v_r step after a failure
  double speed_min_step_relative     = 1e-3;     ///< smallest v_r step: this x |v_r - v_done|
  double speed_min_step_m_s          = 1e-9;     ///< + this [m/s]
};

/// The speed-force curve's no-load search (continuation.cpp, solve_speed_force).
struct SpeedForceSettings
{
  double march_step      = 0.1;  ///< coarse march to the sign change: steps of this x the surface speed estimate
  double march_floor_m_s = 1e-6; ///< the estimate's floor [m/s]
  int    march_steps     = 60;   ///< at most this many steps
  double root_tolerance  = 1e-9; ///< TOMS 748 on the bracket: this x |v_b|
  int    root_iterations = 60;
};

/// Pseudo-arclength continuation in the frequency (resonance.cpp).
struct ResonanceSettings
{
  /// dR/df by central differences, h = this x f. R is quadratic in f in full contact (the bulk's
  /// convected inertia rho v_w^2, the dashpot's v_w) and smooth in partial contact, so central
  /// differences lose nothing there and O(h^2) elsewhere; but the round-off of R's own terms over
  /// 2h must stay far below h dR/df. With 1e-6 it did not on a strip stiffened 512 times (the
  /// corrector walked in f by hertz at R's round-off floor, sweeps found no jump; docs/jump_cause.md §3).
  double derivative_step      = 1e-4;
  double tolerance_floor      = 1e-9;      ///< corrector: relative residual below max(models.fem.tolerance, this)
  double arclength_tolerance  = 1e-10;     ///< and |arclength equation| below this
  int    corrector_iterations = 15;        ///< Keller's bordered corrector: at most this many iterations
  double step_cut             = 0.5;       ///< corrector failure: step x this,
  double min_step             = 1e-6;      ///< the trace ends below this x the initial step
  double fold_step_cut        = 0.25;      ///< f reverses or the amplitude changes by more than
  double amplitude_change     = 0.25;      ///< this fraction inside a step: retaken with step x fold_step_cut
  double fold_min_step        = 1.0 / 256; ///< down to this x the initial step
  double step_growth          = 1.3;       ///< after a step: min(max_step x initial step, step_growth x step)
  double max_step             = 4.0;
  double alpha_end            = 0.02;      ///< the trace ends where alpha falls below this
  double amplitude_end        = 10.0;      ///< or the amplitude exceeds this x the start's
  double range_margin         = 1e-9;      ///< the sweeps from the range ends run in [f_min (1 - m), f_max (1 + m)]
  /// the four traces (down and up from the operating point, the two sweeps) are independent: in
  /// one process each runs in its own thread on its own model (the same points as one after the
  /// other); under mpirun they run one after the other on the processes' shared solver
  bool   concurrent_traces    = true;
};

struct SolverSettings
{
  NewtonSettings       newton;
  ContinuationSettings continuation;
  SpeedForceSettings   speed_force;
  ResonanceSettings    resonance;
};
/// The settings as summary.json records them (`solver_settings`)
nlohmann::json solver_settings_json(const SolverSettings &settings);

struct SolveOptions
{
  std::string vtu_file;      ///< empty: no VTU
  bool        verbose = true; ///< progress and Newton history on stderr
  bool        contact = true; ///< false: free stator (no rotor, no preload), linear solve
  bool        tangential = false; ///< stick/slip contact at the scene's rotor speed (stage 3)
  SolverSettings solver;      ///< the algorithmic constants
  /// The processes that share the solves (the program's: usm-fem passes MPI_COMM_WORLD); the default
  /// is one process. Without MPI initialised the model runs as one process whatever this is.
  MPI_Comm communicator = MPI_COMM_SELF;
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
  double      frequency_min_hz = NAN, frequency_max_hz = NAN; ///< the trace's range
  int         cells_per_wavelength = 0;                       ///< the trace's mesh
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

// One FE driver (study_runs.cpp): one function computes each FE study of a scene, checked for
// admissibility, and returns its typed result; usm-fem (run_planar_studies) and usm-compare both
// call these and format the results themselves.

/// The normal contact at the scene's operating point (Sec. 3.3).
NormalContactResult normal_contact_study(const Scene &scene, const SolveOptions &options);
/// App. B's reference state, one definition for every model and program: the normal contact of
/// usm::reference_state_scene(scene) (rigid rotor, elastic layer, f_ref, v_r = 0), checked against
/// that scene.
NormalContactResult reference_state_study(const Scene &scene, const SolveOptions &options);
/// Stick/slip at the scene's rotor speed (the distributions F_N, F_T, u_c, v_rel and the subzones).
NormalContactResult operating_point_study(const Scene &scene, const SolveOptions &options);
/// The speed-force curve: models.fem.speed_force_points points from stall to
/// studies.speed_force.beyond_no_load times the no-load speed, or `points` and `beyond` if given.
SpeedForceResult speed_force_study(const Scene &scene, const SolveOptions &options, std::optional<int> points = {},
                                   std::optional<double> beyond = {});
/// The resonance trace at fixed M^ on the FE's range (models.fem.resonance_frequency_min_hz/_max_hz,
/// else the study's) and mesh (models.fem.resonance_cells_per_wavelength, else cells_per_wavelength).
ResonanceResult resonance_study(const Scene &scene, const SolveOptions &options);

/// The summary.json sections of the results (one formatting of each for both programs)
nlohmann::json power_balance_json(const PowerBalance &power);
/// normal_contact: zones, amplitudes, n_dofs (the model's unknowns), timings, the mesh settings
nlohmann::json normal_contact_json(const Scene &scene, const NormalContactResult &result);
/// tangential_contact: subzones, transition points, forces, power balance
nlohmann::json tangential_contact_json(const NormalContactResult &result);

/// The studies run_planar_studies (and usm-fem's modal part) compute.
std::vector<std::string> studies_run();

/// Runs the scene's FE studies (normal_contact; the others are reported as not run) and writes
/// summary.json, CSVs and VTU into out_dir. Returns the summary. Throws usm::NotConvergedError when a
/// solve does not converge or fails its admissibility check (nothing that looks converged is written then).
/// options: verbosity, solver settings and communicator of every solve (their vtu_file is ignored).
nlohmann::json run_planar_studies(const Scene &scene, const std::string &out_dir, const SolveOptions &options = {});
} // namespace usm::fem
