// The report's dispersion table (issue 11): every contact-force harmonic n at (n k, n Omega)
// against the branches of the reduced model's beam and of the FE strip.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace usm::compare
{
/// Markdown for the `dispersion` section of an FE `modal` summary section (run_modal_study): a
/// heading, the parameters, the table (n, nk, n f, excitation weight, beam branch, distance,
/// beam K_dyn/K_static, strip branch, distance, strip ratio, flag) and the flagged harmonics.
/// A modal section without dispersion gives "" (a failed one: a line with its reason).
std::string dispersion_markdown(const nlohmann::json &modal_section);
} // namespace usm::compare
