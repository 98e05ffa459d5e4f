// A unit test of an internal room (fem/planar/src/solve_state.h): the solve state's scope puts
// back the state it found, nested and on an early exit, and the speeds keep v_d = v_r - v_w.
#include "solve_state.h"

#include <boost/test/unit_test.hpp>

#include <stdexcept>

using usm::fem::planar::SolveState;
using usm::fem::planar::SolveStateScope;

BOOST_AUTO_TEST_CASE(solve_state_scope_restores_the_state_it_found)
{
  SolveState s;
  s.v_w = 3.0;
  s.set_rotor_speed(-0.5);
  s.slip_penalty = 7.0;
  BOOST_TEST(s.v_d == -3.5);
  {
    const SolveStateScope outer(s);
    s.coupling_scale = 0.0;
    s.contact        = false;
    {
      const SolveStateScope inner(s);
      s.slip_penalty = 0.07;
      s.fixed_moment = 1.5;
      s.set_wave_speed(4.0);
      BOOST_TEST(s.v_d == -4.5);
    }
    BOOST_TEST(s.slip_penalty == 7.0);
    BOOST_TEST(!s.fixed_moment);
    BOOST_TEST(s.v_w == 3.0);
    BOOST_TEST(s.coupling_scale == 0.0);
    BOOST_TEST(!s.contact);
  }
  BOOST_TEST(s.coupling_scale == 1.0);
  BOOST_TEST(s.contact);
  try
  {
    const SolveStateScope failing(s);
    s.damping_scale = 0.25;
    throw std::runtime_error("a stage gives up");
  }
  catch (const std::runtime_error &)
  {
  }
  BOOST_TEST(s.damping_scale == 1.0);
}
