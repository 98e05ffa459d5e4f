// The planar FE model's Newton Jacobian with stick/slip and F_T fed back to the stator (issue 11,
// "Speed"): the assembled J against the residual's difference quotient at a stick/slip state near
// the no-load end of the speed-force curve, and Newton's convergence there.
#define BOOST_TEST_MODULE fem_planar_jacobian
#include "planar_model.h"
#include "../support/parallel_fixture.hpp"

#include <usm/scene.hpp>

#include <boost/test/unit_test.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

using nlohmann::json;
using usm::fem::planar::PlanarModel;
using usm::test::ParallelFixture;
BOOST_TEST_GLOBAL_FIXTURE(ParallelFixture);

namespace
{
/// The reference scene (square wave, damped point layer, F_T fed back) on the 32 x 8 mesh of the
/// error-estimate family (aspect ratio of the scene's 64 x 16)
usm::Scene reference_scene()
{
  std::ifstream in(std::string(USM_SCENE_DIR) + "/reference.json");
  BOOST_REQUIRE(in.good());
  json j;
  in >> j;
  j["models"].erase("reduced");
  j["models"]["fem"]["cells_per_wavelength"]        = 32;
  j["models"]["fem"]["stator_cells_through_height"] = 8;
  j["models"]["fem"]["tangential_coupling"]         = true;
  j["studies"] = {{"normal_contact", json::object()}};
  return usm::parse_scene(j.dump(), "test-jacobian-scene.json");
}

usm::fem::SolveOptions stick_slip()
{
  usm::fem::SolveOptions o;
  o.verbose    = false;
  o.tangential = true;
  return o;
}

/// March from stall to v_r in the speed-force curve's steps (stall to 1.2 x no-load in 29)
void march(PlanarModel &model, double v_r)
{
  const double step = -0.025;
  for (double v = step; v > v_r - 0.5 * step; v += step)
    BOOST_REQUIRE_MESSAGE(model.solve_at_speed(std::max(v, v_r)), "no converged state at v_r = " << v);
}

/// The index of the first unknown of a kind (PlanarModel::unknown_kind: "g", "w_r0", ...), or n
std::size_t first_unknown(const PlanarModel &model, const std::size_t n, const std::string &kind)
{
  std::size_t i = 0;
  while (i < n && model.unknown_kind(i) != kind)
    ++i;
  return i;
}

/// The changes of a sampled D(sigma) from one sample to the next: their median, the largest and the
/// step where it lies. A jump of R shows as one step change far above the median, whatever the step.
struct StepChanges
{
  double      median = 0, largest = 0;
  std::size_t at = 0;
};
StepChanges step_changes(const std::vector<double> &phi)
{
  std::vector<double> inc;
  for (std::size_t i = 0; i + 1 < phi.size(); ++i)
    inc.push_back(std::abs(phi[i + 1] - phi[i]));
  StepChanges c;
  c.at                       = std::max_element(inc.begin(), inc.end()) - inc.begin();
  std::vector<double> sorted = inc;
  std::sort(sorted.begin(), sorted.end());
  c.median  = sorted[sorted.size() / 2];
  c.largest = sorted.back();
  return c;
}

bool has_state(const usm::fem::NormalContactResult &r, int state)
{
  return std::any_of(r.tangential.subzones.begin(), r.tangential.subzones.end(),
                     [state](const auto &z) { return z.state == state; });
}
} // namespace

