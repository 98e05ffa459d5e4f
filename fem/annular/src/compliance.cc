// Harmonic strip compliances of the annular model (issue 14): for every harmonic m = 0..M the
// modal model's operator K(m n_w) - (m Omega)^2 M (AnnulusHarmonicOperator, the wave frame turns
// the time derivative into -(Omega / n_w) d/dtheta~, so harmonic m n_w oscillates at m Omega) is
// factorised once (UMFPACK) and back-substituted for a unit u_z load on each surface node of the
// contact strip and for the piezo eigenstrain (m = 1). Harmonics are distributed round-robin over
// the MPI ranks; each rank factorises its own and the dense results are broadcast.
// The stator is undamped (Table 1: eta_s = 0), so every operator is real and symmetric; the
// quarter-period shifted pattern has the same compliance.
#include "annular_internal.h"

#include <usm/fem/annulus_operator.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

namespace usm::fem
{
using namespace dealii;

namespace
{
struct StationDofs
{
  double r;
  std::array<types::global_dof_index, 3> dof; // U_r, U_theta, U_z
};

/// Block inverse iteration (4 vectors, Rayleigh-Ritz) with the factorised K - sigma M: the
/// eigenvalue nearest sigma and its residual |K x - l M x| / |K x|. The block makes the rate
/// |l_1 - sigma| / |l_5 - sigma| instead of |l_1 - sigma| / |l_2 - sigma| (the spectrum is dense at
/// high orders). Constrained entries are kept zero, so the clamp's spurious eigenvalues never enter.
std::pair<double, double> nearest_eigenvalue(const SparseDirectUMFPACK &lu, const SparseMatrix<double> &K,
                                             const SparseMatrix<double> &M, const AffineConstraints<double> &c,
                                             const double sigma)
{
  constexpr unsigned int b = 4;
  const unsigned int n = K.m();
  std::vector<Vector<double>> X(b, Vector<double>(n)), Y(b, Vector<double>(n)), KY(b, Vector<double>(n)),
    MY(b, Vector<double>(n));
  for (unsigned int k = 0; k < b; ++k) // deterministic start vectors with every component present
    for (unsigned int i = 0; i < n; ++i)
      X[k][i] = c.is_constrained(i) ? 0.0 : 1.0 + 0.37 * std::sin((1.7 + k) * i + k);
  double lambda = 0, previous = std::numeric_limits<double>::max();
  Eigen::VectorXd ritz;
  Eigen::MatrixXd C;
  for (int it = 0; it < 300; ++it)
  {
    for (unsigned int k = 0; k < b; ++k)
    {
      M.vmult(Y[k], X[k]);
      lu.solve(Y[k]);
      for (unsigned int i = 0; i < n; ++i)
        if (c.is_constrained(i))
          Y[k][i] = 0;
      K.vmult(KY[k], Y[k]);
      M.vmult(MY[k], Y[k]);
    }
    Eigen::MatrixXd Kr(b, b), Mr(b, b);
    for (unsigned int k = 0; k < b; ++k)
      for (unsigned int l = 0; l < b; ++l)
        Kr(k, l) = Y[k] * KY[l], Mr(k, l) = Y[k] * MY[l];
    Kr = 0.5 * (Kr + Kr.transpose()), Mr = 0.5 * (Mr + Mr.transpose());
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ges(Kr, Mr);
    ritz = ges.eigenvalues(), C = ges.eigenvectors();
    unsigned int best = 0;
    for (unsigned int k = 1; k < b; ++k)
      if (std::abs(ritz(k) - sigma) < std::abs(ritz(best) - sigma))
        best = k;
    lambda = ritz(best);
    for (unsigned int k = 0; k < b; ++k) // Ritz vectors, M-orthonormal; the nearest one first
    {
      const unsigned int col = k == 0 ? best : (k == best ? 0 : k);
      X[k] = 0;
      for (unsigned int l = 0; l < b; ++l)
        X[k].add(C(l, col), Y[l]);
    }
    if (std::abs(lambda - previous) <= 1e-13 * std::abs(lambda))
      break;
    previous = lambda;
  }
  Vector<double> Kx(n), Mx(n);
  K.vmult(Kx, X[0]);
  const double norm = Kx.l2_norm();
  M.vmult(Mx, X[0]);
  Kx.add(-lambda, Mx);
  for (unsigned int i = 0; i < n; ++i)
    if (c.is_constrained(i))
      Kx[i] = 0;
  return {lambda, Kx.l2_norm() / norm};
}

double hz(const double omega2) { return std::sqrt(std::max(omega2, 0.0)) / (2 * M_PI); }

/// The contact strip's surface nodes: the support points on the top face over [r_a - s, r_a] (the
/// tooth tops), by radius, with their U_r, U_theta, U_z dofs.
std::vector<StationDofs> strip_stations(const AnnulusHarmonicOperator &op, const AnnularProblem &pb)
{
  const auto &dh = op.dof_handler();
  const auto &fe = op.fe();
  std::vector<Point<2>> support(dh.n_dofs());
  DoFTools::map_dofs_to_support_points(op.mapping(), dh, support);
  const double r0 = pb.stator.outer_radius_m - pb.stator.contact_width_m * (1 + 1e-9);
  std::map<double, std::array<types::global_dof_index, 3>> by_radius;
  std::vector<types::global_dof_index> face_dofs(fe.n_dofs_per_face());
  for (const auto &cell : dh.active_cell_iterators())
    for (const unsigned int f : cell->face_indices())
      if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == AnnulusHarmonicOperator::top_id)
      {
        cell->face(f)->get_dof_indices(face_dofs);
        for (unsigned int i = 0; i < face_dofs.size(); ++i)
          if (support[face_dofs[i]][0] >= r0)
            by_radius[support[face_dofs[i]][0]][fe.face_system_to_component_index(i).first] = face_dofs[i];
      }
  std::vector<StationDofs> stations;
  for (const auto &[r, d] : by_radius)
    stations.push_back({r, d});
  AssertThrow(stations.size() >= 2, ExcMessage("annular model: fewer than two surface nodes on the contact strip"));
  return stations;
}

/// The top face's r-weighted mass matrix of u_z over the strip: consistent nodal loads of a
/// traction interpolated by its station values (W_j = its row sums = int N_j r dr).
Eigen::MatrixXd strip_face_mass(const AnnulusHarmonicOperator &op, const AnnularProblem &pb,
                                const std::vector<StationDofs> &stations)
{
  const auto &dh = op.dof_handler();
  const auto &fe = op.fe();
  const double r0 = pb.stator.outer_radius_m - pb.stator.contact_width_m * (1 + 1e-9);
  std::map<types::global_dof_index, unsigned int> station_of_z;
  for (unsigned int j = 0; j < stations.size(); ++j)
    station_of_z[stations[j].dof[2]] = j;
  Eigen::MatrixXd mass = Eigen::MatrixXd::Zero(stations.size(), stations.size());
  const QGauss<1> fq(pb.stator.degree + 2);
  FEFaceValues<2> fv(op.mapping(), fe, fq, update_values | update_quadrature_points | update_JxW_values);
  for (const auto &cell : dh.active_cell_iterators())
    for (const unsigned int f : cell->face_indices())
      if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == AnnulusHarmonicOperator::top_id &&
          cell->face(f)->center()[0] > r0)
      {
        fv.reinit(cell, f);
        std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
        cell->get_dof_indices(dofs);
        for (unsigned int q = 0; q < fq.size(); ++q)
          for (unsigned int i = 0; i < dofs.size(); ++i)
            for (unsigned int l = 0; l < dofs.size(); ++l)
              if (fe.system_to_component_index(i).first == 2 && fe.system_to_component_index(l).first == 2 &&
                  station_of_z.count(dofs[i]) && station_of_z.count(dofs[l]))
                mass(station_of_z[dofs[i]], station_of_z[dofs[l]]) +=
                  fv.shape_value(i, q) * fv.shape_value(l, q) * fv.quadrature_point(q)[0] * fv.JxW(q);
      }
  return mass;
}

