// Internal (fem/planar): the class PlanarModel, defined in several translation units, one per
// responsibility (see the list at the end of this comment).
//
// Planar steady contact model in the wave-fixed frame (formulation §5).
//
// Bodies: the stator strip z in [-h_s/2, h_s/2] (plane strain/stress, out-of-plane width b_s) and
// the upper body: for layer_model = "continuum", the contact layer z in [h_s/2, h_s/2 + h_c]
// (width s), bonded on its top to a rigid rotor (u_x = 0, u_z = w_r0) or to a flexible rotor strip
// z in [h_s/2 + h_c, h_s/2 + h_c + h_r] (width b_r, sharing the layer's top vertices). Stator and
// upper body share no vertices, so one DoFHandler with FE_Q^2 carries both without continuity
// across the contact interface (this avoids the hp/FE_Nothing pitfalls of deal.II 9.4); the
// x-nodes of both sides coincide, so contact is paired face to face. For layer_model =
// "foundation" there is no layer mesh: the paper's point Kelvin-Voigt layer, eq. (40), acts
// between the stator top and w_r0 (rigid rotor) or the rotor strip's bottom (flexible rotor).
//
// Unknowns beyond the DoFHandler's: w_r0 (rigid rotor; for a flexible rotor the mean u_z of its
// top, the reference of its foundation, which acts on the fluctuation only), lambda_x and
// lambda_xr (multipliers of the stator's and the rotor's mean-u_x constraints; the rotor's is the
// load), M^ (moment amplitude; its row is the target amplitude or M^ = given).
//
// The rooms (fem/planar/src):
//   planar_model.cpp    constructor, the staged solve run() and finish(), solve_normal_contact
//   mesh.cpp            the strip mesh, contact pairs, trace polynomials
//   dofs.cpp            DoFs, constraints, the extra unknowns, the sparsity pattern
//   bulk.cpp            the bulk operator, the assembly driver and the extra rows
//   excitation.cpp      moment shape (eigenstress), the amplitude row, the excitation's power
//   layer.cpp           the layer models: Kelvin-Voigt continuum (viscous operator, dissipation check)
//   normal_contact.cpp  the point layer's force / the penalty, sub-segment integration of F_N
//   tangential.cpp      stick/slip on the interface nodes: assembly, upstream end, postprocessing
//   newton.cpp          Newton's method and its convergence measure
//   continuation.cpp    continuation in the coupling, eps_T and v_r; the speed-force curve
//   resonance.cpp       pseudo-arclength continuation in the frequency; the resonance curve
//   postprocess.cpp     stator harmonic, contact zones, F_N samples, the normal power balance
//   output.cpp          VTU output
//   direct_solver.cpp   UMFPACK / MUMPS
//   polynomials.cpp     roots of the trace polynomials
#pragma once

#include "direct_solver.h"
#include "materials.h"
#include "solve_state.h"

#include <usm/derived.hpp>
#include <usm/fem/planar.hpp>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <array>
#include <chrono>
#include <functional>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace dealii
{
class DynamicSparsityPattern;
}

