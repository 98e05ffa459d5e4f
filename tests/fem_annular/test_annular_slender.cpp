// Slender limit of the annular contact model (issue 14): a narrow strip, the annulus itself of
// radial width s (r_i = r_a - s, contact over all of it, not clamped, on the planar strip's vertical
// foundation k_s / s per unit area), at mean radius R = n_w lambda / (2 pi) with lambda, s, h, the
// material, the layer, the preload per unit area, the amplitude and the wave speed fixed, tends to
// the planar FE model in plane stress with stator width s as n_w (and so R) grows.
// Like for like: both driven by the planar model's bending eigenstress (eq. 21; the annular
// model's excitation_bending_eigenstress), the planar one to its target first-harmonic mid-plane
// amplitude, the annular one to the planar solution's first-harmonic *top-surface* amplitude at
// the strip's mean radius (its target is the top surface's). Zones are compared about the crest
// of that first harmonic, as arc length at the mean radius. The layer's normal damping is off in
// the first two cases; the last one shows why the annular model's old normal law (without the
// compression cut, still selectable) differs from the planar one's at the zone entry, and that with
// the paper's law (compression_cut, now the default) the damped case converges too.
#define BOOST_TEST_MODULE annular_slender
#include "../support/parallel_fixture.hpp"
#include "../support/quiet_options.hpp"

#include <usm/derived.hpp>
#include <usm/fem/annular.hpp>
#include <usm/fem/planar.hpp>
#include <usm/roots.hpp>

#include <boost/test/unit_test.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <fstream>

using usm::test::ParallelFixture;
using usm::test::quiet;
BOOST_TEST_GLOBAL_FIXTURE(ParallelFixture);

