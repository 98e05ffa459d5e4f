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
#include <usm/derived.hpp>
#include <usm/fem/planar.hpp>
#include <usm/results.hpp>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/base/mpi.h>
#include <deal.II/lac/petsc_solver.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>

namespace usm::fem
{
namespace
{
using namespace dealii;

void require(bool condition, const std::string &message)
{
  if (!condition)
    throw std::runtime_error(message);
}

constexpr types::material_id stator_id = 0, layer_id = 1, rotor_id = 2;
// boundary ids: stator left/right/bottom/top, layer left/right/bottom/top
constexpr types::boundary_id s_left = 0, s_right = 1, s_bottom = 2, s_top = 3;
constexpr types::boundary_id l_left = 10, l_right = 11, l_bottom = 12, l_top = 13;

struct Elastic
{
  double lambda, mu, width, rho_v2; ///< Lame constants (plane condition applied), b, rho v^2
  /// b C : a : e, the stiffness form per unit area (width b out of plane)
  double stiffness(const SymmetricTensor<2, 2> &a, const SymmetricTensor<2, 2> &e) const
  {
    return width * (lambda * trace(a) * trace(e) + 2 * mu * (a * e));
  }
};

Elastic elastic(double E, double nu, double width, double rho, double v, bool plane_stress)
{
  const double mu  = E / (2 * (1 + nu));
  double       lam = E * nu / ((1 + nu) * (1 - 2 * nu));
  if (plane_stress)
    lam = 2 * lam * mu / (lam + 2 * mu);
  return {lam, mu, width, rho * v * v};
}

/// Real roots of a polynomial (monomial coefficients) in the open interval (0, 1).
std::vector<double> roots_in_unit_interval(const std::vector<double> &c)
{
  auto eval = [&](double t) {
    double v = 0;
    for (std::size_t m = c.size(); m-- > 0;)
      v = v * t + c[m];
    return v;
  };
  double scale = 0;
  for (double x : c)
    scale = std::max(scale, std::abs(x));
  std::vector<double> r;
  if (scale == 0)
    return r;
  constexpr int n = 64;
  double        t0 = 0, f0 = eval(0);
  for (int i = 1; i <= n; ++i)
  {
    const double t1 = double(i) / n, f1 = eval(t1);
    if ((f0 < 0 && f1 > 0) || (f0 > 0 && f1 < 0))
    {
      double a = t0, b = t1, fa = f0;
      for (int it = 0; it < 100 && b - a > 1e-15; ++it)
      {
        const double m = 0.5 * (a + b), fm = eval(m);
        if ((fm < 0) == (fa < 0))
          a = m, fa = fm;
        else
          b = m;
      }
      const double root = 0.5 * (a + b);
      if (root > 1e-13 && root < 1 - 1e-13)
        r.push_back(root);
    }
    else if (f1 == 0 && i < n)
      r.push_back(t1);
    t0 = t1, f0 = f1;
  }
  return r;
}

double poly(const std::vector<double> &c, double t)
{
  double v = 0;
  for (std::size_t m = c.size(); m-- > 0;)
    v = v * t + c[m];
  return v;
}
double dpoly(const std::vector<double> &c, double t)
{
  double v = 0;
  for (std::size_t m = c.size(); m-- > 1;)
    v = v * t + m * c[m];
  return v;
}

/// The MPI processes and this one's rank (a library user that never initialised MPI runs as one).
unsigned int n_processes()
{
  return Utilities::MPI::job_supports_mpi() ? Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) : 1;
}
unsigned int process_rank()
{
  return Utilities::MPI::job_supports_mpi() ? Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) : 0;
}

/// Sparse direct solve of the Jacobian: UMFPACK in one process; under mpirun each process holds
/// its part of the Jacobian (the bulk cells and contact pairs it assembled, see PlanarModel::
/// assemble), the parts are added into a PETSc MPI matrix (rows in contiguous blocks, PETSc sends
/// the off-process rows to their owners) and MUMPS solves in parallel (the Jacobian is
/// nonsymmetric: K - v^2 M_x).
class DirectSolver
{
public:
  DirectSolver()
    : n_proc(n_processes())
    , rank(process_rank())
  {}
  void factorize(const SparseMatrix<double> &J)
  {
    if (n_proc == 1)
    {
      umfpack.initialize(J);
      return;
    }
    const types::global_dof_index n = J.m();
    if (!A || owned.size() != n)
    {
      owned = IndexSet(n);
      owned.add_range(n * rank / n_proc, n * (rank + 1) / n_proc);
      A = std::make_unique<PETScWrappers::MPI::SparseMatrix>(); // PETSc objects only under MPI
      A->reinit(owned, owned, J.get_sparsity_pattern(), MPI_COMM_WORLD);
    }
    *A = 0;
    std::vector<PETScWrappers::MatrixBase::size_type> cols;
    std::vector<PetscScalar>                         vals;
    for (types::global_dof_index i = 0; i < n; ++i)
    {
      cols.clear(), vals.clear();
      for (auto it = J.begin(i); it != J.end(i); ++it)
        if (it->value() != 0)
          cols.push_back(it->column()), vals.push_back(it->value());
      if (!cols.empty())
        A->add(i, cols, vals);
    }
    A->compress(VectorOperation::add);
  }
  void solve(Vector<double> &x) // in place: right-hand side in, solution out
  {
    if (n_proc == 1)
    {
      umfpack.solve(x);
      return;
    }
    PETScWrappers::MPI::Vector b(owned, MPI_COMM_WORLD), y(owned, MPI_COMM_WORLD);
    for (const auto i : owned)
      b(i) = x(i);
    b.compress(VectorOperation::insert);
    SolverControl                     control(1, 0);
    PETScWrappers::SparseDirectMUMPS mumps(control, MPI_COMM_WORLD);
    mumps.solve(*A, y, b);
    x = Vector<double>(y); // gathered on every process
  }

private:
  const unsigned int               n_proc, rank;
  SparseDirectUMFPACK              umfpack;
  IndexSet                         owned;
  std::unique_ptr<PETScWrappers::MPI::SparseMatrix> A;
};

SolveOptions quiet_unless_writer(SolveOptions o)
{
  o.verbose = o.verbose && is_writer();
  return o;
}

class PlanarModel
{
public:
  PlanarModel(const Scene &scene, const SolveOptions &options);
  NormalContactResult run();

private:
  void make_grid();
  void setup_system();
  /// Residual R(U) and, if jacobian, J = dR/dU (semi-smooth where the contact set changes).
  void assemble(bool jacobian);
  bool newton(const std::string &stage);
  double residual_measure(); ///< relative residual of the last assembly (per body, see newton)
  void postprocess();
  void output_results() const;

  // model switches
  bool continuum() const { return scene.fem->layer_model == "continuum"; }
  bool flexible() const { return !scene.motor.rotor.rigid; } ///< rotor strip meshed
  bool upper_mesh() const { return continuum() || flexible(); } ///< the contact's upper side is a mesh
  double moment_shape(double x) const; ///< M~(x)/M^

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
                                                 const std::vector<types::global_dof_index> &idx) const
  {
    auto l = idx;
    if (cell->material_id() == stator_id)
      l.insert(l.end(), {i_lx, i_M});
    else if (cell->material_id() == rotor_id)
    {
      l.push_back(i_rx);
      if (cell->face(3)->at_boundary()) // the top row: foundation about w_r0 and w_r0's own row
        l.push_back(i_wr);
    }
    return l;
  }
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
  bool   tangential_on = false;  ///< false: g = 0 (the normal problem alone)
  double coupling_scale = 1.0;   ///< F_T on the bodies (0: the paper's decoupling, eq. 36 without F_T')
  double k_t = 0, d_t = 0, mu = 0, w_g = 0;
  void   set_slip_penalty(double k) // and the slip rows' weight, in force units: k_t g times the
  {                                 // node spacing compares with p lambda
    k_t = k, w_g = k * scene.motor.wavelength_m / nodes.size();
  }
  double v_r_now = 0, v_d_now = 0, v_w_now = 0; ///< current rotor, layer and wave speeds (continuation)
  std::optional<double> fixed_moment;            ///< resonance: M^ held fixed, the frequency varies
  struct NodeState
  {
    int    state = 0; ///< 0 out of contact, 1 stick, 2 slip with F_T > 0, 3 slip with F_T < 0
    double F_N = 0, F_T = 0, v_rel = 0, margin = 0; ///< margin = mu F_N - |F_T trial|
    int    sign = 0;
    double x_transition = NAN; ///< stick/slip change inside [x, x_up] when the states differ (NaN: none)
  };
  /// The upstream end of a node's segment: the next node, or the entry point C inside the segment
  /// when the contact starts there (sub-node accuracy); A = Q(x_e) - v_r x_e and its rows dA/dU
  /// over the pair (with the motion of x_e as the compression's root at C).
  struct UpstreamEnd
  {
    double              t = 1, A = 0;
    bool                entry = false;
    std::vector<double> dA;
  };
  UpstreamEnd upstream_end(const PairState &ps, const InterfaceNode &node) const;
  mutable std::vector<NodeState> node_states;
  double tangential_integral = 0; ///< int F_T dx over the wavelength, sub-segment exact [N]
  double tangential_stator_power = 0; ///< int F_T (-v_w du_x/dx)(stator top) dx, sub-segment exact [W]
  double excitation_power() const;    ///< power of the travelling eigenstress on the stator [W per wavelength]
  void make_interface_nodes();
  void assemble_tangential(bool jacobian);
  bool jacobian_here = true; ///< this process adds the Jacobian of the replicated terms (the first one)
  void postprocess_tangential();

public:
  /// Dissipation per cycle of the bonded KV layer carrying a prescribed traveling field.
  LayerDissipation layer_dissipation();
  /// Continuation in v_r from the current converged state (speed-force curves).
  bool solve_at_speed(double v_r);
  const NormalContactResult &last_result() const { return result; }
  struct Checkpoint
  {
    Vector<double> solution;
    double         rotor_speed, wave_speed;
  };
  Checkpoint checkpoint() const { return {solution, v_r_now, v_w_now}; }
  void       restore(const Checkpoint &c)
  {
    solution = c.solution, v_r_now = c.rotor_speed, v_w_now = c.wave_speed, v_d_now = v_r_now - v_w_now;
  }
  /// One direction of the pseudo-arclength trace of R(U, f) = 0 at fixed M^ (secant predictor,
  /// Keller's bordered corrector). Appends {f, amplitude, alpha, peak} per step.
  void trace_frequency(int direction, double f_min, double f_max, int max_steps, double step,
                       std::vector<std::array<double, 4>> &points, std::string &end, int &steps);
  void hold_moment() { fixed_moment = solution(i_M); }
  double frequency_hz() const { return v_w_now * d.k / (2 * M_PI); }
  std::array<double, 4> branch_point()
  {
    result.samples.clear();
    result.zones.clear();
    postprocess();
    return {{frequency_hz(), std::hypot(A1, B1), result.alpha, result.stator_peak_m}};
  }
  double surface_speed_estimate() const
  { // peak stator surface speed (h_s/2) v_w k^2 w^ of a sinusoidal stator, eq. (12)
    return 0.5 * scene.motor.stator.height_m * v_w_now * d.k * d.k * std::hypot(A1, B1);
  }
private:

  // current physical switches (continuation)
  double damping_scale = 1.0; ///< d_z multiplier during continuation from the elastic state
  bool   contact_on = true;
  bool   amplitude_linear = false; ///< first solve: target on A_1 (linear) instead of |A_1, B_1|

  double k_z_eff = 0, d_z_eff = 0, penalty = 0, kappa_x = 0, kappa_A = 0, kappa_amp = 0, preload_total = 0;
  double A1 = 0, B1 = 0;
  double residual_scale = 1;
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
  bool continue_coupling(double target);
  /// Stick/slip at the current speed from `start`, first decoupled, then by continuation in the
  /// coupling (the fallback when Newton from a neighbouring speed fails); true if converged.
  bool restart_decoupled(const Vector<double> &start);
  /// Coupled stick/slip from `start` by continuation in the continuum layer's tangential penalty
  /// (from a soft one up to its value); the last fallback. True if converged.
  bool continue_tangential_penalty(const Vector<double> &start);
};

PlanarModel::PlanarModel(const Scene &scene_, const SolveOptions &options)
  : scene(scene_)
  , opts(quiet_unless_writer(options))
  , d(derive(scene_))
  , degree(scene_.fem->degree)
  , plane_stress(scene_.fem->plane_condition == "stress")
  , fe(FE_Q<2>(scene_.fem->degree), 2)
{
  const auto &m = scene.motor;
  if (flexible())
  { // the rotor material flows with v_d: convected inertia -rho_r v_d^2 (dx u, dx w), eq. (37)'s
    // (1 - v_r/v_w)^2 factor; elliptic only below the rotor's shear wave speed
    const double G_r = m.rotor.youngs_modulus_pa / (2 * (1 + m.rotor.poisson_ratio));
    const double c_r = std::sqrt(G_r / m.rotor.density_kg_m3);
    require(std::abs(d.v_d) < c_r,
            fmt::format("usm-fem: flexible rotor refused: |v_d| = {:.1f} m/s exceeds the rotor's shear wave speed "
                        "{:.1f} m/s (the steady problem is hyperbolic there); set motor.rotor.rigid=true",
                        std::abs(d.v_d), c_r));
    require(scene.fem->rotor_cells_through_height > 0,
            "usm-fem: a flexible rotor needs models.fem.rotor_cells_through_height > 0");
    kappa_xr = m.rotor.youngs_modulus_pa * m.rotor.width_m / (m.wavelength_m * m.rotor.height_m);
    kappa_wr = m.rotor.youngs_modulus_pa * m.rotor.width_m / m.wavelength_m;
  }
  require(m.stator.loss_factor == 0, ("usm-fem: stator loss factor eta_s > 0 (eq. 24) is not implemented; set "
                         "motor.stator.loss_factor=0"));
  if (scene.fem->layer_inertia)
  {
    require(continuum(), "usm-fem: models.fem.layer_inertia needs models.fem.layer_model=continuum");
    // steady convected inertia -rho v_d^2 (dx u, dx w) makes the layer equations hyperbolic when
    // |v_d| exceeds the shear wave speed: no steady solution of this elliptic formulation then
    const double c_s = std::sqrt(d.shear_modulus_c / m.layer.density_kg_m3);
    require(std::abs(d.v_d) < c_s,
            fmt::format("usm-fem: layer inertia refused: |v_d| = {:.1f} m/s exceeds the layer's shear wave speed "
                        "sqrt(G_c/rho_c) = {:.1f} m/s (the steady problem is hyperbolic there); set "
                        "models.fem.layer_inertia=false (massless layer, T_c = 0 as in the paper)",
                        std::abs(d.v_d), c_s));
  }
  const int N = scene.fem->cells_per_wavelength;
  if (scene.operating_point.excitation == Excitation::square_wave)
    require(N % 4 == 0, ("usm-fem: the square-wave moment (eq. 22) jumps at x = +-lambda/4; "
                                       "models.fem.cells_per_wavelength must be a multiple of 4"));
  k_z_eff = d.k_z;
  d_z_eff = d.d_z;
  penalty = scene.fem->normal_penalty_factor * d.k_z; // eps_N in units of s E_c / h_c
  preload_total = d.p * m.wavelength_m;
  kappa_x = m.stator.effective_modulus_pa() * m.stator.width_m / (m.wavelength_m * m.stator.height_m);
  kappa_A = m.stator.effective_modulus_pa() * m.stator.width_m;
  // amplitude row weight: the contact stiffness over a wavelength (N/m), so that the curvature
  // of |A1, B1| at B1 = 0 does not dominate the line search merit for very stiff stators
  kappa_amp = std::min(kappa_A, d.k_z * m.wavelength_m);
  contact_on = opts.contact;
  v_r_now    = d.v_r;
  v_d_now    = d.v_d;
  v_w_now    = d.v_w;
  mu         = m.friction_coefficient;
  coupling_scale = scene.fem->tangential_coupling ? 1.0 : 0.0;
  if (continuum())
  { // eps_T in units of the layer's own shear stiffness s G_c / h_c; the layer's damping is in the bulk
    k_t = scene.fem->tangential_penalty_factor * m.contact_width_m * d.shear_modulus_c / m.layer.height_m;
    d_t = 0.0;
  }
  else
  { // the paper's point Kelvin-Voigt layer, eq. (49)
    k_t = d.k_x;
    d_t = d.d_x;
  }
  if (opts.tangential)
    require(k_t > 0, "usm-fem: tangential contact needs a positive tangential stiffness "
                     "(motor.layer.tangential_stiffness_factor / models.fem.tangential_penalty_factor)");
}

