// Tests of the planar FE model (fem/planar), normal contact (stage 2): the point layer against the Winkler limit, flexible rotor and continuum
// layer against the reduced model and each other, mesh convergence, penalty independence, the failure
// path and refused scenes.
#define BOOST_TEST_MODULE fem_planar_normal_contact
#include "planar_fixtures.hpp"

#include <fmt/format.h>

using namespace planar_test;

// Stage 2: point Kelvin-Voigt layer (elastic), rigid rotor, slender and effectively rigid
// stator: the contact half-length converges to the Winkler limit as (h_s/lambda)^2.
BOOST_AUTO_TEST_CASE(winkler_limit_convergence)
{
  std::vector<double> err;
  for (int div : {10, 20, 40})
  {
    const usm::Scene s = scene_from(slender_stiff(div, 64));
    const auto       r = usm::fem::solve_normal_contact(s, quiet());
    BOOST_REQUIRE(r.converged);
    const double c_w = winkler_c(s, r.stator_amplitude_m);
    err.push_back(std::abs(r.c_m - c_w) / c_w);
    BOOST_TEST_MESSAGE("h = lambda/" << div << ": c FE " << r.c_m << ", b FE " << r.b_m << ", Winkler " << c_w
                                     << ", rel. error " << err.back() << ", Newton " << r.iterations);
    BOOST_TEST(std::abs(r.b_m - r.c_m) < 1e-7 * r.c_m);             // elastic: symmetric zone
    BOOST_TEST(std::abs(r.normal_force_integral_n - s.motor.axial_force_n / s.motor.n_waves) <
               1e-8 * s.motor.axial_force_n / s.motor.n_waves);      // eq. (26): all preload in contact
    BOOST_TEST(r.iterations <= 8);
  }
  for (std::size_t i = 1; i < err.size(); ++i)
    BOOST_TEST(err[i - 1] / err[i] > 3.0);
  BOOST_TEST(err.back() < 1e-3);
}

// Flexible rotor strip (stage 1) with the paper's assumptions holding (slender, effectively rigid
// stator, slender rotor with the reference rotor's E I_r and rho A_r, elastic point layer): the
// contact half-length and the rotor's first-harmonic deflection converge to the reduced model's
// flexible-rotor solution (eq. 37, an independent Fourier-Galerkin implementation) as
// (h/lambda)^2; the zone is symmetric and the preload goes through the contact.
BOOST_AUTO_TEST_CASE(flexible_rotor_vs_reduced_slender)
{
  std::vector<double> err_c, err_r, c_fe, rot_fe;
  double              c_red = 0, rot_red = 0;
  for (int div : {10, 20, 40})
  {
    const usm::Scene s = scene_from(slender_flexible(div, 128));
    const auto fe = usm::fem::solve_normal_contact(s, quiet());
    BOOST_REQUIRE(fe.converged);
    const auto red = usm::reduced::solve_operating_point(s, 32, 0.0).normal;
    c_red = red.c, rot_red = std::hypot(red.C(0), red.D(0));
    c_fe.push_back(fe.c_m), rot_fe.push_back(fe.rotor_amplitude_m);
    err_c.push_back(std::abs(fe.c_m - red.c) / red.c);
    err_r.push_back(std::abs(fe.rotor_amplitude_m - rot_red) / rot_red);
    BOOST_TEST_MESSAGE("h = lambda/" << div << ": c FE " << fe.c_m << " reduced " << red.c << "; rotor amplitude FE "
                                     << fe.rotor_amplitude_m << " reduced " << rot_red << "; rel. errors " << err_c.back()
                                     << ", " << err_r.back() << "; Newton " << fe.iterations);
    BOOST_TEST(std::abs(fe.b_m - fe.c_m) < 1e-7 * fe.c_m);
    BOOST_TEST(std::abs(fe.normal_force_integral_n - s.motor.axial_force_n / s.motor.n_waves) <
               1e-8 * s.motor.axial_force_n / s.motor.n_waves);
  }
  for (std::size_t i = 1; i < err_c.size(); ++i)
  {
    BOOST_TEST(err_c[i - 1] / err_c[i] > 3.0);
    BOOST_TEST(err_r[i - 1] / err_r[i] > 3.0);
  }
  // the slenderness error is large here (1 % at lambda/40: the rotor works near its wave-frame
  // resonance), so the limit is checked by Richardson extrapolation of the order-2 sequence
  auto extrapolated = [](const std::vector<double> &v) { return v[2] + (v[2] - v[1]) / 3; };
  BOOST_TEST_MESSAGE("extrapolated: c " << extrapolated(c_fe) << ", rotor amplitude " << extrapolated(rot_fe));
  BOOST_TEST(err_c.back() < 0.02);
  BOOST_TEST(std::abs(extrapolated(c_fe) / c_red - 1) < 1.5e-3);
  BOOST_TEST(std::abs(extrapolated(rot_fe) / rot_red - 1) < 1.5e-3);
}