namespace usm::fem::planar
{
using namespace dealii;

inline void require(bool condition, const std::string &message)
{
  if (!condition)
    throw std::runtime_error(message);
}

class PlanarModel
{
public:
  PlanarModel(const Scene &scene, const SolveOptions &options);
  NormalContactResult run();

private:
  // mesh (mesh.cpp)
  void make_grid();
  void find_contact_pairs(); ///< contact_pairs, mid_cells, rotor_bottom_cells (after the DoFs)
  std::vector<double>        x_vertices, z_stator_vertices; ///< as make_grid used them
  // dofs and constraints (dofs.cpp)
  void setup_system();
  void number_dofs();
  void make_constraints();
  void make_sparsity_pattern();
  /// Residual R(U) and, if jacobian, J = dR/dU (semi-smooth where the contact set changes), in
  /// the solve state `now`; returns what the assembly finds at U besides R and J.
  AssemblyResults assemble(bool jacobian);
  void assemble_bulk(bool jacobian);
  void assemble_normal_contact(bool jacobian);
  /// The replicated terms (the viscous layer, the w_r0 and lambda_xr rows); their Jacobian if
  /// jacobian_here (this process adds it: the first one, in an assembly with the Jacobian)
  void assemble_extra_rows(bool jacobian_here);
  StatorHarmonic assemble_amplitude_row(bool jacobian_here); ///< the row of M^ (replicated); returns A1, B1
  /// The stator mid-plane's first harmonic and, per mid cell, its rows dA1/dU_j (ca), dB1/dU_j (sa)
  struct HarmonicRows
  {
    std::vector<std::vector<double>> ca, sa;
    StatorHarmonic                   harmonic;
  };
  HarmonicRows stator_harmonic_rows() const;
  bool newton(const std::string &stage);
  double residual_measure() const; ///< relative residual of the last assembly (per body, see newton)
  /// max_i |R_i| / sum_j |J_ij u_j| of the last assembly with the Jacobian (the parts of all
  /// processes): near machine epsilon the residual is the round-off of its own terms
  double residual_round_off_ratio() const;
  void postprocess(const StatorHarmonic &harmonic);
  /// mid-plane mean, harmonic, peak; flexible rotor's harmonic; returns the mean
  double postprocess_stator(const StatorHarmonic &harmonic);
  void postprocess_contact(double stator_mean);
  void output_results() const;

  // model switches
  bool continuum() const { return scene.fem->layer_model == "continuum"; }
  bool flexible() const { return !scene.motor.rotor.rigid; } ///< rotor strip meshed
  bool upper_mesh() const { return continuum() || flexible(); } ///< the contact's upper side is a mesh
  double moment_shape(double x) const; ///< M~(x)/M^
  /// Under mpirun each process assembles a contiguous block of the bulk cells and contact pairs
  bool mine(std::size_t i, std::size_t count) const { return i * n_proc / count == rank; }

  /// Trace polynomials of u_z on the stator top (eta = 1) and the upper cell's bottom (eta = 0).
  struct Trace
  {
    FullMatrix<double> P; ///< monomial coefficient m of u_z trace, per cell dof
  };
  Trace make_trace(double eta, unsigned int component = 1) const;
  std::vector<double> coefficients(const Trace &tr, const Vector<double> &u_cell) const;
  /// The trace polynomial tr of the current solution on a cell
  std::vector<double> cell_trace(const DoFHandler<2>::active_cell_iterator &cell, const Trace &tr) const;
  void basis_at(const Trace &tr, double t, std::vector<double> &val, std::vector<double> &dval) const;

  const Scene      &scene;
  const SolveOptions opts;
  const Derived      d;
  const int          degree;
  const bool         plane_stress;
  const unsigned int n_proc, rank; ///< MPI processes and this one's rank

  Triangulation<2>          triangulation;
  FESystem<2>               fe;
  DoFHandler<2>             dof_handler;
  AffineConstraints<double> constraints;
  SparsityPattern           sparsity;
  SparseMatrix<double>      jacobian_matrix;
  DirectSolver              linear_solver;
  Vector<double>            solution, residual;

  types::global_dof_index n_dofs = 0, i_wr = 0, i_lx = 0, i_M = 0, i_rx = 0, n_total = 0;

  std::vector<std::pair<DoFHandler<2>::active_cell_iterator, DoFHandler<2>::active_cell_iterator>>
                                                   contact_pairs; ///< stator cell, upper cell (continuum)
  std::vector<DoFHandler<2>::active_cell_iterator> mid_cells;
  /// flexible rotor: its bottom row of cells, in the order of contact_pairs (the same x-ranges)
  std::vector<DoFHandler<2>::active_cell_iterator> rotor_bottom_cells;
  /// u_z (component 1) or u_x (0) trace polynomial of the rotor's bottom under contact pair p
  std::vector<double> rotor_bottom_trace(std::size_t p, unsigned int component) const;
  double                                           eta_mid = 1;

  Trace tr_top, tr_bottom, tr_mid;   ///< u_z traces
  Trace trx_top, trx_bottom;         ///< u_x traces (tangential contact)

