// The annular model's set-up (issue 14): scene -> problem, and the model object around the
// harmonic compliances.
#include "annular_internal.h"

#include <usm/derived.hpp>

#include <fmt/format.h>

#include <cmath>

namespace usm::fem
{
AnnularProblem annular_problem(const usm::Scene &scene)
{
  const MotorData &m = scene.motor;
  const auto key = [&](const std::string &k, const std::string &why) {
    return usm::SceneError(fmt::format("{}: key '{}': {}", scene.source_file, k, why));
  };
  if (!scene.fem)
    throw key("models.fem", "the annular model needs models.fem (its mesh)");
  if (!m.rotor.rigid)
    throw key("motor.rotor.rigid", "the annular model has a rigid rotor ring only");
  if (m.stator.loss_factor != 0)
    throw key("motor.stator.loss_factor", "the annular model's stator is undamped (real compliances)");
  if (!scene.operating_point.stator_amplitude_m)
    throw key("operating_point.moment_amplitude_n",
              "the annular model is driven by a target first-harmonic amplitude (stator_amplitude_m)");
  const FemAnnularSettings a = scene.fem->annular.value_or(FemAnnularSettings{});
  AnnularProblem p;
  p.stator = axisymmetric_problem(scene);
  p.stator.refinements    = a.mesh_refinements;
  p.stator.tooth_height_m = a.tooth_height_m;
  // the planar models' k_s is per unit length of a stator of width b_s: per unit area k_s / b_s
  if (a.stator_foundation == "scene")
    p.stator.foundation_n_m3 = m.stator.foundation_n_m2 / m.stator.width_m;
  if (a.tooth_height_m >= m.stator.height_m)
    throw key("models.fem.annular.tooth_height_m", "must be below the stator height");
  p.n_waves   = m.n_waves;
  p.omega     = 2 * M_PI * scene.operating_point.frequency_hz;
  p.harmonics = a.harmonics;
  p.tangential_feedback = a.tangential_feedback;
  // eqs. (28)-(32) give the layer per unit length of a strip of width s; per unit area divide by s
  const Derived d = derive(scene);
  const double s  = m.contact_width_m;
  p.normal_stiffness_pa_m     = d.k_z / s;
  p.normal_damping_pa_s_m     = d.d_z / s;
  p.tangential_stiffness_pa_m = d.k_x / s;
  p.tangential_damping_pa_s_m = d.d_x / s;
  p.friction_coefficient      = m.friction_coefficient;
  p.axial_force_n             = m.axial_force_n;
  p.target_amplitude_m        = *scene.operating_point.stator_amplitude_m;
  p.target_radius_m           = m.outer_radius_m - 0.5 * s;
  // Table 1 gives no piezo thickness: the bottom quarter of the base plate
  p.excitation_layer_height_m = 0.25 * (m.stator.height_m - a.tooth_height_m);
  if (scene.fem)
    p.tolerance = std::max(scene.fem->tolerance, 1e-13);
  return p;
}

AnnularModel::AnnularModel(const AnnularProblem &problem) : impl(std::make_unique<Impl>())
{
  if (problem.harmonics < 1)
    throw std::invalid_argument("annular model: at least one harmonic");
  impl->problem = problem;
  build_compliance(*impl);
}

AnnularModel::AnnularModel(std::unique_ptr<Impl> i) : impl(std::move(i)) {}

AnnularModel::~AnnularModel() = default;

std::unique_ptr<AnnularModel> AnnularModel::with_drive_of_station(const unsigned int j) const
{
  if (j >= impl->radii.size())
    throw std::invalid_argument(fmt::format("annular model: station {} outside 0..{}", j, impl->radii.size() - 1));
  auto copy = std::make_unique<Impl>(*impl);
  HarmonicCompliance &c = copy->compliance[1]; // the drive is the first harmonic's (eigenstrain) response
  c.ez.setConstant(c.ez(j));
  c.er.setConstant(c.er(j));
  c.et.setConstant(c.et(j));
  return std::unique_ptr<AnnularModel>(new AnnularModel(std::move(copy)));
}

const AnnularProblem &AnnularModel::problem() const { return impl->problem; }
const std::vector<AnnularHarmonic> &AnnularModel::harmonics() const { return impl->info; }
const std::vector<double> &AnnularModel::station_radii() const { return impl->radii; }
const std::vector<double> &AnnularModel::station_weights() const { return impl->weights; }
unsigned int AnnularModel::target_station() const { return impl->target; }
std::vector<std::vector<double>> AnnularModel::face_mass() const
{
  std::vector<std::vector<double>> m(impl->face_mass.rows(), std::vector<double>(impl->face_mass.cols()));
  for (Eigen::Index j = 0; j < impl->face_mass.rows(); ++j)
    for (Eigen::Index k = 0; k < impl->face_mass.cols(); ++k)
      m[j][k] = impl->face_mass(j, k);
  return m;
}
unsigned int AnnularModel::n_dofs() const { return impl->n_dofs; }
double AnnularModel::setup_time_s() const { return impl->setup_time_s; }
} // namespace usm::fem