// The continuum layer bonded to a flexible rotor strip (shared vertices): thin, Poisson-free and
// elastic, it carries the point layer's global state under the same flexible rotor once eps_N is
// large (the penalty acts in series with the layer): rotor position and rotor deflection. (The
// contact length is not such a quantity: at the zone's ends the 2D layer is not a Winkler bed, and
// its zone shortens as eps_N grows, as with the rigid rotor.)
BOOST_AUTO_TEST_CASE(continuum_layer_on_flexible_rotor_vs_point_layer)
{
  auto scene = [](const std::string &layer_model, double penalty) {
    return scene_from(thin_elastic_layer(slender_flexible(40, 64), layer_model, penalty));
  };
  const auto f = usm::fem::solve_normal_contact(scene("foundation", 1.0), quiet());
  BOOST_REQUIRE(f.converged);
  std::vector<double> dev_m, dev_r;
  for (double eps : {10.0, 100.0, 1000.0})
  {
    const auto r = usm::fem::solve_normal_contact(scene("continuum", eps), quiet());
    BOOST_REQUIRE(r.converged);
    dev_m.push_back(std::abs(r.rotor_mean_m - f.rotor_mean_m) / std::abs(f.rotor_mean_m));
    dev_r.push_back(std::abs(r.rotor_amplitude_m - f.rotor_amplitude_m) / f.rotor_amplitude_m);
    BOOST_TEST_MESSAGE("eps_N = " << eps << " k_z: rotor mean " << r.rotor_mean_m << " (point layer " << f.rotor_mean_m
                                  << "), rotor amplitude " << r.rotor_amplitude_m << " (" << f.rotor_amplitude_m << "), c "
                                  << r.c_m << " (" << f.c_m << "), Newton " << r.iterations);
    BOOST_TEST(std::abs(r.normal_force_integral_n - f.normal_force_integral_n) < 1e-6 * f.normal_force_integral_n);
    BOOST_TEST(std::abs(r.b_m - r.c_m) < 1e-6 * r.c_m); // elastic: symmetric
  }
  for (std::size_t i = 1; i < dev_m.size(); ++i)
  {
    BOOST_TEST(dev_m[i] < 0.5 * dev_m[i - 1]);
    BOOST_TEST(dev_r[i] < 0.5 * dev_r[i - 1]);
  }
  BOOST_TEST(dev_m.back() < 5e-3);
  BOOST_TEST(dev_r.back() < 1e-3);
}

// A flexible rotor strip of growing stiffness tends to the rigid rotor (same scene, same mesh).
BOOST_AUTO_TEST_CASE(stiff_flexible_rotor_tends_to_rigid)
{
  const auto rigid = usm::fem::solve_normal_contact(scene_from(reference_json()), quiet());
  BOOST_REQUIRE(rigid.converged);
  std::vector<double> diff;
  for (double factor : {1e2, 1e3, 1e4})
  {
    json j = reference_json();
    j["motor"]["rotor"]["rigid"]             = false;
    j["motor"]["rotor"]["youngs_modulus_pa"] = 7e10 * factor;
    const auto fe = usm::fem::solve_normal_contact(scene_from(j), quiet());
    BOOST_REQUIRE(fe.converged);
    diff.push_back(std::abs(fe.b_m + fe.c_m - rigid.b_m - rigid.c_m) / (rigid.b_m + rigid.c_m));
    BOOST_TEST_MESSAGE("E_r x " << factor << ": b " << fe.b_m << " c " << fe.c_m << " (rigid " << rigid.b_m << ", "
                                << rigid.c_m << "), rotor amplitude " << fe.rotor_amplitude_m << ", rel. difference "
                                << diff.back());
  }
  for (std::size_t i = 1; i < diff.size(); ++i)
    BOOST_TEST(diff[i - 1] / diff[i] > 5.0); // compliance ~ 1/E_r
  BOOST_TEST(diff.back() < 1e-3);
}