double PlanarModel::moment_shape(const double x) const
{
  if (scene.operating_point.excitation == Excitation::first_harmonic)
    return std::cos(d.k * x);
  // eq. (22) on one wavelength: +M^ for |x~| < lambda/4, -M^ elsewhere
  return std::abs(x) < 0.25 * scene.motor.wavelength_m ? 1.0 : -1.0;
}

void PlanarModel::make_grid()
{
  const auto  &m  = scene.motor;
  const int    N  = scene.fem->cells_per_wavelength;
  const int    Ms = scene.fem->stator_cells_through_height;
  const int    Mc = continuum() ? scene.fem->layer_cells_through_height : 0;
  const double L = m.wavelength_m, hs = m.stator.height_m, hc = m.layer.height_m;

  std::vector<Point<2>>    vertices;
  std::vector<CellData<2>> cells;
  // a block of rows x N cells; on_previous: its bottom row of vertices is the previous block's top
  // (the layer bonded to the flexible rotor), otherwise it has vertices of its own
  auto add_block = [&](double z0, double z1, int rows, types::material_id mat, bool on_previous) {
    const unsigned int base = on_previous ? vertices.size() - (N + 1) : vertices.size();
    for (int j = on_previous ? 1 : 0; j <= rows; ++j)
      for (int i = 0; i <= N; ++i)
        vertices.emplace_back(-0.5 * L + L * i / N, z0 + (z1 - z0) * j / rows);
    for (int j = 0; j < rows; ++j)
      for (int i = 0; i < N; ++i)
      {
        CellData<2> c;
        c.vertices[0] = base + j * (N + 1) + i;
        c.vertices[1] = c.vertices[0] + 1;
        c.vertices[2] = c.vertices[0] + N + 1;
        c.vertices[3] = c.vertices[2] + 1;
        c.material_id = mat;
        cells.push_back(c);
      }
  };
  add_block(-0.5 * hs, 0.5 * hs, Ms, stator_id, false);
  if (Mc > 0) // own vertices: no continuity across the contact interface
    add_block(0.5 * hs, 0.5 * hs + hc, Mc, layer_id, false);
  if (flexible()) // the point layer's height is not meshed: the rotor's bottom sits at h_s/2 + h_c
    add_block(0.5 * hs + hc, 0.5 * hs + hc + m.rotor.height_m, scene.fem->rotor_cells_through_height, rotor_id,
              Mc > 0);
  triangulation.create_triangulation(vertices, cells, SubCellData());

  const double tol = 1e-9 * L;
  for (const auto &cell : triangulation.active_cell_iterators())
    for (unsigned int f = 0; f < 4; ++f)
      if (cell->face(f)->at_boundary())
      {
        const bool s = cell->material_id() == stator_id;
        const auto c = cell->face(f)->center();
        types::boundary_id b;
        if (std::abs(c[0] + 0.5 * L) < tol)
          b = s ? s_left : l_left;
        else if (std::abs(c[0] - 0.5 * L) < tol)
          b = s ? s_right : l_right;
        else if (f == 2)
          b = s ? s_bottom : l_bottom;
        else
          b = s ? s_top : l_top;
        cell->face(f)->set_boundary_id(b);
      }
}

PlanarModel::Trace PlanarModel::make_trace(const double eta, const unsigned int component) const
{
  // u_z (or u_x) trace on the line eta = const of the reference cell, as monomials in xi; exact, since
  // the trace of FE_Q(p) is a polynomial of degree p in xi.
  const unsigned int n = degree + 1, nd = fe.n_dofs_per_cell();
  FullMatrix<double> V(n, n), T(n, nd);
  for (unsigned int k = 0; k < n; ++k)
  {
    const double t = double(k) / degree;
    for (unsigned int m = 0; m < n; ++m)
      V(k, m) = std::pow(t, m);
    for (unsigned int j = 0; j < nd; ++j)
      T(k, j) = fe.shape_value_component(j, Point<2>(t, eta), component);
  }
  FullMatrix<double> Vi(n, n);
  Vi.invert(V);
  Trace tr;
  tr.P.reinit(n, nd);
  Vi.mmult(tr.P, T);
  return tr;
}

std::vector<double> PlanarModel::coefficients(const Trace &tr, const Vector<double> &u) const
{
  std::vector<double> c(tr.P.m(), 0.0);
  for (unsigned int m = 0; m < tr.P.m(); ++m)
    for (unsigned int j = 0; j < tr.P.n(); ++j)
      c[m] += tr.P(m, j) * u[j];
  return c;
}

void PlanarModel::basis_at(const Trace &tr, const double t, std::vector<double> &val,
                           std::vector<double> &dval) const
{
  val.assign(tr.P.n(), 0.0);
  dval.assign(tr.P.n(), 0.0);
  for (unsigned int j = 0; j < tr.P.n(); ++j)
  {
    double v = 0, dv = 0;
    for (unsigned int m = tr.P.m(); m-- > 0;)
    {
      v = v * t + tr.P(m, j);
      if (m > 0)
        dv = dv * t + m * tr.P(m, j);
    }
    val[j] = v, dval[j] = dv;
  }
}

std::vector<double> PlanarModel::cell_trace(const DoFHandler<2>::active_cell_iterator &cell, const Trace &tr) const
{
  std::vector<types::global_dof_index> idx(fe.n_dofs_per_cell());
  cell->get_dof_indices(idx);
  Vector<double> u_cell(idx.size());
  for (unsigned int j = 0; j < idx.size(); ++j)
    u_cell[j] = solution(idx[j]);
  return coefficients(tr, u_cell);
}

std::vector<double> PlanarModel::rotor_bottom_trace(const std::size_t p, const unsigned int component) const
{
  return cell_trace(rotor_bottom_cells[p], component == 1 ? tr_bottom : trx_bottom);
}

std::vector<types::global_dof_index> PlanarModel::pair_dofs(const std::size_t p) const
{
  const auto &[sc, uc] = contact_pairs[p];
  std::vector<types::global_dof_index> l(fe.n_dofs_per_cell()), idx(fe.n_dofs_per_cell());
  sc->get_dof_indices(l);
  if (upper_mesh())
  {
    uc->get_dof_indices(idx);
    l.insert(l.end(), idx.begin(), idx.end());
  }
  else
    l.push_back(i_wr);
  return l;
}

PlanarModel::PairState PlanarModel::pair_state(const std::size_t p) const
{
  const auto &sc = contact_pairs[p].first;
  const unsigned int nd = fe.n_dofs_per_cell();
  PairState ps;
  ps.pair = p;
  ps.x0   = sc->vertex(0)[0];
  ps.dx   = sc->vertex(1)[0] - ps.x0;
  ps.l = pair_dofs(p);
  Vector<double> u_cell(nd);
  for (unsigned int j = 0; j < nd; ++j)
    u_cell[j] = solution(ps.l[j]);
  ps.cs = coefficients(tr_top, u_cell);
  ps.cu.assign(degree + 1, 0.0);
  if (upper_mesh())
  {
    for (unsigned int j = 0; j < nd; ++j)
      u_cell[j] = solution(ps.l[nd + j]);
    ps.cu = coefficients(tr_bottom, u_cell);
  }
  else
    ps.cu[0] = solution(i_wr);
  ps.cc.resize(degree + 1);
  ps.ff.resize(degree + 1);
  const double dz_coef = damping_scale * d_z_eff;
  for (int k = 0; k <= degree; ++k)
  {
    ps.cc[k] = ps.cs[k] - ps.cu[k];
    // layer material derivative of the compression, eqs. (15), (47): -v_w w_s' - v_d w_u'
    const double ds = k < degree ? (k + 1) * ps.cs[k + 1] / ps.dx : 0.0;
    const double du = k < degree ? (k + 1) * ps.cu[k + 1] / ps.dx : 0.0;
    ps.ff[k] = continuum() ? penalty * ps.cc[k] : k_z_eff * ps.cc[k] + dz_coef * (-v_w_now * ds - v_d_now * du);
  }
  return ps;
}

void PlanarModel::compression_rows(const PairState &ps, const double t, std::vector<double> &phi,
                                   std::vector<double> &dphi) const
{
  const unsigned int nd = fe.n_dofs_per_cell(), n = ps.l.size();
  std::vector<double> v, dv;
  basis_at(tr_top, t, v, dv);
  phi.assign(n, 0.0), dphi.assign(n, 0.0);
  for (unsigned int j = 0; j < nd; ++j)
    phi[j] = v[j], dphi[j] = dv[j] / ps.dx;
  if (upper_mesh())
  {
    basis_at(tr_bottom, t, v, dv);
    for (unsigned int j = 0; j < nd; ++j)
      phi[nd + j] = -v[j], dphi[nd + j] = -dv[j] / ps.dx;
  }
  else
    phi[nd] = -1.0, dphi[nd] = 0.0;
}

double PlanarModel::force_row(const PairState &, const unsigned int j, const std::vector<double> &phi,
                              const std::vector<double> &dphi) const
{
  if (continuum())
    return penalty * phi[j];
  // eq. (40): k_z c + d_z (-v_w w_s' - v_d w_u'); the upper trace's derivative enters with v_d
  const double dz_coef = damping_scale * d_z_eff;
  return k_z_eff * phi[j] + dz_coef * (j < fe.n_dofs_per_cell() ? -v_w_now * dphi[j] : -v_d_now * dphi[j]);
}

bool PlanarModel::normal_force_at(const PairState &ps, const double t, double &F, std::vector<double> &dF) const
{
  const double c = poly(ps.cc, t);
  F = poly(ps.ff, t);
  dF.assign(ps.l.size(), 0.0);
  if (!(c > 0 && F > 0))
  {
    F = 0;
    return false;
  }
  std::vector<double> phi, dphi;
  compression_rows(ps, t, phi, dphi);
  for (unsigned int j = 0; j < ps.l.size(); ++j)
    dF[j] = force_row(ps, j, phi, dphi);
  return true;
}

void PlanarModel::kinematic_rows(const PairState &ps, const double t, std::vector<double> &q,
                                 std::vector<double> &dq) const
{
  // Q = -v_w u_x(stator top) - v_d u_x(layer bottom): int (dQ/dx - v_r) dx is the relative
  // tangential travel of stator surface and layer surface (formulation §2)
  const unsigned int nd = fe.n_dofs_per_cell(), n = ps.l.size();
  std::vector<double> v, dv;
  q.assign(n, 0.0), dq.assign(n, 0.0);
  basis_at(trx_top, t, v, dv);
  for (unsigned int k = 0; k < nd; ++k)
    q[k] = -v_w_now * v[k], dq[k] = -v_w_now * dv[k] / ps.dx;
  if (upper_mesh())
  {
    basis_at(trx_bottom, t, v, dv);
    for (unsigned int k = 0; k < nd; ++k)
      q[nd + k] = -v_d_now * v[k], dq[nd + k] = -v_d_now * dv[k] / ps.dx;
  }
}

double PlanarModel::pair_dot(const PairState &ps, const std::vector<double> &row) const
{
  double s = 0;
  for (unsigned int k = 0; k < ps.l.size(); ++k)
    s += row[k] * solution(ps.l[k]);
  return s;
}

void PlanarModel::make_interface_nodes()
{
  // Gauss-Lobatto points are FE_Q's support points for every degree (equidistant for p <= 2)
  const QGaussLobatto<1> gl(degree + 1);
  std::vector<std::pair<double, double>> tw;
  for (unsigned int q = 0; q < gl.size(); ++q)
    tw.emplace_back(gl.point(q)[0], gl.weight(q));
  std::sort(tw.begin(), tw.end());
  const unsigned int nd = fe.n_dofs_per_cell();
  auto local_ux = [&](double t, double eta) {
    for (unsigned int k = 0; k < nd; ++k)
      if (fe.system_to_component_index(k).first == 0 &&
          fe.unit_support_point(k).distance(Point<2>(t, eta)) < 1e-10)
        return k;
    throw std::logic_error("usm-fem planar: no u_x support point at an interface node");
  };
  const std::size_t np = contact_pairs.size();
  for (std::size_t p = 0; p < np; ++p)
  {
    const auto  &sc = contact_pairs[p].first;
    const double x0 = sc->vertex(0)[0], dx = sc->vertex(1)[0] - x0;
    const auto  &prev = contact_pairs[(p + np - 1) % np].first;
    const double dx_prev = prev->vertex(1)[0] - prev->vertex(0)[0];
    for (std::size_t q = 0; q + 1 < tw.size(); ++q)
    {
      InterfaceNode node;
      node.pair      = p;
      node.t         = tw[q].first;
      node.t_up      = tw[q + 1].first;
      node.x         = x0 + node.t * dx;
      node.weight    = tw[q].second * dx + (q == 0 ? tw.back().second * dx_prev : 0.0);
      node.ux_stator = local_ux(node.t, 1.0);
      node.ux_layer  = upper_mesh() ? local_ux(node.t, 0.0) : 0;
      nodes.push_back(node);
    }
  }
  node_states.assign(nodes.size(), NodeState{});
}

