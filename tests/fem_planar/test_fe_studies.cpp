// The one FE driver (fem/planar/src/study_runs.cpp) and the three defects issue 13 found in the two
// drivers it replaces: the model's unknowns named differently (n_dofs / n_unknowns), the App. B
// reference state defined differently, and w_s_at_c_m documented as the stator top but computed on
// the mid-plane. Also: the solver settings are recorded, and a settings struct reaches the solver;
// independent solves at once (run_independent_solves) give the solves' own results.
#define BOOST_TEST_MODULE fem_studies
#include <usm/derived.hpp>
#include <usm/fem/independent_solves.hpp>
#include <usm/fem/planar.hpp>

#include <boost/test/unit_test.hpp>
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

using nlohmann::json;

namespace
{
json small_json()
{
  std::ifstream in(std::string(USM_SCENE_DIR) + "/regression.json");
  BOOST_REQUIRE(in.good());
  json j;
  in >> j;
  j["models"].erase("reduced");
  j["models"]["fem"]["cells_per_wavelength"] = 64;
  return j;
}

usm::Scene scene_from(const json &j) { return usm::parse_scene(j.dump(), "test-scene.json"); }

usm::fem::SolveOptions quiet()
{
  usm::fem::SolveOptions o;
  o.verbose = false;
  return o;
}
} // namespace

// Defect 1 (already fixed before this driver; guarded here): one name for the model's unknowns in
// every program, n_dofs, from one formatting of the result (usm-fem and usm-compare both use it)
BOOST_AUTO_TEST_CASE(normal_contact_json_names_the_unknowns_n_dofs)
{
  const usm::Scene s = scene_from(small_json());
  const auto       r = usm::fem::normal_contact_study(s, quiet());
  BOOST_REQUIRE(r.converged);
  const json j = usm::fem::normal_contact_json(s, r);
  BOOST_TEST(j.at("n_dofs").get<unsigned int>() == r.n_dofs);
  BOOST_TEST(r.n_dofs > 0u);
  BOOST_TEST(!j.contains("n_unknowns"));
  BOOST_TEST(j.at("c_m").get<double>() == r.c_m);
  BOOST_TEST(j.at("w_s_at_c_m").get<double>() == r.w_s_at_c_m);
}

