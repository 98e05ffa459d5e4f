// The planar FE mesh grading (models.fem.contact_half_cell_fraction: the share of the cells per
// wavelength in |x| < L/4 around the contact zone; models.fem.stator_top_cell_ratio: the stator's
// top cell over its bottom cell): off, the mesh and the normal contact are the uniform ones to the
// bit; on, the vertices keep x = 0, +-L/4, +-L/2, the contact pairs are face to face, the
// mid-plane lies where z = 0, and a refined enough scene gives the uniform mesh's c, b, alpha
// within their discretisation error.
#define BOOST_TEST_MODULE fem_planar_grading
#include "planar_model.h"
#include "planar_fixtures.hpp"
#include "../support/parallel_fixture.hpp"

#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>

using planar_test::json;
using planar_test::reference_json;
using planar_test::scene_from;
using usm::fem::planar::PlanarModel;
using usm::test::ParallelFixture;
BOOST_TEST_GLOBAL_FIXTURE(ParallelFixture);

namespace
{
/// The reference scene (square wave, damped point layer, rigid rotor) on p x N x M_s
json reference_mesh(int degree, int cells, int stator_cells)
{
  json j = reference_json();
  j["models"]["fem"]["degree"]                      = degree;
  j["models"]["fem"]["cells_per_wavelength"]        = cells;
  j["models"]["fem"]["stator_cells_through_height"] = stator_cells;
  return j;
}

usm::fem::NormalContactResult normal_contact(const json &j)
{
  const auto r = usm::fem::normal_contact_study(scene_from(j), planar_test::quiet());
  BOOST_REQUIRE_MESSAGE(r.converged, r.failure);
  return r;
}
} // namespace

// Off (the keys absent, or at their uniform values 0.5 and 1): the vertices are the uniform ones
// -L/2 + L i/N and -h_s/2 + h_s j/M_s, and the normal contact equals the uniform run to the bit.
BOOST_AUTO_TEST_CASE(grading_off_is_the_uniform_mesh_to_the_bit)
{
  const json        absent = reference_mesh(2, 32, 8);
  const usm::Scene  s      = scene_from(absent);
  BOOST_TEST(s.fem->contact_half_cell_fraction == 0.5);
  BOOST_TEST(s.fem->stator_top_cell_ratio == 1.0);
  const auto xs = PlanarModel::vertex_xs(s), zs = PlanarModel::stator_vertex_zs(s);
  const double L = s.motor.wavelength_m, hs = s.motor.stator.height_m;
  BOOST_REQUIRE(xs.size() == 33u);
  BOOST_REQUIRE(zs.size() == 9u);
  for (int i = 0; i <= 32; ++i)
    BOOST_TEST(xs[i] == -0.5 * L + L * i / 32); // exact
  for (int j = 0; j <= 8; ++j)
    BOOST_TEST(zs[j] == -0.5 * hs + hs * j / 8);

  json explicit_off = absent;
  explicit_off["models"]["fem"]["contact_half_cell_fraction"] = 0.5;
  explicit_off["models"]["fem"]["stator_top_cell_ratio"]      = 1.0;
  const auto a = normal_contact(absent), b = normal_contact(explicit_off);
  BOOST_TEST(a.c_m == b.c_m);
  BOOST_TEST(a.b_m == b.b_m);
  BOOST_TEST(a.alpha == b.alpha);
  BOOST_TEST(a.moment_amplitude_n == b.moment_amplitude_n);
  BOOST_TEST(a.stator_amplitude_m == b.stator_amplitude_m);
  BOOST_TEST(a.stator_peak_m == b.stator_peak_m);
  BOOST_TEST(a.w_s_at_c_m == b.w_s_at_c_m);
  BOOST_TEST(a.iterations == b.iterations);
  BOOST_TEST(a.n_dofs == b.n_dofs);
  BOOST_REQUIRE(a.samples.size() == b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k)
    for (int q = 0; q < 4; ++q)
      BOOST_TEST(a.samples[k][q] == b.samples[k][q]);
}

// Off with a cell count that is not a multiple of 4 (allowed with the first-harmonic excitation):
// still the uniform vertices; rounding f N to an even count must not grade it, or refuse an odd N.
BOOST_AUTO_TEST_CASE(grading_off_keeps_any_cell_count_uniform)
{
  for (const int n : {18, 25})
  {
    json j = reference_mesh(2, n, 4);
    j["operating_point"]["excitation"] = "first_harmonic";
    const usm::Scene s  = scene_from(j);
    const auto       xs = PlanarModel::vertex_xs(s);
    const double     L  = s.motor.wavelength_m;
    BOOST_REQUIRE(xs.size() == std::size_t(n + 1));
    for (int i = 0; i <= n; ++i)
      BOOST_TEST(xs[i] == -0.5 * L + L * i / n); // exact
  }
}