void PlanarModel::assemble_tangential(bool with_jacobian)
{
  with_jacobian = with_jacobian && jacobian_here; // replicated terms: the first process adds their Jacobian
  const unsigned int nd = fe.n_dofs_per_cell();
  const std::size_t  nn = nodes.size();
  const double       v_r = v_r_now, v_d = v_d_now;
  std::vector<double> dFN, phi, dphi;
  for (std::size_t j = 0; j < nn; ++j)
  {
    const InterfaceNode &node = nodes[j];
    const std::size_t    up   = (j + 1) % nn;
    const PairState      ps   = pair_state(node.pair);
    const unsigned int   n = ps.l.size(), ig = n, iu = n + 1;
    std::vector<types::global_dof_index> l = ps.l;
    l.push_back(i_g0 + j);
    l.push_back(i_g0 + up);
    FullMatrix<double> A(n + 2, n + 2);
    Vector<double>     r(n + 2);
    NodeState         &st = node_states[j];
    st = NodeState{};
    const double g_j = solution(i_g0 + j);
    double       F_N = 0;
    const bool   in_contact = contact_on && normal_force_at(ps, node.t, F_N, dFN);
    st.F_N = F_N;
    if (!tangential_on || !in_contact)
    { // the layer enters the contact undeformed, eq. (41)/(44): g = 0 outside
      r(ig)     = w_g * g_j;
      A(ig, ig) = w_g;
    }
    else
    {
      auto q_rows = [&](double t, std::vector<double> &q, std::vector<double> &dq) { kinematic_rows(ps, t, q, dq); };
      auto dot    = [&](const std::vector<double> &row) { return pair_dot(ps, row); };
      const UpstreamEnd ue = upstream_end(ps, node);
      const double      t_e = ue.t;
      const bool        entry = ue.entry;
      std::vector<double> qj, dqj;
      q_rows(node.t, qj, dqj);
      // v_d (g_up - g_j) = int_{x_j}^{x_e} v_rel dx in stick: K = Q(x_e) - Q(x_j) - v_r (x_e - x_j)
      const double x_e = ps.x0 + t_e * ps.dx, Delta = x_e - node.x;
      const double K = ue.A - (dot(qj) - v_r * node.x);
      std::vector<double> dK(n);
      for (unsigned int k = 0; k < n; ++k)
        dK[k] = ue.dA[k] - qj[k];
      const double g_up = entry ? 0.0 : solution(i_g0 + up);
      const double vrel0 = dot(dqj) - v_r; // v_rel with the layer tip at rest relative to the rotor
      const double g_tr  = g_up - K / v_d;
      const double F_tr  = k_t * g_tr + d_t * vrel0;
      st.margin = mu * F_N - std::abs(F_tr);
      if (st.margin >= 0)
      { // stick: v_rel = 0, eq. (48)
        st.state  = 1;
        r(ig)     = w_g * (g_j - g_up + K / v_d);
        A(ig, ig) = w_g;
        if (!entry)
          A(ig, iu) = -w_g;
        for (unsigned int k = 0; k < n; ++k)
          A(ig, k) = w_g * dK[k] / v_d;
        st.F_T = k_t * g_j + d_t * vrel0;
      }
      else
      { // slip, F_T = sign mu F_N (eq. 50); g from k_t g + d_t v_d g' = F_T along the material
        // path s = x_e - x: dg/ds = (F/k_t - g)/ell, ell = |v_d| d_t / k_t (the relaxation length
        // of eq. 53), integrated exactly with F linear between x_e and x_j
        const int    s = F_tr > 0 ? 1 : -1;
        st.state       = s > 0 ? 2 : 3;
        // slip force at the upstream end (F_N of this element there; at the entry point C the
        // damped layer starts with F_N = d_z dc/dt > 0, eq. 41)
        compression_rows(ps, t_e, phi, dphi);
        const double F0 = std::max(0.0, poly(ps.ff, t_e));
        const double ell = std::abs(v_d) * d_t / k_t, E = ell > 0 ? std::exp(-Delta / ell) : 0.0;
        const double beta = ell > 0 ? ell / Delta * (1 - E) : 0.0; // weight of the force slope
        const double f1 = s * mu * F_N / k_t, f0 = s * mu * F0 / k_t;
        // g_j = f1 - (f1 - f0) beta + (g_up - f0) E
        r(ig)     = w_g * (g_j - (f1 - (f1 - f0) * beta + (g_up - f0) * E));
        A(ig, ig) = w_g;
        if (!entry)
          A(ig, iu) = -w_g * E;
        for (unsigned int k = 0; k < n; ++k)
        {
          const double df1 = s * mu * dFN[k] / k_t, df0 = F0 > 0 ? s * mu * force_row(ps, k, phi, dphi) / k_t : 0.0;
          A(ig, k) = -w_g * (df1 * (1 - beta) + df0 * (beta - E));
        }
        st.F_T = s * mu * F_N;
      }
      // v_rel on the segment, mean value: zero in stick by construction
      st.v_rel = (K - v_d * (g_up - g_j)) / Delta;
      st.sign  = st.state == 2 ? 1 : st.state == 3 ? -1 : 0;
    }
    if (with_jacobian)
      constraints.distribute_local_to_global(A, r, l, jacobian_matrix, residual);
    else
      constraints.distribute_local_to_global(r, l, residual);
  }

  // F_T(x) on each segment [x_j, x_up], integrated exactly on the sub-segments where F_N > 0 (the
  // zone boundaries inside an element, as for F_N). F_T is the Coulomb projection of the stick
  // trial carried from the segment's upstream end, F_T = proj_[-mu F_N, mu F_N] T(x) with
  // T(x) = k_t (g_e + (Q(x) - v_r x - A_e) / v_d) + d_t (Q'(x) - v_r): in stick the layer tip
  // follows the stator, in slip F_T = sign mu F_N. The projection agrees with the node equations
  // at both ends and puts a stick/slip change inside the segment where T meets the bound; so F_T
  // is continuous in x and in the unknowns (a segment switching state as a whole would make the
  // discrete Coulomb problem discontinuous; with the continuum layer's stiff tangential penalty the
  // states would cycle). The kinks are integration cuts; F_T is continuous there, so their motion
  // adds no Leibniz term to the Jacobian. The stator top receives -F_T e_x, the layer bottom
  // +F_T e_x (eq. 23).
  const QGauss<1> seg_quad(degree + 2);
  tangential_integral = tangential_stator_power = 0;
  std::vector<double> ux_s, dux_s, ux_l, dux_l, qv, dqv;
  for (std::size_t j = 0; tangential_on && j < nn; ++j)
  {
    const InterfaceNode &node = nodes[j];
    const std::size_t    up   = (j + 1) % nn;
    NodeState           &sj   = node_states[j];
    sj.x_transition           = NAN;
    if (sj.state == 0 && node_states[up].state == 0)
      continue;
    const PairState    ps = pair_state(node.pair);
    const unsigned int n = ps.l.size(), iu = n + 1;
    std::vector<types::global_dof_index> l = ps.l;
    l.push_back(i_g0 + j);
    l.push_back(i_g0 + up);
    FullMatrix<double> A(n + 2, n + 2);
    Vector<double>     r(n + 2);
    const UpstreamEnd ue  = upstream_end(ps, node);
    const double      g_e = ue.entry ? 0.0 : solution(i_g0 + up);
    auto trial = [&](double t) { // T(t); leaves the kinematic rows at t in qv, dqv
      kinematic_rows(ps, t, qv, dqv);
      return k_t * (g_e + (pair_dot(ps, qv) - v_r * (ps.x0 + t * ps.dx) - ue.A) / v_d) + d_t * (pair_dot(ps, dqv) - v_r);
    };
    std::vector<double> cuts = {node.t, node.t_up};
    for (double t : roots_in_unit_interval(ps.cc))
      if (t > node.t && t < node.t_up)
        cuts.push_back(t);
    if (!continuum())
      for (double t : roots_in_unit_interval(ps.ff))
        if (t > node.t && t < node.t_up)
          cuts.push_back(t);
    // the kinks of F_T are the roots of T -+ mu F_N, polynomials of degree <= p in the cell's
    // coordinate: T's coefficients by interpolation at p + 1 points
    {
      const unsigned int m = degree + 1;
      FullMatrix<double> V(m, m);
      Vector<double>     Tv(m), Tc(m);
      for (unsigned int i = 0; i < m; ++i)
      {
        const double t = (i + 0.5) / m;
        for (unsigned int k = 0; k < m; ++k)
          V(i, k) = std::pow(t, k);
        Tv(i) = trial(t);
      }
      V.gauss_jordan();
      V.vmult(Tc, Tv);
      for (int sign : {1, -1})
      {
        std::vector<double> c(std::max<std::size_t>(m, ps.ff.size()), 0.0);
        for (unsigned int k = 0; k < m; ++k)
          c[k] += Tc(k);
        for (std::size_t k = 0; k < ps.ff.size(); ++k)
          c[k] -= sign * mu * ps.ff[k];
        for (double t : roots_in_unit_interval(c))
          if (t > node.t && t < node.t_up)
          {
            cuts.push_back(t);
            if (sj.state != 0 && node_states[up].state != 0 && sj.state != node_states[up].state)
              sj.x_transition = ps.x0 + t * ps.dx;
          }
      }
    }
    std::sort(cuts.begin(), cuts.end());
    std::vector<double> dFT(n + 2);
    for (std::size_t s = 0; s + 1 < cuts.size(); ++s)
    {
      const double ta = cuts[s], tb = cuts[s + 1], tm = 0.5 * (ta + tb);
      if (tb - ta < 1e-14 || !(poly(ps.cc, tm) > 0 && poly(ps.ff, tm) > 0))
        continue;
      double F_N_mid = 0;
      normal_force_at(ps, tm, F_N_mid, dFN);
      const double T_mid = trial(tm);
      const bool   stick = std::abs(T_mid) <= mu * F_N_mid;
      const int    sign  = T_mid > 0 ? 1 : -1;
      for (unsigned int q = 0; q < seg_quad.size(); ++q)
      {
        const double t = ta + (tb - ta) * seg_quad.point(q)[0], w = (tb - ta) * seg_quad.weight(q) * ps.dx;
        double       F_T;
        std::fill(dFT.begin(), dFT.end(), 0.0);
        if (stick)
        {
          F_T = trial(t);
          if (!ue.entry)
            dFT[iu] = k_t;
          for (unsigned int k = 0; k < n; ++k)
            dFT[k] = k_t * (qv[k] - ue.dA[k]) / v_d + d_t * dqv[k];
        }
        else
        {
          double F_N;
          normal_force_at(ps, t, F_N, dFN);
          F_T = sign * mu * F_N;
          for (unsigned int k = 0; k < n; ++k)
            dFT[k] = sign * mu * dFN[k];
        }
        tangential_integral += F_T * w;
        basis_at(trx_top, t, ux_s, dux_s);
        {
          double v_sx = 0; // stator top's lab-frame x velocity -v_w du_x/dx
          for (unsigned int i = 0; i < nd; ++i)
            v_sx += -v_w_now * dux_s[i] / ps.dx * solution(ps.l[i]);
          tangential_stator_power += F_T * v_sx * w;
        }
        if (coupling_scale == 0)
          continue;
        if (upper_mesh())
          basis_at(trx_bottom, t, ux_l, dux_l);
        const double c = coupling_scale * w;
        for (unsigned int i = 0; i < nd; ++i)
        {
          r(i) += c * F_T * ux_s[i];
          if (upper_mesh())
            r(nd + i) -= c * F_T * ux_l[i];
          if (with_jacobian)
            for (unsigned int k = 0; k < n + 2; ++k)
            {
              A(i, k) += c * ux_s[i] * dFT[k];
              if (upper_mesh())
                A(nd + i, k) -= c * ux_l[i] * dFT[k];
            }
        }
      }
    }
    if (coupling_scale == 0)
      continue;
    if (with_jacobian)
      constraints.distribute_local_to_global(A, r, l, jacobian_matrix, residual);
    else
      constraints.distribute_local_to_global(r, l, residual);
  }
}

PlanarModel::UpstreamEnd PlanarModel::upstream_end(const PairState &ps, const InterfaceNode &node) const
{
  UpstreamEnd ue;
  ue.t = node.t_up;
  if (poly(ps.cc, node.t_up) <= 0) // the compression's root C inside the segment
    for (double t : roots_in_unit_interval(ps.cc))
      if (t > node.t + 1e-12 && t < node.t_up)
      {
        ue.t = t, ue.entry = true;
        break;
      }
  std::vector<double> dq;
  kinematic_rows(ps, ue.t, ue.dA, dq);
  ue.A = pair_dot(ps, ue.dA) - v_r_now * (ps.x0 + ue.t * ps.dx);
  if (ue.entry) // dx_e/dU = -dx (dc/dU) / c'(t_e), and dA/dx_e = v_rel of stick at x_e
  {
    std::vector<double> phi, dphi;
    compression_rows(ps, ue.t, phi, dphi);
    const double slope = dpoly(ps.cc, ue.t), vrel_e = pair_dot(ps, dq) - v_r_now;
    for (unsigned int k = 0; k < ps.l.size(); ++k)
      ue.dA[k] += vrel_e * (-ps.dx * phi[k] / slope);
  }
  return ue;
}