  /// The contact face pair p at the current solution: local dof list (stator cell dofs, then the
  /// layer cell's or w_r0), u_z trace polynomials, compression c = u_z(stator) - u_z(upper) and
  /// normal force polynomial f on the sub-segments where the pair is in contact.
  struct PairState
  {
    std::size_t                          pair;
    std::vector<types::global_dof_index> l;
    std::vector<double>                  cs, cu, cc, ff;
    double                               x0, dx;
  };
  std::vector<types::global_dof_index> pair_dofs(std::size_t p) const; ///< stator cell, then upper cell or w_r0
  /// A cell's dofs and the extra unknowns its bulk terms couple to: stator (lambda_x, M^), rotor
  /// (lambda_xr; the top row also w_r0), layer none.
  std::vector<types::global_dof_index> cell_dofs(const DoFHandler<2>::active_cell_iterator &cell,
                                                 const std::vector<types::global_dof_index> &idx) const;
  PairState pair_state(std::size_t p) const;
  /// Rows dc/dU (phi) and d(dc/dx)/dU (dphi) over ps.l at t.
  void compression_rows(const PairState &ps, double t, std::vector<double> &phi, std::vector<double> &dphi) const;
  /// dF_N/dU_j from the compression rows (penalty, or eq. (40) for the point layer).
  double force_row(const PairState &ps, unsigned int j, const std::vector<double> &phi,
                   const std::vector<double> &dphi) const;
  /// Rows of Q = -v_w u_x(stator top) - v_d u_x(layer bottom) and of dQ/dx over ps.l at t.
  void kinematic_rows(const PairState &ps, double t, std::vector<double> &q, std::vector<double> &dq) const;
  double pair_dot(const PairState &ps, const std::vector<double> &row) const; ///< row . U over ps.l
  /// F_N at t and dF_N/dU over ps.l; false (F = 0) out of contact.
  bool normal_force_at(const PairState &ps, double t, double &F, std::vector<double> &dF) const;

