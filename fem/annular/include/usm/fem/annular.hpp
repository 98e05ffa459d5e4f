// Annular contact model (issue 14; formulation.md §6 "axisymmetric" model with contact): the real
// stator annulus r in [r_i, r_a] x z in [0, h] in 3D linear elasticity by circumferential
// harmonics in the wave frame theta~ = theta - (Omega / n_w) t, a rigid rotor ring carrying the
// point Kelvin-Voigt layer, normal contact with a zone per radial station of the contact strip,
// stick/slip with the Coulomb circle, torque and the torque-speed curve.
// Harmonic m = 0..M of the steady state is the (r, z) problem K(m n_w) - (m Omega)^2 M of the
// modal model's operator (usm/fem/annulus_operator.h); it is factorised once and back-substituted
// for unit loads on the strip's surface nodes, so the contact problem lives on the strip only.
// No deal.II types in this header.
#pragma once

#include <usm/fem/modal.hpp>
#include <usm/scene.hpp>

#include <nlohmann/json.hpp>

#include <mpi.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace usm::fem
{
struct AnnularProblem
{
  AxisymmetricProblem stator; ///< mesh, material, clamp, tooth ring (its `harmonic` is not used)
  int          n_waves = 11;
  double       omega   = 0;  ///< excitation circular frequency Omega [1/s]
  unsigned int harmonics = 8; ///< M: harmonics 0..M of the contact force
  // point Kelvin-Voigt layer per unit area (eqs. 28-32 divided by the strip width s)
  double normal_stiffness_pa_m     = 0; ///< E_c / h_c
  double normal_damping_pa_s_m     = 0; ///< (E_c / h_c) theta_c times the damping factor
  double tangential_stiffness_pa_m = 0; ///< G_c / h_c times the stiffness factor
  double tangential_damping_pa_s_m = 0; ///< its eta_c
  double friction_coefficient = 0.1;
  /// normal law: true (default) F_N = H(g) <k g + d dg/dt>_+, the paper's eqs. 40, 41 as in the
  /// planar and reduced models (the zone begins where the layer is compressed, F_N jumping to
  /// d dg/dt there); false F_N = <k g + d dg/dt>_+, the zone wherever that is positive (the annular
  /// model before stop 19: with the layer's damping its zone opened upstream of g = 0, a defect
  /// found by the slender-limit test). They differ only with the layer's damping.
  bool   compression_cut = true;
  double axial_force_n        = 0;
  /// target first-harmonic u_z of the stator's top surface at the strip station nearest
  /// target_radius_m (the crest of the wave at theta~ = 0 there)
  double target_amplitude_m = 2e-6;
  double target_radius_m    = 0;
  /// the piezo ring: an in-plane eigenstrain eps_rr = eps_tt = a cos(n_w theta~) in z < this
  double excitation_layer_height_m = 0;
  /// instead of the piezo ring: the planar model's drive (eq. 21), a hoop eigenstress
  /// sigma0_tt = a (z - h/2) cos(n_w theta~) through the whole height (zero axial resultant, a pure
  /// bending moment); excitation_layer_height_m is then not used
  bool excitation_bending_eigenstress = false;
  /// per harmonic the free frequency nearest m Omega (block inverse iteration on the harmonic's own
  /// factorisation: the check against the modal model); the lowest one of order n_w is always found
  bool         nearest_free_frequencies = true;
  /// F_T fed back to the stator (models.fem.annular.tangential_feedback): the compliances to
  /// circumferential and radial surface loads are built as well (two more back-substitutions per
  /// station and harmonic), and every tangential solve becomes a fixed point of the normal solve
  /// under the fed-back F_T and the stick/slip march (AnnularModel::solve_coupled).
  bool tangential_feedback = false;
  /// The processes that share the harmonics' factorisations (the program's: usm-fem and
  /// usm-compare pass MPI_COMM_WORLD); the default is one process.
  MPI_Comm communicator = MPI_COMM_SELF;
  struct FeedbackSettings
  {
    double tolerance      = 1e-9; ///< max |F_T change| / max |F_T| over the coefficients ends the iteration
    int    max_iterations = 100;
    double relaxation     = 1.0;  ///< F_T <- F_T + relaxation (F_T new - F_T) (1: plain Picard)
  } feedback;
  unsigned int theta_steps = 400; ///< backward-Euler steps of the stick/slip march per zone
  double       tolerance   = 1e-10;
  int          max_iterations = 60;
};

/// The scene's annular problem: the modal model's annulus (axisymmetric_problem) with
/// models.fem.annular.* (harmonics, mesh_refinements, tooth_height_m), the layer of Table 1 per unit
/// area, target radius = strip mean radius, excitation layer the bottom quarter of the base.
AnnularProblem annular_problem(const usm::Scene &scene);

struct AnnularHarmonic
{
  unsigned int m = 0, order = 0;
  double frequency_hz = 0;        ///< m Omega / 2 pi
  double nearest_free_hz = 0;     ///< free frequency of order m n_w nearest m Omega (NaN: not computed)
  double lowest_free_hz  = 0;     ///< lowest free frequency of order m n_w (m <= 1 only, else NaN)
  double eigen_residual  = 0;     ///< |K x - w^2 M x| / |K x| of the nearest one
  double setup_time_s = 0;        ///< assembly, factorisation, back-substitutions, eigenvalue
  int    rank = 0;                ///< MPI rank that factorised it
};

/// Surface tractions on the strip per station, as Fourier coefficients in phi (the state's layout):
/// circumferential and radial components [Pa]. Empty vectors: none.
struct AnnularSurfaceTraction
{
  std::vector<std::vector<double>> theta, r; ///< [station][coefficient]
  bool empty() const { return theta.empty() && r.empty(); }
};

/// Steady normal state on the strip: per station j (radius r_j), Fourier coefficients in
/// phi = n_w theta~ (index 0: mean, 2m-1: cos m phi, 2m: sin m phi) of the top surface's
/// displacement, the rotor position and the excitation.
struct AnnularNormalState
{
  unsigned int harmonics = 0;
  std::vector<std::vector<double>> u_z, u_r, u_theta; ///< [station][coefficient]
  std::vector<std::vector<double>> force;             ///< F_N coefficients (projection), [Pa]
  std::vector<std::vector<std::array<double, 2>>> segments; ///< contact segments [phi_a, phi_b] per station
  /// the layer's tangential force on the rotor that was fed back to the stator (which receives
  /// minus it) in this solve; empty: none
  AnnularSurfaceTraction fed_back;
  double rotor_position_m = 0;     ///< w_r0: layer rest position above the stator top at rest
  double excitation_cos = 0, excitation_sin = 0; ///< eigenstrain amplitudes
  double axial_force_n = 0;        ///< n_w int int F_N r dr dtheta~
  double force_balance_relative = 0;
  double amplitude_error_relative = 0;
  double peak_compression_m = 0;
  int    iterations = 0;
  bool   converged = false;
};

struct AnnularTangentialState
{
  double rotor_speed_rad_s = 0;
  double torque_n_m = 0;
  double coulomb_torque_n_m = 0;   ///< mu n_w int int F_N r^2 dr dtheta~
  double coulomb_violation = 0;    ///< max (|F_T| - mu F_N) / (mu max F_N)
  double slip_fraction = 0;        ///< share of the march's steps in slip, weighted by W_j
  double radial_force_share = 0;   ///< int |F_T,r| / int |F_T|
  // power, ring total, time average [W]
  double input_w = 0;              ///< stator surface -> layer: F_N dg/dt + F_T . v_s
  double normal_dissipation_w = 0, tangential_dissipation_w = 0, slip_dissipation_w = 0;
  double convected_w = 0;          ///< elastic energy the layer carries out of the zone
  double output_w = 0;             ///< T omega_r
  double balance_relative = 0;     ///< |input - (dissipation + convected + output)| / input
  std::vector<std::vector<double>> slip_map; ///< per station, per step: 0 stick, 1 slip (for plots)
  /// F_T on the rotor projected on the state's Fourier basis per station (the march's rectangle
  /// rule, as its torque): what solve_coupled feeds back; empty unless the problem feeds F_T back
  AnnularSurfaceTraction traction;
};

/// A tangential solve with F_T fed back: the normal state under the converged F_T, the march on
/// it, and the fixed point's record.
struct AnnularCoupledState
{
  AnnularNormalState     normal;
  AnnularTangentialState tangential;
  int    iterations = 0;      ///< fixed-point iterations (0: F_T not fed back, one pass)
  double change     = 0;      ///< the last iteration's max |F_T change| / max |F_T|
  bool   converged  = true;   ///< the fixed point met AnnularProblem::feedback.tolerance
};

/// The model: compliance of every harmonic 0..problem.harmonics built in the constructor
/// (harmonics distributed round-robin over the MPI ranks, each rank factorises its own, the dense
/// strip compliances are then broadcast to all); normal and tangential solves are dense and cheap.
class AnnularModel
{
public:
  explicit AnnularModel(const AnnularProblem &problem);
  ~AnnularModel();
  AnnularModel(const AnnularModel &) = delete;
  AnnularModel &operator=(const AnnularModel &) = delete;

  const AnnularProblem &problem() const;
  const std::vector<AnnularHarmonic> &harmonics() const;
  const std::vector<double> &station_radii() const;
  const std::vector<double> &station_weights() const; ///< W_j = int N_j r dr over the strip top
  /// int N_j N_k r dr over the strip top: the consistent nodal loads of a traction are this times
  /// its station values (so the work of traction t on displacement u is t . face_mass u per coefficient)
  std::vector<std::vector<double>> face_mass() const;
  unsigned int target_station() const;
  unsigned int n_dofs() const;
  double setup_time_s() const; ///< wall time of the constructor

  /// Normal problem with harmonics 0..M (M <= problem().harmonics), the layer at the rotor at rest
  /// (as the paper's Sec. 3.3 and the reduced model by default).
  /// With `fed_back`, the stator also receives minus that tangential force (needs
  /// problem().tangential_feedback); `start` warm-starts Newton from a state of the same M.
  AnnularNormalState solve_normal(unsigned int M, const AnnularSurfaceTraction *fed_back = nullptr,
                                  const AnnularNormalState *start = nullptr) const;
  /// Top-surface displacement (u_z, u_r, u_theta coefficients per station, the state's layout) of
  /// tractions t_z, t_r, t_theta acting on the stator (coefficients per station; an empty one is
  /// zero), harmonics 0..M; the drive not included. t_r, t_theta need problem().tangential_feedback.
  std::array<std::vector<std::vector<double>>, 3>
  surface_response(unsigned int M, const std::vector<std::vector<double>> &t_z, const std::vector<std::vector<double>> &t_r,
                   const std::vector<std::vector<double>> &t_theta) const;
  /// F_N(phi) of station j.
  double normal_force(const AnnularNormalState &s, unsigned int j, double phi) const;
  /// Stick/slip march on every station at rotor speed omega_r (F_T not fed back to the stator).
  AnnularTangentialState solve_tangential(const AnnularNormalState &s, double rotor_speed_rad_s,
                                          bool keep_maps = false) const;
  /// The tangential solve at rotor speed omega_r as the problem asks: with tangential_feedback the
  /// fixed point F_T -> normal solve under -F_T on the stator -> stick/slip march -> F_T, started
  /// from `uncoupled` (the normal state without F_T, the same M); without it, the march on
  /// `uncoupled` (one pass, iterations 0).
  AnnularCoupledState solve_coupled(const AnnularNormalState &uncoupled, double rotor_speed_rad_s,
                                    bool keep_maps = false) const;

  /// The same model with the piezo drive's surface response (u_z, u_r, u_theta per unit
  /// eigenstrain) of station j copied to every station: the travelling wave made uniform across the
  /// strip, the compliances to the contact force (and so the stator's stiffness, clamp and radial
  /// coupling) unchanged. One change against this model: the radial variation of the drive
  /// (assumption 7's kinematic part). No new factorisation.
  std::unique_ptr<AnnularModel> with_drive_of_station(unsigned int j) const;

  struct Impl;

private:
  explicit AnnularModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl;
};

/// The `annular` study: the summary section `annular` (contracts.md) and annular_zone.csv,
/// annular_torque_speed.csv, annular_torque_speed.png, annular_normal_force_map.png,
/// annular_stall_slip_map.png, annular_half_no_load_slip_map.png (heat maps over (r, r theta~)),
/// annular_half_no_load_map.csv, annular_stall_map.csv (F_N and stick/slip
/// over (r, r theta~) at stall; rank 0 writes). Every rank must call it (the
/// harmonics are distributed). Throws usm::NotConvergedError if a solve does not converge or fails
/// its admissibility check (nothing written).
nlohmann::json run_annular_study(const usm::Scene &scene, const std::string &out_dir, bool verbose = true,
                                 MPI_Comm communicator = MPI_COMM_SELF);
} // namespace usm::fem