void PlanarModel::setup_system()
{
  dof_handler.reinit(triangulation);
  dof_handler.distribute_dofs(fe);
  n_dofs  = dof_handler.n_dofs();
  i_wr    = n_dofs;
  i_lx    = n_dofs + 1;
  i_M     = n_dofs + 2;
  i_rx    = n_dofs + 3;
  n_total = n_dofs + 4;

  body_of_dof.assign(n_dofs, 1);
  {
    std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->material_id() != layer_id) // the layer-rotor interface counts as rotor
      {
        cell->get_dof_indices(dofs);
        for (auto i : dofs)
          body_of_dof[i] = cell->material_id() == stator_id ? 0 : 2;
      }
  }
  constraints.clear();
  {
    std::vector<GridTools::PeriodicFacePair<DoFHandler<2>::cell_iterator>> pairs;
    GridTools::collect_periodic_faces(dof_handler, s_left, s_right, 0, pairs);
    if (upper_mesh())
      GridTools::collect_periodic_faces(dof_handler, l_left, l_right, 0, pairs);
    DoFTools::make_periodicity_constraints<2, 2, double>(pairs, constraints);
  }
  if (continuum() && !flexible()) // layer bonded to the rigid rotor: u_x = 0, u_z = w_r0
  {
    std::vector<types::global_dof_index> face_dofs(fe.n_dofs_per_face());
    for (const auto &cell : dof_handler.active_cell_iterators())
      for (unsigned int f = 0; f < 4; ++f)
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == l_top)
        {
          cell->face(f)->get_dof_indices(face_dofs);
          for (unsigned int i = 0; i < face_dofs.size(); ++i)
          {
            if (constraints.is_constrained(face_dofs[i]))
              continue;
            constraints.add_line(face_dofs[i]);
            if (fe.face_system_to_component_index(i).first == 1)
              constraints.add_entry(face_dofs[i], i_wr, 1.0);
          }
        }
  }
  constraints.close();

  // contact pairs (stator top cell, layer bottom cell with the same x-range) and mid-plane cells
  const int    Ms = scene.fem->stator_cells_through_height;
  const double dz = scene.motor.stator.height_m / Ms;
  const int    mid_row = Ms % 2 == 0 ? Ms / 2 - 1 : (Ms - 1) / 2;
  eta_mid              = Ms % 2 == 0 ? 1.0 : 0.5;
  std::map<long, DoFHandler<2>::active_cell_iterator> top, bottom, rotor_bottom;
  const double dx = scene.motor.wavelength_m / scene.fem->cells_per_wavelength;
  for (const auto &cell : dof_handler.active_cell_iterators())
  {
    const long ix = std::lround((cell->center()[0] + 0.5 * scene.motor.wavelength_m) / dx - 0.5);
    if (cell->material_id() == stator_id)
    {
      const int iz = int(std::floor((cell->center()[1] + 0.5 * scene.motor.stator.height_m) / dz));
      if (iz == mid_row)
        mid_cells.push_back(cell);
      if (cell->face(3)->at_boundary())
        top[ix] = cell;
    }
    else if (cell->face(2)->at_boundary())
      bottom[ix] = cell;
    if (cell->material_id() == rotor_id &&
        (cell->face(2)->at_boundary() || cell->neighbor(2)->material_id() == layer_id))
      rotor_bottom[ix] = cell;
  }
  for (const auto &[ix, cell] : top)
  {
    contact_pairs.emplace_back(cell, upper_mesh() ? bottom.at(ix) : dof_handler.end());
    if (flexible())
      rotor_bottom_cells.push_back(rotor_bottom.at(ix));
  }

  tr_top    = make_trace(1.0);
  tr_bottom = make_trace(0.0);
  tr_mid    = make_trace(eta_mid);
  trx_top    = make_trace(1.0, 0);
  trx_bottom = make_trace(0.0, 0);
  if (opts.tangential)
  {
    make_interface_nodes();
    i_g0 = n_total;
    n_total += nodes.size();
    set_slip_penalty(k_t);
  }

  DynamicSparsityPattern dsp(n_total);
  const unsigned int nd = fe.n_dofs_per_cell();
  std::vector<types::global_dof_index> idx(nd);
  for (const auto &cell : dof_handler.active_cell_iterators())
  {
    cell->get_dof_indices(idx);
    constraints.add_entries_local_to_global(cell_dofs(cell, idx), dsp, false);
  }
  for (std::size_t p = 0; p < contact_pairs.size(); ++p)
    constraints.add_entries_local_to_global(pair_dofs(p), dsp, false);
  for (std::size_t j = 0; j < nodes.size(); ++j)
  {
    auto l = pair_dofs(nodes[j].pair);
    l.push_back(i_g0 + j);
    l.push_back(i_g0 + (j + 1) % nodes.size());
    constraints.add_entries_local_to_global(l, dsp, false);
  }
  for (auto i : {i_wr, i_lx, i_M, i_rx})
    dsp.add(i, i);
  if (continuum() && d.theta_c * scene.motor.layer.normal_damping_factor > 0)
    make_viscous_operator(dsp);
  sparsity.copy_from(dsp);
  jacobian_matrix.reinit(sparsity);
  solution.reinit(n_total);
  residual.reinit(n_total);
}

void PlanarModel::make_viscous_operator(DynamicSparsityPattern &dsp)
{
  // The strain of C0 elements jumps across faces, so an element-local dx eps is not a consistent
  // strain rate. Instead the nodal material velocity u_dot = v_d M_L^-1 C_x u (lumped mass, FE_Q
  // on Gauss-Lobatto points: positive row sums) is interpolated and sigma_visc = theta C:eps(u_dot).
  const auto &m = scene.motor;
  const Elastic el = elastic(m.layer.youngs_modulus_pa, m.layer.poisson_ratio, m.contact_width_m, 0.0, 0.0, plane_stress);
  const double theta = d.theta_c * m.layer.normal_damping_factor; // eq. (28)
  const unsigned int nd = fe.n_dofs_per_cell();
  DynamicSparsityPattern dl(n_total);
  std::vector<types::global_dof_index> idx(nd);
  for (const auto &cell : dof_handler.active_cell_iterators())
    if (cell->material_id() == layer_id)
    {
      cell->get_dof_indices(idx);
      constraints.add_entries_local_to_global(idx, dl, false);
    }
  layer_sparsity.copy_from(dl);
  SparseMatrix<double> K(layer_sparsity), C(layer_sparsity);
  Vector<double>       lumped(n_total);
  QGauss<2>            quad(degree + 1);
  FEValues<2>          fv(fe, quad, update_values | update_gradients | update_JxW_values);
  const FEValuesExtractors::Vector disp(0);
  for (const auto &cell : dof_handler.active_cell_iterators())
    if (cell->material_id() == layer_id)
    {
      FullMatrix<double> Kc(nd, nd), Cc(nd, nd);
      Vector<double>     mc(nd);
      fv.reinit(cell);
      for (unsigned int q = 0; q < quad.size(); ++q)
        for (unsigned int i = 0; i < nd; ++i)
        {
          const auto ei = fv[disp].symmetric_gradient(i, q);
          const auto vi = fv[disp].value(i, q);
          mc(i) += (vi[0] + vi[1]) * fv.JxW(q);
          for (unsigned int j = 0; j < nd; ++j)
          {
            const auto ej = fv[disp].symmetric_gradient(j, q);
            const auto gj = fv[disp].gradient(j, q);
            Kc(i, j) += el.stiffness(ei, ej) * fv.JxW(q);
            Cc(i, j) += (vi[0] * gj[0][0] + vi[1] * gj[1][0]) * fv.JxW(q);
          }
        }
      cell->get_dof_indices(idx);
      constraints.distribute_local_to_global(Kc, idx, K);
      constraints.distribute_local_to_global(Cc, idx, C);
      constraints.distribute_local_to_global(mc, idx, lumped);
    }
  // P = v_d M_L^-1 C_x on the free layer dofs (times v_d at assembly: v_r changes). The rows of
  // constrained dofs and of w_r0 (rigid rotor) are zero and stay out of P's pattern: else K P
  // carries the structural block K(:, w_r0) P(w_r0, :), dense over the layer top and all zeros,
  // which the direct solver factors as such.
  const auto free_row = [&](const types::global_dof_index i) {
    return i < n_dofs && body_of_dof[i] != 0 && !constraints.is_constrained(i) && lumped(i) > 0;
  };
  DynamicSparsityPattern dp(n_total);
  for (types::global_dof_index i = 0; i < n_total; ++i)
    if (free_row(i))
      for (auto it = C.begin(i); it != C.end(i); ++it)
        dp.add(i, it->column());
  derivative_sparsity.copy_from(dp);
  SparseMatrix<double> &P = material_derivative;
  P.reinit(derivative_sparsity);
  for (types::global_dof_index i = 0; i < n_total; ++i)
    if (free_row(i))
      for (auto it = C.begin(i); it != C.end(i); ++it)
        P.set(i, it->column(), it->value() / lumped(i));
  viscous_sparsity.copy_from(dl);
  viscous_matrix.reinit(viscous_sparsity); // mmult rebuilds this pattern to that of K P
  K.mmult(viscous_matrix, P, Vector<double>(), true);
  viscous_matrix *= theta;
  have_viscous = true;
  for (types::global_dof_index i = 0; i < n_total; ++i)
    for (auto it = viscous_matrix.begin(i); it != viscous_matrix.end(i); ++it)
      dsp.add(i, it->column());
}