// Defect 2 (already fixed via usm::reference_state_scene; guarded here at the driver): the App. B
// reference state of a flexible-rotor scene at another frequency is the rigid rotor's at f_ref
BOOST_AUTO_TEST_CASE(reference_state_is_one_definition)
{
  json rigid = small_json();
  json flex  = rigid;
  flex["motor"]["rotor"]["rigid"]            = false;
  flex["operating_point"]["frequency_hz"]    = 43000.0;
  flex["motor"]["layer"]["normal_damping_factor"] = 3.0;
  const auto a = usm::fem::reference_state_study(scene_from(rigid), quiet());
  const auto b = usm::fem::reference_state_study(scene_from(flex), quiet());
  BOOST_REQUIRE(a.converged);
  BOOST_REQUIRE(b.converged);
  BOOST_TEST(b.c_m == a.c_m, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(b.w_s_at_c_m == a.w_s_at_c_m, boost::test_tools::tolerance(1e-12));
  // and it is the normal contact of reference_state_scene, not of the scene itself
  const auto c = usm::fem::normal_contact_study(usm::reference_state_scene(scene_from(flex)), quiet());
  BOOST_TEST(c.c_m == b.c_m, boost::test_tools::tolerance(1e-14));
}

// Defect 3 (fixed by documenting what is computed; guarded here): w_s_at_c_m is the stator's
// mid-plane deflection at c~ relative to its mean (the beam's neutral axis), not the top surface.
// At c~ the point layer's compression vanishes, so the top surface there is at w_r0, rotor_mean_m
// (both relative to the stator mean) to solver tolerance: a top-surface value would equal it, the
// mid-plane one differs by the stator's thickness change (3 % here). The mid-plane value follows
// the mid-plane's first harmonic A1 cos(k c) + B1 sin(k c) up to its higher harmonics (bounded by
// peak - amplitude).
BOOST_AUTO_TEST_CASE(w_s_at_c_is_the_mid_plane)
{
  const usm::Scene s = scene_from(small_json());
  const auto       r = usm::fem::normal_contact_study(s, quiet());
  BOOST_REQUIRE(r.converged);
  const double k          = 2 * M_PI / s.motor.wavelength_m;
  const double harmonic   = r.stator_A1_m * std::cos(k * r.c_m) + r.stator_B1_m * std::sin(k * r.c_m);
  const double higher     = std::abs(r.stator_peak_m - r.stator_amplitude_m);
  const double top_at_c   = r.rotor_mean_m;
  BOOST_TEST_MESSAGE("w_s(c): mid-plane " << r.w_s_at_c_m << ", first harmonic " << harmonic << ", top surface "
                                          << top_at_c << ", higher harmonics <= " << higher);
  BOOST_TEST(std::abs(r.w_s_at_c_m - harmonic) <= higher + 1e-3 * r.stator_amplitude_m);
  BOOST_TEST(std::abs(r.w_s_at_c_m - top_at_c) > 1e-2 * std::abs(top_at_c)); // not the top surface
}

// One driver: the speed-force study takes the scene's point count unless given, and its results are
// checked for admissibility; the resonance study reports the range and mesh it traced
BOOST_AUTO_TEST_CASE(drivers_use_the_scene_settings)
{
  json j = small_json();
  j["models"]["fem"]["speed_force_points"] = 3;
  j["studies"]["speed_force"]              = {{"points", 3}, {"beyond_no_load", 1.0}};
  const usm::Scene s  = scene_from(j);
  const auto       sf = usm::fem::speed_force_study(s, quiet());
  BOOST_REQUIRE(sf.converged);
  BOOST_TEST(sf.points.size() == 3u);
  const auto two = usm::fem::speed_force_study(s, quiet(), 2, 1.0);
  BOOST_REQUIRE(two.converged);
  BOOST_TEST(two.points.size() == 2u);
  BOOST_TEST(two.stall_force_n == sf.stall_force_n, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(two.no_load_speed_m_s == sf.no_load_speed_m_s, boost::test_tools::tolerance(1e-9));
}

// Every algorithmic constant is recorded with its default, and a settings struct reaches the solver
BOOST_AUTO_TEST_CASE(solver_settings_are_recorded_and_used)
{
  const usm::fem::SolverSettings defaults;
  const json                     j = usm::fem::solver_settings_json(defaults);
  BOOST_TEST(j.at("newton").at("armijo").get<double>() == 1e-4);
  BOOST_TEST(j.at("newton").at("line_search_steps").get<int>() == 12);
  BOOST_TEST(j.at("continuation").at("eps_t_start").get<double>() == 1.0 / 16);
  BOOST_TEST(j.at("speed_force").at("march_steps").get<int>() == 60);
  BOOST_TEST(j.at("resonance").at("corrector_iterations").get<int>() == 15);
  BOOST_TEST(j.at("resonance").at("alpha_end").get<double>() == 0.02);

  // Newton: without a single step length to try it never moves, so the solve fails
  json js = small_json();
  js["models"]["fem"]["max_iterations"] = 5;
  const usm::Scene s = scene_from(js);
  auto             o = quiet();
  BOOST_TEST(usm::fem::normal_contact_study(s, o).converged);
  o.solver.newton.line_search_steps = 0;
  BOOST_TEST(!usm::fem::normal_contact_study(s, o).converged);

  // resonance: an end criterion alpha < 2 (every state) ends each trace after its first step
  json jr = small_json();
  jr["studies"]["resonance"] = {{"frequency_min_hz", 30000.0}, {"frequency_max_hz", 50000.0}, {"max_steps", 50}, {"step", 0.02}};
  auto ro                    = quiet();
  ro.solver.resonance.alpha_end = 2.0;
  const auto rr = usm::fem::resonance_study(scene_from(jr), ro);
  BOOST_REQUIRE(rr.converged);
  BOOST_TEST(rr.cells_per_wavelength == 64);
  BOOST_TEST(rr.frequency_min_hz == 25000.0); // models.fem.resonance_frequency_min_hz of the scene
  BOOST_TEST(rr.frequency_max_hz == 50000.0); // the study's (no FE override)
  BOOST_TEST(rr.low_end == "contact shrinks to a line (alpha < 200 %)");
  BOOST_TEST(rr.high_end == rr.low_end);
  BOOST_TEST(rr.points.size() == 3u); // one step down, the operating point, one step up
}

BOOST_AUTO_TEST_CASE(resonance_trace_ends_where_a_higher_harmonic_diverges)
{
  // M^ holds the first harmonic: upwards from the operating point a higher harmonic of the contact
  // force grows at almost fixed f (3 Omega near the strip's branch at 3k) while the first stays.
  // The trace ends at the first step whose peak deflection exceeds amplitude_end x the start's.
  const auto rr = usm::fem::resonance_study(scene_from(small_json()), quiet());
  BOOST_REQUIRE(rr.converged);
  BOOST_REQUIRE(rr.traces.size() == 4u);
  const auto &up = rr.traces[1];
  BOOST_TEST(up.end == "peak deflection diverges while the first harmonic does not (a higher harmonic at resonance; "
                       "undamped stator)");
  BOOST_REQUIRE(up.points.size() >= 2u);
  const auto &start = rr.points[rr.traces[0].points.size()]; // the operating point on the whole branch
  const double limit = usm::fem::ResonanceSettings{}.amplitude_end;
  const auto  &last = up.points.back(), &before = up.points[up.points.size() - 2];
  BOOST_TEST(last[3] > limit * start[3]);
  BOOST_TEST(before[3] <= limit * start[3]);
  BOOST_TEST(last[1] < limit * start[1]);
  BOOST_TEST_MESSAGE("upward trace: " << up.points.size() << " steps to f = " << last[0] << " Hz, first harmonic "
                                      << last[1] << " m (start " << start[1] << "), peak " << last[3] << " m (start "
                                      << start[3] << ")");
  // the folds come from the downward part and the sweeps: still found
  BOOST_TEST(rr.folds.size() >= 2u);
}

// Independent solves at once (the harness's mesh families, error bars and decomposition rows, the
// resonance's traces): each builds its own model, so the results must be those of the same solves
// one after the other, bit for bit, and the solves must in fact have run in more than one thread
// where the machine has more than one core.
BOOST_AUTO_TEST_CASE(independent_solves_at_once_equal_the_solves_one_after_the_other)
{
  std::vector<usm::Scene> scenes;
  for (const int cells : {32, 48, 64})
  {
    json j = small_json();
    j["models"]["fem"]["cells_per_wavelength"] = cells;
    scenes.push_back(scene_from(j));
  }
  struct Values
  {
    double alpha = NAN, c = NAN, b = NAN, moment = NAN, motor_force = NAN;
    bool   converged = false; // checked in the test's thread (Boost.Test's checks are not thread-safe)
  };
  auto run = [&](const bool concurrent, std::set<std::thread::id> &threads, std::vector<MPI_Comm> &communicators) {
    std::vector<Values>                      v(scenes.size() + 1);
    std::mutex                               m;
    std::vector<usm::fem::IndependentSolve> tasks;
    for (std::size_t i = 0; i < scenes.size(); ++i)
      tasks.push_back([&, i](const usm::fem::SolveOptions &o) {
        {
          const std::lock_guard<std::mutex> lock(m);
          threads.insert(std::this_thread::get_id());
          communicators.push_back(o.communicator);
        }
        const auto r = usm::fem::normal_contact_study(scenes[i], o);
        v[i] = {r.alpha, r.c_m, r.b_m, r.moment_amplitude_n, NAN, r.converged};
      });
    tasks.push_back([&](const usm::fem::SolveOptions &o) { // stick/slip at the scene's rotor speed
      {
        const std::lock_guard<std::mutex> lock(m);
        threads.insert(std::this_thread::get_id());
      }
      const auto r = usm::fem::operating_point_study(scenes[0], o);
      v.back().motor_force = r.tangential.motor_force_n;
      v.back().converged   = r.converged;
    });
    std::vector<std::size_t> finished;
    usm::fem::SolveOptions   o = quiet();
    o.communicator             = MPI_COMM_WORLD; // MPI not initialised: one process, so at once is allowed
    usm::fem::run_independent_solves(tasks, o, concurrent, [&](const std::size_t i) { finished.push_back(i); });
    BOOST_TEST(finished.size() == tasks.size()); // once per task
    return v;
  };
  std::set<std::thread::id> serial_threads, concurrent_threads;
  std::vector<MPI_Comm>     serial_comms, concurrent_comms;
  const auto one_after_the_other = run(false, serial_threads, serial_comms);
  const auto at_once             = run(true, concurrent_threads, concurrent_comms);
  for (std::size_t i = 0; i < at_once.size(); ++i)
  {
    BOOST_TEST_CONTEXT("task " << i)
    {
      BOOST_TEST(at_once[i].converged);
      BOOST_TEST(one_after_the_other[i].converged);
      auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
      BOOST_TEST(same(at_once[i].alpha, one_after_the_other[i].alpha));
      BOOST_TEST(same(at_once[i].c, one_after_the_other[i].c));
      BOOST_TEST(same(at_once[i].b, one_after_the_other[i].b));
      BOOST_TEST(same(at_once[i].moment, one_after_the_other[i].moment));
      BOOST_TEST(same(at_once[i].motor_force, one_after_the_other[i].motor_force));
    }
  }
  BOOST_TEST(serial_threads.size() == 1u);
  BOOST_TEST(*serial_threads.begin() == std::this_thread::get_id());
  if (std::thread::hardware_concurrency() > 1)
    BOOST_TEST(concurrent_threads.size() > 1u);
  // at once, each solve on MPI_COMM_SELF (no MPI call leaves a thread); one after the other, the
  // caller's communicator
  for (const MPI_Comm c : concurrent_comms)
    BOOST_TEST((c == MPI_COMM_SELF));
  for (const MPI_Comm c : serial_comms)
    BOOST_TEST((c == MPI_COMM_WORLD));
}

// A failing task: one after the other, the run ends at the first failure; at once, every task
// runs and the first failure in task order is rethrown (the same exception as the loop's).
BOOST_AUTO_TEST_CASE(independent_solves_rethrow_the_first_failure_in_task_order)
{
  for (const bool concurrent : {false, true})
  {
    BOOST_TEST_CONTEXT("concurrent " << concurrent)
    {
      std::atomic<int>                         ran{0};
      std::vector<usm::fem::IndependentSolve> tasks{
        [&](const usm::fem::SolveOptions &) { ++ran; },
        [&](const usm::fem::SolveOptions &) {
          ++ran;
          std::this_thread::sleep_for(std::chrono::milliseconds(50)); // the later failure ends first
          throw std::runtime_error("first");
        },
        [&](const usm::fem::SolveOptions &) {
          ++ran;
          throw std::logic_error("second");
        },
        [&](const usm::fem::SolveOptions &) { ++ran; }};
      std::string what;
      try
      {
        usm::fem::run_independent_solves(tasks, quiet(), concurrent);
      }
      catch (const std::runtime_error &e)
      {
        what = e.what();
      }
      BOOST_TEST(what == "first");
      BOOST_TEST(ran.load() == (concurrent && std::thread::hardware_concurrency() > 1 ? 4 : 2));
    }
  }
}