/// The drive's equivalent load of order n (base pattern): the piezo ring's unit in-plane
/// eigenstrain eps_rr = eps_tt = cos(n_w theta~) in z < h_p, int B^T D eps* r dr dz; or the bending
/// eigenstress sigma0_tt = (z - h/2) / h cos(n_w theta~) (the planar eq. 21), int B_tt sigma0_tt r dr dz.
Vector<double> excitation_load(const AnnulusHarmonicOperator &op, const AnnularProblem &pb, const double n)
{
  const auto &dh = op.dof_handler();
  const auto &fe = op.fe();
  Vector<double> f_exc(dh.n_dofs());
  const QGauss<2> quadrature(pb.stator.degree + 1);
  FEValues<2> fv(op.mapping(), fe, quadrature, update_values | update_gradients | update_quadrature_points | update_JxW_values);
  std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
  for (const auto &cell : dh.active_cell_iterators())
  {
    fv.reinit(cell);
    cell->get_dof_indices(dofs);
    const FullMatrix<double> &D = op.elasticity(cell->material_id() == AnnulusHarmonicOperator::tooth_material_id);
    for (unsigned int q = 0; q < quadrature.size(); ++q)
    {
      const double z = fv.quadrature_point(q)[1];
      if (!pb.excitation_bending_eigenstress && z >= pb.excitation_layer_height_m)
        continue;
      const double r = fv.quadrature_point(q)[0], w = r * fv.JxW(q);
      for (unsigned int i = 0; i < dofs.size(); ++i)
      {
        const auto B = AnnulusHarmonicOperator::strain_row(fe.system_to_component_index(i).first,
                                                           fv.shape_value(i, q), fv.shape_grad(i, q), r, n);
        double e = 0;
        if (pb.excitation_bending_eigenstress)
          e = B[1] * (z - 0.5 * pb.stator.height_m) / pb.stator.height_m;
        else
          for (unsigned int a = 0; a < 6; ++a)
            e += B[a] * (D(a, 0) + D(a, 1));
        f_exc[dofs[i]] += e * w;
      }
    }
  }
  return f_exc;
}