// J d against (R(U + h d) - R(U)) / h for seeded random relative perturbations of every unknown
// (they move the zone ends b, c, the entry point and the stick/slip kinks inside the segments):
// with a consistent Jacobian the defect is O(h) until round-off, so its minimum over h is small.
// A dropped block (a zone end's motion, F_N's dependence in slip) leaves a defect of O(1) relative
// to that block's share of J d.
BOOST_AUTO_TEST_CASE(jacobian_matches_difference_quotient_near_no_load)
{
  const usm::Scene scene = reference_scene();
  PlanarModel      model(scene, stick_slip());
  BOOST_REQUIRE(model.run().converged);
  const double stall = model.last_result().tangential.motor_force_n;
  march(model, -0.6);
  const auto &r = model.last_result();
  // near the no-load end: the motor force is a small part of the stall force; stick and slip
  BOOST_TEST_MESSAGE("F_motor at v_r = -0.6 m/s: " << r.tangential.motor_force_n << " N (stall " << stall << " N)");
  BOOST_REQUIRE(std::abs(r.tangential.motor_force_n) < 0.25 * stall);
  BOOST_REQUIRE(has_state(r, 0));
  BOOST_REQUIRE(has_state(r, 1) || has_state(r, -1));

  const dealii::Vector<double> u = model.checkpoint().solution;
  std::mt19937                 rng(11);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int trial = 0; trial < 3; ++trial)
  {
    dealii::Vector<double> d(u.size());
    for (unsigned int i = 0; i < u.size(); ++i)
      d(i) = u(i) * uniform(rng);
    double best = 1e300;
    for (double h : {1e-4, 1e-5, 1e-6, 1e-7})
    {
      const auto c = model.check_jacobian(d, h);
      BOOST_TEST_MESSAGE("direction " << trial << ", h = " << h << ": defect " << c.defect << ", worst row "
                                      << c.worst_row << " (" << c.worst_kind << ") " << c.worst_defect
                                      << " against J d " << c.worst_Jd);
      best = std::min(best, c.defect);
    }
    BOOST_TEST(best < 1e-6);
  }
}

