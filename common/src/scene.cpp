// The scene file (contracts.md): its sections read into typed settings, overrides by --set, and
// the restriction of a scene to one study.
#include <usm/scene.hpp>
#include "json_reader.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace usm
{
namespace
{
using nlohmann::json;
using detail::Reader;
using detail::parse_strict;

/// The value of --set KEY=VALUE: JSON where it parses as JSON, else a bare word (a string).
json parse_value(const std::string &file, const Override &o)
{
  const std::string &text = o.value;
  json value;
  const auto error = parse_strict(text, value);
  if (!error)
    return value;
  // a number that JSON cannot hold (1e400) or broken JSON is an error, not a string
  const char first = text.empty() ? ' ' : text[0];
  if (std::isdigit(static_cast<unsigned char>(first)) || std::string("-+.{[\"").find(first) != std::string::npos)
    throw SceneError(fmt::format("{}: key '{}' (set by --set): value '{}' is not valid: {}", file, o.path, text, *error));
  return json(text); // a bare word is a string
}

StudySettings read_studies(Reader &r)
{
  StudySettings s;
  const std::string st = "studies.";
  s.normal_contact  = r.section(st + "normal_contact");
  s.reference_state = r.section(st + "reference_state");
  s.coupling        = r.section(st + "coupling");
  if (r.section(st + "speed_force"))
    s.speed_force = StudySettings::SpeedForce{
      r.integer(st + "speed_force.points", 2, 100000, 100),
      r.number(st + "speed_force.beyond_no_load", 1.0, 10.0, 1.2)};
  if (r.section(st + "resonance"))
  {
    StudySettings::Resonance q;
    q.frequency_min_hz = r.number(st + "resonance.frequency_min_hz", 1.0, 1e8, 38000.0);
    q.frequency_max_hz = r.number(st + "resonance.frequency_max_hz", 1.0, 1e8, 52000.0);
    if (q.frequency_max_hz <= q.frequency_min_hz)
      r.fail(st + "resonance.frequency_max_hz", "must exceed frequency_min_hz");
    q.max_steps = r.integer(st + "resonance.max_steps", 10, 1000000, 400);
    q.step      = r.number(st + "resonance.step", 1e-6, 1.0, 0.02, true);
    s.resonance = q;
  }
  if (r.section(st + "alpha_vs_amplitude"))
  {
    StudySettings::AlphaVsAmplitude q;
    q.damping_factors = r.numbers(st + "alpha_vs_amplitude.damping_factors", 0.0, 1e3, {0, 1, 5, 10});
    q.amplitude_min_m = r.number(st + "alpha_vs_amplitude.amplitude_min_m", 0.0, 1e-3, 0.2e-6, true);
    q.amplitude_max_m = r.number(st + "alpha_vs_amplitude.amplitude_max_m", 0.0, 1e-3, 4e-6, true);
    if (q.amplitude_max_m <= q.amplitude_min_m)
      r.fail(st + "alpha_vs_amplitude.amplitude_max_m", "must exceed amplitude_min_m");
    q.points = r.integer(st + "alpha_vs_amplitude.points", 2, 100000, 60);
    s.alpha_vs_amplitude = q;
  }
  if (r.section(st + "rotor_deformation"))
    s.rotor_deformation = StudySettings::RotorDeformation{
      r.numbers(st + "rotor_deformation.rotor_heights_m", 1e-5, 1.0, {1e-3, 2e-3, 3.5e-3, 7e-3})};
  if (r.section(st + "distributions"))
    s.distributions = StudySettings::Distributions{
      r.numbers(st + "distributions.rotor_speeds_nondim", -10.0, 10.0, {-0.8}),
      r.numbers(st + "distributions.tangential_stiffness_factors", 1e-3, 1e6, {0.1, 1, 10, 100})};
  if (r.section(st + "speed_force_families"))
  {
    StudySettings::SpeedForceFamilies q;
    const std::string f = st + "speed_force_families.";
    q.stator_amplitudes_m = r.numbers(f + "stator_amplitudes_m", 1e-9, 1e-3, {1e-6, 1.5e-6, 2e-6, 2.5e-6});
    q.axial_forces_n      = r.numbers(f + "axial_forces_n", 1e-3, 1e7, {450, 900, 1350, 1800});
    q.layer_heights_m     = r.numbers(f + "layer_heights_m", 1e-7, 1e-1, {1e-4, 2e-4, 4e-4, 8e-4});
    q.rotor_heights_m     = r.numbers(f + "rotor_heights_m", 1e-5, 1.0, {1e-3, 2e-3, 3.5e-3, 7e-3});
    s.speed_force_families = q;
  }
  if (r.section(st + "convergence"))
    s.convergence = StudySettings::Convergence{
      r.integers(st + "convergence.harmonics", 1, 4096, {2, 3, 4, 6, 8, 12, 16, 24, 32}),
      r.integer(st + "convergence.reference_harmonics", 2, 8192, 128)};
  if (r.section(st + "modal"))
    s.modal = StudySettings::Modal{r.integer(st + "modal.n_eigenvalues", 1, 1000, 4)};
  s.assumption_audit = r.section(st + "assumption_audit");
  s.stability        = r.section(st + "stability");
  s.error_estimates  = r.section(st + "error_estimates");
  s.decomposition    = r.section(st + "decomposition");
  if (s.decomposition)
    s.decomposition_error_bars = r.choice(st + "decomposition.error_bars", {"coarsened", "bracketing", "none"}, "coarsened");
  s.annular          = r.section(st + "annular");
  if (r.section(st + "slenderness"))
    s.slenderness = StudySettings::Slenderness{r.numbers(st + "slenderness.factors", 1e-3, 1e3, {1.0, 0.5, 0.25}),
                                               r.boolean(st + "slenderness.error_bars", true),
                                               r.choice(st + "slenderness.error_bar_family", {"coarsened", "bracketing"}, "coarsened"),
                                               s.resonance};
  if (r.section(st + "fem_convergence"))
    s.fem_convergence = StudySettings::FemConvergence{
      r.integer(st + "fem_convergence.coarsest_cells_per_wavelength", 4, 1 << 12, 16),
      r.integer(st + "fem_convergence.coarsest_stator_cells", 1, 1 << 10, 4),
      r.integer(st + "fem_convergence.levels", 3, 8, 4),
      r.integers(st + "fem_convergence.degrees", 1, 4, {1, 2, 3}),
      r.integer(st + "fem_convergence.max_dofs", 1000, 1 << 26, 120000),
      r.numbers(st + "fem_convergence.penalty_factors", 1e-3, 1e12, {10, 100, 1e3, 1e4, 1e5, 1e6}),
      r.number(st + "fem_convergence.graded_contact_half_cell_fraction", 0, 1, 0.75, true)};
  return s;
}

/// name: a plain file name (it becomes a folder under --out).
std::string read_name(Reader &r)
{
  const std::string name = r.string("name");
  // the name becomes a folder under --out (out/<name>, usm-compare's per-scene folders): a plain
  // file name, so that a scene from somebody else cannot write outside the output folder
  {
    const bool plain = name.size() <= 100 && std::isalnum(static_cast<unsigned char>(name[0])) &&
                       std::all_of(name.begin(), name.end(), [](const char ch) {
                         return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.';
                       });
    if (!plain)
      r.fail("name", fmt::format("'{}' is not a plain name: use letters, digits, '_', '-' and '.' (it names the "
                                 "output folder), starting with a letter or digit, at most 100 characters",
                                 name));
  }
  return name;
}

/// motor.*: Table 1's motor, stator, rotor and layer.
MotorData read_motor(Reader &r)
{
  MotorData m;
  const double big = 1e30;
  m.wavelength_m           = r.number("motor.wavelength_m", 0, 10, {}, true);
  m.n_waves                = r.integer("motor.n_waves", 1, 10000);
  m.contact_width_m        = r.number("motor.contact_width_m", 0, 10, {}, true);
  m.axial_force_n          = r.number("motor.axial_force_n", 0, big, {}, true);
  m.friction_coefficient   = r.number("motor.friction_coefficient", 0, 10);
  m.reference_frequency_hz = r.number("motor.reference_frequency_hz", 0, 1e9, {}, true);
  m.inner_radius_m         = r.number("motor.inner_radius_m", 0, 100, {}, true);
  m.outer_radius_m         = r.number("motor.outer_radius_m", 0, 100, {}, true);
  if (m.outer_radius_m <= m.inner_radius_m)
    r.fail("motor.outer_radius_m", "must exceed motor.inner_radius_m");

  StatorData &s = m.stator;
  s.height_m          = r.number("motor.stator.height_m", 0, 10, {}, true);
  s.width_m           = r.number("motor.stator.width_m", 0, 10, {}, true);
  s.density_kg_m3     = r.number("motor.stator.density_kg_m3", 0, 1e6, {}, true);
  s.youngs_modulus_pa = r.number("motor.stator.youngs_modulus_pa", 0, big, {}, true);
  s.modulus_factor    = r.number("motor.stator.modulus_factor", 0, 1e6, 1.0, true);
  s.poisson_ratio     = r.number("motor.stator.poisson_ratio", -0.999, 0.4999);
  s.foundation_n_m2   = r.number("motor.stator.foundation_n_m2", 0, big);
  s.loss_factor       = r.number("motor.stator.loss_factor", 0, 10, 0.0);

  RotorData &ro = m.rotor;
  ro.height_m          = r.number("motor.rotor.height_m", 0, 10, {}, true);
  ro.width_m           = r.number("motor.rotor.width_m", 0, 10, {}, true);
  ro.density_kg_m3     = r.number("motor.rotor.density_kg_m3", 0, 1e6, {}, true);
  ro.youngs_modulus_pa = r.number("motor.rotor.youngs_modulus_pa", 0, big, {}, true);
  ro.poisson_ratio     = r.number("motor.rotor.poisson_ratio", -0.999, 0.4999);
  ro.foundation_n_m2   = r.number("motor.rotor.foundation_n_m2", 0, big);
  ro.rigid             = r.boolean("motor.rotor.rigid");

  LayerData &c = m.layer;
  c.height_m          = r.number("motor.layer.height_m", 0, 10, {}, true);
  c.youngs_modulus_pa = r.number("motor.layer.youngs_modulus_pa", 0, big, {}, true);
  c.poisson_ratio     = r.number("motor.layer.poisson_ratio", -0.999, 0.4999);
  c.loss_tangent      = r.number("motor.layer.loss_tangent", 0, 10);
  c.density_kg_m3     = r.number("motor.layer.density_kg_m3", 0, 1e6, {}, true);
  c.normal_damping_factor       = r.number("motor.layer.normal_damping_factor", 0, 1e6, 1.0);
  c.tangential_stiffness_factor = r.number("motor.layer.tangential_stiffness_factor", 0, 1e12, 1.0, true);

  return m;
}

/// operating_point.*: frequency, rotor speed, the amplitude (exactly one of two) and the excitation.
OperatingPoint read_operating_point(Reader &r)
{
  OperatingPoint op;
  const double big = 1e30;
  // a travelling-wave ultrasonic motor: below 100 Hz the layer hardly moves through the zone in the
  // wave frame and the stick/slip march needs of the order of 1/f subzones (7 s at 1 Hz, 76 s at 0.1 Hz)
  op.frequency_hz    = r.number("operating_point.frequency_hz", 0, 1e9, {}, true);
  if (op.frequency_hz < 100)
    r.fail("operating_point.frequency_hz",
           fmt::format("value {} below 100 Hz: the wave-frame model of a travelling-wave motor is not meant for it "
                       "(the stick/slip march would need ~1/f subzones)",
                       op.frequency_hz));
  op.rotor_speed_m_s = r.number("operating_point.rotor_speed_m_s", -1e4, 1e4, 0.0);
  const bool has_w = r.has("operating_point.stator_amplitude_m");
  const bool has_m = r.has("operating_point.moment_amplitude_n");
  if (has_w == has_m)
    r.fail("operating_point.stator_amplitude_m",
           "give exactly one of operating_point.stator_amplitude_m and operating_point.moment_amplitude_n");
  if (has_w)
    op.stator_amplitude_m = r.number("operating_point.stator_amplitude_m", 0, 1, {}, true);
  else
    op.moment_amplitude_n = r.number("operating_point.moment_amplitude_n", -big, big);
  op.excitation = r.choice("operating_point.excitation", {"square_wave", "first_harmonic"}) == "square_wave"
                    ? Excitation::square_wave
                    : Excitation::first_harmonic;

  return op;
}

/// models.reduced.* (absent: no reduced model).
std::optional<ReducedModelSettings> read_reduced(Reader &r)
{
  if (!r.section("models.reduced"))
    return std::nullopt;
  ReducedModelSettings q;
  const std::string p = "models.reduced.";
  q.harmonics             = r.integer(p + "harmonics", 1, 4096);
  q.coupled               = r.boolean(p + "coupled", false);
  q.normal_at_rotor_speed = r.boolean(p + "normal_at_rotor_speed", false);
  q.paper_load_vector     = r.choice(p + "load_vector", {"projected", "paper"}, "projected") == "paper";
  q.tolerance             = r.number(p + "tolerance", 0, 1e-2, 1e-11, true);
  q.max_iterations        = r.integer(p + "max_iterations", 1, 100000, 60);
  return q;
}

/// models.fem.annular.* (absent: defaults where the annular model runs).
std::optional<FemAnnularSettings> read_fem_annular(Reader &r, const std::string &p)
{
  if (!r.section(p + "annular"))
    return std::nullopt;
  FemAnnularSettings a;
  a.harmonics           = r.integer(p + "annular.harmonics", 1, 256, a.harmonics);
  a.mesh_refinements    = r.integer(p + "annular.mesh_refinements", 0, 4, a.mesh_refinements);
  a.tooth_height_m      = r.number(p + "annular.tooth_height_m", 0, 1, a.tooth_height_m);
  a.stator_foundation   = r.choice(p + "annular.stator_foundation", {"none", "scene"}, "none");
  a.tangential_feedback = r.boolean(p + "annular.tangential_feedback", false);
  return a;
}

/// models.fem.* (absent: no FE model).
std::optional<FemModelSettings> read_fem(Reader &r)
{
  if (!r.section("models.fem"))
    return std::nullopt;
  FemModelSettings q;
  const std::string p = "models.fem.";
  q.degree               = r.integer(p + "degree", 1, 6);
  q.cells_per_wavelength = r.integer(p + "cells_per_wavelength", 4, 1 << 16);
  q.plane_condition      = r.choice(p + "plane_condition", {"strain", "stress"});
  q.layer_model          = r.choice(p + "layer_model", {"continuum", "foundation"});
  q.stator_cells_through_height = r.integer(p + "stator_cells_through_height", 1, 4096, 4);
  q.layer_cells_through_height  = r.integer(p + "layer_cells_through_height", 1, 4096, 1);
  q.rotor_cells_through_height  = r.integer(p + "rotor_cells_through_height", 1, 4096, 2);
  q.contact_half_cell_fraction  = r.number(p + "contact_half_cell_fraction", 0, 1, 0.5, true);
  q.stator_top_cell_ratio       = r.number(p + "stator_top_cell_ratio", 1e-3, 1e3, 1.0);
  q.x_focus_m                   = r.numbers(p + "x_focus_m", -1e3, 1e3, {});
  q.x_focus_power               = r.number(p + "x_focus_power", 1.0, 4.0, 2.0);
  q.normal_penalty_factor       = r.number(p + "normal_penalty_factor", 0, 1e12, 1e3, true);
  q.tangential_penalty_factor   = r.number(p + "tangential_penalty_factor", 0, 1e12, 1e3, true);
  q.tolerance                   = r.number(p + "tolerance", 0, 1e-2, 1e-10, true);
  q.max_iterations              = r.integer(p + "max_iterations", 1, 100000, 50);
  q.layer_inertia               = r.boolean(p + "layer_inertia", false);
  q.tangential_coupling         = r.boolean(p + "tangential_coupling", true);
  q.speed_force_points          = r.integer(p + "speed_force_points", 2, 10000, 30);
  if (r.has(p + "resonance_frequency_min_hz"))
    q.resonance_frequency_min_hz = r.number(p + "resonance_frequency_min_hz", 1.0, 1e8);
  if (r.has(p + "resonance_frequency_max_hz"))
    q.resonance_frequency_max_hz = r.number(p + "resonance_frequency_max_hz", 1.0, 1e8);
  if (r.has(p + "resonance_cells_per_wavelength"))
    q.resonance_cells_per_wavelength = r.integer(p + "resonance_cells_per_wavelength", 4, 1 << 16);
  q.modulus_calibration = r.choice(p + "modulus_calibration", {"none", "free_frequency"}, "none");
  q.annular = read_fem_annular(r, p);
  return q;
}

/// checks.* (absent: the defaults of AdmissibilityLimits).
AdmissibilityLimits read_checks(Reader &r)
{
  AdmissibilityLimits c;
  if (!r.section("checks"))
    return c;
  c.amplitude_relative     = r.number("checks.amplitude_relative", 0, 1e300, c.amplitude_relative, true);
  c.layer_strain_max       = r.number("checks.layer_strain_max", 0, 1e300, c.layer_strain_max, true);
  c.bending_strain_max     = r.number("checks.bending_strain_max", 0, 1e300, c.bending_strain_max, true);
  c.coulomb_relative       = r.number("checks.coulomb_relative", 0, 1e300, c.coulomb_relative, true);
  c.force_balance_relative = r.number("checks.force_balance_relative", 0, 1e300, c.force_balance_relative, true);
  return c;
}

Scene build(Reader &r, const std::string &file)
{
  Scene sc;
  sc.source_file     = file;
  sc.name            = read_name(r);
  sc.motor           = read_motor(r);
  sc.operating_point = read_operating_point(r);
  sc.reduced         = read_reduced(r);
  sc.fem             = read_fem(r);
  if (sc.fem && !sc.fem->x_focus_m.empty())
  { // each focus strictly inside a quarter next to the crest, at most one per quarter
    const double L = sc.motor.wavelength_m;
    int          in_quarter[2] = {0, 0};
    for (const double x : sc.fem->x_focus_m)
    {
      if (!(std::abs(x) > 0 && std::abs(x) < 0.25 * L))
        r.fail("models.fem.x_focus_m", fmt::format("{} m is not inside a quarter wavelength next to the crest: "
                                                   "0 < |x| < lambda/4 = {} m",
                                                   x, 0.25 * L));
      if (++in_quarter[x > 0] > 1)
        r.fail("models.fem.x_focus_m", "at most one focus in each quarter (-lambda/4, 0) and (0, lambda/4)");
    }
  }
  if (!sc.reduced && !sc.fem)
    r.fail("models", "the scene names no model (models.reduced and/or models.fem)");
  sc.checks = read_checks(r);
  r.section("studies");
  sc.studies = read_studies(r);
  r.reject_unknown();
  return sc;
}
} // namespace

std::vector<std::string> StudySettings::names() const
{
  std::vector<std::string> n;
  if (normal_contact) n.push_back("normal_contact");
  if (reference_state) n.push_back("reference_state");
  if (coupling) n.push_back("coupling");
  if (speed_force) n.push_back("speed_force");
  if (resonance) n.push_back("resonance");
  if (alpha_vs_amplitude) n.push_back("alpha_vs_amplitude");
  if (rotor_deformation) n.push_back("rotor_deformation");
  if (distributions) n.push_back("distributions");
  if (speed_force_families) n.push_back("speed_force_families");
  if (convergence) n.push_back("convergence");
  if (modal) n.push_back("modal");
  if (assumption_audit) n.push_back("assumption_audit");
  if (stability) n.push_back("stability");
  if (error_estimates) n.push_back("error_estimates");
  if (decomposition) n.push_back("decomposition");
  if (fem_convergence) n.push_back("fem_convergence");
  if (annular) n.push_back("annular");
  if (slenderness) n.push_back("slenderness");
  return n;
}

Override parse_override(const std::string &assignment)
{
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == assignment.size())
    throw SceneError(fmt::format("--set '{}': expected KEY=VALUE", assignment));
  return {assignment.substr(0, eq), assignment.substr(eq + 1)};
}

