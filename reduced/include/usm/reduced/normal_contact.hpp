// Normal contact problem of Sec. 3.3: Galerkin projection of the stator and rotor equations
// (36), (37) on the trigonometric basis plus the contact boundary conditions (42), (43), solved by
// Newton's method with the exact Jacobian and a damped step.
#pragma once

#include <usm/derived.hpp>
#include <usm/reduced/basis.hpp>
#include <usm/scene.hpp>

#include <Eigen/Dense>

#include <string>
#include <vector>

namespace usm::reduced
{
/// Raised when Newton does not converge; carries the iteration history.
class NotConverged : public usm::NotConvergedError
{
public:
  NotConverged(const std::string &what, std::vector<double> history)
    : usm::NotConvergedError(what), residual_history(std::move(history))
  {}
  std::vector<double> residual_history;
};

/// A solution of the normal contact problem: eqs. (58), (59) and the contact boundaries.
struct NormalSolution
{
  Eigen::VectorXd A, B, C, D; ///< Fourier coefficients of w_s (A, B) and w_r (C, D), n = 1..N
  double w_r0 = 0;            ///< rotor mean deflection
  double b = 0, c = 0;        ///< contact zone [-b, c]; b + c = lambda in full contact
  double moment_amplitude = 0; ///< M_hat [N m]
  bool   full_contact = false;
  double frequency_hz = 0, rotor_speed_m_s = 0; ///< where it was solved
  int    iterations = 0;
  std::vector<double> residual_history;
  /// Moment mode without a start: how many first-harmonic steady states the root search found
  /// (more than one: the largest amplitude was taken; continue from a guess to pick another).
  int    candidate_states = 0;

  double alpha(double wavelength) const { return (b + c) / wavelength; } // eq. (B4)
  double stator_amplitude() const { return std::hypot(A(0), B(0)); }   ///< first harmonic
  int    harmonics() const { return static_cast<int>(A.size()); }
};

class NormalContactModel
{
public:
  /// The model at the scene's operating point with N harmonics.
  NormalContactModel(const Scene &scene, int harmonics);

  const Scene     &scene() const { return scene_; }
  const TrigBasis &basis() const { return basis_; }
  const Derived   &derived() const { return d_; }
  double           wavelength() const { return scene_.motor.wavelength_m; }

  /// Moves the operating point (frequency, rotor speed); the normal problem of Sec. 3.3 is solved
  /// at v_r = 0 unless the scene asks for models.reduced.normal_at_rotor_speed.
  void set_operating_point(double frequency_hz, double rotor_speed_m_s);
  /// Scales d_z (continuation from the elastic solution, Sec. 3.3).
  void set_damping_scale(double s) { damping_scale_ = s; }
  /// <F_T, phi_j> of the coupled mode (the (h/2) F_T' terms); zero: the paper's decoupling.
  void set_tangential_projection(const Eigen::VectorXd &t) { tangential_projection_ = t; }

  /// Solves with a prescribed first-harmonic stator amplitude (M_hat is one more unknown).
  NormalSolution solve_for_amplitude(double amplitude, const NormalSolution *guess = nullptr) const;
  /// Solves with a prescribed moment amplitude M_hat.
  NormalSolution solve_for_moment(double moment, const NormalSolution *guess = nullptr) const;
  /// As the scene prescribes (operating_point.stator_amplitude_m or .moment_amplitude_n).
  NormalSolution solve() const;
  /// The linear problem with contact over the whole wavelength (alpha = 1); check it with
  /// consistency_violation() before trusting it.
  NormalSolution solve_full_contact(bool amplitude_mode, double target, double moment) const;

  // Field evaluation (wave frame), valid for any x.
  double stator(const NormalSolution &s, double x, int derivative = 0) const;
  double rotor(const NormalSolution &s, double x, int derivative = 0) const;
  /// The stator's largest |w_s| over the wavelength, sampled at 8 N + 64 points (N: the
  /// solution's harmonics; the summary's stator_peak_m).
  double stator_peak(const NormalSolution &s) const;
  /// Coefficients of the gap g = w_s - w_r (= w_c in contact, eq. 46) in the basis.
  Eigen::VectorXd gap_coefficients(const NormalSolution &s) const;
  /// Coefficients of k_z g + d_z v_d g': F_N inside the contact zone (eqs. 38, 40).
  Eigen::VectorXd normal_force_coefficients(const NormalSolution &s) const;
  /// F_N(x): zero outside the contact zone.
  double normal_force(const NormalSolution &s, double x) const;
  /// Coefficients of the projected load <M'', phi_j> per unit M_hat.
  const Eigen::VectorXd &load_vector() const { return load_; }

  /// Dynamic stiffness of harmonic n relative to its static value: near 0 means the n-th
  /// harmonic of the contact force (wave number nk, frequency n Omega) drives a resonance.
  double stator_resonance_distance(int n) const;
  double rotor_resonance_distance(int n) const;