namespace
{
using nlohmann::json;

constexpr double lambda = 0.0234; // the reference scene's wavelength, kept at the mean radius
constexpr int    planar_waves = 11;

/// The comparison's scene: comparisons/scenes/annular.json (material, layer, foundation k_s,
/// frequency 42.2 kHz, 2 um) with the stator strip of width s = lambda / div, the real modulus
/// (modulus factor 1), the reference preload per unit area, the planar model's first-harmonic
/// moment, F_T not fed back (as the annular model), the layer's normal damping times `damping`.
json scene_json(const double div, const double damping)
{
  std::ifstream in(std::string(USM_SCENE_DIR) + "/annular.json");
  BOOST_REQUIRE(in.good());
  json j;
  in >> j;
  const double s = lambda / div;
  auto &m = j["motor"];
  m["wavelength_m"]    = lambda;
  m["n_waves"]         = planar_waves;
  m["contact_width_m"] = s;
  m["axial_force_n"]   = 900.0 * s / 0.0056; // 900 N over the scene's 5.6 mm strip, per unit area
  m["stator"]["width_m"]        = s;
  m["stator"]["modulus_factor"] = 1.0;
  m["layer"]["normal_damping_factor"] = damping;
  const double R = planar_waves * lambda / (2 * M_PI);
  m["inner_radius_m"] = R - 0.5 * s;
  m["outer_radius_m"] = R + 0.5 * s;
  j["operating_point"]["excitation"] = "first_harmonic";
  auto &f = j["models"]["fem"];
  f["cells_per_wavelength"]        = 64;
  f["stator_cells_through_height"] = 4;
  f["tangential_coupling"]         = false;
  j["studies"] = {{"normal_contact", json::object()}};
  return j;
}

usm::Scene scene_of(const json &j) { return usm::parse_scene(j.dump(), "slender-scene.json"); }

struct Contact
{
  double b = 0, c = 0;    ///< zone [-b, c] about the crest of the top surface's first harmonic [m]
  double alpha = 0;       ///< contact fraction (b + c) / lambda
  double stall = 0;       ///< stall force per wavelength [N] (planar F_motor / n_w; annular -T / (R n_w))
  double no_load = NAN;   ///< no-load rotor speed [m/s] (annular omega_r R)
  double amplitude = 0;   ///< first-harmonic top-surface u_z [m]
  double entry_root = NAN; ///< annular: where the gap g becomes positive inside the zone, from the crest [m]
};

/// The planar model: stall (operating point at v_r = 0); the zone about the crest of the top
/// surface's first harmonic, from the result's samples (9 per cell at t = 0, 1/8, ..., 1; uniform
/// cells: the periodic trapezoidal rule); optionally the no-load speed (speed-force study).
Contact planar(const double div, const double damping, const bool no_load = false, const int cells_per_wavelength = 64,
               const int cells_through_height = 4)
{
  json j = scene_json(div, damping);
  j["models"]["fem"]["cells_per_wavelength"]        = cells_per_wavelength;
  j["models"]["fem"]["stator_cells_through_height"] = cells_through_height;
  const usm::Scene sc = scene_of(j);
  const usm::fem::NormalContactResult r = usm::fem::operating_point_study(sc, quiet());
  BOOST_REQUIRE(r.converged);
  double A = 0, B = 0;
  int    n = 0;
  const double k = 2 * M_PI / lambda;
  for (std::size_t i = 0; i < r.samples.size(); ++i)
    if (i % 9 != 8)
      A += r.samples[i][3] * std::cos(k * r.samples[i][0]), B += r.samples[i][3] * std::sin(k * r.samples[i][0]), ++n;
  BOOST_REQUIRE(n == 8 * sc.fem->cells_per_wavelength);
  A *= 2.0 / n, B *= 2.0 / n;
  const double crest = std::atan2(B, A) / k;
  Contact out;
  out.amplitude = std::hypot(A, B);
  out.b = r.b_m + crest, out.c = r.c_m - crest, out.alpha = r.alpha;
  out.stall = r.tangential.motor_force_n / sc.motor.n_waves;
  if (no_load)
  {
    const usm::fem::SpeedForceResult sf = usm::fem::speed_force_study(sc, quiet(), 2, 1.0);
    BOOST_REQUIRE(sf.converged);
    out.no_load = sf.no_load_speed_m_s;
  }
  BOOST_TEST_MESSAGE("planar s = lambda/" << div << ": mid-plane amplitude " << r.stator_amplitude_m << ", top "
                     << out.amplitude << " m, crest at " << crest << " m, zone [-" << out.b << ", " << out.c
                     << "], alpha " << out.alpha << ", stall force per wavelength " << out.stall << " N, no-load speed "
                     << out.no_load << " m/s, " << r.n_dofs << " dofs");
  return out;
}

/// The annular strip (r_i = r_a - s, not clamped, foundation k_s / s, cells x cells of degree 2, the
/// planar drive) at n_w waves, mean radius R = n_w lambda / (2 pi), the same preload per unit area,
/// driven to the first-harmonic top amplitude `amplitude` at R; M harmonics.
Contact annular(const double div, const double damping, const int n_waves, const double amplitude,
                const bool no_load = false, const bool compression_cut = false, const unsigned int M = 8,
                const unsigned int cells = 4)
{
  json j = scene_json(div, damping);
  const double R = n_waves * lambda / (2 * M_PI), s = lambda / div;
  j["motor"]["n_waves"]        = n_waves;
  j["motor"]["inner_radius_m"] = R - 0.5 * s;
  j["motor"]["outer_radius_m"] = R + 0.5 * s;
  j["motor"]["axial_force_n"]  = j["motor"]["axial_force_n"].get<double>() * n_waves / planar_waves;
  const usm::Scene sc = scene_of(j);
  usm::fem::AnnularProblem p = usm::fem::annular_problem(sc);
  // the annulus is the strip (to round-off of r_a - r_i), its mean radius the target's
  BOOST_REQUIRE(std::abs(p.stator.contact_width_m / (p.stator.outer_radius_m - p.stator.inner_radius_m) - 1) < 1e-12);
  BOOST_REQUIRE(std::abs(p.target_radius_m / R - 1) < 1e-14);
  p.stator.clamp_inner     = false;
  p.stator.foundation_n_m3 = sc.motor.stator.foundation_n_m2 / s;
  p.stator.strip_cells     = cells;
  p.stator.height_cells    = cells;
  p.excitation_bending_eigenstress = true;
  p.target_amplitude_m       = amplitude;
  p.harmonics                = M;
  p.nearest_free_frequencies = false;
  p.compression_cut          = compression_cut;
  const usm::fem::AnnularModel m(p);
  const usm::fem::AnnularNormalState st = m.solve_normal(M);
  BOOST_REQUIRE(st.converged);
  const unsigned int t = m.target_station();
  BOOST_REQUIRE(std::abs(m.station_radii()[t] - R) < 1e-12 * R);
  BOOST_REQUIRE(st.segments[t].size() == 1u);
  const double x = lambda / (2 * M_PI); // arc length at R per unit phi = n_w theta~
  const auto seg = st.segments[t][0];
  Contact c;
  c.b = -seg[0] * x, c.c = seg[1] * x;
  c.alpha = (seg[1] - seg[0]) / (2 * M_PI);
  c.amplitude = std::hypot(st.u_z[t][1], st.u_z[t][2]);
  const double T0 = m.solve_tangential(st, 0.0).torque_n_m;
  c.stall = -T0 / (R * n_waves);
  // the gap g = u_z - w_r0 at the target station and its root inside the zone nearest the entry
  auto gap = [&](double phi) {
    double g = st.u_z[t][0] - st.rotor_position_m;
    for (unsigned int k = 1; k <= M; ++k)
      g += st.u_z[t][2 * k - 1] * std::cos(k * phi) + st.u_z[t][2 * k] * std::sin(k * phi);
    return g;
  };
  if (gap(seg[1]) < 0 && gap(0.0) > 0)
    c.entry_root = usm::bracketed_root(gap, 0.0, gap(0.0), seg[1], gap(seg[1]), 1e-14) * x;
  if (no_load)
  {
    // torque zero between stall (T < 0: the surface drives the rotor against the wave) and a rotor
    // driven backwards at 5 % of the wave's angular speed (everything slips, T > 0)
    const double w1 = -0.05 * p.omega / n_waves;
    auto torque = [&](double w) { return m.solve_tangential(st, w).torque_n_m; };
    const double T1 = torque(w1);
    BOOST_REQUIRE(T0 < 0);
    BOOST_REQUIRE(T1 > 0);
    c.no_load = usm::bracketed_root(torque, w1, T1, 0.0, T0, 1e-10 * std::abs(w1)) * R;
  }
  BOOST_TEST_MESSAGE("annular s = lambda/" << div << ", n_w = " << n_waves << ", R = " << R << " m: zone [-" << c.b << ", "
                     << c.c << "], alpha " << c.alpha << ", stall force per wavelength " << c.stall << " N, no-load speed "
                     << c.no_load << " m/s, entry gap root " << c.entry_root << " m, " << m.n_dofs() << " dofs");
  return c;
}

double seconds_since(const std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}


/// Relative differences of the annular strip against the planar one at each n_w (zone ends in units
/// of the planar zone's length, alpha absolute, stall force and no-load speed relative).
struct Differences
{
  std::vector<double> zone, alpha, stall, no_load;
};

Differences sequence(const double div, const std::vector<int> &waves, const double damping = 0.0, const bool cut = false)
{
  const Contact pl = planar(div, damping, true);
  Differences d;
  for (const int n : waves)
  {
    const Contact a = annular(div, damping, n, pl.amplitude, true, cut);
    d.zone.push_back(std::max(std::abs(a.b - pl.b), std::abs(a.c - pl.c)) / (pl.b + pl.c));
    d.alpha.push_back(std::abs(a.alpha - pl.alpha));
    d.stall.push_back(std::abs(a.stall / pl.stall - 1));
    d.no_load.push_back(std::abs(a.no_load / pl.no_load - 1));
    BOOST_TEST_MESSAGE("s = lambda/" << div << (cut ? ", damped, compression cut" : "") << ", n_w = " << n << ": differences zone " << d.zone.back() << ", alpha "
                       << d.alpha.back() << ", stall force " << d.stall.back() << ", no-load speed " << d.no_load.back());
  }
  return d;
}

/// ratio of successive entries: e[i] / e[i + 1]
std::vector<double> ratios(const std::vector<double> &e)
{
  std::vector<double> r;
  for (std::size_t i = 0; i + 1 < e.size(); ++i)
    r.push_back(e[i] / e[i + 1]);
  return r;
}
} // namespace

