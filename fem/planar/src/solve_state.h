// Internal (fem/planar): what an assembly of the planar model reads besides the solution (the
// solve state, changed by the stages and continuations of the solve) and what it finds besides
// R and J (the assembly results, which post-processing takes).
#pragma once

#include <cmath>
#include <optional>
#include <vector>

namespace usm::fem::planar
{
/// The state of a solve: the switches and parameters the staged solve and the continuations set
/// (in the coupling, eps_T, d_z, v_r, the frequency) and the assembly reads. One of them is the
/// model's current state (PlanarModel::now); a Checkpoint holds a copy.
struct SolveState
{
  bool   contact          = true;  ///< false: no contact terms (the free stator)
  bool   amplitude_linear = false; ///< first solve: target on A_1 (linear) instead of |A_1, B_1|
  double damping_scale    = 1.0;   ///< d_z multiplier during continuation from the elastic state
  bool   tangential       = false; ///< false: g = 0 (the normal problem alone)
  double coupling_scale   = 1.0;   ///< F_T on the bodies (0: the paper's decoupling, eq. 36 without F_T')
  double slip_penalty     = 0;     ///< k_t: eps_T of the continuum layer, k_x of the point layer
  double v_r = 0, v_d = 0, v_w = 0; ///< rotor, layer (v_r - v_w) and wave speeds
  std::optional<double> fixed_moment; ///< resonance: M^ held fixed, the frequency varies

  void set_rotor_speed(const double v) { v_r = v, v_d = v - v_w; }
  void set_wave_speed(const double v) { v_w = v, v_d = v_r - v; }
};

/// A scope in which a solve state may change: its destructor puts back the state it found.
class SolveStateScope
{
public:
  explicit SolveStateScope(SolveState &s) : state(s), saved(s) {}
  ~SolveStateScope() { state = saved; }
  SolveStateScope(const SolveStateScope &)            = delete;
  SolveStateScope &operator=(const SolveStateScope &) = delete;

private:
  SolveState      &state;
  const SolveState saved;
};

/// First harmonic A1 cos(kx) + B1 sin(kx) of the stator mid-plane's u_z (formulation §2)
struct StatorHarmonic
{
  double A1 = 0, B1 = 0;
  double amplitude() const { return std::hypot(A1, B1); }
};

/// Stick/slip at an interface node, as one assembly finds it
struct NodeState
{
  int    state = 0; ///< 0 out of contact, 1 stick, 2 slip with F_T > 0, 3 slip with F_T < 0
  double F_N = 0, F_T = 0, v_rel = 0, margin = 0; ///< margin = mu F_N - |F_T trial|
  int    sign = 0;
  double x_transition = NAN; ///< stick/slip change inside [x, x_up] when the states differ (NaN: none)
};

/// What one assembly finds besides R and J, at the solution it assembled
struct AssemblyResults
{
  std::vector<NodeState> node_states;      ///< per interface node (empty without tangential contact)
  double tangential_integral     = 0;      ///< int F_T dx over the wavelength, sub-segment exact [N]
  double tangential_stator_power = 0;      ///< int F_T (-v_w du_x/dx)(stator top) dx, sub-segment exact [W]
  StatorHarmonic harmonic;                 ///< of the stator mid-plane
};
} // namespace usm::fem::planar
