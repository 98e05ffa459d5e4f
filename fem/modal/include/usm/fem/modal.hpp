// FE modal analyses of the stator (formulation.md §6): a periodic cell of one wavelength in the
// lab frame (free, bonded to layer and rotor, partial contact) and the axisymmetric stator annulus
// with circumferential harmonic n. K phi = omega^2 M phi by SLEPc Krylov-Schur with shift-invert.
// The dispersion diagnostics (issue 11) put the contact force's harmonics beside the branches of
// the beam and of the strip.
// No deal.II types in this header: the implementation lives in fem/modal/src.
#pragma once

#include <usm/scene.hpp>

#include <mpi.h>
#include <nlohmann/json.hpp>

#include <array>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace usm::fem
{
/// The eigensolver did not deliver the requested eigenpairs (no convergence, SLEPc error).
class EigenSolverError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// MPI, PETSc and SLEPc initialised for the lifetime of the object (deal.II's MPI_InitFinalize),
/// for programs and tests that have no other reason to include deal.II.
class ParallelEnvironment
{
public:
  ParallelEnvironment(int &argc, char **&argv);
  ~ParallelEnvironment();

private:
  struct Impl;
  std::unique_ptr<Impl> impl;
};

/// Linear isotropic material of one body of the plane model, with its out-of-plane width.
struct BodyMaterial
{
  double youngs_modulus_pa;
  double poisson_ratio;
  double density_kg_m3;
  double width_m; ///< out of plane; every body term is weighted by it (forces per unit length)
};

struct EigenSolverSettings
{
  unsigned int n_eigenpairs   = 8;
  /// shift; NaN: the model's own choice (beam estimate for the cell, 0 for the clamped annulus)
  double       target_omega2  = std::numeric_limits<double>::quiet_NaN();
  double       tolerance      = 1e-10;
  unsigned int max_iterations = 500;
};

struct ModeInfo
{
  double omega2;        ///< eigenvalue [1/s^2]
  double frequency_hz;
  double bending_score; ///< (0..1] share of a first-harmonic, through-height-uniform u_z in the stator
  double cos_share;     ///< |<u_z, cos kx>|^2 / (|<u_z, cos kx>|^2 + |<u_z, sin kx>|^2), stator
  double residual;      ///< |K phi - omega^2 M phi| / |K phi|
  /// Periodic cell: share of the stator's |u|^2 (both components) in the cell's fundamental
  /// x-harmonic, wave number 2 pi / wavelength_m: 1 for a branch mode at that wave number, 0 for
  /// one uniform in x or at twice, three times, ... the wave number. NaN: not computed.
  double fundamental_share = std::numeric_limits<double>::quiet_NaN();
};

/// Receptance of the free periodic cell's stator top to a travelling unit pressure
/// p = cos(kappa x - omega t), kappa = 2 pi / wavelength_m, pressing on the top (the stator receives
/// -F_N e_z, eq. 23): the fundamental harmonic of the top's deflection into the stator, -u_z, per
/// unit pressure [m/Pa], from the direct solve (K - omega^2 M) u = f for the cos and the sin part.
/// Positive: in phase with the pressure (below the first branch), negative: in antiphase.
struct SurfaceReceptance
{
  double omega;    ///< [1/s]
  double cos_load; ///< (2/L) int -u_z cos(kappa x) dx for p = cos(kappa x)
  double sin_load; ///< (2/L) int -u_z sin(kappa x) dx for p = sin(kappa x)
  double cross;    ///< max of the cross projections (cos load on sin and back), relative: 0 by symmetry
};

/// One wavelength of the stator strip (x periodic), optionally with the contact layer and the rotor.
struct PeriodicCellProblem
{
  enum class Partner
  {
    none,    ///< free stator (alpha = 0)
    rigid,   ///< rigid rotor: layer top clamped (continuum) or springs to ground (foundation)
    flexible ///< rotor strip with its height, width and top foundation k_r
  };
  enum class LayerModel
  {
    continuum, ///< layer continuum (E_c, nu_c, width s) bonded to the stator over the zone
    foundation ///< the paper's point layer: Winkler springs k_z (per unit length) over the zone
  };

  double       wavelength_m;
  double       stator_height_m;
  BodyMaterial stator;
  double       stator_foundation_n_m2 = 0.0; ///< k_s per unit length on the stator bottom (u_z)
  bool         plane_stress           = true;

  Partner      partner     = Partner::none;
  LayerModel   layer_model = LayerModel::continuum;
  double       layer_height_m = 0.0;
  BodyMaterial layer{};
  double       layer_normal_stiffness_n_m2 = 0.0; ///< k_z = s E_c / h_c (eq. 31), foundation model
  double       rotor_height_m = 0.0;
  BodyMaterial rotor{};
  double       rotor_foundation_n_m2 = 0.0; ///< k_r per unit length on the rotor top (u_z)
  /// Contact fraction: bonded (springs) over |x| <= alpha lambda / 2 about the crest at x = 0.
  double alpha = 1.0;

  unsigned int degree               = 2;
  unsigned int cells_per_wavelength = 32;
  unsigned int stator_cells         = 4;
  unsigned int layer_cells          = 1;
  unsigned int rotor_cells          = 2;
  /// Height of the stator's top cell over its bottom cell (< 1: cells shrink toward the contact),
  /// a geometric progression between them. A ratio of the whole height, not per cell, so that a
  /// family of cell counts (the error estimates, the convergence studies) refines every cell.
  double       stator_cell_ratio    = 1.0;
  unsigned int refinements          = 0;   ///< global refinements of the gmsh mesh

  EigenSolverSettings solver;
  /// false: no operational bending pair is sought (for cells whose modes near the target are not
  /// beam-like, e.g. short dispersion cells); symmetric = antisymmetric = 0, m_orthogonality NaN.
  bool operational_pair = true;
  /// Circular frequencies [1/s] at which the stator top's SurfaceReceptance is computed (free
  /// stator only, Partner::none); 0 is the static receptance.
  std::vector<double> receptance_omegas;
};

struct PeriodicCellResult
{
  std::vector<ModeInfo> modes;     ///< all converged eigenpairs, ascending
  std::vector<SurfaceReceptance> receptances; ///< one per problem.receptance_omegas
  unsigned int symmetric  = 0;     ///< index of the operational mode with the crest at x = 0
  unsigned int antisymmetric = 0;  ///< index of its partner (node at x = 0)
  double       m_orthogonality = 0; ///< |phi_a^T M phi_b| / sqrt(phi_a^T M phi_a phi_b^T M phi_b)
  double       beam_estimate_omega2 = 0; ///< (EI k^4 + k_s [+ alpha k_z]) / (rho A)
  double       target_omega2 = 0;
  unsigned int n_dofs = 0;
  double       solve_time_s = 0; ///< eigensolver only
  double       wall_time_s  = 0; ///< mesh, assembly, solve, output
  double frequency_symmetric_hz() const { return modes[symmetric].frequency_hz; }
  double frequency_antisymmetric_hz() const { return modes[antisymmetric].frequency_hz; }
};

/// Solves the periodic-cell eigenproblem; writes the operational pair as VTU if vtu_file is given.
PeriodicCellResult solve_periodic_cell(const PeriodicCellProblem &problem, const std::string &vtu_file = "");

/// Stator annulus r in [r_i, r_a], z in [0, h], u_r = U_r cos n theta, u_theta = U_theta sin n theta,
/// u_z = U_z cos n theta.
struct AxisymmetricProblem
{
  double       inner_radius_m;
  double       outer_radius_m;
  double       height_m;
  double       youngs_modulus_pa;
  double       poisson_ratio;
  double       density_kg_m3;
  unsigned int harmonic            = 11;
  bool         clamp_inner         = true; ///< clamp all components at r = r_i
  /// Vertical Winkler foundation per unit area on the bottom face z = 0, acting on u_z only
  /// (r-weighted like every other term of the harmonic operator). 0: none (the stator is held by
  /// the clamp alone). The planar strip's k_s per unit length over its width s is k_s / s.
  double       foundation_n_m3     = 0.0;
  double       contact_width_m     = 0.0;  ///< strip [r_a - s, r_a] for the radial profile; 0: none
                                           ///< (= r_a - r_i: the annulus is the strip, one block)
  /// Optional ring of teeth [r_a - s, r_a] x [h - h_t, h] on a base plate of height h - h_t
  /// (0: solid section). Slotted teeth homogenised without hoop stiffness: sigma_theta = 0 is
  /// condensed out, the other terms and the mass are scaled by the material's volume fraction.
  double       tooth_height_m      = 0.0;
  double       tooth_fill          = 1.0;
  unsigned int tooth_cells         = 2;
  unsigned int degree              = 2;
  unsigned int radial_cells        = 16;   ///< over [r_i, r_a - s]
  unsigned int strip_cells         = 4;    ///< over the strip
  unsigned int height_cells        = 4;
  /// Width of the inner block's outermost cell over its innermost one (< 1: cells shrink toward
  /// the contact strip), geometric between them; held fixed when radial_cells changes (as
  /// PeriodicCellProblem::stator_cell_ratio).
  double       radial_cell_ratio   = 1.0;
  unsigned int refinements         = 0;
  EigenSolverSettings solver{6, std::numeric_limits<double>::quiet_NaN(), 1e-10, 500};
};

struct AxisymmetricResult
{
  std::vector<ModeInfo> modes;  ///< bending_score: U_z share of |U|^2 r in the base (solid part); cos_share unused
  std::vector<std::array<double, 3>> component_shares; ///< kinetic shares of U_r, U_theta, U_z per mode
  unsigned int operational = 0; ///< lowest mode whose U_z share in the base exceeds 1/2
  std::vector<double> profile_r_m, profile_uz; ///< U_z on the top surface across the strip
  double radial_profile_ratio = 0; ///< max |U_z| / min |U_z| over the strip
  unsigned int n_dofs = 0;
  double solve_time_s = 0, wall_time_s = 0;
  double frequency_hz() const { return modes[operational].frequency_hz; }
};

AxisymmetricResult solve_axisymmetric(const AxisymmetricProblem &problem, const std::string &vtu_file = "");

/// The scene's periodic-cell problem (stator data with the modulus factor, widths, foundations,
/// models.fem discretisation if the scene has it) with the given partner.
PeriodicCellProblem periodic_cell_problem(const usm::Scene &scene, PeriodicCellProblem::Partner partner);

/// The scene's stator annulus (material modulus without the beam's modulus factor), n = n_w.
AxisymmetricProblem axisymmetric_problem(const usm::Scene &scene);

/// Modulus factor that makes the Bernoulli-Euler beam of the scene (width b_s, height h_s,
/// foundation k_s, wave number 2 pi / lambda) have the circular frequency omega.
double beam_modulus_factor(const usm::Scene &scene, double omega);

/// Free frequency [Hz] of the scene's Bernoulli-Euler stator beam on its foundation at the
/// scene's modulus factor (the reduced model's): omega^2 rho A = f E I k^4 + k_s.
double beam_free_frequency_hz(const usm::Scene &scene);

/// A stator modulus factor fitted to a free frequency of the FE periodic cell.
struct ModulusCalibration
{
  double factor;      ///< motor.stator.modulus_factor that gives target_hz
  double target_hz;
  double achieved_hz; ///< the cell's free operational frequency at `factor`
  int    iterations;  ///< periodic-cell solves
  std::vector<std::array<double, 2>> history; ///< (factor, free frequency [Hz]) of every solve
};

/// The modulus factor for which the free stator of the scene's periodic cell (Partner::none, one
/// wavelength, the modal study's mesh) has its operational frequency at target_hz, to a relative
/// 1e-7 in frequency. Secant iteration on omega^2(f): K = f K_e + K_s makes it affine in f but
/// for the foundation. Throws std::runtime_error if the target is below the foundation's own
/// frequency or the iteration does not converge.
ModulusCalibration calibrate_modulus_factor(const usm::Scene &scene, double target_hz);

/// The scene with motor.stator.modulus_factor calibrated to target_hz (and models.fem
/// modulus_calibration "none", so that it is not calibrated again); the calibration in *out.
/// resolved_json is left as read.
usm::Scene with_calibrated_modulus(const usm::Scene &scene, double target_hz, ModulusCalibration *out = nullptr);

/// Dispersion diagnostics (issue 11, formulation.md §3): in the wave frame the contact force's
/// harmonic n loads the stator at wave number n k and circular frequency n Omega. How near each
/// harmonic lies to a branch of the stator's dispersion relation, for the reduced model's beam and
/// for the FE strip.
struct DispersionSettings
{
  /// FE cell of length lambda / n: degree, cells along it, and cells through the height chosen for
  /// an aspect ratio ~1 (at least min_cells_through_height), uniform through the height.
  unsigned int degree                   = 2;
  unsigned int cells_per_wavelength     = 16;
  unsigned int min_cells_through_height = 4;
  unsigned int n_eigenpairs             = 12; ///< first request; doubled until the nearest branch is certain
  /// A harmonic is flagged when |n Omega - omega_branch| / omega_branch <= flag_distance.
  double flag_distance = 0.1;
  /// A mode belongs to a branch at wave number n k if its fundamental_share exceeds this.
  double branch_share = 0.9;
  /// The strip's modulus factor; NaN: the scene's, calibrated first if models.fem
  /// modulus_calibration = "free_frequency". The beam always has the scene's (the reduced model's).
  double strip_modulus_factor = std::numeric_limits<double>::quiet_NaN();
};

struct DispersionHarmonic
{
  unsigned int n;
  double wavenumber_1_m;    ///< n k
  double wavenumber_times_height; ///< n k h_s (thin beam: << 1)
  double frequency_hz;      ///< n f
  double excitation_weight; ///< |Fourier coefficient| of the moment's shape: 4/(n pi) for odd n (square wave), 1 at n = 1 (first harmonic), else 0
  double beam_branch_hz;    ///< omega_b(n k): omega_b^2 rho A = f E I (n k)^4 + k_s
  double beam_distance;     ///< (n Omega - omega_b) / omega_b
  double beam_dynamic_stiffness_ratio; ///< K_dyn / K_static = 1 - (n Omega)^2 / omega_b^2
  double strip_branch_hz;   ///< the strip's branch at n k nearest n Omega (fundamental-harmonic modes only)
  double strip_distance;    ///< (n Omega - omega_branch) / omega_branch
  /// C(0) / C(n Omega), C the top's receptance to the travelling pressure (SurfaceReceptance),
  /// sign kept: > 0 below the lowest branch, -> 0 at a branch, < 0 just above it.
  double strip_dynamic_stiffness_ratio;
  double strip_static_receptance_m_per_pa;
  double strip_dynamic_receptance_m_per_pa;
  double strip_branch_share;   ///< fundamental_share of the branch's mode
  double strip_receptance_asymmetry; ///< |C_sin / C_cos - 1| at n Omega (0: a travelling response)
  unsigned int strip_cells_x, strip_cells_z, strip_dofs;
  bool beam_flagged, strip_flagged, flagged;
  /// The flexural branch at n k of a beam of the strip's own material and section (plane strain: the
  /// bending modulus E / (1 - nu^2)), one thickness effect at a time, in usm::BeamTheory's order:
  /// Bernoulli-Euler, rotary inertia alone, shear alone, both (Timoshenko, Cowper's kappa). Which
  /// effect carries the beam's branch to the strip's (strip_branch_hz: meaningful where that is the
  /// strip's flexural branch, the A0 wave).
  std::array<double, 4> strip_material_beam_hz;
};

/// Plane elastic waves of a body: P (plane stress: the plate's sqrt(E / (rho (1 - nu^2))); plane
/// strain: the bulk one), shear sqrt(G / rho) and Rayleigh speed (the root of R(v) below).
struct ElasticWaveSpeeds
{
  double p_m_s = 0, shear_m_s = 0, rayleigh_m_s = 0;
};
ElasticWaveSpeeds elastic_wave_speeds(const BodyMaterial &material, bool plane_stress);

/// The surface slope of a half-plane under a normal load moving steadily at speed v, relative to the
/// static one: D(v) = K(v) / K(0), K(v) = (v/c_2)^2 alpha_1 / (G R(v)), R = 4 alpha_1 alpha_2 -
/// (1 + alpha_2^2)^2, alpha_i = sqrt(1 - v^2 / c_i^2), K(0) = 1 / (2 G (1 - c_2^2 / c_1^2)) (2 / E in
/// plane stress). D > 1 below the Rayleigh speed, diverging at it, negative between c_R and c_2;
/// NaN from c_2 on. In the wave frame the contact load stands still and the stator flows under it at
/// v_w (docs/x_damping.md §6.5: the exponent of F_N at the entry follows D).
double moving_load_compliance_factor(const BodyMaterial &material, bool plane_stress, double speed_m_s);

struct DispersionDiagnostics
{
  std::vector<DispersionHarmonic> harmonics; ///< n = 1..N
  std::vector<unsigned int> flagged;          ///< n of every flagged harmonic
  DispersionSettings settings;                ///< as used (strip_modulus_factor resolved)
  double beam_modulus_factor = 0;
  bool   plane_stress        = true;
  std::string excitation;                     ///< "square_wave" | "first_harmonic"
  std::string modulus_calibration;            ///< the scene's models.fem.modulus_calibration
  /// Every harmonic travels at v_w = lambda f; for n k h_s >> 1 the strip's branch is the Rayleigh
  /// wave, so its distance tends to v_w / c_R - 1 (the strip's material, its modulus factor).
  double            wave_speed_m_s = 0;
  ElasticWaveSpeeds strip_waves;
  double            rayleigh_limit_distance       = 0;
  double            moving_load_compliance_factor = 0; ///< D(v_w) of the strip's half-plane
  double            shear_coefficient = 0; ///< kappa of strip_material_beam_hz (Cowper's, the strip's nu)
  double wall_time_s = 0;
};

/// The FE periodic cell of harmonic n: the scene's free stator (periodic_cell_problem with
/// Partner::none: plane condition, modulus factor, widths, foundation) on a cell of length
/// lambda / n with the mesh of `settings`, shifted to (n Omega)^2, with the static and the
/// n Omega receptances requested.
PeriodicCellProblem dispersion_cell_problem(const usm::Scene &scene, unsigned int n,
                                            const DispersionSettings &settings = {});

/// Beam and strip against harmonics n = 1..harmonics of the scene's operating point. Needs
/// MPI/PETSc/SLEPc initialised. Throws EigenSolverError if no branch at n k is found.
DispersionDiagnostics dispersion_diagnostics(const usm::Scene &scene, unsigned int harmonics,
                                             const DispersionSettings &settings = {});

/// The `dispersion` section of the modal summary.
nlohmann::json dispersion_json(const DispersionDiagnostics &diagnostics);

/// The modal study: free stator, full contact (rigid and flexible rotor), f(alpha), axisymmetric
/// stator; returns the `modal` section of summary.json and writes VTU mode shapes and
/// f_alpha.csv / radial_profile.csv into out_dir (rank 0 only). Runs in every MPI process on
/// MPI_COMM_SELF (the problems are small). Needs MPI/PETSc/SLEPc initialised (ParallelEnvironment
/// or deal.II's MPI_InitFinalize).
/// `verbose`: progress lines on stderr (off under --quiet). `communicator`: the program's processes;
/// its rank 0 writes the files (usm-fem passes MPI_COMM_WORLD; the default is one process).
/// models.fem.modulus_calibration "free_frequency": the whole study runs with the modulus factor
/// that puts the cell's free frequency on beam_free_frequency_hz (calibration_* keys).
/// `dispersion`: dispersion_diagnostics for N = models.reduced.harmonics (16 without a reduced
/// section, at most 32), the strip at the study's (calibrated) factor, the beam at the scene's.
nlohmann::json run_modal_study(const usm::Scene &scene, const std::string &out_dir, bool verbose = true,
                               MPI_Comm communicator = MPI_COMM_SELF);
} // namespace usm::fem