BOOST_AUTO_TEST_CASE(narrow_free_strip_at_growing_radius_tends_to_the_planar_strip)
{
  // s = lambda / 32 (0.73 mm against h = 6.54 mm, lambda = 23.4 mm), n_w = 11 ... 176
  // (R = 41 mm ... 655 mm), the layer's normal damping off (see the last case: with it the two
  // models' contact laws differ at the zone entry). Measured (this machine, Release):
  //   n_w         11        22        44        88        176
  //   zone     9.89e-4   8.14e-4   7.77e-4   7.72e-4   7.71e-4   (floor; its R-dependent part
  //                                                              against n_w = 176: 2.2e-4, 4.3e-5,
  //                                                              6.0e-6, 9.3e-7, ratios 5.1, 7.2, 6.4)
  //   alpha    5.87e-4   4.83e-4   4.61e-4   4.58e-4   4.58e-4   (the same, floor)
  //   stall    3.41e-2   9.44e-3   2.47e-3   6.50e-4   1.80e-4   ratios 3.6, 3.8, 3.8, 3.6: (s or
  //                                                              lambda) / R squared, not first order
  //   no-load  4.52e-2   1.58e-2   4.63e-3   1.91e-3   1.25e-3   ratios 2.9, 3.4, 2.4, 1.5: towards a
  //                                                              floor of about 1.1e-3 (n_w = 352)
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<int> waves{11, 22, 44, 88, 176};
  const Differences d = sequence(32, waves);
  const auto rs = ratios(d.stall), rv = ratios(d.no_load);
  for (std::size_t i = 0; i < rs.size(); ++i)
    BOOST_TEST_MESSAGE("n_w " << waves[i] << " -> " << waves[i + 1] << ": ratio stall " << rs[i] << ", no-load " << rv[i]);
  // the stall force: second order in 1 / R down to 2e-4
  for (const double r : rs)
    BOOST_TEST(r > 3.0);
  BOOST_TEST(d.stall.back() < 3e-4);
  // the no-load speed: falls with R towards its floor
  for (std::size_t i = 0; i < 3; ++i)
    BOOST_TEST(rv[i] > 2.0);
  BOOST_TEST(d.no_load.back() < 2e-3);
  // zone and alpha: the part that depends on R falls at least fourfold per doubling; what is left
  // is the floor of the strip's width (next case), below 1e-3 here
  for (std::size_t i = 0; i + 2 < waves.size(); ++i)
  {
    BOOST_TEST((d.zone[i] - d.zone.back()) / (d.zone[i + 1] - d.zone.back()) > 4.0);
    BOOST_TEST((d.alpha[i] - d.alpha.back()) / (d.alpha[i + 1] - d.alpha.back()) > 4.0);
  }
  BOOST_TEST(d.zone.back() < 1e-3);
  BOOST_TEST(d.alpha.back() < 1e-3);
  BOOST_TEST_MESSAGE("time " << seconds_since(t0) << " s");
}