/// The dense payload of one harmonic, as one rank computes and broadcasts it: per load component
/// (z; with the feedback also r, theta) the responses z, r, theta (S x S each, nodal-force
/// compliance), then the drive's ez, er, et (S each, m = 1), then 5 numbers of AnnularHarmonic.
struct PayloadLayout
{
  unsigned int S, loads;
  std::size_t  dense() const { return std::size_t(loads) * 3 * S * S; }
  std::size_t  size() const { return dense() + 3 * S + 5; }
  std::size_t  block(const unsigned int load, const unsigned int component) const
  {
    return std::size_t(3 * load + component) * S * S;
  }
};

/// Harmonic m's payload: K(m n_w) - (m Omega)^2 M assembled and factorised once, back-substituted
/// for a unit load on every strip station (and the drive for m = 1), its nearest free frequency
/// and (m <= 1) the lowest one.
std::vector<double> harmonic_payload(const AnnulusHarmonicOperator &op, const AnnularProblem &pb,
                                     const SparsityPattern &sparsity, const std::vector<StationDofs> &stations,
                                     const PayloadLayout &layout, const unsigned int m, const unsigned int rank)
{
  Timer timer;
  const auto &dh = op.dof_handler();
  const unsigned int S = layout.S;
  const double n = double(m) * pb.n_waves, sigma = std::pow(m * pb.omega, 2);
  // without the clamp, m = 0 has the rigid rotation pinned (AnnulusHarmonicOperator::constraints(n))
  const AffineConstraints<double> &constraints = op.constraints(n);
  SparseMatrix<double> K(sparsity), Mm(sparsity), A(sparsity);
  op.for_each_cell_matrix(n, [&](const FullMatrix<double> &cK, const FullMatrix<double> &cM,
                                 const std::vector<types::global_dof_index> &dofs) {
    constraints.distribute_local_to_global(cK, dofs, K);
    constraints.distribute_local_to_global(cM, dofs, Mm);
  });
  A.copy_from(K);
  A.add(-sigma, Mm);
  for (unsigned int i = 0; i < dh.n_dofs(); ++i) // the clamp's rows: keep K's diagonal, not K - sigma M
    if (constraints.is_constrained(i))
      A.set(i, i, K.diag_element(i));
  SparseDirectUMFPACK lu;
  lu.factorize(A);

  std::vector<double> out(layout.size(), 0.0);
  // the dof of response or load component c (0: z, 1: r, 2: theta) of station j
  auto dof_of = [&](const unsigned int j, const unsigned int c) { return stations[j].dof[c == 0 ? 2 : (c == 1 ? 0 : 1)]; };
  Vector<double> x(dh.n_dofs());
  for (unsigned int load = 0; load < layout.loads; ++load)
    for (unsigned int k = 0; k < S; ++k)
    {
      x = 0;
      x[dof_of(k, load)] = 1.0;
      constraints.set_zero(x); // m = 0 without the clamp: the pinned rotation takes no load
      lu.solve(x);
      for (unsigned int j = 0; j < S; ++j)
        for (unsigned int c = 0; c < 3; ++c) // column k of the nodal-force compliance, component c
          out[layout.block(load, c) + j * S + k] = x[dof_of(j, c)];
    }
  if (m == 1)
  {
    Vector<double> f_exc = excitation_load(op, pb, n);
    constraints.set_zero(f_exc);
    lu.solve(f_exc);
    for (unsigned int j = 0; j < S; ++j)
      for (unsigned int c = 0; c < 3; ++c)
        out[layout.dense() + c * S + j] = f_exc[dof_of(j, c)];
  }
  double lambda = std::numeric_limits<double>::quiet_NaN(), residual = lambda;
  if (pb.nearest_free_frequencies || m == 0)
    std::tie(lambda, residual) = nearest_eigenvalue(lu, K, Mm, constraints, sigma);
  double lowest = std::numeric_limits<double>::quiet_NaN();
  if (m == 1)
  {
    // the lowest free mode of order n_w (the operational one of the modal model): shift 0
    SparseMatrix<double> K0(sparsity);
    K0.copy_from(K);
    SparseDirectUMFPACK lu0;
    lu0.factorize(K0);
    lowest = hz(nearest_eigenvalue(lu0, K, Mm, constraints, 0.0).first);
  }
  else if (m == 0)
    lowest = hz(lambda);
  const std::size_t info = layout.size() - 5;
  out[info]     = hz(lambda);
  out[info + 1] = lowest;
  out[info + 2] = residual;
  out[info + 3] = timer.wall_time();
  out[info + 4] = rank;
  return out;
}

