// The reduced model's studies, one function a study, each returning its summary section and
// writing its CSV and PNG files; run_reduced_studies (studies.cpp) runs those a scene names.
// Private to reduced/src.
#pragma once

#include <usm/reduced/studies.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <string>

namespace usm::reduced::study
{
using nlohmann::json;
using Clock = std::chrono::steady_clock;

inline double seconds_since(const Clock::time_point t0)
{
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// What the studies of one run share: the scene, the output folder, and the speed scale [v_r] of
/// eq. (B1), which reference_section sets from the computed reference state (App. B).
struct Run
{
  Scene       scene;
  std::string out;
  bool        show      = false; ///< progress on stderr
  int         harmonics = 0;     ///< N of the Fourier-Galerkin truncation
  Derived     derived;
  double      speed_scale  = 0.47;
  std::string speed_source = "paper";

  std::string path(const std::string &file) const { return out + "/" + file; }
};

/// The reference state of App. B (c*, w_s(c*), [v_r] of eq. B1) and Fig. 4's f(alpha); sets
/// run.speed_scale (also when the section itself is not wanted).
json reference_section(Run &run, bool wanted);

// studies_contact.cpp: states of the contact zone
json normal_contact_section(const Run &run);     ///< Sec. 3.3 at the scene's operating point
json alpha_vs_amplitude_section(const Run &run); ///< Fig. 6
json rotor_deformation_section(const Run &run);  ///< Fig. 7
json distributions_section(const Run &run);      ///< Figs. 8-11

// studies_curves.cpp: curves and families of operating points
json speed_force_section(const Run &run); ///< the speed-force characteristic
json resonance_section(const Run &run);   ///< Fig. 5 by pseudo-arclength continuation
json families_section(const Run &run);    ///< Figs. 12-15
json convergence_section(const Run &run); ///< errors and orders in the truncation N
json coupling_section(const Run &run);    ///< the decoupling assumption of Sec. 3.2
} // namespace usm::reduced::study