Scene parse_scene(const std::string &text, const std::string &file, const std::vector<Override> &overrides)
{
  json root;
  if (const auto error = parse_strict(text, root))
    throw SceneError(fmt::format("{}: {}", file, *error));
  if (!root.is_object())
    throw SceneError(fmt::format("{}: the scene must be a JSON object", file));

  std::set<std::string> overridden;
  for (const auto &o : overrides)
  {
    json *node = &root;
    std::stringstream ss(o.path);
    std::string part;
    std::vector<std::string> parts;
    while (std::getline(ss, part, '.'))
      parts.push_back(part);
    for (std::size_t i = 0; i + 1 < parts.size(); ++i)
    {
      if (!node->contains(parts[i]))
        (*node)[parts[i]] = json::object();
      node = &(*node)[parts[i]];
      if (!node->is_object())
        throw SceneError(fmt::format("{}: --set {}: '{}' is not an object", file, o.path, parts[i]));
    }
    json value = parse_value(file, o);
    // replacing a whole section by a value would only show up later as a "missing key" below it
    if (node->contains(parts.back()) && (*node)[parts.back()].is_object() && !value.is_object())
      throw SceneError(fmt::format("{}: key '{}' (set by --set): '{}' is a section; set one of its keys "
                                   "(e.g. --set {}.<key>=...)",
                                   file, o.path, o.path, o.path));
    (*node)[parts.back()] = std::move(value);
    overridden.insert(o.path);
  }

  Reader reader(root, file, overridden);
  Scene  scene = build(reader, file);
  scene.resolved_json = root.dump(2);
  return scene;
}