// On: the x's are uniform inside |x| < L/4 (n_in = f N cells) and in each outer quarter, with
// x = 0, +-L/4, +-L/2 vertices; the z's a geometric progression of the given top/bottom ratio.
// With a continuum layer on a flexible rotor (both meshed), every contact pair's stator top face
// and layer bottom face span the same x-range, and the mid-plane trace lies at z = 0.
BOOST_AUTO_TEST_CASE(graded_vertices_and_face_to_face_pairs)
{
  json j = planar_test::thin_elastic_layer(reference_mesh(2, 32, 7), "continuum", 100);
  j["motor"]["rotor"]["rigid"]                      = false;
  j["models"]["fem"]["contact_half_cell_fraction"] = 0.75; // 24 cells inside, 4 in each outer quarter
  j["models"]["fem"]["stator_top_cell_ratio"]      = 0.25;
  const usm::Scene s = scene_from(j);
  const double     L = s.motor.wavelength_m, hs = s.motor.stator.height_m;

  const auto xs = PlanarModel::vertex_xs(s);
  BOOST_REQUIRE(xs.size() == 33u);
  BOOST_TEST(xs[0] == -0.5 * L);
  BOOST_TEST(xs[4] == -0.25 * L);
  BOOST_TEST(xs[16] == 0.0, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(xs[28] == 0.25 * L, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(xs[32] == 0.5 * L);
  for (int i = 0; i < 32; ++i)
  {
    const bool   inside = i >= 4 && i < 28;
    const double dx     = inside ? 0.5 * L / 24 : 0.25 * L / 4;
    BOOST_TEST(xs[i + 1] - xs[i] == dx, boost::test_tools::tolerance(1e-12));
  }
  const auto zs = PlanarModel::stator_vertex_zs(s);
  BOOST_REQUIRE(zs.size() == 8u);
  BOOST_TEST(zs.front() == -0.5 * hs);
  BOOST_TEST(zs.back() == 0.5 * hs);
  const double q = std::pow(0.25, 1.0 / 6);
  for (int k = 0; k + 2 < 8; ++k)
    BOOST_TEST((zs[k + 2] - zs[k + 1]) / (zs[k + 1] - zs[k]) == q, boost::test_tools::tolerance(1e-10));
  BOOST_TEST((zs[7] - zs[6]) / (zs[1] - zs[0]) == 0.25, boost::test_tools::tolerance(1e-10));

  PlanarModel model(s, planar_test::quiet());
  const auto  r = model.run(); // the mesh, the pairs and the normal contact on them
  BOOST_TEST_REQUIRE(r.converged, r.failure);
  BOOST_TEST(r.c_m > 0);
  const auto pairs = model.contact_pair_x_ranges();
  BOOST_REQUIRE_EQUAL(pairs.size(), 32u);
  for (std::size_t p = 0; p < pairs.size(); ++p)
  {
    BOOST_TEST(pairs[p][0] == xs[p]); // in x order, one per column
    BOOST_TEST(pairs[p][1] == xs[p + 1]);
    BOOST_TEST(pairs[p][2] == pairs[p][0]); // the layer's bottom face over the stator's top face
    BOOST_TEST(pairs[p][3] == pairs[p][1]);
  }
  // z = 0 in the mid-plane row, at eta: z_row + eta dz_row = 0
  BOOST_TEST(model.mid_plane_cells() == 32u);
  const double eta = model.mid_plane_eta();
  BOOST_TEST((eta > 0 && eta <= 1));
  const auto row = std::upper_bound(zs.begin(), zs.end(), 0.0) - zs.begin() - 1;
  BOOST_TEST(zs[row] + eta * (zs[row + 1] - zs[row]) == 0.0, boost::test_tools::tolerance(1e-12 * hs));
}

// Refined enough (p = 2, 64 x 16, the reference scene's mesh): the graded mesh (0.75 of the cells in
// |x| < L/4, the stator's top cell a quarter of its bottom one) gives the uniform mesh's c, b and
// alpha within the uniform mesh's discretisation error (its estimates in the FE convergence study:
// alpha 2.3e-3, b 3.9e-3 relative; c below 1e-3), and the same stator amplitude (the target, on the
// mid-plane wherever z = 0 lies).
BOOST_AUTO_TEST_CASE(graded_mesh_agrees_with_the_uniform_one)
{
  const json uniform = reference_mesh(2, 64, 16);
  json       graded  = uniform;
  graded["models"]["fem"]["contact_half_cell_fraction"] = 0.75;
  graded["models"]["fem"]["stator_top_cell_ratio"]      = 0.25;
  const auto u = normal_contact(uniform), g = normal_contact(graded);
  BOOST_TEST(g.stator_amplitude_m == u.stator_amplitude_m, boost::test_tools::tolerance(1e-8));
  BOOST_TEST(g.c_m == u.c_m, boost::test_tools::tolerance(2e-3));
  BOOST_TEST(g.b_m == u.b_m, boost::test_tools::tolerance(5e-3));
  BOOST_TEST(g.alpha == u.alpha, boost::test_tools::tolerance(3e-3));
  BOOST_TEST(g.moment_amplitude_n == u.moment_amplitude_n, boost::test_tools::tolerance(3e-3));
}

// A fraction whose rounded count leaves no outer cells is refused, naming the key.
BOOST_AUTO_TEST_CASE(grading_without_outer_cells_is_refused)
{
  json j = reference_mesh(2, 16, 4);
  j["models"]["fem"]["contact_half_cell_fraction"] = 0.95;
  const usm::Scene s = scene_from(j);
  try
  {
    PlanarModel::vertex_xs(s);
    BOOST_FAIL("no error");
  }
  catch (const std::runtime_error &e)
  {
    BOOST_TEST(std::string(e.what()).find("contact_half_cell_fraction") != std::string::npos);
  }
}

// models.fem.x_focus_m: each focus grades its quarter (-L/4, 0) or (0, L/4) by a power law in the
// vertex index towards a vertex at the focus; every vertex outside the two quarters, and the
// quarters' ends x = 0, +-L/4, stay where they were, and the cells shrink monotonically towards the
// focus from both sides, the two next to it (x_f - a) / i_f^power and (b - x_f) / (n - i_f)^power.
BOOST_AUTO_TEST_CASE(focus_grades_its_quarter_towards_a_vertex_at_the_focus)
{
  json j = reference_mesh(2, 64, 16);
  const usm::Scene plain = scene_from(j);
  const double     c = 1.9297e-3, b = -1.6409e-3;
  j["models"]["fem"]["x_focus_m"] = {c, b};
  for (const double power : {1.0, 2.0, 3.0})
  {
    j["models"]["fem"]["x_focus_power"] = power;
    const usm::Scene s  = scene_from(j);
    const auto       xs = PlanarModel::vertex_xs(s), x0 = PlanarModel::vertex_xs(plain);
    BOOST_REQUIRE(xs.size() == 65u);
    BOOST_TEST(PlanarModel::uniform_or_graded_vertex_xs(s) == x0);
    for (int i : {0, 1, 15, 16, 32, 48, 49, 63, 64}) // outside the quarters and their ends: unchanged
      BOOST_TEST(xs[i] == x0[i]);
    for (const auto &[x_f, i0] : {std::pair{c, 32}, std::pair{b, 16}})
    {
      const double a = xs[i0], e = xs[i0 + 16];
      const long   i_f = std::lround(16 * (x_f - a) / (e - a));
      BOOST_TEST(xs[i0 + i_f] == x_f, boost::test_tools::tolerance(1e-15));
      for (long i = 0; i < 16; ++i)
      {
        const double h = xs[i0 + i + 1] - xs[i0 + i];
        BOOST_TEST(h > 0);
        if (power > 1 && i + 1 < i_f) // shrinking towards the focus from the left ...
          BOOST_TEST(xs[i0 + i + 2] - xs[i0 + i + 1] < h);
        if (power > 1 && i > i_f) // ... and from the right
          BOOST_TEST(xs[i0 + i] - xs[i0 + i - 1] < h);
      }
      BOOST_TEST(x_f - xs[i0 + i_f - 1] == (x_f - a) / std::pow(double(i_f), power), boost::test_tools::tolerance(1e-9));
      BOOST_TEST(xs[i0 + i_f + 1] - x_f == (e - x_f) / std::pow(double(16 - i_f), power), boost::test_tools::tolerance(1e-9));
    }
  }
  // the normal contact runs on it and the pairs stay face to face (one per column)
  j["models"]["fem"]["x_focus_power"] = 2.0;
  const usm::Scene s = scene_from(j);
  PlanarModel      model(s, planar_test::quiet());
  const auto       r = model.run();
  BOOST_TEST_REQUIRE(r.converged, r.failure);
  const auto xs = PlanarModel::vertex_xs(s);
  const auto pairs = model.contact_pair_x_ranges();
  BOOST_REQUIRE_EQUAL(pairs.size(), 64u);
  for (std::size_t p = 0; p < pairs.size(); ++p)
    BOOST_TEST((pairs[p][0] == xs[p] && pairs[p][1] == xs[p + 1]));
  BOOST_TEST(r.c_m == 1.9297e-3, boost::test_tools::tolerance(1e-3)); // the entry near the focus put there
}

// A focus on the crest, outside the quarters, two in one quarter, or a cell count without x = +-L/4
// as vertices is refused, naming the key (and, where the scene is read, the file).
BOOST_AUTO_TEST_CASE(focus_outside_a_quarter_is_refused)
{
  const double L = 0.0234;
  for (const json &foci : {json{0.0}, json{0.25 * L}, json{-0.3 * L}, json{1e-3, 2e-3}})
  {
    json j                          = reference_mesh(2, 64, 16);
    j["models"]["fem"]["x_focus_m"] = foci;
    try
    {
      scene_from(j);
      BOOST_FAIL("no error for " << foci.dump());
    }
    catch (const std::exception &e)
    {
      BOOST_TEST(std::string(e.what()).find("models.fem.x_focus_m") != std::string::npos);
      BOOST_TEST(std::string(e.what()).find("test-scene.json") != std::string::npos);
    }
  }
  json j                              = reference_mesh(2, 18, 4); // 18 cells: x = +-L/4 not vertices
  j["operating_point"]["excitation"]  = "first_harmonic";
  j["models"]["fem"]["x_focus_m"]     = {1.9e-3};
  const usm::Scene s                  = scene_from(j);
  try
  {
    PlanarModel::vertex_xs(s);
    BOOST_FAIL("no error");
  }
  catch (const std::runtime_error &e)
  {
    BOOST_TEST(std::string(e.what()).find("x_focus_m") != std::string::npos);
  }
}

// A mesh graded hard towards the zone ends (power 4: the cell at the focus is 1/16^4 of the
// quarter) lifts the residual's round-off floor above models.fem.tolerance of the force-scaled
// measure (1.3e-10 ... 3e-10 against 1e-10; every row then sits at ~1e-16 of the magnitude of its
// own terms). Newton accepts such a residual as round-off, and the answer is the one a tolerance
// above the floor accepts; an iterate still converging (max_iterations cut before the floor, its
// rows at ~1e-9 of their terms, its relative residual already below round_off_residual) is refused.
BOOST_AUTO_TEST_CASE(strongly_graded_mesh_converges_at_its_round_off_floor)
{
  json j                              = reference_mesh(2, 64, 16);
  j["models"]["fem"]["x_focus_m"]     = {1.9297e-3, -1.6409e-3};
  j["models"]["fem"]["x_focus_power"] = 4.0;
  const auto   at_floor = normal_contact(j);
  const double tol      = scene_from(j).fem->tolerance;
  BOOST_TEST_REQUIRE(!at_floor.residual_history.empty());
  BOOST_TEST_MESSAGE("last relative residual " << at_floor.residual_history.back());
  // the scene still exercises the floor: its last residual lies above the tolerance
  BOOST_TEST(at_floor.residual_history.back() > tol);
  json loose                          = j;
  loose["models"]["fem"]["tolerance"] = 1e-9;
  const auto by_tolerance             = normal_contact(loose);
  BOOST_TEST(by_tolerance.residual_history.back() < 1e-9);
  for (const auto &[a, b] : {std::pair{at_floor.alpha, by_tolerance.alpha}, std::pair{at_floor.c_m, by_tolerance.c_m},
                             std::pair{at_floor.b_m, by_tolerance.b_m},
                             std::pair{at_floor.moment_amplitude_n, by_tolerance.moment_amplitude_n}})
    BOOST_TEST(a == b, boost::test_tools::tolerance(1e-9));

  json cut                                 = j;
  cut["models"]["fem"]["max_iterations"]   = 3;
  const auto unconverged                   = usm::fem::normal_contact_study(scene_from(cut), planar_test::quiet());
  BOOST_TEST(!unconverged.converged);
  BOOST_TEST_REQUIRE(!unconverged.residual_history.empty());
  BOOST_TEST(unconverged.residual_history.back() < 1e-6); // below round_off_residual: the row test refused it
}