BOOST_AUTO_TEST_CASE(the_floor_falls_with_the_strip_width)
{
  // s = lambda / 8 (2.9 mm), the brief's first choice: the stall force still converges in R (ratios
  // 3.15, 3.03, 2.34 measured, then a floor of about 3e-4), the zone and the no-load speed stop at
  // floors that do not fall with R (zone 5.6e-3, alpha 3.3e-3, no-load speed 9.2e-3 at n_w = 176)
  // and fall with s: at lambda / 32 7.7e-4, 4.6e-4, 1.25e-3 (7.2, 7.2 and 7.4 times smaller for a
  // 4 times narrower strip: order 1.4; at lambda / 8 the discretisations move the floor by a few
  // per cent of itself, next case).
  // (s = lambda / 16 is left out: there harmonics m = 1, 2, 3 lie within 4-10 % of free modes of
  // the strip that the plane-stress strip does not have, motion out of its plane (U_r's kinetic
  // share 0.94 and 0.93 for m = 1 at 0.949 m Omega and m = 2 at 1.090 m Omega, solve_axisymmetric
  // at n_w = 88; m = 3 at 1.038 m Omega), reached from the normal load through the curvature, and
  // the difference falls slowly: stall 5.9e-1, 3.1e-1, 1.2e-1, 3.8e-2, 1.1e-2, 2.7e-3 for
  // n_w = 11 ... 352.)
  const std::vector<int> waves{11, 22, 44, 88, 176};
  const Differences wide = sequence(8, waves), narrow = sequence(32, {176});
  const auto rs = ratios(wide.stall);
  for (std::size_t i = 0; i < 3; ++i)
    BOOST_TEST(rs[i] > 2.0);
  BOOST_TEST(wide.zone.back() / narrow.zone.back() > 4.0);
  BOOST_TEST(wide.alpha.back() / narrow.alpha.back() > 4.0);
  BOOST_TEST(wide.no_load.back() / narrow.no_load.back() > 4.0);
  // and the wide strip's floor is a floor: from n_w = 44 to 176 the zone changes by under 1 %
  BOOST_TEST(std::abs(wide.zone[2] / wide.zone.back() - 1) < 0.01);
}