// Stage 2: the contact length converges in h at fixed geometry; exact sub-segment integration
// keeps Newton quadratic (few iterations) on every mesh.
BOOST_AUTO_TEST_CASE(contact_length_mesh_convergence)
{
  std::vector<double> c;
  for (int n : {16, 32, 64, 128})
  {
    json j = reference_json();
    j["models"]["fem"]["cells_per_wavelength"] = n;
    j["models"]["fem"]["plane_condition"]      = "strain";
    const auto r = usm::fem::solve_normal_contact(scene_from(j), quiet());
    BOOST_REQUIRE(r.converged);
    BOOST_TEST(r.iterations <= 12);
    BOOST_TEST(r.b_m < r.c_m); // Kelvin-Voigt damping: the zone leans towards the entry side C
    c.push_back(r.c_m + r.b_m);
    BOOST_TEST_MESSAGE(n << " cells/lambda: b " << r.b_m << ", c " << r.c_m << ", alpha " << r.alpha
                         << ", Newton " << r.iterations);
  }
  const double d1 = std::abs(c[1] - c[0]), d2 = std::abs(c[2] - c[1]), d3 = std::abs(c[3] - c[2]);
  BOOST_TEST_MESSAGE("successive differences " << d1 << " " << d2 << " " << d3);
  BOOST_TEST(d2 < 0.5 * d1);
  BOOST_TEST(d3 < 0.5 * d2);
  BOOST_TEST(d3 < 1e-3 * c[3]);
}

// Non-convergence: reported, non-zero status through an exception, nothing that looks converged.
BOOST_AUTO_TEST_CASE(non_convergence_is_reported)
{
  json j = reference_json();
  j["models"]["fem"]["max_iterations"] = 1;
  const usm::Scene s = scene_from(j);
  // a quiet solve writes nothing to stderr (a continuation that recovers from a failed step would
  // otherwise alarm its user); its failure names the last residuals instead
  std::ostringstream     err;
  std::streambuf *const  cerr_buffer = std::cerr.rdbuf(err.rdbuf());
  const auto r = usm::fem::solve_normal_contact(s, quiet());
  std::cerr.rdbuf(cerr_buffer);
  BOOST_TEST(!r.converged);
  BOOST_TEST(!r.failure.empty());
  BOOST_TEST(!r.residual_history.empty());
  BOOST_TEST(err.str().find("NOT CONVERGED") == std::string::npos);
  BOOST_TEST(r.failure.find(fmt::format("last relative residuals {:.2e}", r.residual_history.size() >= 4
                                          ? r.residual_history[r.residual_history.size() - 4] : r.residual_history.front())) != std::string::npos,
             r.failure);
  BOOST_TEST(r.failure.find(fmt::format(" {:.2e})", r.residual_history.back())) != std::string::npos, r.failure);
  // a verbose one prints the whole history
  {
    usm::fem::SolveOptions loud = quiet();
    loud.verbose                = true;
    std::ostringstream verbose_err;
    std::cerr.rdbuf(verbose_err.rdbuf());
    const auto v = usm::fem::solve_normal_contact(s, loud);
    std::cerr.rdbuf(cerr_buffer);
    BOOST_TEST(!v.converged);
    BOOST_TEST(verbose_err.str().find("NOT CONVERGED; residual history:") != std::string::npos);
  }
  const std::string out = (std::filesystem::temp_directory_path() / "usm_fem_planar_fail").string();
  std::filesystem::remove_all(out);
  BOOST_CHECK_THROW(usm::fem::run_planar_studies(s, out), std::runtime_error);
  std::ifstream in(out + "/summary.json");
  BOOST_REQUIRE(in.good());
  json summary;
  in >> summary;
  BOOST_TEST(summary["converged"].get<bool>() == false);
  BOOST_TEST(!summary.contains("normal_contact"));
}

