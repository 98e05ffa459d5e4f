// Tests of the planar FE model (fem/planar): operator convergence, the moment excitation against
// the Bernoulli-Euler beam, normal contact against the Winkler limit, penalty independence and
// the failure path. Every expected value is derived here independently of the model code.
#define BOOST_TEST_MODULE fem_planar
#include <usm/derived.hpp>
#include <usm/fem/planar.hpp>
#include <usm/reduced/studies.hpp>

#include <boost/test/unit_test.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

using nlohmann::json;

namespace
{
json reference_json()
{
  std::ifstream in(std::string(USM_SCENE_DIR) + "/reference.json");
  BOOST_REQUIRE(in.good());
  json j;
  in >> j;
  j["models"].erase("reduced");
  j["models"]["fem"] = {{"degree", 2},
                        {"cells_per_wavelength", 64},
                        {"plane_condition", "stress"},
                        {"layer_model", "foundation"}};
  j["studies"] = {{"normal_contact", json::object()}};
  return j;
}

usm::Scene scene_from(const json &j) { return usm::parse_scene(j.dump(), "test-scene.json"); }

usm::fem::SolveOptions quiet()
{
  usm::fem::SolveOptions o;
  o.verbose = false;
  return o;
}

/// Winkler limit, derived independently: rigid rotor, stator w cos(kx), layer k_z:
/// k_z w (2/k)(sin th - th cos th) = p lambda = F_axial / n_w, c = th / k.
double winkler_c(const usm::Scene &s, double w)
{
  const usm::Derived d = usm::derive(s);
  const double rhs = s.motor.axial_force_n / s.motor.n_waves * d.k / (2 * d.k_z * w);
  double a = 0, b = M_PI;
  for (int i = 0; i < 200; ++i)
  {
    const double m = 0.5 * (a + b);
    (std::sin(m) - m * std::cos(m) < rhs ? a : b) = m;
  }
  return 0.5 * (a + b) / d.k;
}

/// A slender, effectively rigid stator of height lambda/div with E scaled to keep E h^3.
json slender_stiff(int div, int cells)
{
  json j = reference_json();
  const double h = 0.0234 / div;
  j["motor"]["stator"]["height_m"]          = h;
  j["motor"]["stator"]["youngs_modulus_pa"] = 1.1e11 * 3000 * std::pow(0.00654 / h, 3);
  j["operating_point"]["excitation"]        = "first_harmonic";
  j["motor"]["layer"]["normal_damping_factor"] = 0.0;
  j["models"]["fem"]["cells_per_wavelength"] = cells;
  return j;
}
} // namespace

// Stage 1: the stator operator (elasticity, convected inertia, foundation, periodicity, mean-u_x
// multiplier) on a manufactured solution; optimal rates for degrees 1-3.
BOOST_AUTO_TEST_CASE(manufactured_solution_rates)
{
  for (int p = 1; p <= 3; ++p)
    for (bool plane_stress : {false, true})
    {
      std::vector<usm::fem::ManufacturedErrors> e;
      for (int r : {1, 2, 4})
        e.push_back(usm::fem::run_manufactured(p, 8 * r, 2 * r, plane_stress));
      for (std::size_t i = 1; i < e.size(); ++i)
      {
        const double rl2 = std::log2(e[i - 1].l2_error / e[i].l2_error);
        const double rh1 = std::log2(e[i - 1].h1_error / e[i].h1_error);
        BOOST_TEST_MESSAGE("degree " << p << (plane_stress ? " stress" : " strain") << " level " << i
                                     << ": L2 rate " << rl2 << ", H1 rate " << rh1 << ", L2 error "
                                     << e[i].l2_error);
        BOOST_TEST(rl2 > p + 1 - 0.25);
        BOOST_TEST(rh1 > p - 0.25);
      }
    }
}