BOOST_AUTO_TEST_CASE(the_floor_is_not_the_discretisation)
{
  // The floor of the first cases, split one change at a time at s = lambda / 8, n_w = 88 (curvature
  // negligible there: the R-dependent part is below 1e-5), undamped: each discretisation refined
  // alone by 2 in every direction it has. What stays is the model difference that no
  // discretisation removes: the 3D strip of width s against plane stress (inferred as the
  // remainder, not computed as a row of its own). Measured (this machine, Release):
  //   change                          zone      alpha     no-load speed
  //   none (M 8, 4 x 4; planar 64x4)  5.59e-3   3.32e-3   9.43e-3
  //   annular M 8 -> 16               5.32e-3   3.15e-3   9.23e-3   (-4.9 %, -4.9 %, -2.2 %)
  //   annular cells 4x4 -> 8x8        5.43e-3   3.22e-3   8.99e-3   (-2.9 %, -2.9 %, -4.7 %)
  //   planar 64x4 -> 128x8            5.76e-3   3.42e-3   9.98e-3   (+3.1 %, +3.2 %, +5.9 %)
  // Each discretisation moves the floor by a few per cent of itself: the floor is the models'.
  const double div = 8;
  const int    n_w = 88;
  const Contact pl = planar(div, 0.0, true), pl_fine = planar(div, 0.0, true, 128, 8);
  const auto zone = [&](const Contact &a, const Contact &p) {
    return std::max(std::abs(a.b - p.b), std::abs(a.c - p.c)) / (p.b + p.c);
  };
  const auto no_load = [](const Contact &a, const Contact &p) { return std::abs(a.no_load / p.no_load - 1); };
  const Contact base   = annular(div, 0.0, n_w, pl.amplitude, true);
  const Contact fine_m = annular(div, 0.0, n_w, pl.amplitude, true, false, 16);
  const Contact fine_h = annular(div, 0.0, n_w, pl.amplitude, true, false, 8, 8);
  const Contact fine_p = annular(div, 0.0, n_w, pl_fine.amplitude, true);
  struct Row
  {
    const char *change;
    double      zone, alpha, no_load;
  };
  const Row rows[] = {{"as in the cases above (M = 8, 4 x 4 cells; planar 64 x 4)", zone(base, pl),
                       std::abs(base.alpha - pl.alpha), no_load(base, pl)},
                      {"annular harmonics M 8 -> 16", zone(fine_m, pl), std::abs(fine_m.alpha - pl.alpha), no_load(fine_m, pl)},
                      {"annular (r, z) cells 4 x 4 -> 8 x 8", zone(fine_h, pl), std::abs(fine_h.alpha - pl.alpha), no_load(fine_h, pl)},
                      {"planar cells 64 x 4 -> 128 x 8", zone(fine_p, pl_fine), std::abs(fine_p.alpha - pl_fine.alpha),
                       no_load(fine_p, pl_fine)}};
  for (const Row &r : rows)
  {
    BOOST_TEST_MESSAGE("floor at s = lambda/8, n_w = 88, " << r.change << ": zone " << r.zone << ", alpha " << r.alpha
                                                            << ", no-load speed " << r.no_load);
    BOOST_TEST(std::abs(r.zone / rows[0].zone - 1) < 0.1);
    BOOST_TEST(std::abs(r.alpha / rows[0].alpha - 1) < 0.1);
    BOOST_TEST(std::abs(r.no_load / rows[0].no_load - 1) < 0.1);
  }
  BOOST_TEST(rows[0].zone > 4e-3); // a floor well above what the discretisations move
}