Scene load_scene(const std::string &file, const std::vector<Override> &overrides)
{
  std::ifstream in(file);
  if (!in)
    throw SceneError(fmt::format("{}: cannot open scene file", file));
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_scene(buffer.str(), file, overrides);
}

void restrict_to_study(Scene &scene, const std::string &study)
{
  const auto names = scene.studies.names();
  if (std::find(names.begin(), names.end(), study) == names.end())
    throw SceneError(fmt::format("{}: --study {}: the scene has no such study (it has: {})",
                                 scene.source_file, study, fmt::join(names, ", ")));
  StudySettings only;
  const StudySettings &s = scene.studies;
  if (study == "normal_contact") only.normal_contact = true;
  if (study == "reference_state") only.reference_state = true;
  if (study == "coupling") only.coupling = true;
  if (study == "speed_force") only.speed_force = s.speed_force;
  if (study == "resonance") only.resonance = s.resonance;
  if (study == "alpha_vs_amplitude") only.alpha_vs_amplitude = s.alpha_vs_amplitude;
  if (study == "rotor_deformation") only.rotor_deformation = s.rotor_deformation;
  if (study == "distributions") only.distributions = s.distributions;
  if (study == "speed_force_families") only.speed_force_families = s.speed_force_families;
  if (study == "convergence") only.convergence = s.convergence;
  if (study == "modal") only.modal = s.modal;
  if (study == "assumption_audit") only.assumption_audit = true;
  if (study == "stability") only.stability = true;
  if (study == "error_estimates") only.error_estimates = true;
  if (study == "decomposition") only.decomposition = true;
  if (study == "annular") only.annular = true;
  if (study == "fem_convergence") only.fem_convergence = s.fem_convergence;
  if (study == "slenderness") only.slenderness = s.slenderness;
  scene.studies = only;
}
} // namespace usm