// Stage 1: a slender strip under the moment eigenstress against Bernoulli-Euler, eq. (36) without
// contact: A_1 = <M'', cos kx> / (EI k^4 + k_s - rho A v_w^2 k^2) / (lambda/2); for M = M^ cos kx
// the projection gives -k^2 M^, for the square wave of eq. (22) -k^2 (4/pi) M^.
BOOST_AUTO_TEST_CASE(slender_strip_vs_beam)
{
  const double M_hat = 0.5;
  for (const std::string excitation : {"first_harmonic", "square_wave"})
  {
    std::vector<double> err;
    for (int div : {10, 20, 40})
    {
      json j = reference_json();
      const double h = 0.0234 / div, h0 = 0.00654;
      j["motor"]["stator"]["height_m"]          = h;
      j["motor"]["stator"]["youngs_modulus_pa"] = 1.1e11 * std::pow(h0 / h, 3); // EI fixed
      j["motor"]["stator"]["density_kg_m3"]     = 8800 * h0 / h;                 // rho A fixed
      j["operating_point"]["frequency_hz"]      = 20000.0;
      j["operating_point"].erase("stator_amplitude_m");
      j["operating_point"]["moment_amplitude_n"] = M_hat;
      j["operating_point"]["excitation"]         = excitation;
      j["models"]["fem"]["cells_per_wavelength"] = 64;
      const usm::Scene s = scene_from(j);
      auto             o = quiet();
      o.contact          = false;
      const auto r       = usm::fem::solve_normal_contact(s, o);
      BOOST_REQUIRE(r.converged);
      const usm::Derived d = usm::derive(s);
      const double den = d.EI_s * std::pow(d.k, 4) + s.motor.stator.foundation_n_m2 - d.rhoA_s * d.v_w * d.v_w * d.k * d.k;
      const double proj = excitation == "square_wave" ? 4 / M_PI : 1.0;
      const double A1   = -d.k * d.k * proj * M_hat / den;
      err.push_back(std::abs(r.stator_A1_m - A1) / std::abs(A1));
      BOOST_TEST_MESSAGE(excitation << " h = lambda/" << div << ": A1 FE " << r.stator_A1_m << ", beam " << A1
                                    << ", rel. difference " << err.back());
      BOOST_TEST(std::abs(r.stator_B1_m) < 1e-8 * std::abs(A1)); // undamped: in phase
      BOOST_TEST(std::abs(r.moment_amplitude_n - M_hat) < 1e-12);
    }
    // shear and rotary inertia vanish as (kh)^2: the difference falls by ~4 per halving of h
    for (std::size_t i = 1; i < err.size(); ++i)
      BOOST_TEST(err[i - 1] / err[i] > 3.0);
    BOOST_TEST(err.back() < 5e-3);
  }
}

// Target amplitude mode: M^ is solved for so that |A_1, B_1| equals the scene's value.
BOOST_AUTO_TEST_CASE(target_amplitude_inverts_moment)
{
  json j = reference_json();
  j["operating_point"]["frequency_hz"] = 30000.0;
  const usm::Scene s = scene_from(j);
  auto o = quiet();
  o.contact = false;
  const auto r = usm::fem::solve_normal_contact(s, o);
  BOOST_REQUIRE(r.converged);
  BOOST_TEST(std::abs(r.stator_amplitude_m - 2e-6) < 1e-12 * 2e-6 + 1e-18);
  // linearity: the prescribed-moment run with the solved M^ reproduces the amplitude
  j["operating_point"].erase("stator_amplitude_m");
  j["operating_point"]["moment_amplitude_n"] = r.moment_amplitude_n;
  const auto r2 = usm::fem::solve_normal_contact(scene_from(j), o);
  BOOST_TEST(std::abs(r2.stator_amplitude_m - 2e-6) / 2e-6 < 1e-9);
}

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

namespace
{
/// An elastic, Poisson-free layer (where the continuum and the point layer must agree) of the given
/// model, with the continuum's penalty eps_N in units of k_z.
json thin_elastic_layer(json j, const std::string &layer_model, double penalty)
{
  j["motor"]["layer"]["loss_tangent"]         = 0.0;
  j["motor"]["layer"]["poisson_ratio"]        = 0.0;
  j["models"]["fem"]["layer_model"]           = layer_model;
  j["models"]["fem"]["normal_penalty_factor"] = penalty;
  j["models"]["fem"]["max_iterations"]        = 60;
  return j;
}

/// slender_stiff with a flexible rotor strip of height lambda/div whose beam properties E I_r and
/// rho A_r are the reference rotor's (E and rho scaled with the height).
json slender_flexible(int div, int cells)
{
  json j = slender_stiff(div, cells);
  const double h = 0.0234 / div, h0 = 0.0035;
  j["motor"]["rotor"]["rigid"]             = false;
  j["motor"]["rotor"]["height_m"]          = h;
  j["motor"]["rotor"]["youngs_modulus_pa"] = 7e10 * std::pow(h0 / h, 3);
  j["motor"]["rotor"]["density_kg_m3"]     = 2650 * h0 / h;
  j["models"]["reduced"]                   = {{"harmonics", 32}};
  return j;
}
} // namespace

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
  const auto r = usm::fem::solve_normal_contact(s, quiet());
  BOOST_TEST(!r.converged);
  BOOST_TEST(!r.failure.empty());
  BOOST_TEST(!r.residual_history.empty());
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