void PlanarModel::assemble(const bool with_jacobian)
{
  const auto t0 = std::chrono::steady_clock::now();
  const auto &m = scene.motor;
  if (with_jacobian)
    jacobian_matrix = 0;
  residual = 0;

  const unsigned int nd = fe.n_dofs_per_cell();
  QGauss<2>          quad(degree + 1);
  QGauss<1>          fquad(degree + 1);
  FEValues<2>        fv(fe, quad, update_values | update_gradients | update_quadrature_points | update_JxW_values);
  FEFaceValues<2>    ffv(fe, fquad, update_values | update_JxW_values);
  const FEValuesExtractors::Vector disp(0);

  const Elastic es = elastic(m.stator.effective_modulus_pa(), m.stator.poisson_ratio, m.stator.width_m,
                             m.stator.density_kg_m3, v_w_now, plane_stress);
  // massless layer by default (T_c = 0, Sec. 2.2.1); optional convected inertia with v_d
  const Elastic el = elastic(m.layer.youngs_modulus_pa, m.layer.poisson_ratio, m.contact_width_m,
                             scene.fem->layer_inertia ? m.layer.density_kg_m3 : 0.0, v_d_now, plane_stress);
  const Elastic er = elastic(m.rotor.youngs_modulus_pa, m.rotor.poisson_ratio, m.rotor.width_m,
                             m.rotor.density_kg_m3, v_d_now, plane_stress);
  const double hs = m.stator.height_m;
  // rotor foundation k_r on the fluctuation u_z - w_r0 of the rotor top (Sec. 3.3: all of the
  // preload goes through the contact); without contact the rotor is held by k_r (or, for k_r = 0,
  // by a weak spring: it carries no load then) and w_r0 = 0
  const double k_rotor = contact_on ? m.rotor.foundation_n_m2
                                    : std::max(m.rotor.foundation_n_m2, 1e-6 * kappa_wr / m.wavelength_m);
  const double p_line = contact_on ? preload_total / m.wavelength_m : 0.0; // preload per unit length

  std::vector<types::global_dof_index> idx(nd);
  Vector<double>                       u_cell(nd);
  std::vector<SymmetricTensor<2, 2>>   eps(nd);
  std::vector<Tensor<1, 2>>            dxu(nd);

  // Under mpirun each process assembles a contiguous block of the bulk cells and of the contact
  // pairs (the mesh is replicated: one wavelength is small); the residual is then summed over the
  // processes and the Jacobian parts are summed by the solver. The remaining terms (the viscous
  // operator, the extra rows, the interface nodes, the amplitude row) are cheap and computed by
  // every process (the node states are needed everywhere); only the first adds their Jacobian.
  const unsigned int n_proc = n_processes(), rank = process_rank();
  auto mine = [&](std::size_t i, std::size_t count) { return i * n_proc / count == rank; };
  jacobian_here = with_jacobian && rank == 0;

  // bulk: both bodies
  for (const auto &cell : dof_handler.active_cell_iterators())
  {
    if (!mine(cell->active_cell_index(), triangulation.n_active_cells()))
      continue;
    const bool   stator = cell->material_id() == stator_id, rotor = cell->material_id() == rotor_id;
    const auto  &e      = stator ? es : rotor ? er : el;
    fv.reinit(cell);
    cell->get_dof_indices(idx);
    const auto         l = cell_dofs(cell, idx);
    const unsigned int n = l.size();
    FullMatrix<double> A(n, n);
    Vector<double>     r(n);
    for (unsigned int q = 0; q < quad.size(); ++q)
    {
      const double JxW = fv.JxW(q);
      const double x = fv.quadrature_point(q)[0], z = fv.quadrature_point(q)[1];
      for (unsigned int i = 0; i < nd; ++i)
      {
        eps[i] = fv[disp].symmetric_gradient(i, q);
        const auto g = fv[disp].gradient(i, q);
        dxu[i]       = Tensor<1, 2>({g[0][0], g[1][0]});
      }
      for (unsigned int i = 0; i < nd; ++i)
      {
        for (unsigned int j = 0; j < nd; ++j)
          A(i, j) += (e.stiffness(eps[i], eps[j]) - e.width * e.rho_v2 * (dxu[i] * dxu[j])) *
                     JxW; // convected inertia -rho v^2 (dx u, dx w)
        if (stator)
        {
          A(i, nd) += kappa_x * fv[disp].value(i, q)[0] * JxW; // mean u_x multiplier
          A(nd, i) += kappa_x * fv[disp].value(i, q)[0] * JxW;
          // eigenstress sigma0_xx = M~ z / I_s, zero axial resultant (beam: -int M dw''), eq. (21)
          A(i, nd + 1) += 12.0 * moment_shape(x) * z / (hs * hs * hs) * eps[i][0][0] * JxW;
        }
        else if (rotor)
        {
          A(i, nd) += kappa_xr * fv[disp].value(i, q)[0] * JxW; // rotor mean u_x: its reaction is the load
          A(nd, i) += kappa_xr * fv[disp].value(i, q)[0] * JxW;
        }
      }
    }
    if (rotor && cell->face(3)->at_boundary() && cell->face(3)->boundary_id() == l_top)
    { // foundation k_r (u_z - w_r0) and the preload on the rotor top; w_r0's row: lambda w_r0 = int u_z
      ffv.reinit(cell, 3);
      for (unsigned int q = 0; q < fquad.size(); ++q)
        for (unsigned int i = 0; i < nd; ++i)
        {
          const double vi = ffv[disp].value(i, q)[1], JxW = ffv.JxW(q);
          for (unsigned int j = 0; j < nd; ++j)
            A(i, j) += k_rotor * vi * ffv[disp].value(j, q)[1] * JxW;
          A(i, nd + 1) -= k_rotor * vi * JxW;
          if (contact_on)
            A(nd + 1, i) -= kappa_wr * vi * JxW;
          r(i) += p_line * vi * JxW; // eq. (26): the preload p as a pressure on the rotor top
        }
    }
    if (stator && cell->face(2)->at_boundary() && cell->face(2)->boundary_id() == s_bottom)
    { // stator foundation k_s (per unit length, vertical)
      ffv.reinit(cell, 2);
      for (unsigned int q = 0; q < fquad.size(); ++q)
        for (unsigned int i = 0; i < nd; ++i)
          for (unsigned int j = 0; j < nd; ++j)
            A(i, j) += m.stator.foundation_n_m2 * ffv[disp].value(i, q)[1] * ffv[disp].value(j, q)[1] *
                       ffv.JxW(q);
    }
    // the operator is linear in (u, lambda_x, M^, lambda_xr, w_r0): r = A U (+ preload)
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < n; ++j)
        r(i) += A(i, j) * solution(l[j]);
    if (with_jacobian)
      constraints.distribute_local_to_global(A, r, l, jacobian_matrix, residual);
    else
      constraints.distribute_local_to_global(r, l, residual);
  }

  // contact: integrate exactly on the sub-segments between the roots of the compression c(x)
  // and (foundation) of the Kelvin-Voigt force, eq. (40); F_N = H(c) <k_z c + d_z dc/dt>_+
  if (contact_on)
  {
    const QGauss<1> seg_quad(degree + 2);
    std::vector<double> phi, dphi;
    for (std::size_t p = 0; p < contact_pairs.size(); ++p)
    {
      if (!mine(p, contact_pairs.size()))
        continue;
      const PairState ps = pair_state(p);
      const unsigned int n = ps.l.size();
      std::vector<double> cuts = {0.0, 1.0};
      std::vector<char>   c_root = {0, 0};
      for (double t : roots_in_unit_interval(ps.cc))
        cuts.push_back(t), c_root.push_back(1);
      if (!continuum())
        for (double t : roots_in_unit_interval(ps.ff))
          cuts.push_back(t), c_root.push_back(0);
      std::vector<std::size_t> order(cuts.size());
      for (std::size_t i = 0; i < order.size(); ++i)
        order[i] = i;
      std::sort(order.begin(), order.end(), [&](auto a, auto b) { return cuts[a] < cuts[b]; });

      FullMatrix<double> A(n, n);
      Vector<double>     r(n);
      for (std::size_t s = 0; s + 1 < order.size(); ++s)
      {
        const double ta = cuts[order[s]], tb = cuts[order[s + 1]];
        if (tb - ta < 1e-14)
          continue;
        const double tm = 0.5 * (ta + tb);
        if (!(poly(ps.cc, tm) > 0 && poly(ps.ff, tm) > 0))
          continue;
        for (unsigned int q = 0; q < seg_quad.size(); ++q)
        {
          const double t = ta + (tb - ta) * seg_quad.point(q)[0];
          const double w = (tb - ta) * seg_quad.weight(q) * ps.dx;
          compression_rows(ps, t, phi, dphi);
          const double F = poly(ps.ff, t);
          for (unsigned int i = 0; i < n; ++i)
          {
            r(i) += F * phi[i] * w;
            if (with_jacobian)
              for (unsigned int j = 0; j < n; ++j)
                A(i, j) += phi[i] * force_row(ps, j, phi, dphi) * w;
          }
        }
        // Leibniz terms: an end of the active segment at a root of c moves with U, and F jumps
        // there when the layer is damped (the contact starts with F = d_z dc/dt > 0, eq. 41)
        if (with_jacobian && !continuum())
          for (int side = 0; side < 2; ++side)
          {
            const std::size_t ci = order[s + side];
            if (!c_root[ci])
              continue;
            const double t = cuts[ci], F = poly(ps.ff, t), slope = dpoly(ps.cc, t);
            if (F == 0 || slope == 0)
              continue;
            compression_rows(ps, t, phi, dphi);
            const double sign = side == 1 ? 1.0 : -1.0; // d/dt_b int^{t_b} = +f, d/dt_a = -f
            for (unsigned int i = 0; i < n; ++i)
              for (unsigned int j = 0; j < n; ++j)
                A(i, j) += sign * ps.dx * F * phi[i] * (-phi[j] / slope);
          }
      }
      if (with_jacobian)
        constraints.distribute_local_to_global(A, r, ps.l, jacobian_matrix, residual);
      else
        constraints.distribute_local_to_global(r, ps.l, residual);
    }
  }
  if (n_proc > 1)
    Utilities::MPI::sum(ArrayView<const double>(residual.begin(), residual.size()), MPI_COMM_WORLD,
                        ArrayView<double>(residual.begin(), residual.size())); // in place

  if (have_viscous && damping_scale > 0) // Kelvin-Voigt layer, linear in U
  {
    Vector<double> r(n_total);
    viscous_matrix.vmult(r, solution);
    const double scale = damping_scale * v_d_now;
    residual.add(scale, r);
    if (jacobian_here)
      for (types::global_dof_index i = 0; i < n_total; ++i)
        for (auto it = viscous_matrix.begin(i); it != viscous_matrix.end(i); ++it)
          jacobian_matrix.add(i, it->column(), scale * it->value());
  }

  if (contact_on)
  {
    if (!flexible())
      residual(i_wr) += preload_total; // eq. (26): the preload p over one wavelength
    if (jacobian_here && !upper_mesh())
      jacobian_matrix.add(i_wr, i_wr, 1e-9 * k_z_eff * m.wavelength_m); // guards an empty contact set
  }
  if (flexible())
  { // w_r0 = mean rotor-top u_z (its coupling to u_z is in the bulk loop); 0 without contact
    residual(i_wr) += kappa_wr * m.wavelength_m * solution(i_wr);
    if (jacobian_here)
      jacobian_matrix.add(i_wr, i_wr, kappa_wr * m.wavelength_m);
  }
  else if (!contact_on && !continuum())
  {
    residual(i_wr) += solution(i_wr); // no contact: w_r0 = 0, decoupled
    if (jacobian_here)
      jacobian_matrix.add(i_wr, i_wr, 1.0);
  }
  else if (!contact_on)
  {
    // no contact, continuum layer: the layer hangs on the rotor; hold w_r0 = 0
    residual(i_wr) += kappa_A * solution(i_wr);
    if (jacobian_here)
      jacobian_matrix.add(i_wr, i_wr, kappa_A);
  }

  if (!flexible()) // no rotor mesh: lambda_xr = 0
  {
    residual(i_rx) += kappa_A * solution(i_rx);
    if (jacobian_here)
      jacobian_matrix.add(i_rx, i_rx, kappa_A);
  }

  if (!nodes.empty()) // without contact the rows hold g = 0
    assemble_tangential(with_jacobian);

  // amplitude row: first harmonic of the mid-plane u_z (formulation §2)
  {
    const QGauss<1> aq(std::max(8, 2 * degree + 4));
    std::vector<double> a_val, a_d;
    A1 = B1 = 0;
    std::vector<std::vector<double>> ca(mid_cells.size()), sa(mid_cells.size());
    for (std::size_t c = 0; c < mid_cells.size(); ++c)
    {
      const auto  &cell = mid_cells[c];
      const double x0 = cell->vertex(0)[0], dx = cell->vertex(1)[0] - x0;
      cell->get_dof_indices(idx);
      ca[c].assign(nd, 0.0), sa[c].assign(nd, 0.0);
      for (unsigned int q = 0; q < aq.size(); ++q)
      {
        const double t = aq.point(q)[0], x = x0 + t * dx, w = aq.weight(q) * dx * 2.0 / m.wavelength_m;
        basis_at(tr_mid, t, a_val, a_d);
        for (unsigned int j = 0; j < nd; ++j)
        {
          ca[c][j] += a_val[j] * std::cos(d.k * x) * w;
          sa[c][j] += a_val[j] * std::sin(d.k * x) * w;
        }
      }
      for (unsigned int j = 0; j < nd; ++j)
        A1 += ca[c][j] * solution(idx[j]), B1 += sa[c][j] * solution(idx[j]);
    }
    const auto &op = scene.operating_point;
    if (op.stator_amplitude_m && !fixed_moment)
    {
      const double amp = std::hypot(A1, B1);
      const bool   lin = amplitude_linear || amp == 0;
      residual(i_M) += kappa_amp * ((lin ? A1 : amp) - *op.stator_amplitude_m);
      if (jacobian_here)
        for (std::size_t c = 0; c < mid_cells.size(); ++c)
        {
          mid_cells[c]->get_dof_indices(idx);
          auto l = idx;
          l.push_back(i_M);
          FullMatrix<double> A(nd + 1, nd + 1);
          for (unsigned int j = 0; j < nd; ++j)
            A(nd, j) = kappa_amp * (lin ? ca[c][j] : (A1 * ca[c][j] + B1 * sa[c][j]) / amp);
          constraints.distribute_local_to_global(A, l, jacobian_matrix);
        }
    }
    else
    {
      residual(i_M) += kappa_A * (solution(i_M) - (fixed_moment ? *fixed_moment : *op.moment_amplitude_n));
      if (jacobian_here)
        jacobian_matrix.add(i_M, i_M, kappa_A);
    }
  }
  t_assemble += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Convergence measure: the residual of each body relative to its own force scale, the preload
// over a wavelength plus a round-off floor 1e-3 (E b) |u|_max of that body (so the tolerance
// asks for ~1e-13 of its internal forces; this matters for very stiff stators). The rigid rotor's
// equilibrium, eq. (26), is checked on its own against p lambda.
double PlanarModel::residual_measure()
{
  double r2[3] = {0, 0, 0}, u_max[3] = {0, 0, 0};
  for (types::global_dof_index i = 0; i < n_total; ++i)
  {
    const int b = i < n_dofs ? body_of_dof[i]
                  : (i == i_wr || i == i_rx) ? (flexible() ? 2 : 1)
                  : (!nodes.empty() && i >= i_g0) ? 1 : 0;
    r2[b] += residual(i) * residual(i);
    if (i < n_dofs)
      u_max[b] = std::max(u_max[b], std::abs(solution(i)));
  }
  const auto  &m  = scene.motor;
  const double es = kappa_A, el = m.layer.youngs_modulus_pa * m.contact_width_m,
               er = m.rotor.youngs_modulus_pa * m.rotor.width_m;
  residual_scale = preload_total + 1e-3 * es * u_max[0];
  double rel = std::max({std::sqrt(r2[0]) / residual_scale, std::sqrt(r2[1]) / (preload_total + 1e-3 * el * u_max[1]),
                         std::sqrt(r2[2]) / (preload_total + 1e-3 * er * u_max[2])});
  if (contact_on && !flexible())
    rel = std::max(rel, std::abs(residual(i_wr)) / preload_total);
  return rel;
}
bool PlanarModel::newton(const std::string &stage)
{
  const int    max_it = scene.fem->max_iterations;
  const double tol    = scene.fem->tolerance;
  assemble(true);
  double r0 = residual.l2_norm();
  auto measure = [&]() { return residual_measure(); };

  for (int it = 0; it < max_it; ++it)
  {
    const double rel = measure();
    result.residual_history.push_back(rel);
    if (opts.verbose)
      std::cerr << fmt::format("  [{}] Newton {:2d}: |R|/R_ref = {:.3e}\n", stage, it, rel);
    if (std::getenv("USM_STATE_TRACE") && !nodes.empty()) // debugging aid: the node states per iteration
    {
      std::string states;
      for (std::size_t j = 0; j < nodes.size(); ++j)
        if (node_states[j].state != 0)
          states += fmt::format("{}{} ", j, ".s+-"[node_states[j].state]);
      std::cerr << "    states: " << states << "\n";
    }
    if (rel < tol)
      return true;
    // stagnation with F_T fed back (the states frozen on an ended branch, see restart_decoupled):
    // give up early, the caller restarts
    const auto &h = result.residual_history;
    if (tangential_on && coupling_scale > 0 && it >= 10 && rel > 0.5 * h[h.size() - 9])
    {
      if (opts.verbose)
        std::cerr << fmt::format("  [{}] stagnates (|R| fell by less than 2 in 8 iterations)\n", stage);
      return false;
    }
    ++result.iterations;
    Vector<double> delta(residual);
    delta *= -1.0;
    const auto t0 = std::chrono::steady_clock::now();
    linear_solver.factorize(jacobian_matrix);
    linear_solver.solve(delta);
    t_solve += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    constraints.distribute(delta);
    // a step at round-off level with a small residual: the floor of double precision
    double du = 0, u_max = 1e-300;
    for (types::global_dof_index i = 0; i < n_dofs; ++i)
      du = std::max(du, std::abs(delta(i))), u_max = std::max(u_max, std::abs(solution(i)));
    if (du <= 1e-13 * u_max && rel < 1e-6)
    {
      if (opts.verbose)
        std::cerr << fmt::format("  [{}] step at round-off level; accepted at |R|/R_ref = {:.3e}\n", stage, rel);
      return true;
    }
    if (std::getenv("USM_FD_CHECK")) // debugging aid: directional derivative of R vs J delta
    {
      Vector<double> Jd(n_total), R0(residual), Rp(n_total);
      jacobian_matrix.vmult(Jd, delta);
      constraints.set_zero(Jd); // constrained rows carry only a diagonal
      const Vector<double> u0 = solution;
      for (double e : {1e-3, 1e-5, 1e-7})
      {
        solution = u0;
        solution.add(e, delta);
        assemble(false);
        Rp = residual;
        Rp -= R0;
        Rp /= e;
        Rp -= Jd;
        types::global_dof_index imax = 0;
        for (types::global_dof_index i = 0; i < n_total; ++i)
          if (std::abs(Rp(i)) > std::abs(Rp(imax)))
            imax = i;
        std::cerr << fmt::format("    FD check eps {:.0e}: |dR - J d| / |J d| = {:.3e}, worst row {} of {} ({}), {:.3e} vs Jd {:.3e}\n", e,
                                 Rp.l2_norm() / Jd.l2_norm(), imax, n_total, imax < n_dofs ? (body_of_dof[imax] == 0 ? "stator" : body_of_dof[imax] == 1 ? "layer" : "rotor") : "extra", Rp(imax), Jd(imax));
      }
      solution = u0;
      assemble(true);
    }
    // backtracking line search on |R|
    const Vector<double> u_old = solution;
    double               step = 1.0, r_new = 0;
    for (int ls = 0; ls < 12; ++ls)
    {
      solution = u_old;
      solution.add(step, delta);
      assemble(false);
      r_new = residual.l2_norm();
      if (r_new < (1 - 1e-4 * step) * r0 || measure() < tol)
        break;
      step *= 0.5;
    }
    if (step < 1 && opts.verbose)
      std::cerr << fmt::format("  [{}]   line search: step {:.3g}\n", stage, step);
    assemble(true);
    r0 = residual.l2_norm();
  }
  const double rel = measure();
  result.residual_history.push_back(rel);
  return rel < tol;
}