BOOST_AUTO_TEST_CASE(damped_layer_the_annular_zone_opens_before_the_layer_is_compressed)
{
  // A difference of the contact laws, not of the geometry: the planar model takes
  // F_N = H(c) <k_z c + d_z dc/dt>_+ (eqs. 40, 41: the zone begins where the layer starts to be
  // compressed, c = 0, F_N jumping to d_z dc/dt there), the annular model's old law (compression_cut
  // = false) <k g + d dg/dt>_+ only, so with the layer's normal damping its zone begins upstream of g = 0, where
  // k g + d dg/dt = 0 with g < 0. At s = lambda / 8, n_w = 88 (curvature negligible, see above):
  // the annular entry c is 5.1 % of the zone length beyond the planar one (measured
  // 3.777 mm against 3.441 mm), while its gap root g = 0 lies 0.8 % before it (3.387 mm): with the
  // old law the damped annular model does not tend to the planar one.
  const Contact pl = planar(8, 1.0), a = annular(8, 1.0, 88, pl.amplitude);
  const double L = pl.b + pl.c;
  BOOST_TEST_MESSAGE("entry: annular " << a.c << " m, its gap root " << a.entry_root << " m, planar " << pl.c << " m");
  BOOST_TEST((a.c - pl.c) / L > 0.04);
  BOOST_TEST(std::abs(a.entry_root - pl.c) / L < 0.012);
  BOOST_TEST(std::abs(a.b - pl.b) / L < 0.012); // the exit (F_N = 0 in both) agrees as undamped
  // With the paper's law in the annular model (AnnularProblem::compression_cut, the default) the damped case
  // tends to the planar one as the undamped case does. Measured at s = lambda / 32 for
  // n_w = 11 ... 176: zone 1.16e-3, 9.59e-4, 9.16e-4, 9.10e-4, 9.09e-4 (floor), alpha 4.7e-4 at the
  // floor, stall force 3.9e-2, 1.1e-2, 3.3e-3, 1.1e-3, 5.8e-4 (ratios 3.5, 3.5, 2.9, 2.0), no-load
  // speed 4.9e-2, 1.2e-2, 1.6e-3, 1.5e-3, 1.6e-3 (ratios 4.1, 7.5, then its floor). At s = lambda / 8,
  // n_w = 88 its zone is 0.60 % from the planar one (0.56 % undamped), its entry 3.402 mm.
  const Contact cut = annular(8, 1.0, 88, pl.amplitude, false, true);
  BOOST_TEST(std::max(std::abs(cut.b - pl.b), std::abs(cut.c - pl.c)) / L < 0.008);
  const Differences d = sequence(32, {11, 22, 44, 88, 176}, 1.0, true);
  const auto rs = ratios(d.stall), rv = ratios(d.no_load);
  for (std::size_t i = 0; i < 3; ++i)
    BOOST_TEST(rs[i] > 2.5);
  BOOST_TEST(d.stall.back() < 1e-3);
  for (std::size_t i = 0; i < 2; ++i)
    BOOST_TEST(rv[i] > 3.0);
  BOOST_TEST(d.no_load.back() < 2.5e-3);
  BOOST_TEST(d.zone.back() < 1.5e-3);
  BOOST_TEST(d.alpha.back() < 1e-3);
}
