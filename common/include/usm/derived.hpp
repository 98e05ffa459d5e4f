// Quantities derived from a scene that both models use: wave kinematics (Sec. 2.1), the point
// Kelvin-Voigt layer constants (eqs. 28-32), beam section properties, preload and the
// nondimensional scales of Appendix B.
#pragma once

#include <usm/scene.hpp>

namespace usm
{
struct Derived
{
  // kinematics, eqs. (4), (5), (8)
  double k;      ///< wave number 2 pi / lambda [1/m]
  double omega;  ///< excitation circular frequency [rad/s]
  double v_w;    ///< wave speed Omega / k [m/s]
  double v_r;    ///< rotor speed [m/s]
  double v_d;    ///< v_r - v_w [m/s]
  double omega_ref;

  // layer, eqs. (28), (31), (32)
  double shear_modulus_c; ///< G_c
  double k_z, k_x;        ///< per unit length [N/m^2]
  double theta_c, eta_c;  ///< viscous time constants [s]
  double d_z, d_x;        ///< [N s/m^2]

  // beams (Bernoulli-Euler, rectangular sections b h)
  double EI_s, rhoA_s, EI_r, rhoA_r;

  // loads
  double p;                  ///< preload per unit length F_axial / (n_w lambda), eq. (26)
  double static_compression; ///< p / k_z: layer compression with the stator at rest

  // Appendix B scales
  double force_scale;    ///< [F] = F_axial
  double pressure_scale; ///< [p] = F_axial / (n_w lambda)
};

Derived derive(const Scene &scene);

/// Same, at a different frequency or rotor speed (continuation studies).
Derived derive(const Scene &scene, double frequency_hz, double rotor_speed_m_s);

/// The reference state of App. B, for every model: rigid rotor, elastic layer (d_x = d_z = 0), the
/// reference frequency, v_r = 0, the first-harmonic stator amplitude 2 um unless the scene gives one;
/// the reduced model's optional couplings off.
Scene reference_state_scene(const Scene &scene);

/// Lame constants of an isotropic body (Young's modulus E, Poisson ratio nu) in a plane problem:
/// plane strain as they are; plane stress (no stress out of the plane) with the reduced
/// lambda* = 2 lambda mu / (lambda + 2 mu) = E nu / (1 - nu^2). One place for every FE model.
struct LameConstants
{
  double lambda, mu;
};
LameConstants lame_constants(double youngs_modulus, double poisson_ratio, bool plane_stress);

/// A beam's flexural wave at wave number q on a Winkler foundation, one thickness effect at a time.
/// The reduced model's stator is the Bernoulli-Euler beam (eq. 24); a thick strip (the FE stator, k
/// h_s = 1.76 at the reference wave number) also has rotary inertia and shear. omega^2 of the lower
/// branch of the Timoshenko equations
///   (kappa G A q^2 + k_s - rho A omega^2) (E I q^2 + kappa G A - rho I omega^2) = (kappa G A q)^2
/// and of its limits: kappa G -> infinity (rotary inertia alone, Rayleigh's beam), rho I -> 0 (shear
/// alone), both (Bernoulli-Euler: omega^2 rho A = E I q^4 + k_s).
enum class BeamTheory
{
  bernoulli_euler,
  rotary_inertia,
  shear,
  timoshenko
};

/// A rectangular section b h of one material on a foundation k_s [N/m^2] (per unit length of the beam).
struct BeamSection
{
  double youngs_modulus_pa; ///< the bending modulus (a strip in plane strain: E / (1 - nu^2))
  double shear_modulus_pa;
  double shear_coefficient; ///< kappa, e.g. cowper_shear_coefficient
  double density_kg_m3;
  double width_m, height_m;
  double foundation_n_m2;
};

/// omega^2 [1/s^2] of the flexural branch at wave number q [1/m] (the lower root for Timoshenko).
/// Throws std::invalid_argument for a non-positive modulus, density or dimension.
double flexural_branch_omega2(const BeamSection &section, double q, BeamTheory theory);

/// Cowper's shear coefficient of a rectangular section, 10 (1 + nu) / (12 + 11 nu).
double cowper_shear_coefficient(double poisson_ratio);

/// The Winkler limit of the contact zone, the start of both models' contact solves: a sinusoid
/// A cos(kx) pressed by the preload p on a point layer k_z against a rigid rotor touches over
/// |kx| < theta with sin(theta) - theta cos(theta) = kappa = p lambda k / (2 k_z A). Returns theta
/// (pi, full contact, for kappa >= pi), by bisection to adjacent doubles.
double winkler_half_angle(double kappa);
} // namespace usm