void PlanarModel::postprocess()
{
  const auto &m = scene.motor;
  const double L = m.wavelength_m;
  const unsigned int nd = fe.n_dofs_per_cell();
  std::vector<types::global_dof_index> idx(nd);
  Vector<double> u_cell(nd);

  // mid-plane: mean, harmonic, peak
  double mean = 0, peak = 0;
  std::vector<double> xs, ws;
  for (const auto &cell : mid_cells)
  {
    const double x0 = cell->vertex(0)[0], dx = cell->vertex(1)[0] - x0;
    const auto   c  = cell_trace(cell, tr_mid);
    for (int k = 0; k < 16; ++k)
    {
      const double t = (k + 0.5) / 16;
      xs.push_back(x0 + t * dx), ws.push_back(poly(c, t));
    }
    for (int k = 0; k <= degree; ++k)
      mean += c[k] / (k + 1) * dx / L;
  }
  for (double w : ws)
    peak = std::max(peak, std::abs(w - mean));
  result.stator_mean_m      = mean;
  result.stator_peak_m      = peak;
  result.stator_A1_m        = A1;
  result.stator_B1_m        = B1;
  result.stator_amplitude_m = std::hypot(A1, B1);
  result.moment_amplitude_n = solution(i_M);
  result.rotor_mean_m       = solution(i_wr) - mean;
  if (flexible())
  { // first harmonic of the rotor bottom's u_z (the upper trace of the contact pairs)
    double C1 = 0, D1 = 0;
    const QGauss<1> aq(std::max(8, 2 * degree + 4));
    for (std::size_t p = 0; p < contact_pairs.size(); ++p)
    {
      const auto  &cell = rotor_bottom_cells[p];
      const double x0 = cell->vertex(0)[0], dx = cell->vertex(1)[0] - x0;
      const auto   cu = rotor_bottom_trace(p, 1);
      for (unsigned int q = 0; q < aq.size(); ++q)
      {
        const double t = aq.point(q)[0], x = x0 + t * dx, w = aq.weight(q) * dx * 2.0 / L;
        C1 += poly(cu, t) * std::cos(d.k * x) * w, D1 += poly(cu, t) * std::sin(d.k * x) * w;
      }
    }
    result.rotor_amplitude_m = std::hypot(C1, D1);
  }

  // contact zones, F_N samples
  if (contact_on)
  {
    std::vector<ContactZone> segs;
    double total = 0, force_integral = 0, p_normal = 0, p_damp = 0, p_relax = 0;
    for (std::size_t p = 0; p < contact_pairs.size(); ++p)
    {
      const PairState ps = pair_state(p);
      const double x0 = ps.x0, dx = ps.dx;
      const auto &cc = ps.cc, &ff = ps.ff, &cs = ps.cs;
      std::vector<double> cuts = {0.0, 1.0};
      for (double t : roots_in_unit_interval(cc))
        cuts.push_back(t);
      if (!continuum())
        for (double t : roots_in_unit_interval(ff))
          cuts.push_back(t);
      std::sort(cuts.begin(), cuts.end());
      for (std::size_t s = 0; s + 1 < cuts.size(); ++s)
      {
        const double tm = 0.5 * (cuts[s] + cuts[s + 1]);
        if (poly(cc, tm) > 0 && poly(ff, tm) > 0)
        {
          const double a = x0 + cuts[s] * dx, b = x0 + cuts[s + 1] * dx;
          if (!segs.empty() && std::abs(segs.back().x_end - a) < 1e-12 * L)
            segs.back().x_end = b;
          else
            segs.push_back({a, b});
          total += b - a;
          for (int k = 0; k <= degree; ++k) // exact: F is a polynomial on the sub-segment
            force_integral += ff[k] * (std::pow(cuts[s + 1], k + 1) - std::pow(cuts[s], k + 1)) / (k + 1) * dx;
          { // power through the contact: F_N times the stator top's velocity -v_w dw_s/dx (any
            // upper side); into the point layer: the dashpot d_z c_dot^2 and the elastic energy
            // carried across the ends (c_dot = -v_w c')
            const QGauss<1> pq(degree + 2);
            const double    dz_coef = damping_scale * d_z_eff;
            for (unsigned int q = 0; q < pq.size(); ++q)
            {
              const double t = cuts[s] + (cuts[s + 1] - cuts[s]) * pq.point(q)[0];
              const double w = (cuts[s + 1] - cuts[s]) * pq.weight(q) * dx, v_sz = -v_w_now * dpoly(cs, t) / dx;
              p_normal += poly(ff, t) * v_sz * w;
              p_damp += dz_coef * v_sz * v_sz * w;
            }
            p_relax += 0.5 * v_w_now * k_z_eff * (std::pow(poly(cc, cuts[s]), 2) - std::pow(poly(cc, cuts[s + 1]), 2));
          }
        }
      }
      for (int k = 0; k <= 8; ++k)
      {
        const double t = k / 8.0;
        const double c = poly(cc, t), f = poly(ff, t);
        bool active = c > 0 && f > 0;
        result.samples.push_back({{x0 + t * dx, active ? f : 0.0, c, poly(cs, t)}});
      }
    }
    // periodic wrap: a zone through x~ = +-lambda/2
    if (segs.size() > 1 && std::abs(segs.front().x_begin + 0.5 * L) < 1e-12 * L &&
        std::abs(segs.back().x_end - 0.5 * L) < 1e-12 * L)
    {
      segs.front().x_begin = segs.back().x_begin - L;
      segs.pop_back();
    }
    result.zones = segs;
    result.alpha = total / L;
    if (!segs.empty())
    {
      const auto main = *std::max_element(segs.begin(), segs.end(), [](auto &a, auto &b) {
        return a.x_end - a.x_begin < b.x_end - b.x_begin;
      });
      result.b_m = -main.x_begin;
      result.c_m = main.x_end;
      // stator mid-plane u_z at c~, relative to its mean (App. B: w~_s(c~*))
      for (const auto &cell : mid_cells)
      {
        const double x0 = cell->vertex(0)[0], dx = cell->vertex(1)[0] - x0;
        if (main.x_end >= x0 && main.x_end <= x0 + dx)
        {
          result.w_s_at_c_m = poly(cell_trace(cell, tr_mid), (main.x_end - x0) / dx) - mean;
          break;
        }
      }
    }
    result.normal_force_integral_n = force_integral;
    // the stator's balance holds for every upper side (the stator has no loss); the layer's
    // split into dashpot and relaxation only for the point layer on a rigid rotor
    result.power.excitation             = excitation_power();
    result.power.stator_to_layer_normal = p_normal;
    if (!upper_mesh())
    {
      result.power.normal_damping    = p_damp;
      result.power.normal_relaxation = p_relax;
    }
  }
  result.n_dofs  = n_total;
  result.n_cells = triangulation.n_active_cells();
}

void PlanarModel::postprocess_tangential()
{
  assemble(false); // node states at the converged solution
  const auto  &m = scene.motor;
  const double L = m.wavelength_m;
  TangentialResult &t = result.tangential;
  t.solved          = true;
  t.rotor_speed_m_s = v_r_now;
  double integral = 0, power = 0;
  for (std::size_t j = 0; j < nodes.size(); ++j)
  {
    const NodeState &s = node_states[j];
    integral += nodes[j].weight * s.F_T;
    power += nodes[j].weight * s.F_T * s.v_rel;
    const double state = s.state == 0 ? NAN : s.state == 1 ? 0.0 : s.state == 2 ? 1.0 : -1.0;
    t.samples.push_back({{nodes[j].x, s.F_N, s.F_T, solution(i_g0 + j), s.v_rel, state}});
  }
  // stator top surface speed -v_w du_x/dx at the nodes, against the beam's (h_s/2) v_w w'' (eq. 12)
  std::vector<double> v_s(nodes.size());
  {
    for (std::size_t j = 0; j < nodes.size(); ++j)
    {
      const auto  &node = nodes[j];
      const double dx   = contact_pairs[node.pair].first->vertex(1)[0] - contact_pairs[node.pair].first->vertex(0)[0];
      v_s[j] = -v_w_now * dpoly(cell_trace(contact_pairs[node.pair].first, trx_top), node.t) / dx;
      t.stator_surface_speed_peak_m_s = std::max(t.stator_surface_speed_peak_m_s, v_s[j]);
      if (flexible())
      {
        const double sr = v_d_now * dpoly(rotor_bottom_trace(node.pair, 0), node.t) / dx;
        t.rotor_surface_speed_peak_m_s = std::max(t.rotor_surface_speed_peak_m_s, std::abs(sr));
      }
    }
    t.beam_surface_speed_peak_m_s = surface_speed_estimate();
    if (flexible())
      t.rotor_beam_surface_speed_peak_m_s = (0.5 * m.rotor.height_m + m.layer.height_m) * std::abs(v_d_now) * d.k * d.k *
                                            result.rotor_amplitude_m;
  }
  t.tangential_force_integral_n = tangential_integral;
  result.power.stator_to_layer_tangential = tangential_stator_power;
  result.power.output                     = v_r_now * tangential_integral;
  if (!upper_mesh() && d_t > 0)
  { // the layer tip's balance, node by node: v_d g' from the tip's force balance
    // F_T = k_t g + d_t v_d g' (stick: v_d g' = v_s - v_r), v_rel = v_s - v_r - v_d g'
    PowerBalance &pb = result.power;
    pb.friction = pb.tangential_damping = pb.tangential_relaxation = 0;
    for (std::size_t j = 0; j < nodes.size(); ++j)
    {
      const NodeState &s = node_states[j];
      if (s.state == 0)
        continue;
      const double g = solution(i_g0 + j), vg = (s.F_T - k_t * g) / d_t, v_rel = v_s[j] - v_r_now - vg;
      pb.friction += nodes[j].weight * s.F_T * v_rel;
      pb.tangential_damping += nodes[j].weight * d_t * vg * vg;
      if (node_states[(j + nodes.size() - 1) % nodes.size()].state == 0) // the material leaves the zone here
        pb.tangential_relaxation += 0.5 * std::abs(v_d_now) * k_t * g * g;
    }
  }
  t.nodal_force_integral_n      = integral;
  t.motor_force_n               = -m.n_waves * tangential_integral; // eq. (45), driving force positive
  t.friction_power_w            = m.n_waves * power;
  // the mount's x-force on the stator through the mean-u_x multiplier (= int F_T when coupled)
  t.stator_reaction_n = -kappa_x * solution(i_lx) * m.stator.height_m * L;
  // the load on the flexible rotor through its mean-u_x multiplier (= -int F_T when coupled)
  t.rotor_reaction_n = flexible() ? -kappa_xr * solution(i_rx) * m.rotor.height_m * L : 0.0;

  // subzones of the main zone [-b~, c~] in material order (decreasing x~), transitions where F_T's
  // projection changes branch inside the segment, else by linear interpolation of the stick margin
  // mu F_N - |F_T|
  if (result.zones.empty())
    return;
  const double c = result.c_m, b = result.b_m;
  std::vector<std::size_t> order;
  for (std::size_t j = 0; j < nodes.size(); ++j)
  {
    double x = nodes[j].x;
    if (x > c)
      x -= L;
    if (x >= -b && node_states[j].state != 0)
      order.push_back(j);
  }
  auto xs = [&](std::size_t j) { return nodes[j].x > c ? nodes[j].x - L : nodes[j].x; };
  std::sort(order.begin(), order.end(), [&](auto a, auto b2) { return xs(a) > xs(b2); });
  if (order.empty())
    return;
  auto state_of = [&](std::size_t j) { return node_states[j].state == 1 ? 0 : node_states[j].state == 2 ? 1 : -1; };
  t.transition_points_m.push_back(c);
  Subzone z{c, -b, state_of(order[0])};
  for (std::size_t k = 1; k < order.size(); ++k)
  {
    const std::size_t a = order[k - 1], bb = order[k];
    if (state_of(a) == state_of(bb))
      continue;
    const double ma = node_states[a].margin, mb = node_states[bb].margin;
    const bool   across_stick = (ma >= 0) != (mb >= 0);
    const double w = across_stick ? ma / (ma - mb) : 0.5;
    double       x = xs(a) + (xs(bb) - xs(a)) * w;
    if (std::isfinite(node_states[bb].x_transition) && (bb + 1) % nodes.size() == a) // found inside the segment
      x = node_states[bb].x_transition > c ? node_states[bb].x_transition - L : node_states[bb].x_transition;
    z.x_downstream = x;
    t.subzones.push_back(z);
    t.transition_points_m.push_back(x);
    z = Subzone{x, -b, state_of(bb)};
  }
  t.subzones.push_back(z);
  t.transition_points_m.push_back(-b);
}

void PlanarModel::output_results() const
{
  if (opts.vtu_file.empty() || !is_writer())
    return;
  Vector<double> u(n_dofs);
  for (types::global_dof_index i = 0; i < n_dofs; ++i)
    u(i) = solution(i);
  Vector<float> material(triangulation.n_active_cells());
  for (const auto &cell : triangulation.active_cell_iterators())
    material(cell->active_cell_index()) = cell->material_id();
  DataOut<2> data_out;
  data_out.attach_dof_handler(dof_handler);
  std::vector<DataComponentInterpretation::DataComponentInterpretation> interp(
    2, DataComponentInterpretation::component_is_part_of_vector);
  data_out.add_data_vector(u, std::vector<std::string>(2, "displacement"), DataOut<2>::type_dof_data, interp);
  data_out.add_data_vector(material, "material");
  data_out.build_patches(degree);
  const std::string tmp = opts.vtu_file + ".tmp";
  {
    std::ofstream out(tmp);
    data_out.write_vtu(out);
    require(out.good(), ("cannot write " + tmp));
  }
  std::rename(tmp.c_str(), opts.vtu_file.c_str());
}