  /// Checks the solution: F_N >= 0 in contact, no penetration outside (layer relaxing with its
  /// time constant). Returns the worst violation relative to the static compression (0: none).
  double consistency_violation(const NormalSolution &s) const;
  struct ContactCheck
  {
    double tension;     ///< worst -F_N inside the zone / (k_z x static compression)
    double penetration; ///< worst stator penetration of the relaxing layer outside / static compression
  };
  ContactCheck check_contact(const NormalSolution &s) const;
  /// Compression left in the layer when it re-enters contact, relative to its exit compression
  /// (assumption of eq. 41).
  double relaxation_residual(const NormalSolution &s) const;

  // --- interface for continuation (resonance study): y = [A, B, C, D, w_r0, b, c] at fixed M_hat
  int             unknowns() const { return 4 * basis_.harmonics() + 3; }
  Eigen::VectorXd pack(const NormalSolution &s) const;
  NormalSolution  unpack(const Eigen::VectorXd &y, double moment) const;
  /// Residual G(y; Omega) and its derivatives G_y and G_Omega; rows scaled as in Newton.
  void residual(const Eigen::VectorXd &y, double moment, double omega, Eigen::VectorXd &r,
                Eigen::MatrixXd *jac, Eigen::VectorXd *d_omega) const;
  /// Column scales of y (amplitude scale for coefficients, 1/k for b, c).
  Eigen::VectorXd column_scales() const;

private:
  NormalSolution newton(Eigen::VectorXd u, bool amplitude_mode, double target, double moment) const;
  void           full_residual(const Eigen::VectorXd &u, bool amplitude_mode, double target,
                               double moment, double omega, Eigen::VectorXd &r, Eigen::MatrixXd *jac,
                               Eigen::VectorXd *d_omega) const;
  /// What the residual, its Jacobian and its Omega-derivative share at (u, Omega): the unknowns,
  /// the kinematics, the gap's coefficients, the Gram matrices of the zone [-b, c] and F_N's
  /// projections and end values.
  struct ContactTerms
  {
    int             N = 0, ny = 0, n = 0;
    double          k = 0, lambda = 0, half = 0, M = 0, v_w = 0, v_d = 0, dz = 0, kz = 0, eta = 0;
    bool            rigid = true;
    NormalSolution  s;
    Eigen::VectorXd g, P, Dt, phic, dphic, ddphic, phib, dphib, ddphib;
    Eigen::MatrixXd Q, QD;
    double          FNc = 0, FNb = 0;
  };
  ContactTerms contact_terms(const Eigen::VectorXd &u, bool amplitude_mode, double moment, double omega) const;
  /// the equations (36), (37), the preload, (42), (43) and the amplitude target, unscaled
  void residual_rows(const ContactTerms &t, bool amplitude_mode, double target, Eigen::VectorXd &r) const;
  void jacobian_rows(const ContactTerms &t, bool amplitude_mode, Eigen::MatrixXd &J) const;
  void omega_derivative(const ContactTerms &t, Eigen::VectorXd &dw) const;
  NormalSolution initial_guess(double amplitude) const;
  /// Throws NotConverged naming every violated condition (usm::AdmissibilityCheck) of a solution.
  void check_admissible(const NormalSolution &s, bool amplitude_mode, double target) const;
  struct BeamStiffness
  {
    double stator, stator_loss, rotor;
  };
  BeamStiffness   beam_stiffness(double wave_number, double v_w, double v_d) const;
  /// Rows 0 .. 4N-1 of a zeroed matrix A: the stator's and rotor's harmonic equations (36), (37)
  /// with the contact force entering through `projection` (rows of <F_N, phi> per unknown: the
  /// Jacobian's derivative or the full-contact problem's linear map), the beams' blocks
  /// (lambda/2) [S -H; H S] and (lambda/2) R; a rigid rotor's rows fix C = D = 0.
  void            add_harmonic_rows(Eigen::MatrixXd &A, const Eigen::MatrixXd &projection, double v_w, double v_d) const;
  Eigen::MatrixXd gap_map(int columns) const;
  double         amplitude_scale() const;
  /// full_residual's row scales (n rows): every row to O(1), a beam row by the size of its own
  /// terms at (v_w, v_d), so that stiff beams (large E I (nk)^4) keep the tolerance above round-off.
  Eigen::VectorXd residual_row_scales(int n, bool amplitude_mode, double v_w, double v_d) const;

  Scene           scene_;
  TrigBasis       basis_;
  Derived         d_;
  Eigen::VectorXd load_;
  Eigen::VectorXd tangential_projection_;
  double          damping_scale_ = 1.0;
  double          amplitude_hint_;
};
} // namespace usm::reduced