// Scenes the model cannot handle are refused with the reason.
BOOST_AUTO_TEST_CASE(unsupported_scenes_are_refused)
{
  json j = reference_json();
  j["motor"]["rotor"]["rigid"]         = false;
  j["motor"]["rotor"]["density_kg_m3"] = 2650 * 1e4; // shear wave speed below |v_d|
  BOOST_CHECK_THROW(usm::fem::solve_normal_contact(scene_from(j), quiet()), std::runtime_error);
  j = reference_json();
  j["models"]["fem"]["cells_per_wavelength"] = 66; // square wave needs cells at +-lambda/4
  BOOST_CHECK_THROW(usm::fem::solve_normal_contact(scene_from(j), quiet()), std::runtime_error);
}

// Stage 2, continuum layer with penalty contact: the global response (rotor mean position) does
// not depend on eps_N once it is large (the penalty acts in series with the layer: error ~ 1/eps),
// and a thin, Poisson-free layer gives the point foundation's value (formulation §7, item 2).
BOOST_AUTO_TEST_CASE(continuum_layer_penalty_independence)
{
  auto base = [](const std::string &layer_model, double penalty) {
    return scene_from(thin_elastic_layer(slender_stiff(40, 64), layer_model, penalty));
  };
  const auto f = usm::fem::solve_normal_contact(base("foundation", 1.0), quiet());
  BOOST_REQUIRE(f.converged);
  std::vector<double> dev;
  for (double eps : {10.0, 100.0, 1000.0})
  {
    const auto r = usm::fem::solve_normal_contact(base("continuum", eps), quiet());
    BOOST_REQUIRE(r.converged);
    dev.push_back(std::abs(r.rotor_mean_m - f.rotor_mean_m) / std::abs(f.rotor_mean_m));
    BOOST_TEST_MESSAGE("eps_N = " << eps << " k_z: rotor mean " << r.rotor_mean_m << " (foundation "
                                  << f.rotor_mean_m << "), c " << r.c_m << " (foundation " << f.c_m << "), zones "
                                  << r.zones.size() << ", Newton " << r.iterations);
    BOOST_TEST(std::abs(r.normal_force_integral_n - f.normal_force_integral_n) < 1e-6 * f.normal_force_integral_n);
  }
  for (std::size_t i = 1; i < dev.size(); ++i)
    BOOST_TEST(dev[i - 1] / dev[i] > 5.0); // ~1/eps
  BOOST_TEST(dev.back() < 1e-3);
}

// Stage 1/2, Kelvin-Voigt continuum layer: the discrete material velocity u_dot = v_d M_L^-1 C_x u
// gives the damping-induced lean of the contact zone (c~ > b~) and the rotor position of the
// point Kelvin-Voigt law, eq. (40), for a thin, Poisson-free layer (where both must agree).
BOOST_AUTO_TEST_CASE(continuum_kelvin_voigt_vs_point_foundation)
{
  auto scene = [](const std::string &layer_model) {
    json j = slender_stiff(40, 64);
    j["motor"]["layer"]["poisson_ratio"]         = 0.0;
    j["motor"]["layer"]["normal_damping_factor"] = 5.0;
    j["models"]["fem"]["layer_model"]            = layer_model;
    j["models"]["fem"]["normal_penalty_factor"]  = 100.0;
    j["models"]["fem"]["max_iterations"]         = 60;
    return scene_from(j);
  };
  const auto f = usm::fem::solve_normal_contact(scene("foundation"), quiet());
  const auto c = usm::fem::solve_normal_contact(scene("continuum"), quiet());
  BOOST_REQUIRE(f.converged);
  BOOST_REQUIRE(c.converged);
  const double lean_f = f.c_m - f.b_m, lean_c = c.c_m - c.b_m;
  BOOST_TEST_MESSAGE("lean c-b: foundation " << lean_f << ", continuum " << lean_c << "; rotor mean "
                                             << f.rotor_mean_m << " / " << c.rotor_mean_m);
  BOOST_TEST(lean_f > 0.2 * f.c_m); // damping matters in this scene
  BOOST_TEST(std::abs(lean_c - lean_f) < 0.03 * lean_f);
  BOOST_TEST(std::abs(c.rotor_mean_m - f.rotor_mean_m) < 0.01 * f.rotor_mean_m);
  // and without damping the continuum zone is symmetric again
  json j = slender_stiff(40, 64);
  j["motor"]["layer"]["poisson_ratio"]         = 0.0;
  j["motor"]["layer"]["normal_damping_factor"] = 0.0;
  j["models"]["fem"]["layer_model"]            = "continuum";
  j["models"]["fem"]["normal_penalty_factor"]  = 100.0;
  const auto e = usm::fem::solve_normal_contact(scene_from(j), quiet());
  BOOST_REQUIRE(e.converged);
  BOOST_TEST(std::abs(e.c_m - e.b_m) < 1e-6 * e.c_m);
}