NormalContactResult PlanarModel::run()
{
  t_start = std::chrono::steady_clock::now();
  make_grid();
  setup_system();
  if (opts.verbose)
    std::cerr << fmt::format("usm-fem planar: {} cells, {} unknowns, degree {}, layer {}, plane {}\n",
                             triangulation.n_active_cells(), n_total, degree, scene.fem->layer_model,
                             scene.fem->plane_condition);

  // 1. free stator (linear): the excitation that gives the target A_1, no contact
  const bool want_contact = contact_on;
  contact_on       = false;
  amplitude_linear = true;
  bool ok          = newton("free stator");
  amplitude_linear = false;
  if (ok && scene.operating_point.stator_amplitude_m)
    ok = newton("free stator |A1,B1|");
  if (ok && want_contact)
  {
    // 2. start: stator moved by -p/k_s, rotor from the Winkler estimate of a sinusoidal stator
    //    (sin th - th cos th = p lambda k / (2 k_eff w^), Sec. 4 of the brief / reduced model)
    const auto  &m   = scene.motor;
    const double w   = std::max(std::hypot(A1, B1), 1e-12);
    const double k_e = continuum() ? d.k_z / (1 + 1 / scene.fem->normal_penalty_factor) : d.k_z;
    const double rhs = preload_total * d.k / (2 * k_e * w);
    double th = M_PI;
    if (rhs < M_PI)
    {
      double a = 0, b = M_PI;
      for (int i = 0; i < 200; ++i)
      {
        const double mth = 0.5 * (a + b);
        (std::sin(mth) - mth * std::cos(mth) < rhs ? a : b) = mth;
      }
      th = 0.5 * (a + b);
    }
    const double shift = m.stator.foundation_n_m2 > 0 ? -d.p / m.stator.foundation_n_m2 : 0.0;
    const unsigned int nd = fe.n_dofs_per_cell();
    std::vector<types::global_dof_index> idx(nd);
    std::vector<bool> done(n_dofs, false);
    solution(i_wr) = shift + w * std::cos(th) - (rhs >= M_PI ? d.p / k_e : 0.0);
    for (const auto &cell : dof_handler.active_cell_iterators())
    {
      cell->get_dof_indices(idx);
      for (unsigned int j = 0; j < nd; ++j)
        if (!done[idx[j]] && fe.system_to_component_index(j).first == 1)
        {
          done[idx[j]] = true;
          solution(idx[j]) = cell->material_id() == stator_id ? solution(idx[j]) + shift : solution(i_wr);
        }
    }
    constraints.distribute(solution);
    contact_on    = true;
    damping_scale = 0.0;
    ok            = newton("contact, elastic layer");
    // 3. continuation in d_z from the symmetric elastic solution (Sec. 3.3)
    if (ok && (continuum() ? have_viscous : d_z_eff > 0))
    {
      double done_s = 0, ds = 1.0;
      Vector<double> last = solution;
      while (ok && done_s < 1.0)
      {
        damping_scale = std::min(1.0, done_s + ds);
        if (newton(fmt::format("contact, d_z x {:.3g}", damping_scale)))
          done_s = damping_scale, last = solution, ds = std::min(1.0, 2 * ds);
        else if (ds > 1.0 / 64)
          solution = last, ds *= 0.5;
        else
          ok = false;
      }
    }
  }
  if (ok && opts.tangential && want_contact)
  {
    // 4. stick/slip on the converged normal state: first decoupled (the recurrences alone),
    //    then with F_T acting on the bodies, by continuation in that coupling if needed
    tangential_on = true;
    const double target = coupling_scale;
    const Vector<double> normal_state = solution;
    coupling_scale = 0.0;
    ok = newton("stick/slip, decoupled");
    if (ok && target > 0)
      ok = continue_coupling(target);
    if (!ok && target > 0)
      coupling_scale = target, ok = continue_tangential_penalty(normal_state);
  }
  finish(ok);
  return result;
}

bool PlanarModel::continue_coupling(const double target)
{
  double done_s = coupling_scale, ds = target - coupling_scale;
  Vector<double> last = solution;
  bool ok = true;
  while (ok && done_s < target)
  {
    coupling_scale = std::min(target, done_s + ds);
    if (newton(fmt::format("stick/slip, F_T on the bodies x {:.3g}", coupling_scale)))
      done_s = coupling_scale, last = solution, ds = std::min(target, 2 * ds);
    else if (ds > target / (continuum() ? 8 : 64)) // the continuum has the eps_T continuation to fall back on
      solution = last, ds *= 0.5;
    else
      ok = false;
  }
  return ok;
}

bool PlanarModel::restart_decoupled(const Vector<double> &start)
{
  // With F_T fed back the stick/slip problem need not have a unique solution, and the node states
  // followed from the last speed may belong to a branch that has ended (Newton then stagnates
  // with the states frozen). The decoupled problem's states follow from the upwind sweep alone:
  // restart there from the last converged state and continue in the coupling, as a cold start does.
  if (!tangential_on || coupling_scale == 0)
    return false;
  const double target = coupling_scale;
  solution = start, coupling_scale = 0.0;
  if (opts.verbose)
    std::cerr << fmt::format("  [v_r = {:.5g} m/s] restart from the decoupled problem\n", v_r_now);
  bool ok = newton("stick/slip, decoupled") && continue_coupling(target);
  coupling_scale = target;
  if (!ok)
    ok = continue_tangential_penalty(start);
  return ok;
}

bool PlanarModel::continue_tangential_penalty(const Vector<double> &start)
{
  // The continuum layer's tangential penalty eps_T is a numerical parameter (F_motor converges as
  // eps_T grows, see the tests); the coupled problem is much better conditioned for a soft one.
  // Solve there (decoupled, then coupled) and raise eps_T to its value from converged states,
  // rescaling g = F_T / eps_T with it.
  if (!continuum() || !tangential_on || coupling_scale == 0)
    return false;
  const double k_target = k_t, target = coupling_scale;
  auto set_penalty = [&](double k) { // and rescale the current g to the same F_T
    for (std::size_t j = 0; j < nodes.size(); ++j)
      solution(i_g0 + j) *= k_t / k;
    set_slip_penalty(k);
  };
  solution = start; // its g belong to the target penalty
  set_penalty(k_target / 16);
  coupling_scale = 0.0;
  if (opts.verbose)
    std::cerr << fmt::format("  [v_r = {:.5g} m/s] continuation in eps_T from 1/16 of its value\n", v_r_now);
  bool ok = newton("stick/slip, soft eps_T, decoupled") && continue_coupling(target);
  coupling_scale = target;
  double growth = 2.0, k_last = k_t;
  Vector<double> last = solution;
  while (ok && k_t < k_target)
  {
    set_penalty(std::min(k_target, k_t * growth));
    if (newton(fmt::format("stick/slip, eps_T x {:.3g}", k_t / k_target)))
      last = solution, k_last = k_t, growth = std::min(2.0, growth * growth);
    else if (growth > 1.05)
      set_slip_penalty(k_last), solution = last, growth = std::sqrt(growth);
    else
      ok = false;
  }
  if (!ok) // leave the target penalty in place (the caller restores its own state)
    set_slip_penalty(k_target);
  return ok;
}

bool PlanarModel::solve_at_speed(const double v_r)
{
  t_start = std::chrono::steady_clock::now();
  result  = NormalContactResult{};
  t_assemble = t_solve = 0;
  // continuation in v_r: on failure, halve the step from the last converged speed
  const Vector<double> start = solution;
  double v_done = v_r_now, step = v_r - v_r_now;
  Vector<double> last = solution;
  bool ok = true;
  while (ok && v_done != v_r)
  {
    const double v = std::abs(v_r - v_done) <= std::abs(step) ? v_r : v_done + step;
    v_r_now = v, v_d_now = v - v_w_now;
    if (newton(fmt::format("v_r = {:.5g} m/s", v)) || restart_decoupled(last))
      v_done = v, last = solution, step *= 2; // grow the step again after a retaken one
    else if (std::abs(step) > 1e-3 * std::abs(v_r - v_done) + 1e-9)
      solution = last, step *= 0.25;
    else
      ok = false;
  }
  if (!ok)
    solution = start, v_r_now = v_done, v_d_now = v_done - v_w_now;
  finish(ok);
  return ok;
}

void PlanarModel::trace_frequency(const int direction, const double f_min, const double f_max, const int max_steps,
                                  const double step, std::vector<std::array<double, 4>> &points, std::string &end,
                                  int &steps)
{
  // weighted norm: the unknowns relative to the start's stator amplitude (the mean shift -p/k_s
  // does not move with f; M^ is held), the frequency relative to the start frequency
  const double f0     = frequency_hz();
  const double u_ref2 = double(n_dofs) * std::max(1e-30, A1 * A1 + B1 * B1);
  const double w_f = 1.0 / (f0 * f0);
  auto set_frequency = [&](double f) {
    v_w_now = 2 * M_PI * f / d.k;
    v_d_now = v_r_now - v_w_now;
  };
  auto dot_w = [&](const Vector<double> &a, double af, const Vector<double> &b, double bf) {
    double s = 0;
    for (types::global_dof_index i = 0; i < n_total; ++i)
      if (i != i_M)
        s += a(i) * b(i);
    return s / u_ref2 + af * bf * w_f;
  };
  // dR/df by central differences (R is linear in v_w^2 and v_w: exact up to round-off)
  auto residual_f = [&](double f, Vector<double> &Rf) {
    const double h = 1e-6 * f;
    set_frequency(f + h);
    assemble(false);
    Rf = residual;
    set_frequency(f - h);
    assemble(false);
    Rf -= residual;
    Rf /= 2 * h;
    set_frequency(f);
  };
  const double tol = std::max(scene.fem->tolerance, 1e-9);
  // first tangent from J dU/df = -dR/df at the start
  Vector<double> tU(n_total), Rf(n_total);
  double         tf = 1.0;
  {
    residual_f(f0, Rf);
    assemble(true);
    linear_solver.factorize(jacobian_matrix);
    tU = Rf;
    tU *= -1.0;
    linear_solver.solve(tU);
    constraints.distribute(tU);
    const double nrm = std::sqrt(dot_w(tU, tf, tU, tf));
    tU *= direction / nrm;
    tf = direction / nrm;
  }
  double         ds = step, f = f0;
  Vector<double> U = solution, z1(n_total), z2(n_total);
  const double   amp0 = std::hypot(A1, B1);
  end = "maximum number of steps";
  for (int k = 0; k < max_steps; ++k)
  {
    // predictor
    Vector<double> Xp = U;
    Xp.add(ds, tU);
    const double fp = f + ds * tf;
    solution        = Xp;
    set_frequency(fp);
    bool   ok = false;
    double fc = fp;
    for (int it = 0; it < 15; ++it)
    {
      residual_f(fc, Rf);
      assemble(true);
      const double rel = residual_measure();
      Vector<double> dX = solution;
      dX -= Xp;
      const double N = dot_w(tU, tf, dX, fc - fp);
      if (rel < tol && std::abs(N) < 1e-10)
      {
        ok = true;
        break;
      }
      linear_solver.factorize(jacobian_matrix);
      z1 = residual;
      z1 *= -1.0;
      linear_solver.solve(z1);
      constraints.distribute(z1);
      z2 = Rf;
      z2 *= -1.0;
      linear_solver.solve(z2);
      constraints.distribute(z2);
      const double df = (-N - dot_w(tU, 0.0, z1, 0.0)) / (dot_w(tU, 0.0, z2, 0.0) + tf * w_f);
      solution.add(1.0, z1);
      solution.add(df, z2);
      fc += df;
      set_frequency(fc);
    }
    if (!ok)
    {
      solution = U;
      set_frequency(f);
      ds *= 0.5;
      if (ds < 1e-6 * step)
      {
        end = "step size underflow (corrector did not converge)";
        break;
      }
      --k;
      continue;
    }
    // secant tangent, orientation kept
    Vector<double> dU = solution;
    dU -= U;
    const double dfs = fc - f, nrm = std::sqrt(dot_w(dU, dfs, dU, dfs));
    // a turning point inside the step (f reverses): retake it with smaller steps, so that the
    // points are dense around every fold and its refinement is accurate
    const double amp_new = std::hypot(A1, B1), amp_old = points.empty() ? amp0 : points.back()[1];
    if ((dfs * tf < 0 || std::abs(amp_new - amp_old) > 0.25 * amp_old) && ds > step / 256)
    {
      solution = U;
      set_frequency(f);
      ds *= 0.25;
      --k;
      continue;
    }
    tU = dU;
    tU /= nrm;
    tf = dfs / nrm;
    U  = solution;
    f  = fc;
    ++steps;
    const auto pt = branch_point();
    points.push_back(pt);
    if (opts.verbose && steps % 10 == 0)
      std::cerr << fmt::format("  [resonance] step {}: f = {:.1f} Hz, amplitude {:.4g} um, alpha {:.4f}\n", steps, f,
                               1e6 * pt[1], pt[2]);
    if (f < f_min || f > f_max)
    {
      end = "frequency range";
      break;
    }
    if (pt[2] < 0.02)
    {
      end = "contact shrinks to a line (alpha < 2 %)";
      break;
    }
    if (pt[1] > 10 * amp0)
    {
      end = "amplitude diverges (contact damping vanishes as alpha -> 0; undamped stator)";
      break;
    }
    ds = std::min(4 * step, 1.3 * ds);
  }
}

void PlanarModel::finish(const bool ok)
{
  result.converged = ok;
  if (!ok)
  {
    result.failure = fmt::format("Newton did not converge in {} iterations per stage (relative residual "
                                 "history on stderr, tolerance {})",
                                 scene.fem->max_iterations, scene.fem->tolerance);
    if (is_writer())
    {
      std::cerr << "usm-fem planar: NOT CONVERGED; residual history:";
      for (double r : result.residual_history)
        std::cerr << fmt::format(" {:.2e}", r);
      std::cerr << "\n";
    }
  }
  else
  {
    postprocess();
    if (tangential_on)
      postprocess_tangential();
    output_results();
  }
  result.n_dofs          = n_total;
  result.n_cells         = triangulation.n_active_cells();
  result.assemble_time_s = t_assemble;
  result.solve_time_s    = t_solve;
  result.wall_time_s     = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
}
} // namespace