/// Harmonic m's compliances per unit nodal traction (nodal-force compliance times the face mass)
/// and its record, from its payload.
void unpack(AnnularModel::Impl &impl, const std::vector<double> &in, const PayloadLayout &layout, const unsigned int m)
{
  const unsigned int S = layout.S;
  const AnnularProblem &pb = impl.problem;
  HarmonicCompliance &c = impl.compliance[m];
  auto block = [&](const unsigned int load, const unsigned int component) {
    Eigen::MatrixXd g(S, S);
    for (unsigned int j = 0; j < S; ++j)
      for (unsigned int k = 0; k < S; ++k)
        g(j, k) = in[layout.block(load, component) + j * S + k];
    return Eigen::MatrixXd(g * impl.face_mass);
  };
  c.zz = block(0, 0), c.rz = block(0, 1), c.tz = block(0, 2);
  if (layout.loads == 3)
    c.zr = block(1, 0), c.rr = block(1, 1), c.tr = block(1, 2), c.zt = block(2, 0), c.rt = block(2, 1), c.tt = block(2, 2);
  if (m == 1)
  {
    c.ez = Eigen::Map<const Eigen::VectorXd>(in.data() + layout.dense(), S);
    c.er = Eigen::Map<const Eigen::VectorXd>(in.data() + layout.dense() + S, S);
    c.et = Eigen::Map<const Eigen::VectorXd>(in.data() + layout.dense() + 2 * S, S);
  }
  const std::size_t info = layout.size() - 5;
  AnnularHarmonic &h = impl.info[m];
  h.m = m;
  h.order = m * pb.n_waves;
  h.frequency_hz = m * pb.omega / (2 * M_PI);
  h.nearest_free_hz = in[info];
  h.lowest_free_hz  = in[info + 1];
  h.eigen_residual  = in[info + 2];
  h.setup_time_s    = in[info + 3];
  h.rank            = int(in[info + 4]);
}
} // namespace


void build_compliance(AnnularModel::Impl &impl)
{
  Timer total;
  const AnnularProblem &pb = impl.problem;
  const AnnulusHarmonicOperator op(pb.stator);
  const auto &dh = op.dof_handler();
  impl.n_dofs = dh.n_dofs();

  const std::vector<StationDofs> stations = strip_stations(op, pb);
  const unsigned int S = stations.size();
  impl.radii.resize(S);
  for (unsigned int j = 0; j < S; ++j)
    impl.radii[j] = stations[j].r;
  impl.target = std::min_element(impl.radii.begin(), impl.radii.end(), [&](double a, double b) {
                  return std::abs(a - pb.target_radius_m) < std::abs(b - pb.target_radius_m);
                }) - impl.radii.begin();
  impl.face_mass = strip_face_mass(op, pb, stations);
  impl.weights.resize(S);
  for (unsigned int j = 0; j < S; ++j)
    impl.weights[j] = impl.face_mass.row(j).sum();

  DynamicSparsityPattern dsp(dh.n_dofs());
  DoFTools::make_sparsity_pattern(dh, dsp, op.constraints(), false); // a superset for every order
  SparsityPattern sparsity;
  sparsity.copy_from(dsp);

  const unsigned int M = pb.harmonics;
  const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(pb.communicator);
  const unsigned int rank    = Utilities::MPI::this_mpi_process(pb.communicator);
  impl.info.assign(M + 1, {});
  impl.compliance.assign(M + 1, {});
  const PayloadLayout layout{S, pb.tangential_feedback ? 3u : 1u};
  std::vector<std::vector<double>> data(M + 1, std::vector<double>(layout.size(), 0.0));
  for (unsigned int m = 0; m <= M; ++m)
    if (m % n_ranks == rank)
      data[m] = harmonic_payload(op, pb, sparsity, stations, layout, m, rank);
  for (unsigned int m = 0; m <= M; ++m)
  {
    if (n_ranks > 1)
    {
      const int ierr = MPI_Bcast(data[m].data(), int(layout.size()), MPI_DOUBLE, int(m % n_ranks), pb.communicator);
      AssertThrowMPI(ierr);
    }
    unpack(impl, data[m], layout, m);
  }
  impl.setup_time_s = total.wall_time();
}
} // namespace usm::fem