// Layer inertia: refused with the reason when |v_d| exceeds the layer's shear wave speed (the
// reference point, |v_d| ~ 988 m/s > 524 m/s); accepted below it, where it stiffens/softens the
// layer by a small, convected amount.
BOOST_AUTO_TEST_CASE(layer_inertia_refused_above_shear_wave_speed)
{
  json j = reference_json();
  j["models"]["fem"]["layer_model"]   = "continuum";
  j["models"]["fem"]["layer_inertia"] = true;
  j["motor"]["layer"]["loss_tangent"] = 0.0;
  try
  {
    usm::fem::solve_normal_contact(scene_from(j), quiet());
    BOOST_ERROR("layer inertia at |v_d| > c_s was not refused");
  }
  catch (const std::runtime_error &e)
  {
    BOOST_TEST(std::string(e.what()).find("shear wave speed") != std::string::npos);
  }
  j["operating_point"]["frequency_hz"] = 15000.0; // |v_d| = 351 m/s < 524 m/s
  const auto with = usm::fem::solve_normal_contact(scene_from(j), quiet());
  j["models"]["fem"]["layer_inertia"] = false;
  const auto without = usm::fem::solve_normal_contact(scene_from(j), quiet());
  BOOST_REQUIRE(with.converged);
  BOOST_REQUIRE(without.converged);
  BOOST_TEST(with.rotor_mean_m != without.rotor_mean_m);
  BOOST_TEST(std::abs(with.alpha - without.alpha) < 0.05 * without.alpha);
}

// The contact surface of a bent plane-stress strip: Poisson's effect thins it where it is stretched,
// so the stator top's first harmonic is 1 - nu (k h_s)^2 / 8 of the prescribed mid-plane one to
// first order (docs/jump_cause.md §2d), with an error of order (k h_s)^4, and the top follows the
// mid-plane without nu. Slender strips of the reference scene at a fixed beam (height x s, modulus
// / s^3, density / s), p2 64 x 16.
BOOST_AUTO_TEST_CASE(the_stator_top_thins_by_poisson_under_bending)
{
  for (const double nu : {0.34, 0.0})
  {
    std::vector<double> errors;
    for (const double s : {0.25, 0.125})
    {
      json j = reference_json();
      j["motor"]["stator"]["height_m"]            = 0.00654 * s;
      j["motor"]["stator"]["youngs_modulus_pa"]   = 1.1e11 / (s * s * s);
      j["motor"]["stator"]["density_kg_m3"]       = 8800 / s;
      j["motor"]["stator"]["poisson_ratio"]       = nu;
      j["models"]["fem"]["stator_cells_through_height"] = 16;
      const usm::Scene sc = scene_from(j);
      const auto       r  = usm::fem::solve_normal_contact(sc, quiet());
      BOOST_REQUIRE(r.converged);
      const double kh = 2 * M_PI / sc.motor.wavelength_m * sc.motor.stator.height_m;
      const double first_order = 1 - nu * kh * kh / 8, ratio = r.stator_top_amplitude_m / r.stator_amplitude_m;
      errors.push_back(std::abs(ratio - first_order));
      BOOST_TEST_MESSAGE("nu " << nu << ", s " << s << ": top / mid " << ratio << ", first order " << first_order);
      BOOST_TEST(errors.back() < 0.05 * std::pow(kh, 4));
      if (nu > 0)
        BOOST_TEST(1 - ratio > 0.8 * nu * kh * kh / 8); // the offset itself, not only a bound
    }
    if (nu > 0)
      BOOST_TEST(errors[0] / errors[1] > 8); // (k h)^4: 16 per halving of h
  }
}