ResonanceResult solve_resonance(const Scene &scene, const double f_min, const double f_max, const int max_steps,
                                const double step, const SolveOptions &options)
{
  if (!scene.fem)
    throw std::runtime_error(scene.source_file + ": the scene has no models.fem section");
  const auto      t0 = std::chrono::steady_clock::now();
  ResonanceResult out;
  SolveOptions    o = options;
  o.tangential      = false;
  o.vtu_file.clear();
  try
  {
    std::vector<std::array<double, 4>> down, up;
    {
      PlanarModel model(scene, o);
      const NormalContactResult start = model.run();
      if (!start.converged)
      {
        out.failure = "operating point: " + start.failure;
        return out;
      }
      out.moment_amplitude_n = start.moment_amplitude_n;
      model.hold_moment();
      const auto cp = model.checkpoint();
      const auto p0 = model.branch_point();
      model.trace_frequency(-1, f_min, f_max, max_steps, step, down, out.low_end, out.steps);
      model.restore(cp);
      model.hold_moment();
      model.trace_frequency(+1, f_min, f_max, max_steps, step, up, out.high_end, out.steps);
      out.points.assign(down.rbegin(), down.rend());
      out.points.push_back(p0);
      out.points.insert(out.points.end(), up.begin(), up.end());
    }
    out.traces.push_back({"from operating point, down", out.low_end, down});
    out.traces.push_back({"from operating point, up", out.high_end, up});
    // the jump frequencies: sweeps at fixed M^ from the ends of the range (the branch through
    // the operating point need not be the one a sweep follows)
    for (const int dir : {+1, -1})
    {
      Scene s = scene;
      s.operating_point.frequency_hz       = dir > 0 ? f_min : f_max;
      s.operating_point.stator_amplitude_m = std::nullopt;
      s.operating_point.moment_amplitude_n = out.moment_amplitude_n;
      PlanarModel model(s, o);
      ResonanceResult::Trace t{dir > 0 ? "sweep up from f_min" : "sweep down from f_max", "", {}};
      const NormalContactResult start = model.run();
      if (!start.converged)
        t.end = "no converged start: " + start.failure;
      else
      {
        model.hold_moment();
        t.points.push_back(model.branch_point());
        model.trace_frequency(dir, f_min * (1 - 1e-9), f_max * (1 + 1e-9), max_steps, step, t.points, t.end, out.steps);
      }
      out.traces.push_back(t);
    }
    // turning points: local extrema of f along each trace, refined by a parabola in arclength
    for (std::size_t ti = 0; ti < out.traces.size(); ++ti)
    {
      const auto &P = ti == 0 ? out.points : out.traces[ti].points; // trace 0: the whole branch
      if (ti == 1)
        continue;
      for (std::size_t i = 1; i + 1 < P.size(); ++i)
      {
        const double a = P[i][0] - P[i - 1][0], b = P[i + 1][0] - P[i][0];
        if (a * b >= 0)
          continue;
        auto dist = [&](std::size_t u, std::size_t v) {
          return std::hypot((P[v][0] - P[u][0]) / P[i][0], (P[v][1] - P[u][1]) / P[i][1]);
        };
        const double s0 = -dist(i - 1, i), s2 = dist(i, i + 1);
        const double f0 = P[i - 1][0], f1 = P[i][0], f2 = P[i + 1][0];
        const double A0 = P[i - 1][1], A1v = P[i][1], A2 = P[i + 1][1];
        // f(s) = f1 + c1 s + c2 s^2 through (s0, f0), (0, f1), (s2, f2)
        const double c2 = ((f2 - f1) / s2 - (f0 - f1) / s0) / (s2 - s0);
        const double c1 = (f2 - f1) / s2 - c2 * s2;
        const double s_star = c2 != 0 ? -c1 / (2 * c2) : 0.0;
        const double f_star = f1 + c1 * s_star + c2 * s_star * s_star;
        const double d2     = ((A2 - A1v) / s2 - (A0 - A1v) / s0) / (s2 - s0);
        const double d1     = (A2 - A1v) / s2 - d2 * s2;
        out.folds.push_back({{f_star, A1v + d1 * s_star + d2 * s_star * s_star}});
        if (ti == 2 && a > 0 && std::isnan(out.sweep_up_jump_hz))
          out.sweep_up_jump_hz = f_star;
        if (ti == 3 && a < 0 && std::isnan(out.sweep_down_jump_hz))
          out.sweep_down_jump_hz = f_star;
      }
    }
    out.converged = true;
  }
  catch (const dealii::ExceptionBase &e)
  {
    throw std::runtime_error(e.what());
  }
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

SpeedForceResult solve_speed_force(const Scene &scene_in, const int points, const double beyond,
                                   const SolveOptions &options)
{
  if (!scene_in.fem)
    throw std::runtime_error(scene_in.source_file + ": the scene has no models.fem section");
  const auto t0 = std::chrono::steady_clock::now();
  SpeedForceResult out;
  Scene scene = scene_in;
  scene.operating_point.rotor_speed_m_s = 0.0; // stall
  SolveOptions o = options;
  o.tangential   = true;
  o.vtu_file.clear();
  try
  {
    PlanarModel model(scene, o);
    auto fail = [&](const std::string &what) {
      out.converged = false;
      out.failure   = what + ": " + model.last_result().failure;
      out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return out;
    };
    const NormalContactResult stall = model.run();
    ++out.solves;
    if (!stall.converged)
      return fail("stall (v_r = 0)");
    const auto stall_state = model.checkpoint();
    out.stall_force_n      = stall.tangential.motor_force_n;
    out.drives_at_stall    = out.stall_force_n > 0;
    double v_nl            = NAN;
    if (out.drives_at_stall)
    {
      // coarse march towards negative v_r (the rotor runs against the wave, Sec. 2) until the
      // motor force changes sign; then Illinois regula falsi on the bracket
      const double step = -0.1 * std::max(model.surface_speed_estimate(), 1e-6);
      double va = 0, fa = out.stall_force_n, vb = NAN, fb = NAN;
      auto   ca = stall_state;
      decltype(ca) cb;
      for (int i = 1; i <= 60 && std::isnan(vb); ++i)
      {
        const double v = i * step;
        if (!model.solve_at_speed(v))
          return fail(fmt::format("v_r = {:.4g} m/s", v));
        ++out.solves;
        const double f = model.last_result().tangential.motor_force_n;
        if (f > 0)
          va = v, fa = f, ca = model.checkpoint();
        else
          vb = v, fb = f, cb = model.checkpoint();
        if (options.verbose)
          progress(fmt::format("fem speed-force: bracketing the no-load speed, v_r = {:.4f} m/s, F = {:.3f} N", v, f));
      }
      if (std::isnan(vb))
        return fail("no sign change of F_motor down to 6x the stator surface speed");
      int side = 0;
      for (int it = 0; it < 60; ++it)
      {
        const double v = vb - fb * (vb - va) / (fb - fa);
        model.restore(std::abs(v - va) < std::abs(v - vb) ? ca : cb);
        if (!model.solve_at_speed(v))
          return fail(fmt::format("no-load search, v_r = {:.6g} m/s", v));
        ++out.solves;
        const double f = model.last_result().tangential.motor_force_n;
        v_nl           = v;
        out.no_load    = model.last_result();
        if (std::abs(f) < 1e-9 * scene.motor.axial_force_n || std::abs(vb - va) < 1e-9 * std::abs(v))
          break;
        if (f > 0)
        {
          va = v, fa = f, ca = model.checkpoint();
          if (side == 1)
            fb *= 0.5;
          side = 1;
        }
        else
        {
          vb = v, fb = f, cb = model.checkpoint();
          if (side == -1)
            fa *= 0.5;
          side = -1;
        }
      }
    }
    out.no_load_speed_m_s = v_nl;
    // the curve: from stall to `beyond` times the no-load speed (or the surface speed estimate)
    const double v_end = beyond * (std::isnan(v_nl) ? -model.surface_speed_estimate() : v_nl);
    model.restore(stall_state);
    out.points.push_back(stall);
    for (int i = 1; i < points; ++i)
    {
      const double v = v_end * i / (points - 1);
      if (!model.solve_at_speed(v))
        return fail(fmt::format("speed-force point v_r = {:.4g} m/s", v));
      ++out.solves;
      out.points.push_back(model.last_result());
      if (options.verbose)
        progress(fmt::format("fem speed-force: point {}/{}: v_r = {:.4f} m/s, F_motor = {:.3f} N", i + 1, points, v,
                             model.last_result().tangential.motor_force_n));
    }
    out.converged = true;
  }
  catch (const dealii::ExceptionBase &e)
  {
    throw std::runtime_error(e.what());
  }
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

double PlanarModel::excitation_power() const
{
  // F_ext = -int sigma0 eps(phi) b dA does work on the stator material moving with u_dot = -v_w du/dx:
  // P = v_w int sigma0 d/dx eps_xx(u) b dA, with b sigma0 = 12 M~(x) z / h^3 (M~ is the section's
  // moment, eq. 21). By parts in x (periodic): -v_w int d(b sigma0)/dx eps_xx dA, with the square
  // wave's jumps [S] at x = -+lambda/4 as -v_w sum [S] int 12 M^ z / h^3 eps_xx(x_j, z) dz
  // (eps_xx averaged over both sides).
  const auto  &m  = scene.motor;
  const double hs = m.stator.height_m, M = solution(i_M);
  double P = 0;
  if (scene.operating_point.excitation == Excitation::first_harmonic)
  {
    QGauss<2>   quad(degree + 2);
    FEValues<2> fv(fe, quad, update_gradients | update_quadrature_points | update_JxW_values);
    const FEValuesExtractors::Vector disp(0);
    std::vector<Tensor<2, 2>> grad(quad.size());
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->material_id() == stator_id)
      {
        fv.reinit(cell);
        fv[disp].get_function_gradients(solution, grad);
        for (unsigned int q = 0; q < quad.size(); ++q)
        {
          const double x = fv.quadrature_point(q)[0], z = fv.quadrature_point(q)[1];
          const double dsigma = 12.0 * M * z / (hs * hs * hs) * (-d.k * std::sin(d.k * x));
          P += -v_w_now * dsigma * grad[q][0][0] * fv.JxW(q);
        }
      }
    return P;
  }
  const double    L = m.wavelength_m;
  const QGauss<1> zq(degree + 2);
  for (const auto &cell : dof_handler.active_cell_iterators())
    if (cell->material_id() == stator_id)
      for (const double xj : {-0.25 * L, 0.25 * L})
        for (int side = 0; side < 2; ++side) // side 0: x_j is the cell's right edge, 1: its left edge
        {
          const double xe = side == 0 ? cell->vertex(1)[0] : cell->vertex(0)[0];
          if (std::abs(xe - xj) > 1e-9 * L)
            continue;
          const double jump = xj < 0 ? 2.0 : -2.0; // S = -1 -> +1 at -lambda/4, +1 -> -1 at +lambda/4
          std::vector<Point<2>> pts;
          for (unsigned int q = 0; q < zq.size(); ++q)
            pts.emplace_back(side == 0 ? 1.0 : 0.0, zq.point(q)[0]);
          FEValues<2> fv(fe, Quadrature<2>(pts), update_gradients | update_quadrature_points);
          fv.reinit(cell);
          const FEValuesExtractors::Vector disp(0);
          std::vector<Tensor<2, 2>> grad(pts.size());
          fv[disp].get_function_gradients(solution, grad);
          const double dz = cell->vertex(2)[1] - cell->vertex(0)[1];
          for (unsigned int q = 0; q < pts.size(); ++q)
          {
            const double z = fv.quadrature_point(q)[1];
            P += -v_w_now * jump * 12.0 * M * z / (hs * hs * hs) * 0.5 * grad[q][0][0] * zq.weight(q) * dz;
          }
        }
  return P;
}

LayerDissipation PlanarModel::layer_dissipation()
{
  require(continuum() && !flexible(), "layer dissipation check: needs layer_model = continuum and a rigid rotor");
  make_grid();
  setup_system();
  require(have_viscous, "layer dissipation check: the layer has no damping (tan delta = 0)");
  const auto  &m  = scene.motor;
  const double a  = 1e-6, z_top = 0.5 * m.stator.height_m + m.layer.height_m;
  // the traveling field at the layer's support points (top: u = 0, the rigid rotor with w_r0 = 0)
  const unsigned int nd = fe.n_dofs_per_cell();
  std::vector<types::global_dof_index> idx(nd);
  solution = 0;
  for (const auto &cell : dof_handler.active_cell_iterators())
    if (cell->material_id() == layer_id)
    {
      cell->get_dof_indices(idx);
      for (unsigned int j = 0; j < nd; ++j)
      {
        const Point<2> x = cell->vertex(0) + Point<2>(fe.unit_support_point(j)[0] * (cell->vertex(1)[0] - cell->vertex(0)[0]),
                                                       fe.unit_support_point(j)[1] * (cell->vertex(2)[1] - cell->vertex(0)[1]));
        const double f = a * (z_top - x[1]) / m.layer.height_m;
        solution(idx[j]) = fe.system_to_component_index(j).first == 0 ? f * std::cos(d.k * x[0]) : f * std::sin(d.k * x[0]);
      }
    }
  constraints.distribute(solution);
  // stored energy 1/2 u^T K_l u by quadrature; viscous power v_d^2 (P u)^T V u = v_d^2 theta (Pu)^T K_l (Pu)
  const Elastic el = elastic(m.layer.youngs_modulus_pa, m.layer.poisson_ratio, m.contact_width_m, 0.0, 0.0, plane_stress);
  QGauss<2>     quad(degree + 1);
  FEValues<2>   fv(fe, quad, update_gradients | update_JxW_values);
  const FEValuesExtractors::Vector disp(0);
  std::vector<SymmetricTensor<2, 2>> eps(quad.size());
  double U = 0;
  for (const auto &cell : dof_handler.active_cell_iterators())
    if (cell->material_id() == layer_id)
    {
      fv.reinit(cell);
      fv[disp].get_function_symmetric_gradients(solution, eps);
      for (unsigned int q = 0; q < quad.size(); ++q)
        U += 0.5 * el.stiffness(eps[q], eps[q]) * fv.JxW(q);
    }
  Vector<double> Pu(n_total), VU(n_total);
  material_derivative.vmult(Pu, solution);
  viscous_matrix.vmult(VU, solution);
  LayerDissipation r;
  r.power_w         = v_d_now * v_d_now * (Pu * VU);
  r.stored_energy_j = U;
  const double omega = d.k * std::abs(v_d_now), period = m.wavelength_m / std::abs(v_d_now);
  r.loss_factor = r.power_w * period / (4 * M_PI * U);
  r.expected    = d.theta_c * m.layer.normal_damping_factor * omega;
  r.n_dofs      = n_total;
  return r;
}

LayerDissipation layer_dissipation_per_cycle(const Scene &scene)
{
  SolveOptions o;
  o.verbose = false;
  PlanarModel model(scene, o);
  return model.layer_dissipation();
}

NormalContactResult solve_normal_contact(const Scene &scene, const SolveOptions &options)
{
  if (!scene.fem)
    throw std::runtime_error(scene.source_file + ": the scene has no models.fem section");
  try
  {
    PlanarModel model(scene, options);
    return model.run();
  }
  catch (const dealii::ExceptionBase &e)
  {
    throw std::runtime_error(e.what());
  }
}
} // namespace usm::fem
