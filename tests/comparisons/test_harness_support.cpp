// The harness's look-ups into model summaries (comparisons/src/harness_support.h): a value that was
// not computed is null (NaN), a study that did not run or did not converge reads as NaN, and a key
// that must be there and is not (a mistyped key) is an error naming it, never a silent NaN.
#define BOOST_TEST_MODULE harness_support
#include "harness_support.h"

#include <boost/test/unit_test.hpp>

#include <cmath>

using nlohmann::json;
using namespace usm::compare::support;

namespace
{
bool names(const std::logic_error &e, const std::string &key) { return std::string(e.what()).find(key) != std::string::npos; }
} // namespace

BOOST_AUTO_TEST_CASE(required_number_throws_naming_a_missing_key)
{
  const json j = {{"normal_contact", {{"c_m", 3e-3}, {"b_m", nullptr}, {"zones", "x"}}}};
  BOOST_TEST(required_number(j, "/normal_contact/c_m") == 3e-3);
  BOOST_TEST(std::isnan(required_number(j, "/normal_contact/b_m"))); // null: not computed
  BOOST_CHECK_EXCEPTION(required_number(j, "/normal_contact/c_mm"), std::logic_error,
                        [](const std::logic_error &e) { return names(e, "/normal_contact/c_mm"); });
  BOOST_CHECK_EXCEPTION(required_number(j, "/normal_contact/zones"), std::logic_error,
                        [](const std::logic_error &e) { return names(e, "/normal_contact/zones"); });
}

BOOST_AUTO_TEST_CASE(study_number_is_nan_only_for_a_study_not_run_or_failed)
{
  const json j = {{"normal_contact", {{"converged", true}, {"alpha", 0.4}}},
                  {"speed_force", {{"converged", false}, {"error", "did not converge"}}},
                  {"modal", {{"f_free_hz", 41000.0}}}};
  BOOST_TEST(study_number(j, "/normal_contact/alpha") == 0.4);
  BOOST_TEST(study_number(j, "/modal/f_free_hz") == 41000.0);
  BOOST_TEST(std::isnan(study_number(j, "/speed_force/stall_force_n"))); // the study failed
  BOOST_TEST(std::isnan(study_number(j, "/resonance/sweep_up_jump_hz"))); // the study was not run
  BOOST_TEST(std::isnan(study_number(json(), "/normal_contact/alpha")));   // the model was not run
  BOOST_CHECK_EXCEPTION(study_number(j, "/normal_contact/aplha"), std::logic_error,
                        [](const std::logic_error &e) { return names(e, "/normal_contact/aplha"); });
  BOOST_CHECK_EXCEPTION(study_number(j, "/modal/f_fre_hz"), std::logic_error,
                        [](const std::logic_error &e) { return names(e, "/modal/f_fre_hz"); });
}

BOOST_AUTO_TEST_CASE(optional_number_is_for_entries_absent_by_design)
{
  const json j = {{"normal_contact", {{"c_m", 3e-3}, {"c_m_error_estimate", 1e-5}}}};
  BOOST_TEST(optional_number(j, "/normal_contact/c_m_error_estimate") == 1e-5);
  BOOST_TEST(std::isnan(optional_number(j, "/normal_contact/b_m_error_estimate")));
}