  // Tangential contact (stage 3, formulation §5): an elastic slip g carried by the layer
  // material on the interface nodes (the GL support points of the stator top), upwind from the
  // entry C towards the exit B, v_d dg/dx = v_rel - xi, with Coulomb return mapping. For the
  // point layer g is the layer tip displacement u_c and F_T = k_x u_c + d_x v_d u_c' (eq. 49);
  // for the continuum F_T = eps_T g and the layer bottom's own u_x enters v_rel.
  struct InterfaceNode
  {
    std::size_t  pair;         ///< contact pair containing [x, x_up]
    double       t, t_up, x;   ///< local coordinates of the node and its upstream neighbour
    double       weight;       ///< Gauss-Lobatto weight of the node on the interface [m]
    unsigned int ux_stator, ux_layer; ///< local dof index of u_x at the node (stator top, layer bottom)
  };
  std::vector<InterfaceNode> nodes;
  types::global_dof_index    i_g0 = 0;
  double d_t = 0, mu = 0; ///< the layer's tangential damping (point layer) and the friction coefficient
  /// The slip rows' weight, in force units: k_t g times the node spacing compares with p lambda
  double slip_weight() const { return now.slip_penalty * scene.motor.wavelength_m / nodes.size(); }
  /// The upstream end of a node's segment: the next node, or the entry point C inside the segment
  /// when the contact starts there (sub-node accuracy); A = Q(x_e) - v_r x_e and its rows dA/dU
  /// over the pair (with the motion of x_e as the compression's root at C).
  struct UpstreamEnd
  {
    double              t = 1, A = 0;
    bool                entry = false;
    std::vector<double> dA;
    /// stick resumes at t inside the segment after the material slipped from t_slip (the next
    /// node or C) with F_T = slip_sign mu F_N (resume_stick); then g (g at t) and dA include the
    /// slip path's dependence on U, and dg_up = dG/dg_up for G = g - A / v_d
    bool   resumed = false;
    double t_slip = 1, g = 0, dg_up = 1;
    int    slip_sign = 0;
  };
  UpstreamEnd upstream_end(const PairState &ps, const InterfaceNode &node) const;
  /// A stick node whose material arrives slipping at the upstream end ue (g_e: g there): the
  /// slip path (eq. 50 relaxed along the material, F linear) to where its stick trial meets
  /// mu F_N, stick from there; ue becomes that point. False (ue unchanged): no slip arrives.
  bool resume_stick(const PairState &ps, const InterfaceNode &node, double g_e, UpstreamEnd &ue) const;
  /// g at a slip node (sign s) whose material arrives at the upstream end ue still sticking, and its
  /// derivatives over ps.l and g_up
  struct StickThenSlip
  {
    double              t = 0, g = 0, dg_up = 0; ///< t: where the stick trial meets s mu F_N
    std::vector<double> dg;
  };
  /// v_rel of stick at t (g' = 0): Q(t) U - v_r, with the rows q, dq of kinematic_rows at t
  double stick_relative_velocity(const PairState &ps, double t, std::vector<double> &q, std::vector<double> &dq) const;
  /// d/dt of stick_relative_velocity at t: a central difference of 1e-7 in t, kept inside [0, 1]
  double stick_relative_velocity_slope(const PairState &ps, double t) const;
  /// The counterpart of resume_stick: stick from ue to the point where the stick trial meets the
  /// bound, then the slip path (eq. 50 relaxed along the material, F linear) to the node, so that g
  /// is continuous in U where the node's stick margin passes through zero. False (out unchanged):
  /// the material arrives slipping, or the layer is undamped (no path memory).
  bool stick_then_slip(const PairState &ps, const InterfaceNode &node, const UpstreamEnd &ue, double g_up, int s,
                       StickThenSlip &out) const;
  double excitation_power() const;    ///< power of the travelling eigenstress on the stator [W per wavelength]
  void make_interface_nodes();
  /// The node equations and F_T (replicated: their Jacobian if jacobian_here); the node states, int F_T
  /// and its power on the stator into out
  void assemble_tangential(bool jacobian_here, AssemblyResults &out);
  /// The node equations for g (stick: the recurrence of eq. (48); slip: eq. (50) relaxed along the
  /// material path) and the node states
  void assemble_node_equations(bool jacobian, std::vector<NodeState> &node_states);
  /// The node equation of node j out of contact (F_T = 0): g relaxed freely from the upstream node,
  /// or from the exit B inside the segment; its residual and Jacobian rows into r, A (local: ps.l,
  /// then g_j, g_up)
  void free_relaxation_row(const PairState &ps, const InterfaceNode &node, std::size_t j, FullMatrix<double> &A,
                           Vector<double> &r) const;
  /// F_T on the bodies, integrated on the sub-segments of each node's segment (the transitions
  /// inside them into out.node_states, the integrals into out)
  void assemble_tangential_force(bool jacobian, AssemblyResults &out);
  /// The Jacobian's Leibniz terms of a sub-segment [ends] of F_T's integral whose ends lie at a root
  /// of the compression (c_roots); force_at(t): F_T there
  void add_zone_end_terms(const PairState &ps, const std::array<double, 2> &ends, const std::vector<double> &c_roots,
                          const std::function<double(double)> &force_at, FullMatrix<double> &A) const;
  /// The stick trial T(t) = k_t (g_e + (Q(t) - v_r x - A_e) / v_d) + d_t (Q'(t) - v_r) on a node's
  /// segment from its upstream end ue (g_e: g there); leaves the kinematic rows at t in q, dq
  double stick_trial(const PairState &ps, const UpstreamEnd &ue, double g_e, double t, std::vector<double> &q,
                     std::vector<double> &dq) const;
  /// The integration cuts of node j's segment in (t, t_up): roots of c, of f (point layer) and the
  /// kinks of F_T (where T meets +-mu F_N; there the node's x_transition)
  std::vector<double> tangential_cuts(std::size_t j, const PairState &ps, const UpstreamEnd &ue, double g_e,
                                      std::vector<NodeState> &node_states) const;
  /// The tangential results from an assembly at the converged solution
  void postprocess_tangential(const AssemblyResults &at);
  /// Subzones and transition points of the main zone from the node states
  void postprocess_subzones(const std::vector<NodeState> &node_states);

public:
  /// The Jacobian against the residual's difference quotient at the current solution: defect
  /// |R(U + h d) - R(U) - h J d| / (h |J d|) for a direction d (constraints applied to it) and
  /// its worst row. The solution is left unchanged and assembled again.
  struct JacobianCheck
  {
    double                  step = 0, defect = 0, worst_defect = 0, worst_Jd = 0;
    types::global_dof_index worst_row = 0;
    std::string             worst_kind; ///< stator, layer, rotor, g (node equation), w_r0, lambda_x, M, lambda_xr
    double                  watched_defect = 0; ///< the defect's component in row `watch` (not divided by step)
  };
  JacobianCheck check_jacobian(Vector<double> direction, double step,
                               types::global_dof_index watch = numbers::invalid_dof_index);
  /// Per contact pair (in x order): the stator top face's x-range and the upper body's bottom face's
  /// (NaN, NaN for the rigid rotor without a layer mesh): {x0_s, x1_s, x0_u, x1_u}
  std::vector<std::array<double, 4>> contact_pair_x_ranges() const;
  std::size_t                        mid_plane_cells() const { return mid_cells.size(); }
  double                             mid_plane_eta() const { return eta_mid; }
  /// The mesh's vertex x's (N + 1, sorted, -L/2 .. L/2) and the stator's vertex z's (sorted, -h_s/2 ..
  /// h_s/2), uniform or graded (models.fem.contact_half_cell_fraction, stator_top_cell_ratio), the
  /// x's then graded towards the foci models.fem.x_focus_m
  static std::vector<double> vertex_xs(const Scene &scene);
  static std::vector<double> uniform_or_graded_vertex_xs(const Scene &scene); ///< vertex_xs without the foci
  static std::vector<double> stator_vertex_zs(const Scene &scene);
  std::string   unknown_kind(types::global_dof_index i) const;
  /// Dissipation per cycle of the bonded KV layer carrying a prescribed traveling field.
  LayerDissipation layer_dissipation();
  /// Continuation in v_r from the current converged state (speed-force curves).
  bool solve_at_speed(double v_r);
  const NormalContactResult &last_result() const { return result; }
  /// A converged state to come back to: the solution and the solve state it belongs to
  struct Checkpoint
  {
    Vector<double> solution;
    SolveState     state;
  };
  Checkpoint checkpoint() const { return {solution, now}; }
  void       restore(const Checkpoint &c) { solution = c.solution, now = c.state; }
  /// One direction of the pseudo-arclength trace of R(U, f) = 0 at fixed M^ (secant predictor,
  /// Keller's bordered corrector). Appends {f, amplitude, alpha, peak} per step. The arclength
  /// norm scales the unknowns with the stator harmonic `scale` (the operating point's: a trace
  /// must not depend on where another trace stopped). `stop_at_first_fold`: the trace ends at its
  /// first turning point (f, having moved in `direction`, reverses), its points up to there
  /// those of the whole trace.
  void trace_frequency(int direction, const StatorHarmonic &scale, double f_min, double f_max,
                       int max_steps, double step, std::vector<std::array<double, 4>> &points, std::string &end,
                       int &steps, bool stop_at_first_fold = false);
  void hold_moment() { now.fixed_moment = solution(i_M); }
  double frequency_hz() const { return now.v_w * d.k / (2 * M_PI); }
  StatorHarmonic stator_harmonic() const { return stator_harmonic_rows().harmonic; } ///< of the solution
  std::array<double, 4> branch_point()
  {
    result.samples.clear();
    result.zones.clear();
    const StatorHarmonic h = stator_harmonic();
    postprocess(h);
    return {{frequency_hz(), h.amplitude(), result.alpha, result.stator_peak_m}};
  }
  double surface_speed_estimate() const { return surface_speed_estimate(stator_harmonic()); }
private:
  double surface_speed_estimate(const StatorHarmonic &h) const
  { // peak stator surface speed (h_s/2) v_w k^2 w^ of a sinusoidal stator, eq. (12)
    return 0.5 * scene.motor.stator.height_m * now.v_w * d.k * d.k * h.amplitude();
  }
  // resonance (resonance.cpp): the frequency as an unknown
  void set_frequency(double f) { now.set_wave_speed(2 * M_PI * f / d.k); }
  /// dR/df by central differences (R is linear in v_w^2 and v_w: exact up to round-off)
  void frequency_derivative(double f, Vector<double> &Rf);
  /// The arclength's weighted inner product: the unknowns relative to u_ref2 (M^ left out), the
  /// frequency with weight w_f
  struct ArclengthNorm
  {
    double                  u_ref2, w_f;
    types::global_dof_index i_M;
    double dot(const Vector<double> &a, double af, const Vector<double> &b, double bf) const;
  };
  /// Keller's bordered corrector from the predictor (Xp, fp) with the tangent (tU, tf); true if
  /// converged, the corrected state in solution and fc; the harmonic of its last assembly in last
  bool correct_on_arclength(const ArclengthNorm &norm, const Vector<double> &Xp, double fp,
                            const Vector<double> &tU, double tf, double &fc, StatorHarmonic &last);

