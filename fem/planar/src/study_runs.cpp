// One FE driver (fem/planar): one function per FE study of a scene, each solve checked for
// admissibility, typed results. usm-fem (studies.cpp, run_planar_studies) and usm-compare (the
// harness, its error estimates and convergence study) call these and format the results themselves.
#include <usm/derived.hpp>
#include <usm/fem/jump_frequencies.hpp>
#include <usm/fem/planar.hpp>

#include <stdexcept>

namespace usm::fem
{
namespace
{
const Scene &with_fem(const Scene &scene)
{
  if (!scene.fem)
    throw std::runtime_error(scene.source_file + ": the scene has no models.fem section");
  return scene;
}

/// One contact solve at the scene's operating point, normal or with stick/slip, checked
NormalContactResult contact_study(const Scene &scene, const SolveOptions &options, const bool tangential)
{
  SolveOptions o = options;
  o.tangential   = tangential;
  NormalContactResult r = solve_normal_contact(with_fem(scene), o);
  check_admissibility(scene, r);
  return r;
}
} // namespace

NormalContactResult normal_contact_study(const Scene &scene, const SolveOptions &options)
{
  return contact_study(scene, options, false);
}

NormalContactResult reference_state_study(const Scene &scene, const SolveOptions &options)
{
  // App. B (one definition for every model): rigid rotor, elastic layer, the reference frequency
  const Scene ref = reference_state_scene(with_fem(scene));
  return normal_contact_study(ref, options);
}

NormalContactResult operating_point_study(const Scene &scene, const SolveOptions &options)
{
  return contact_study(scene, options, true);
}

SpeedForceResult speed_force_study(const Scene &scene, const SolveOptions &options, const std::optional<int> points,
                                   const std::optional<double> beyond)
{
  with_fem(scene);
  if (!beyond && !scene.studies.speed_force)
    throw std::runtime_error(scene.source_file + ": the scene has no studies.speed_force section");
  SolveOptions o = options;
  o.vtu_file.clear();
  SpeedForceResult r = solve_speed_force(scene, points.value_or(scene.fem->speed_force_points),
                                         beyond ? *beyond : scene.studies.speed_force->beyond_no_load, o);
  check_admissibility(scene, r);
  return r;
}

namespace
{
/// The resonance study's trace: the scene on its own mesh (models.fem.resonance_cells_per_wavelength)
/// and its range (models.fem's, else the study's)
struct ResonanceTrace
{
  Scene  scene;
  double f_min, f_max;
};
ResonanceTrace resonance_trace(const Scene &scene)
{
  if (!with_fem(scene).studies.resonance)
    throw std::runtime_error(scene.source_file + ": the scene has no studies.resonance section");
  const auto    &q = *scene.studies.resonance;
  ResonanceTrace t{scene, scene.fem->resonance_frequency_min_hz.value_or(q.frequency_min_hz),
                   scene.fem->resonance_frequency_max_hz.value_or(q.frequency_max_hz)};
  t.scene.fem->cells_per_wavelength = scene.fem->resonance_cells_per_wavelength.value_or(scene.fem->cells_per_wavelength);
  return t;
}
} // namespace

ResonanceResult resonance_study(const Scene &scene, const SolveOptions &options)
{
  const auto  t = resonance_trace(scene);
  const auto &q = *scene.studies.resonance;
  return solve_resonance(t.scene, t.f_min, t.f_max, q.max_steps, q.step, options);
}

JumpFrequencyResult jump_frequencies_study(const Scene &scene, const bool sweep_up, const bool sweep_down,
                                           const SolveOptions &options)
{
  const auto  t = resonance_trace(scene);
  const auto &q = *scene.studies.resonance;
  return solve_jump_frequencies(t.scene, t.f_min, t.f_max, q.max_steps, q.step, sweep_up, sweep_down, options);
}
} // namespace usm::fem