// The slip path's closed form (eq. 50 relaxed along the material), which the whole-segment slip,
// resume_stick and stick_then_slip all take: g at the path's end against a Runge-Kutta integration
// of ell dg/ds = f(s) - g with f linear from f0 to f1 (not the formula it checks), dg/dDelta
// against a difference quotient, the limits ell = 0 and Delta = 0, and no step where the closed
// form hands over to its series (Delta / ell = 1e-4).
BOOST_AUTO_TEST_CASE(relaxed_slip_integrates_the_slip_path_exactly)
{
  using usm::fem::planar::relaxed_slip;
  const double f0 = 0.7, f1 = -1.3, g0 = 2.1;
  for (const double ell : {1e-6, 1e-3, 0.5})
    for (const double x : {1e-7, 3e-5, 2e-3, 0.1, 1.0, 7.0, 60.0})
    {
      const double Delta = x * ell;
      // classical RK4 on s in [0, Delta], 4000 steps: error ~ (x / 4000)^4 relative
      const int    steps = 4000;
      const double ds    = Delta / steps;
      auto         rate  = [&](double s, double g) { return (f0 + (f1 - f0) * s / Delta - g) / ell; };
      double       g     = g0;
      for (int i = 0; i < steps; ++i)
      {
        const double s = i * ds, k1 = rate(s, g), k2 = rate(s + ds / 2, g + ds / 2 * k1),
                     k3 = rate(s + ds / 2, g + ds / 2 * k2), k4 = rate(s + ds, g + ds * k3);
        g += ds / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
      const auto r = relaxed_slip(Delta, ell, f0, f1, g0);
      BOOST_TEST_INFO("ell = " << ell << ", Delta / ell = " << x);
      BOOST_TEST(std::abs(r.g - g) < 1e-12);
      BOOST_TEST(std::abs(r.E - std::exp(-x)) < 1e-15);
      // dg/dDelta at fixed f0, f1, g0: a central difference of the closed form (h on the scale of
      // ell; below Delta = h the series continues the closed form analytically to Delta < 0)
      const double h = 1e-5 * ell, dq = (relaxed_slip(Delta + h, ell, f0, f1, g0).g - relaxed_slip(Delta - h, ell, f0, f1, g0).g) / (2 * h);
      BOOST_TEST(std::abs(r.dg_dDelta - dq) < 1e-6 * (1 + std::abs(dq)));
    }
  // no dashpot: the material has no memory, g = f1 at once; no path: g = g0
  BOOST_TEST(relaxed_slip(1e-3, 0.0, f0, f1, g0).g == f1);
  const auto zero = relaxed_slip(0.0, 1e-3, f0, f1, g0);
  BOOST_TEST(zero.g == g0);
  BOOST_TEST(std::abs(zero.dg_dDelta - (-f1 * -0.5 + f0 * (-0.5 + 1) - g0) / 1e-3) < 1e-9);
  // the hand-over to the series at Delta / ell = 1e-4 is continuous to round-off
  const double ell = 2e-4, below = relaxed_slip(ell * 1e-4 * (1 - 1e-12), ell, f0, f1, g0).g,
               above = relaxed_slip(ell * 1e-4 * (1 + 1e-12), ell, f0, f1, g0).g;
  BOOST_TEST(std::abs(below - above) < 1e-14);
}

// The node equation where a node's stick margin passes through zero. At a slip node whose upstream
// node sticks, the upstream g is moved alone (d = e_g_up) across the value at which the node would
// stick: the node's residual row switches branch there. The change of D(sigma) = R(U + sigma d) -
// R(U) - sigma J d from one sample of sigma to the next is small and smooth unless R jumps, and
// then one step's change is the jump, whatever the step. The branch that let the whole segment
// slip from its upstream end, while the material there still stuck, did not meet the stick branch:
// R jumped at every such switch.
BOOST_AUTO_TEST_CASE(node_equation_has_no_jump_where_a_node_switches_between_stick_and_slip)
{
  const usm::Scene scene = reference_scene();
  PlanarModel      model(scene, stick_slip());
  BOOST_REQUIRE(model.run().converged);
  march(model, -0.6);
  const auto &nodes = model.last_result().tangential.samples; // x, F_N, F_T, g, v_rel, state per node
  const dealii::Vector<double> u = model.checkpoint().solution;
  const std::size_t i_g0 = first_unknown(model, u.size(), "g");
  BOOST_REQUIRE(i_g0 + nodes.size() <= u.size());
  int checked = 0;
  for (std::size_t j = 0; j < nodes.size(); ++j)
  {
    const std::size_t up = (j + 1) % nodes.size();
    if (!(std::abs(nodes[j][5]) == 1.0 && nodes[up][5] == 0.0)) // slip node, upstream node in stick
      continue;
    dealii::Vector<double> d(u.size());
    d(i_g0 + up)     = 1.0;
    const double span = std::abs(nodes[j][3]); // g_up moved by up to this either way
    BOOST_REQUIRE(span > 0);
    const int n_steps = 200;
    std::vector<double> phi; // |D(sigma)| / |J d| for sigma from -span to span
    for (int i = -n_steps; i <= n_steps; ++i)
    {
      const double sigma = span * i / n_steps;
      phi.push_back(i == 0 ? 0.0 : std::abs(model.check_jacobian(d, sigma).defect * sigma));
    }
    const StepChanges c = step_changes(phi);
    const double      median = c.median, largest = c.largest;
    const auto        at     = c.at;
    BOOST_TEST_MESSAGE("slip node at x = " << nodes[j][0] << ", stick upstream: g_up moved by up to " << span
                                           << "; |D|/|Jd| at the ends " << phi.front() << ", " << phi.back()
                                           << "; step changes: median " << median << ", largest " << largest
                                           << " at sigma = " << span * (double(at) + 0.5 - n_steps) / n_steps);
    BOOST_TEST(largest <= 20 * median);
    ++checked;
  }
  BOOST_TEST(checked > 0);
}

// The node equation where the exit B crosses a node. The rigid rotor's height w_r0 is moved alone,
// which shifts F_N by -k_z sigma everywhere, across the value at which the last node in contact
// leaves it (and, the other way, at which the first node out of it enters). Out of contact the
// layer's tip relaxes freely from B (free_relaxation_row), so the node's row passes continuously
// from the slip equation to the free one; with g = 0 outside (before), R jumped by g_j there and
// the line search held the exit at the node (the calibrated scene's stagnation at -0.2328 m/s).
BOOST_AUTO_TEST_CASE(node_equation_has_no_jump_where_the_exit_crosses_a_node)
{
  const usm::Scene scene = reference_scene();
  PlanarModel      model(scene, stick_slip());
  BOOST_REQUIRE(model.run().converged);
  march(model, -0.3);
  const auto &nodes = model.last_result().tangential.samples; // x, F_N, F_T, g, v_rel, state per node
  const dealii::Vector<double> u = model.checkpoint().solution;
  const std::size_t i_w = first_unknown(model, u.size(), "w_r0"), i_g0 = first_unknown(model, u.size(), "g");
  BOOST_REQUIRE(i_w < u.size());
  BOOST_REQUIRE(i_g0 + nodes.size() <= u.size());
  // the exit: the in-contact node whose downstream neighbour (lower x) is out of contact
  std::size_t j_exit = nodes.size();
  for (std::size_t j = 0; j < nodes.size(); ++j)
    if (nodes[j][1] > 0 && nodes[(j + nodes.size() - 1) % nodes.size()][1] == 0)
      j_exit = j;
  BOOST_REQUIRE(j_exit < nodes.size());
  BOOST_REQUIRE(std::abs(nodes[j_exit][3]) > 0); // it carries a layer deformation out of the zone
  const double k_z   = scene.motor.contact_width_m * scene.motor.layer.youngs_modulus_pa / scene.motor.layer.height_m;
  const double span  = 2.5 * nodes[j_exit][1] / k_z; // the node leaves contact at sigma ~ +-F_N / k_z
  dealii::Vector<double> d(u.size());
  d(i_w) = 1.0;
  // D in the node equations of the exit node and of its downstream neighbour (which enters contact
  // as B moves down): a jump of either row shows as one large step change
  const int           n_steps = 200;
  std::vector<double> phi;
  for (int i = -n_steps; i <= n_steps; ++i)
  {
    const double sigma = span * i / n_steps;
    phi.push_back(i == 0 ? 0.0
                         : std::abs(model.check_jacobian(d, sigma, i_g0 + j_exit).watched_defect) +
                             std::abs(model.check_jacobian(d, sigma, i_g0 + (j_exit + nodes.size() - 1) % nodes.size()).watched_defect));
  }
  const StepChanges c = step_changes(phi);
  const double      median = c.median, largest = c.largest;
  const auto        at     = c.at;
  BOOST_TEST_MESSAGE("exit node at x = " << nodes[j_exit][0] << " (F_N " << nodes[j_exit][1] << " N/m, g " << nodes[j_exit][3]
                                         << " m); w_r0 moved by up to " << span << " m; step changes: median " << median
                                         << ", largest " << largest << " at sigma = " << span * (double(at) + 0.5 - n_steps) / n_steps);
  BOOST_TEST(largest <= 20 * median);
}

// Newton from the converged neighbour on the curve: without a restart, in few iterations, and with
// a superlinear step on the way (the linear convergence of issue 11 kept |R_k+1| / |R_k| near 0.85
// for a dozen iterations; a consistent Jacobian gains orders of magnitude per step near the root).
BOOST_AUTO_TEST_CASE(newton_converges_superlinearly_near_no_load)
{
  const usm::Scene scene = reference_scene();
  PlanarModel      model(scene, stick_slip());
  BOOST_REQUIRE(model.run().converged);
  march(model, -0.575);
  for (double v : {-0.6, -0.625})
  {
    BOOST_REQUIRE(model.solve_at_speed(v));
    const auto &h = model.last_result().residual_history;
    std::ostringstream text;
    for (double x : h)
      text << " " << x;
    BOOST_TEST_MESSAGE("v_r = " << v << ": " << model.last_result().iterations << " iterations, |R|/R_ref:" << text.str());
    BOOST_TEST(model.last_result().iterations <= 8); // one Newton run, no restart from the decoupled problem
    BOOST_REQUIRE(h.size() >= 3);
    // ratios of successive residuals above the round-off floor: they fall, the last below 1e-2
    std::vector<double> q;
    for (std::size_t k = 0; k + 1 < h.size() && h[k + 1] > 1e-9; ++k)
      q.push_back(h[k + 1] / h[k]);
    BOOST_REQUIRE(q.size() >= 2);
    BOOST_TEST(q.back() < q[q.size() - 2]);
    BOOST_TEST(q.back() < 1e-2);
  }
}
