// Tests of the planar FE model (fem/planar), the slip -> stick transition of the point Kelvin-Voigt
// layer (issue 11, the no-load speed without mesh order; docs/noload_mesh_order.md). Where the
// material arrives slipping, it must stick again where its stick trial meets mu F_N inside the
// segment, not at the next interface node: stick carried from the upstream node put an error of
// the order of the distance from the transition to that node into g at the onset of stick, and
// F_T carried it through the whole stick zone. The no-load speed then followed where the
// transition fell between the nodes (up to 3.5e-3 m/s between 36 and 40 cells per wavelength, more
// than between 32 and 128), and on the coarse meshes the entry slip zone could vanish.
#define BOOST_TEST_MODULE fem_planar_stick_transition
#include "planar_fixtures.hpp"

using namespace planar_test;

namespace
{
usm::fem::SpeedForceResult no_load_on(int cells, int through_height)
{
  json j = reference_json(); // the reference scene: modulus factor 0.3, square wave, rigid rotor, F_T fed back
  j["models"]["fem"]["cells_per_wavelength"]        = cells;
  j["models"]["fem"]["stator_cells_through_height"] = through_height;
  const usm::Scene s = scene_from(j);
  auto sf = usm::fem::solve_speed_force(s, 2, 1.0, quiet());
  BOOST_REQUIRE(sf.converged);
  BOOST_REQUIRE(sf.drives_at_stall);
  BOOST_TEST_MESSAGE(cells << "x" << through_height << ": no-load speed " << sf.no_load_speed_m_s << " m/s, "
                           << sf.no_load.tangential.subzones.size() << " subzones, " << sf.wall_time_s << " s");
  return sf;
}

int states_of(const usm::fem::SpeedForceResult &sf)
{
  int states = 0;
  for (const auto &z : sf.no_load.tangential.subzones)
    states |= z.state == 0 ? 1 : z.state > 0 ? 2 : 4;
  return states;
}
} // namespace

// Two meshes of nearly the same size whose nodes fall differently about the transition point
// (36 cells: the first node below the transition lies 0.23 mm downstream of C, 40 cells: 0.01 mm
// below the transition): the no-load speed must not depend on that by more than the
// discretisation error of the 32 -> 128 cell family (2e-3 m/s before the fix), and both keep the
// entry slip zone (slip+, stick, slip-).
BOOST_AUTO_TEST_CASE(no_load_speed_independent_of_where_stick_resumes)
{
  const auto a = no_load_on(36, 8), b = no_load_on(40, 8);
  BOOST_TEST(states_of(a) == 7);
  BOOST_TEST(states_of(b) == 7);
  BOOST_TEST(std::abs(a.no_load_speed_m_s - b.no_load_speed_m_s) < 5e-4);
  BOOST_TEST(std::abs(a.no_load.tangential.motor_force_n) < 1e-6);
  BOOST_TEST(std::abs(b.no_load.tangential.motor_force_n) < 1e-6);
}