  /// The solve state the assembly reads: set by the stages of run() and the continuations (in a
  /// SolveStateScope where they put it back)
  SolveState now;

  double k_z_eff = 0, d_z_eff = 0, penalty = 0, kappa_x = 0, kappa_A = 0, kappa_amp = 0, preload_total = 0;
  std::vector<unsigned char> body_of_dof; ///< 0 stator, 1 layer, 2 rotor (per-body convergence measure)
  double kappa_xr = 0, kappa_wr = 0; ///< rotor mean-u_x multiplier weight; rotor mean-u_z row weight
  /// Kelvin-Voigt layer (continuum): V = theta K_l P with the discrete material velocity
  /// u_dot = P u, P = v_d M_L^-1 C_x (formulation §5); linear and constant, so built once
  SparsityPattern      viscous_sparsity, layer_sparsity, derivative_sparsity;
  SparseMatrix<double> viscous_matrix, material_derivative; ///< V = theta K_l P and P (without v_d)
  bool                 have_viscous = false;
  void make_viscous_operator(DynamicSparsityPattern &dsp);

  NormalContactResult result;
  double t_assemble = 0, t_solve = 0;
  std::chrono::steady_clock::time_point t_start = std::chrono::steady_clock::now();
  void finish(bool ok);
  /// The start of the contact solve: stator moved by -p/k_s, rotor from the Winkler estimate
  void initial_contact_state();
  /// Continuation in d_z from the elastic layer (damping_scale 0) to its value; true if converged
  bool continue_damping();
  bool continue_coupling(double target);
  /// Stick/slip decoupled (coupling 0), then by continuation in the coupling up to its value in
  /// `now`, which is kept; true if converged
  bool solve_decoupled_then_coupled(const std::string &stage);
  /// Stick/slip at the current speed from `start`, first decoupled, then by continuation in the
  /// coupling (the fallback when Newton from a neighbouring speed fails); true if converged.
  bool restart_decoupled(const Vector<double> &start);
  /// Coupled stick/slip from `start` by continuation in the continuum layer's tangential penalty
  /// (from a soft one up to its value); the last fallback. True if converged.
  bool continue_tangential_penalty(const Vector<double> &start);
};

/// The slip path of the point layer's material (eq. 50 relaxed along the material; eq. 53's
/// relaxation length ell = |v_d| d_t / k_t): k_t g + d_t v_d dg/dx = F_T = s mu F_N with F_N linear
/// along a path of length Delta, integrated exactly from g0 at its upstream end:
///   g = f1 (1 - beta) + f0 (beta - E) + g0 E,  E = exp(-Delta / ell),  beta = ell / Delta (1 - E),
/// with f = s mu F_N / k_t at the upstream end (f0) and at the path's end (f1). Limits: ell = 0 (no
/// dashpot, no memory) g = f1; Delta = 0: g = g0.
struct RelaxedSlip
{
  double g = 0, E = 0, beta = 0;
  double dg_dDelta = 0; ///< at fixed f0, f1, g0
};
RelaxedSlip relaxed_slip(double Delta, double ell, double f0, double f1, double g0);
} // namespace usm::fem::planar