// Stage 1: the Kelvin-Voigt continuum layer's discrete strain rate (u_dot = v_d M_L^-1 C_x u) on a
// traveling field in the bonded layer dissipates per material cycle what tan(delta) says,
// D_cycle / (4 pi <U>) = theta omega, converging with the mesh.
BOOST_AUTO_TEST_CASE(kelvin_voigt_layer_dissipation_per_cycle)
{
  std::vector<double> err;
  for (int cells : {16, 32, 64, 128})
  {
    json j = reference_json();
    j["models"]["fem"]["layer_model"]          = "continuum";
    j["models"]["fem"]["cells_per_wavelength"] = cells;
    j["operating_point"]["frequency_hz"]       = 30000.0; // away from the reference frequency of tan(delta)
    j["operating_point"]["rotor_speed_m_s"]    = -0.4;
    const usm::Scene s = scene_from(j);
    const auto r = usm::fem::layer_dissipation_per_cycle(s);
    // omega = k |v_d| of the layer material, theta = tan(delta) / omega_ref (eq. 28)
    const double k = 2 * M_PI / s.motor.wavelength_m, v_d = -0.4 - 2 * M_PI * 30000.0 / k;
    const double expected = s.motor.layer.loss_tangent * k * std::abs(v_d) / (2 * M_PI * s.motor.reference_frequency_hz);
    BOOST_TEST(std::abs(r.expected / expected - 1) < 1e-12);
    err.push_back(std::abs(r.loss_factor / expected - 1));
    BOOST_TEST_MESSAGE(cells << " cells/lambda: loss factor " << r.loss_factor << ", theta omega " << r.expected
                             << ", rel. error " << err.back());
    BOOST_TEST(r.power_w > 0);
  }
  for (std::size_t i = 1; i < err.size(); ++i)
    BOOST_TEST(err[i - 1] / err[i] > 3.0); // order >= 2 in h
  BOOST_TEST(err.back() < 1e-4);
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

// ---------------------------------------------------------------------------------------------
// Stage 3: stick and slip.

namespace
{
json slender_tangential(int div, int cells, double rotor_speed, bool coupled)
{
  json j = slender_stiff(div, cells);
  j["operating_point"]["rotor_speed_m_s"]     = rotor_speed;
  j["models"]["fem"]["tangential_coupling"]   = coupled;
  j["models"]["reduced"]                      = {{"harmonics", 32}};
  return j;
}

/// "p1 p2 ... | reduced q1 q2 ..." for the test log
std::string transitions_text(const std::vector<double> &fe, const std::vector<double> &reduced)
{
  std::ostringstream tp;
  for (double x : fe)
    tp << " " << x;
  tp << " | reduced";
  for (double x : reduced)
    tp << " " << x;
  return tp.str();
}

usm::fem::SolveOptions quiet_tangential()
{
  usm::fem::SolveOptions o = quiet();
  o.tangential             = true;
  return o;
}
} // namespace

// A slender, effectively rigid stator with the paper's decoupling (F_T not fed back): the FE
// stick/slip state against the reduced model's (Sec. 3.4, an independent implementation:
// closed-form zone profiles, bracketed transition points). The FE converges in h to a value
// within the slenderness error O((h_s / lambda)^2) = 6e-4 of the reduced model's.
BOOST_AUTO_TEST_CASE(stick_slip_vs_reduced_slender)
{
  for (double loss : {0.0, 0.1})
  {
    std::vector<double> force;
    double red_force = 0;
    for (int cells : {64, 128, 256})
    {
      json j = slender_tangential(40, cells, -0.022, false);
      j["motor"]["layer"]["loss_tangent"] = loss;
      const usm::Scene s = scene_from(j);
      const auto fe = usm::fem::solve_normal_contact(s, quiet_tangential());
      BOOST_REQUIRE(fe.converged);
      const auto red = usm::reduced::solve_operating_point(s, 32, s.operating_point.rotor_speed_m_s);
      red_force      = red.tangential.motor_force;
      force.push_back(fe.tangential.motor_force_n);
      const std::string tp = transitions_text(fe.tangential.transition_points_m, red.tangential.transition_points);
      BOOST_TEST_MESSAGE("tan delta " << loss << ", " << cells << " cells: F_motor FE " << fe.tangential.motor_force_n
                                      << " reduced " << red_force << "; transitions" << tp);
      // the same sequence of subzones, each transition within 2 um, once the nodes (spacing
      // 91 um at 128 cells) resolve the 20 um entry slip zone of the damped layer
      if (cells >= 128)
      {
        BOOST_REQUIRE(fe.tangential.transition_points_m.size() == red.tangential.transition_points.size());
        for (std::size_t i = 0; i < red.tangential.transition_points.size(); ++i)
          BOOST_TEST(std::abs(fe.tangential.transition_points_m[i] - red.tangential.transition_points[i]) < 2e-6);
      }
      // the decoupled stick/slip state leaves the normal state as it is
      const auto normal = usm::fem::solve_normal_contact(s, quiet());
      BOOST_TEST(std::abs(normal.c_m - fe.c_m) < 1e-8 * fe.c_m);
      BOOST_TEST(std::abs(normal.b_m - fe.b_m) < 1e-8 * fe.b_m);
    }
    BOOST_TEST(std::abs(force[2] - red_force) < 1e-3 * red_force);
  }
}

// The flexible rotor's surface moves too: v_rel contains its bottom's -v_d du_x/dx, the reduced
// model's v_d (h_r/2 + h_c) w_r'' (eq. 47 with the rotor arm). With a thin point layer (h_c -> 0
// at fixed k_z, k_x, so that the two arms agree) on the slender scene, the FE stick/slip state
// converges to the reduced model's (decoupled, as the paper).
BOOST_AUTO_TEST_CASE(flexible_rotor_stick_slip_vs_reduced_slender)
{
  // F_motor itself changes with h (the surface speeds scale with the heights): compare per height,
  // in units of the force scale mu F_axial
  std::vector<double> diff;
  for (int div : {80, 160, 320})
  {
    json j = slender_flexible(div, 256);
    j["motor"]["layer"]["height_m"]          = 2e-7;
    j["motor"]["layer"]["youngs_modulus_pa"] = j["motor"]["layer"]["youngs_modulus_pa"].get<double>() * 1e-3;
    j["operating_point"]["rotor_speed_m_s"]   = -0.022;
    j["models"]["fem"]["tangential_coupling"] = false;
    // the thin-layer limit at fixed k_z is a mathematical one: the point layer's compression
    // exceeds its vanishing height, which the admissibility check would otherwise refuse
    j["checks"]["layer_strain_max"] = 1e30;
    const usm::Scene s = scene_from(j);
    const auto fe = usm::fem::solve_normal_contact(s, quiet_tangential());
    BOOST_REQUIRE(fe.converged);
    const auto red = usm::reduced::solve_operating_point(s, 32, s.operating_point.rotor_speed_m_s);
    diff.push_back(std::abs(fe.tangential.motor_force_n - red.tangential.motor_force) /
                   (s.motor.friction_coefficient * s.motor.axial_force_n));
    const std::string tp = transitions_text(fe.tangential.transition_points_m, red.tangential.transition_points);
    BOOST_TEST_MESSAGE("h = lambda/" << div << ": F_motor FE " << fe.tangential.motor_force_n << " reduced "
                                     << red.tangential.motor_force << " (difference / mu F " << diff.back()
                                     << "); transitions" << tp);
    BOOST_REQUIRE(fe.tangential.transition_points_m.size() == red.tangential.transition_points.size());
    if (div == 320)
      for (std::size_t i = 0; i < red.tangential.transition_points.size(); ++i)
        BOOST_TEST(std::abs(fe.tangential.transition_points_m[i] - red.tangential.transition_points[i]) < 1e-5);
  }
  for (std::size_t i = 1; i < diff.size(); ++i)
    BOOST_TEST(diff[i] < 0.7 * diff[i - 1]);
  BOOST_TEST(diff.back() < 1e-3);
}

// At stall (v_r = 0) on the reference scene every contact node slips backwards: the motor force
// is mu times the preload exactly (eq. 26 with the sub-segment integration), and the stator's
// mount reaction balances int F_T (x-equilibrium of the stator with F_T fed back); with a
// flexible rotor strip, its own mean-u_x reaction balances -int F_T.
BOOST_AUTO_TEST_CASE(stall_is_full_slip_and_equilibrium)
{
  for (const bool rigid : {true, false})
  {
  json j = reference_json();
  j["operating_point"]["rotor_speed_m_s"] = 0.0;
  j["motor"]["rotor"]["rigid"]            = rigid;
  const usm::Scene s = scene_from(j);
  const auto r = usm::fem::solve_normal_contact(s, quiet_tangential());
  BOOST_REQUIRE(r.converged);
  const double mu_f = s.motor.friction_coefficient * s.motor.axial_force_n;
  BOOST_TEST_MESSAGE("stall: F_motor " << r.tangential.motor_force_n << " N, mu F_axial " << mu_f << ", subzones "
                                       << r.tangential.subzones.size() << ", reaction " << r.tangential.stator_reaction_n
                                       << ", int F_T " << r.tangential.tangential_force_integral_n);
  BOOST_REQUIRE(r.tangential.subzones.size() == 1);
  BOOST_TEST(r.tangential.subzones[0].state == -1);
  BOOST_TEST(std::abs(r.tangential.motor_force_n - mu_f) < 1e-9 * mu_f);
  BOOST_TEST(std::abs(r.tangential.stator_reaction_n - r.tangential.tangential_force_integral_n) <
             1e-7 * std::abs(r.tangential.tangential_force_integral_n));
  // the flexible rotor's mean-u_x reaction is the load it carries: -int F_T (x-equilibrium)
  if (!rigid)
    BOOST_TEST(std::abs(r.tangential.rotor_reaction_n + r.tangential.tangential_force_integral_n) <
               1e-7 * std::abs(r.tangential.tangential_force_integral_n));
  // F_T fed back changes the normal state (the paper's decoupling is an approximation)
  const auto normal = usm::fem::solve_normal_contact(s, quiet());
  BOOST_TEST(std::abs(normal.c_m - r.c_m) > 1e-9);
  }
}

namespace
{
/// The stator's relative power imbalance: excitation against the power through the contact.
double stator_imbalance(const usm::fem::PowerBalance &p)
{
  return std::abs(p.excitation - p.stator_to_layer_normal - p.stator_to_layer_tangential) / p.excitation;
}
} // namespace

// Power balance (lab frame, one wavelength) of an operating point with stick/slip and F_T fed
// back: the excitation's power leaves the (lossless) stator through the contact, and the point
// layer turns what it receives into dashpot and friction losses, the elastic energy it carries out
// of the zone, and the power delivered to the rotor. The discrete model is not exactly
// translation invariant, so the balances close as the mesh is refined.
BOOST_AUTO_TEST_CASE(power_balance_of_an_operating_point)
{
  for (const std::string excitation : {"square_wave", "first_harmonic"})
  {
    std::vector<double> stator_err, layer_err;
    for (int cells : {64, 128, 256})
    {
      json j = reference_json();
      j["operating_point"]["rotor_speed_m_s"]    = -0.3;
      j["operating_point"]["excitation"]         = excitation;
      j["models"]["fem"]["cells_per_wavelength"] = cells;
      const auto r = usm::fem::solve_normal_contact(scene_from(j), quiet_tangential());
      BOOST_REQUIRE(r.converged);
      const auto &p = r.power;
      stator_err.push_back(stator_imbalance(p));
      const double losses = p.friction + p.tangential_damping + p.tangential_relaxation;
      layer_err.push_back(std::abs(p.stator_to_layer_tangential - p.output - losses) / p.excitation);
      BOOST_TEST_MESSAGE(excitation << ", " << cells << " cells: excitation " << p.excitation << " W, to the layer "
                                    << p.stator_to_layer_normal << " + " << p.stator_to_layer_tangential << " W; normal damping "
                                    << p.normal_damping << ", relaxation " << p.normal_relaxation << "; output " << p.output
                                    << ", friction " << p.friction << ", dashpot " << p.tangential_damping
                                    << ", relaxation " << p.tangential_relaxation << "; rel. imbalances " << stator_err.back()
                                    << ", " << layer_err.back());
      BOOST_TEST(p.excitation > 0);
      if (excitation == "square_wave")
        BOOST_TEST(p.output > 0); // motor regime: F_motor > 0 at v_r < 0 (the first harmonic brakes here)
      BOOST_TEST(p.friction > 0);
      // the normal part closes exactly (polynomials integrated exactly on the sub-segments)
      BOOST_TEST(std::abs(p.stator_to_layer_normal - p.normal_damping - p.normal_relaxation) <
                 1e-9 * std::abs(p.stator_to_layer_normal));
    }
    for (std::size_t i = 1; i < stator_err.size(); ++i)
      BOOST_TEST(stator_err[i] < 0.6 * stator_err[i - 1]);
    BOOST_TEST(stator_err.back() < 1e-3);
    for (std::size_t i = 1; i < layer_err.size(); ++i)
      BOOST_TEST(layer_err[i] < 0.7 * layer_err[i - 1]);
    BOOST_TEST(layer_err.back() < 1e-3);
  }
}

// The stator's power balance (excitation = power through the contact, F_N and F_T times the stator
// top's velocity) does not depend on what is above the contact: it closes under refinement, at
// order 2 as for the point layer, with the Kelvin-Voigt continuum layer (F_T fed back) on the rigid
// rotor and with the point layer on the flexible rotor strip.
BOOST_AUTO_TEST_CASE(stator_power_balance_for_continuum_layer_and_flexible_rotor)
{
  for (const std::string variant : {"continuum layer", "flexible rotor"})
  {
    std::vector<double> err;
    for (int cells : {64, 128})
    {
      json j = reference_json();
      j["operating_point"]["rotor_speed_m_s"]    = -0.3;
      j["models"]["fem"]["cells_per_wavelength"] = cells;
      j["models"]["fem"]["max_iterations"]       = 80;
      if (variant == "continuum layer")
        j["models"]["fem"]["layer_model"] = "continuum";
      else
        j["motor"]["rotor"]["rigid"] = false;
      const auto r = usm::fem::solve_normal_contact(scene_from(j), quiet_tangential());
      BOOST_REQUIRE(r.converged);
      const auto &p = r.power;
      err.push_back(stator_imbalance(p));
      BOOST_TEST_MESSAGE(variant << ", " << cells << " cells: excitation " << p.excitation << " W = " << p.stator_to_layer_normal
                                 << " (F_N) + " << p.stator_to_layer_tangential << " (F_T) W, rel. imbalance " << err.back());
      BOOST_TEST(p.excitation > 0);
      BOOST_TEST(std::isnan(p.friction)); // the layer's terms: point layer on a rigid rotor only
    }
    BOOST_TEST(err[1] < 0.35 * err[0]); // ~order 2 (measured 0.29, 0.24)
    BOOST_TEST(err[1] < 2e-3);
  }
}

// Speed-force curve by continuation in v_r: stall at mu F_axial, F_motor decreasing in |v_r|,
// and at the no-load speed int F_T = 0 with stick between slip zones of both signs.
BOOST_AUTO_TEST_CASE(speed_force_curve_continuation)
{
  json j = reference_json();
  const usm::Scene s = scene_from(j);
  const auto sf = usm::fem::solve_speed_force(s, 6, 1.2, quiet());
  BOOST_REQUIRE(sf.converged);
  BOOST_TEST(sf.drives_at_stall);
  BOOST_TEST(std::abs(sf.stall_force_n - 90.0) < 1e-7);
  BOOST_TEST(sf.no_load_speed_m_s < 0);
  BOOST_TEST(std::abs(sf.no_load.tangential.motor_force_n) < 1e-6);
  for (std::size_t i = 1; i < sf.points.size(); ++i)
    BOOST_TEST(sf.points[i].tangential.motor_force_n < sf.points[i - 1].tangential.motor_force_n);
  BOOST_TEST(sf.points.back().tangential.motor_force_n < 0); // beyond the no-load speed: brakes
  int states = 0;
  for (const auto &z : sf.no_load.tangential.subzones)
    states |= z.state == 0 ? 1 : z.state > 0 ? 2 : 4;
  BOOST_TEST(states == 7);
  BOOST_TEST_MESSAGE("no-load speed " << sf.no_load_speed_m_s << " m/s, " << sf.solves << " solves, "
                                      << sf.wall_time_s << " s");
}

// The continuum layer with F_T fed back to both bodies, at stall and at an operating point well
// below it (v_r = -0.3 m/s, where a whole-segment state decision made the node states cycle): the
// Coulomb bound at every node, the mount's reaction = int F_T, stick inside the zone away from stall,
// the subzones in material order, and (an independent check) F_motor = -n_w int F_T matches the
// nodal quadrature of F_T to the quadrature error of the kinks; the stator's power balance.
BOOST_AUTO_TEST_CASE(continuum_layer_stick_slip_with_feedback)
{
  // the third case, a thin stiff layer (h_c / 4 at the same k_z, k_x) with the default eps_T
  // (1000 G_c / h_c), needs the continuation in eps_T (the coupling continuation stagnates there)
  for (const auto &[v_r, thin] : std::vector<std::pair<double, bool>>{{0.0, false}, {-0.3, false}, {-0.3, true}})
  {
    json j = reference_json();
    if (thin)
    {
      j["motor"]["layer"]["height_m"]          = 0.00005;
      j["motor"]["layer"]["youngs_modulus_pa"] = 2.5e8;
      j["motor"]["layer"]["poisson_ratio"]     = 0.0;
    }
    j["operating_point"]["rotor_speed_m_s"]         = v_r;
    j["motor"]["layer"]["loss_tangent"]             = 0.0;
    j["models"]["fem"]["cells_per_wavelength"]      = 64;
    j["models"]["fem"]["layer_model"]               = "continuum";
    j["models"]["fem"]["normal_penalty_factor"]     = 100.0;
    if (!thin)
      j["models"]["fem"]["tangential_penalty_factor"] = 10.0;
    j["models"]["fem"]["max_iterations"]            = 80;
    const usm::Scene s = scene_from(j);
    const auto r = usm::fem::solve_normal_contact(s, quiet_tangential());
    BOOST_REQUIRE(r.converged);
    const double mu_f = s.motor.friction_coefficient * s.motor.axial_force_n;
    const auto  &t    = r.tangential;
    BOOST_TEST_MESSAGE("continuum" << (thin ? " (thin)" : "") << ", v_r = " << v_r << ": F_motor " << t.motor_force_n << " N, subzones "
                                           << t.subzones.size() << ", Newton " << r.iterations);
    BOOST_TEST(t.motor_force_n > 0.5 * mu_f); // drives at both speeds (no-load is beyond -0.5 m/s)
    BOOST_TEST(t.motor_force_n <= mu_f * (1 + 1e-9));
    for (const auto &n : t.samples)
      BOOST_TEST(std::abs(n[2]) <= s.motor.friction_coefficient * n[1] * (1 + 1e-9) + 1e-9);
    BOOST_TEST(std::abs(t.stator_reaction_n - t.tangential_force_integral_n) < 1e-7 * std::abs(t.tangential_force_integral_n));
    BOOST_TEST(std::abs(t.nodal_force_integral_n - t.tangential_force_integral_n) < 0.1 * std::abs(t.tangential_force_integral_n));
    const auto &p = r.power; // the stator's balance, to the discretisation error of 64 cells
    BOOST_TEST(p.excitation > 0);
    BOOST_TEST(stator_imbalance(p) < 1e-2);
    for (std::size_t k = 1; k < t.transition_points_m.size(); ++k)
      BOOST_TEST(t.transition_points_m[k] <= t.transition_points_m[k - 1] + 1e-12);
    if (v_r != 0)
    {
      BOOST_TEST(t.motor_force_n < 0.99 * mu_f);
      bool sticks = false;
      for (const auto &z : t.subzones)
        sticks = sticks || z.state == 0;
      BOOST_TEST(sticks);
    }
  }
}

// The tangential penalty eps_T of the continuum layer (F_T = eps_T g, in series with the layer's
// shear): with F_T fed back, F_motor at an operating point below stall stops depending on eps_T
// once it is large: the successive differences (eps_T x 10/3 each) shrink as for an O(1/eps_T)
// error (ratio 2.9, then 3.5; measured 3.5, 4.2) and the last one is below 1e-3 of F_motor.
BOOST_AUTO_TEST_CASE(continuum_layer_tangential_penalty_independence)
{
  std::vector<double> force;
  for (double eps_t : {10.0, 30.0, 100.0, 300.0})
  {
    json j = reference_json();
    j["operating_point"]["rotor_speed_m_s"]         = -0.3;
    j["motor"]["layer"]["loss_tangent"]             = 0.0;
    j["models"]["fem"]["cells_per_wavelength"]      = 128;
    j["models"]["fem"]["layer_model"]               = "continuum";
    j["models"]["fem"]["tangential_penalty_factor"] = eps_t;
    j["models"]["fem"]["max_iterations"]            = 80;
    const auto r = usm::fem::solve_normal_contact(scene_from(j), quiet_tangential());
    BOOST_REQUIRE(r.converged);
    force.push_back(r.tangential.motor_force_n);
    BOOST_TEST_MESSAGE("eps_T = " << eps_t << " s G_c/h_c: F_motor " << r.tangential.motor_force_n << " N, Newton "
                                  << r.iterations);
  }
  for (std::size_t i = 2; i < force.size(); ++i)
    BOOST_TEST(std::abs(force[i - 1] - force[i - 2]) / std::abs(force[i] - force[i - 1]) > 2.5);
  BOOST_TEST(std::abs(force[3] - force[2]) < 1e-3 * force[3]);
}

// ---------------------------------------------------------------------------------------------
// Stage 4: resonance at fixed M^ by pseudo-arclength continuation through the turning points.

// A slender strip with the beam's EI and rho A (a 2D stand-in for the paper's beam): the trace
// at fixed M^ turns back at folds. Each fold is checked independently of the continuation: at
// the fold frequency, the amplitude-controlled solve (M^ unknown) needs M^(A) = the held M^ at
// the fold amplitude, and M^(A) is extremal there (both neighbours on the same side).
BOOST_AUTO_TEST_CASE(resonance_folds_are_level_set_extrema)
{
  json j = reference_json();
  const double h = 0.0234 / 20, hs = 0.00654;
  j["motor"]["stator"]["height_m"]          = h;
  j["motor"]["stator"]["youngs_modulus_pa"] = 1.1e11 * std::pow(hs / h, 3);
  j["motor"]["stator"]["density_kg_m3"]     = 8800 * hs / h;
  j["operating_point"]["frequency_hz"]      = 41500.0;
  const usm::Scene s  = scene_from(j);
  const auto       rr = usm::fem::solve_resonance(s, 40000, 46000, 400, 0.02, quiet());
  BOOST_REQUIRE(rr.converged);
  BOOST_TEST_MESSAGE("resonance: M^ " << rr.moment_amplitude_n << " N m, " << rr.folds.size() << " folds, sweep-up jump "
                                      << rr.sweep_up_jump_hz << " Hz, " << rr.steps << " steps, " << rr.wall_time_s << " s");
  BOOST_REQUIRE(!rr.folds.empty());
  BOOST_TEST(!std::isnan(rr.sweep_up_jump_hz));
  for (const auto &fold : rr.folds)
  {
    auto moment_for = [&](double amplitude) {
      json q = j;
      q["operating_point"]["frequency_hz"]       = fold[0];
      q["operating_point"]["stator_amplitude_m"] = amplitude;
      const auto r = usm::fem::solve_normal_contact(scene_from(q), quiet());
      BOOST_REQUIRE(r.converged);
      return r.moment_amplitude_n;
    };
    const double m0 = moment_for(fold[1]), m_lo = moment_for(0.97 * fold[1]), m_hi = moment_for(1.03 * fold[1]);
    const double M  = rr.moment_amplitude_n;
    BOOST_TEST_MESSAGE("fold " << fold[0] << " Hz, amplitude " << fold[1] << ": M^(A) " << m0 << ", at 0.97 A " << m_lo
                               << ", at 1.03 A " << m_hi << " (held " << M << ")");
    BOOST_TEST(std::abs(std::abs(m0) - std::abs(M)) < 1e-3 * std::abs(M));
    BOOST_TEST((std::abs(m_lo) - std::abs(M)) * (std::abs(m_hi) - std::abs(M)) > 0);
  }
}
