// Scene data shared by every model of the suite: the motor (Table 1 of the paper), the operating
// point, the models to run and the studies to do. Read from JSON, validated key by key.
#pragma once

#include <usm/admissibility.hpp>
#include <usm/exit_status.hpp>

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace usm
{
/// Error in a scene file or an override; the message names the key and the file.
class SceneError : public InputError
{
public:
  using InputError::InputError;
};

struct StatorData
{
  double height_m;
  double width_m;           ///< beam width b_s (cross section A_s = b_s h_s); Table 1 leaves it open
  double density_kg_m3;
  double youngs_modulus_pa; ///< material modulus, before the modulus factor
  double modulus_factor;    ///< Table 1 footnote a: E_s is multiplied by 0.3
  double poisson_ratio;
  double foundation_n_m2;   ///< k_s, per unit length of beam
  double loss_factor;       ///< eta_s of eq. (24)
  double effective_modulus_pa() const { return modulus_factor * youngs_modulus_pa; }
};

struct RotorData
{
  double height_m;
  double width_m;
  double density_kg_m3;
  double youngs_modulus_pa;
  double poisson_ratio;
  double foundation_n_m2; ///< k_r, applied to the fluctuation of w_r only (Sec. 3.3)
  bool   rigid;
};

struct LayerData
{
  double height_m;
  double youngs_modulus_pa;
  double poisson_ratio;
  double loss_tangent;                ///< tan(delta_c), normal and tangential (Table 1, note b)
  double density_kg_m3;
  double normal_damping_factor;       ///< d_z / d_z0 (Fig. 6)
  double tangential_stiffness_factor; ///< k_x / k_x0 (Fig. 10); d_x scales with it
};

struct MotorData
{
  double wavelength_m;
  int    n_waves;
  double contact_width_m; ///< s of eq. (31)
  double axial_force_n;
  double friction_coefficient;
  double reference_frequency_hz; ///< Omega_ref / 2 pi of eq. (28)
  double inner_radius_m;
  double outer_radius_m;
  StatorData stator;
  RotorData  rotor;
  LayerData  layer;
};

enum class Excitation
{
  square_wave,   ///< eq. (22)
  first_harmonic ///< M_hat cos(k x) only
};

struct OperatingPoint
{
  double frequency_hz;
  double rotor_speed_m_s;
  /// Exactly one of the two is set: a target first-harmonic stator amplitude (M_hat solved for),
  /// or the moment amplitude M_hat itself [N m].
  std::optional<double> stator_amplitude_m;
  std::optional<double> moment_amplitude_n;
  Excitation excitation;
};

struct ReducedModelSettings
{
  int    harmonics;
  bool   coupled;                ///< feed F_T back into the stator (and rotor) equation
  bool   normal_at_rotor_speed;  ///< solve the normal problem at v_r instead of v_r = 0 (Sec. 3.3)
  bool   paper_load_vector;      ///< use the printed eq. (62) instead of the projection of M''
  double tolerance;
  int    max_iterations;
};

/// models.fem.annular.*: the annular contact model (issue 14)
struct FemAnnularSettings
{
  int    harmonics        = 8;   ///< M: harmonics 0..M of the contact force in the wave frame
  int    mesh_refinements = 0;   ///< global refinements of the modal model's (r, z) annulus mesh
  double tooth_height_m   = 0.0; ///< slotted tooth ring over the strip (0: solid section)
  /// "none": the clamp at r_i alone supports the annulus (as the modal model); "scene": also the
  /// scene's stator foundation k_s, as a Winkler foundation k_s / b_s per unit area on the bottom
  /// (the planar models' k_s per unit length of a stator of width b_s)
  std::string stator_foundation = "none";
  /// true: the tangential contact force F_T acts on the stator as well (the stator's surface
  /// compliance to circumferential and radial loads, a fixed point between the normal and the
  /// tangential solve); false (default): the paper's decoupling, F_T on the rotor only
  bool tangential_feedback = false;
};

struct FemModelSettings
{
  int         degree;
  int         cells_per_wavelength;
  /// Fraction of the cells_per_wavelength cells placed in the half wavelength |x| < L/4 around the
  /// contact zone (planar FE; uniform within |x| < L/4 and within the outer half, so x = +-L/4 stay
  /// vertices); rounded to an even count. 0.5: uniform (default)
  double      contact_half_cell_fraction = 0.5;
  std::string plane_condition; ///< "strain" | "stress"
  std::string layer_model;     ///< "continuum" | "foundation"
  int         stator_cells_through_height;
  int         layer_cells_through_height;
  int         rotor_cells_through_height;
  /// Planar FE stator: height of its top (contact) cell over its bottom cell, a geometric progression
  /// between them; a ratio of the whole height, the same for every cell count. 1: uniform (default)
  double      stator_top_cell_ratio = 1.0;
  /// Planar FE: points x~ (wave frame, at most one in each quarter -L/4 < x~ < 0 and 0 < x~ < L/4)
  /// towards which the x-vertices of that quarter are graded, a power law x_focus_power in the
  /// vertex index on each side, so that the focus is a vertex and the cells shrink like
  /// (distance)^(1 - 1/power) towards it; for refining at the ends of the contact zone (the
  /// entry x~ = c~, where F_N is singular with the normal dashpot: docs/x_damping.md). Empty: none
  std::vector<double> x_focus_m;
  double              x_focus_power = 2.0;
  double      normal_penalty_factor;     ///< epsilon_N in units of E_c / h_c
  double      tangential_penalty_factor; ///< epsilon_T in units of G_c / h_c
  double      tolerance;
  int         max_iterations;
  bool        layer_inertia = false; ///< convected layer inertia (refused above the shear wave speed)
  bool        tangential_coupling = true; ///< F_T acts on the stator (false: the paper's decoupling)
  int         speed_force_points = 30;    ///< FE speed-force curve: points from stall to beyond no-load
  /// FE resonance trace range (the 2D stator resonates well below the beam: its own range);
  /// unset: the resonance study's range
  std::optional<double> resonance_frequency_min_hz, resonance_frequency_max_hz;
  std::optional<int>    resonance_cells_per_wavelength; ///< FE resonance trace mesh (unset: cells_per_wavelength)
  /// "none" | "free_frequency": the FE stator's modulus factor chosen so that the periodic cell's
  /// free operational frequency equals the Bernoulli-Euler beam's (issue 11)
  std::string modulus_calibration = "none";
  std::optional<FemAnnularSettings> annular; ///< models.fem.annular (defaults when absent)
};

/// Parameters of the studies; a study is run only if the scene names it.
struct StudySettings
{
  struct SpeedForce
  {
    int    points;
    double beyond_no_load; ///< the curve runs from stall to this multiple of the no-load speed
  };
  struct Resonance
  {
    double frequency_min_hz, frequency_max_hz;
    int    max_steps;
    double step; ///< initial arclength step, nondimensional
  };
  struct AlphaVsAmplitude
  {
    std::vector<double> damping_factors;
    double amplitude_min_m, amplitude_max_m;
    int    points;
  };
  struct RotorDeformation
  {
    std::vector<double> rotor_heights_m;
  };
  struct Distributions
  {
    std::vector<double> rotor_speeds_nondim;           ///< v_r / [v_r] (Figs. 8, 9, 11)
    std::vector<double> tangential_stiffness_factors; ///< Fig. 10
  };
  struct SpeedForceFamilies
  {
    std::vector<double> stator_amplitudes_m; ///< Fig. 12
    std::vector<double> axial_forces_n;      ///< Fig. 13
    std::vector<double> layer_heights_m;     ///< Fig. 14
    std::vector<double> rotor_heights_m;     ///< Fig. 15
  };
  struct Convergence
  {
    std::vector<int> harmonics;
    int              reference_harmonics;
  };
  struct Modal
  {
    int n_eigenvalues;
  };
  /// Harness only: FE convergence in h and p (every direction refined together: level l has
  /// 2^l times the coarsest cell counts along the wavelength and through every body), and in the
  /// penalty parameter.
  struct FemConvergence
  {
    int                 coarsest_cells_per_wavelength;
    int                 coarsest_stator_cells; ///< through the stator's height at level 0
    int                 levels;
    std::vector<int>    degrees;
    int                 max_dofs; ///< a level above this is not run (its degree stops there)
    std::vector<double> penalty_factors;
    /// the one-change family "grading": the scene's degree with this share of the cells in
    /// |x| < L/4 (models.fem.contact_half_cell_fraction); not run where the scene has it already
    double graded_contact_half_cell_fraction = 0.75;
  };

  /// Harness only: the slender limit at a fixed beam (comparisons/slenderness.hpp): the stator
  /// height x s, modulus / s^3, density / s for every factor s, FE against reduced.
  struct Slenderness
  {
    std::vector<double> factors{1.0, 0.5, 0.25};
    bool                error_bars = true; ///< false: rows without bars (the tests' cheap form)
    /// the FE rows' mesh family: "coarsened" (the row's mesh coarsened by 4 and 2, the row the
    /// finest) or "bracketing" (coarsened and refined by 2, the row in the middle)
    std::string         error_bar_family = "coarsened";
    /// the scene's studies.resonance where it has one: the rows' sweep-up jump (kept here so that
    /// `--study slenderness` alone still computes it)
    std::optional<Resonance> resonance;
  };

  bool                              normal_contact = false;
  bool                              reference_state = false;
  bool                              coupling = false;
  std::optional<SpeedForce>         speed_force;
  std::optional<Resonance>          resonance;
  std::optional<AlphaVsAmplitude>   alpha_vs_amplitude;
  std::optional<RotorDeformation>   rotor_deformation;
  std::optional<Distributions>      distributions;
  std::optional<SpeedForceFamilies> speed_force_families;
  std::optional<Convergence>        convergence;
  std::optional<Modal>              modal;
  bool                              assumption_audit = false; ///< harness: formulation §7
  bool                              stability = false;        ///< harness: stiff and extreme cases
  bool                              decomposition = false;    ///< harness: reduced vs FE, one change at a time (issue 11)
  /// studies.decomposition.error_bars: the family each row's error bar comes from. "coarsened":
  /// FE rows from the row's mesh coarsened by 4 and by 2 in every direction (the bar of the
  /// finest member, Roache's GCI; about 1.3 times one row's cost); "bracketing": coarsened and
  /// refined by 2 (as studies.error_estimates; about 5 times); "none". Reduced rows: N, 2N, 4N.
  std::string                       decomposition_error_bars = "coarsened";
  bool                              annular = false;          ///< usm-fem: annular contact model (issue 14)
  std::optional<FemConvergence>     fem_convergence;          ///< harness
  std::optional<Slenderness>        slenderness;              ///< harness
  /// harness: every compared value with its discretisation-error estimate (FE: the scene's mesh
  /// and two coarsenings by 2 in every direction; reduced: N, 2N, 4N harmonics)
  bool                              error_estimates = false;

  std::vector<std::string> names() const;
};

struct Scene
{
  std::string    name;
  std::string    source_file;
  MotorData      motor;
  OperatingPoint operating_point;
  std::optional<ReducedModelSettings> reduced;
  std::optional<FemModelSettings>     fem;
  StudySettings  studies;
  AdmissibilityLimits checks; ///< optional "checks.*": what a converged solution must satisfy
  std::string    resolved_json; ///< the scene as run, overrides applied (written beside results)
};

/// One "--set dotted.path=value" override.
struct Override
{
  std::string path;
  std::string value;
};

Override parse_override(const std::string &assignment);

/// Reads and validates a scene. Unknown keys, wrong types, out-of-range values, a missing file
/// and an unknown override path are SceneErrors that name the key and the file.
Scene load_scene(const std::string &file, const std::vector<Override> &overrides = {});

/// Same, from JSON text (the file name is used in messages only).
Scene parse_scene(const std::string &json_text, const std::string &file_name,
                  const std::vector<Override> &overrides = {});

/// Keeps only the named study (contracts: --study NAME); error if the scene does not have it.
void restrict_to_study(Scene &scene, const std::string &study);
} // namespace usm
