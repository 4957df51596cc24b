// One rule per inertia (tandem/core/inertia.hpp): every inertia key of a scenario, planar and 3-D, the plant's and
// the controller's believed one, is refused with the message core::require_inertia gives for that key and value;
// the models' own validators (rigid body, dynamic base, 3-D controller, planar UAV) apply the same rule, so a
// model built outside a scenario refuses the same values. The triangle inequality of principal moments holds
// with equality (a thin plate) and is refused just beyond it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "scenario_text.hpp"
#include "tandem/core/base3d.hpp"
#include "tandem/core/controller3d.hpp"
#include "tandem/core/inertia.hpp"
#include "tandem/core/rigid_body.hpp"
#include "tandem/core/uav.hpp"

namespace {

using namespace tandem;
using core::Vec3;

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}
std::string rule(const std::string& key, double v) { return error_of([&] { core::require_inertia(key, v); }); }
std::string rule(const std::string& key, const Vec3& v) { return error_of([&] { core::require_inertia(key, v); }); }
std::string load(const char* file, const std::string& pattern, const std::string& replacement) {
  return test::scenario_error(test::replace_first(test::scenario_text(file), pattern, replacement));
}

TEST(Inertia, TheRuleIsPositiveFiniteAndForPrincipalMomentsTheTriangleInequality) {
  EXPECT_EQ(rule("k", 0.03), "");
  EXPECT_EQ(rule("k", 0.0), "k = 0: must be > 0 and finite");
  EXPECT_EQ(rule("k", std::numeric_limits<double>::infinity()), "k = inf: must be > 0 and finite");
  EXPECT_EQ(rule("k", Vec3(0.03, 0.03, 0.05)), "");
  EXPECT_EQ(rule("k", Vec3(0.03, 0.03, 0.06)), "");  // a thin plate: J_zz = J_xx + J_yy
  EXPECT_EQ(rule("k", Vec3(0.03, 0.03, 0.0600001)),
            "k[2] = 0.0600001: must not exceed the sum of the other two principal moments");
  EXPECT_EQ(rule("k", Vec3(0.2, 0.03, 0.05)), "k[0] = 0.2: must not exceed the sum of the other two principal moments");
  EXPECT_EQ(rule("k", Vec3(0.03, std::nan(""), 0.05)), "k[1] = nan: must be > 0 and finite");
  // Positivity first: a negative moment is named as such, not as a triangle violation of another.
  EXPECT_EQ(rule("k", Vec3(0.03, 0.03, -1.0)), "k[2] = -1: must be > 0 and finite");
}

struct Case {
  const char* file;
  const char* pattern;
  const char* replacement;
  const char* key;
  bool spatial;
  double scalar;
  Vec3 vector;
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.file << ": " << c.replacement; }

class EveryInertiaKey : public ::testing::TestWithParam<Case> {};

TEST_P(EveryInertiaKey, IsRefusedWithTheOneRulesMessageForItsKey) {
  const Case& c = GetParam();
  const std::string want = c.spatial ? rule(c.key, c.vector) : rule(c.key, c.scalar);
  ASSERT_NE(want, "");
  EXPECT_EQ(load(c.file, c.pattern, c.replacement), want);
}

INSTANTIATE_TEST_SUITE_P(
    Scenario, EveryInertiaKey,
    ::testing::Values(
        // Planar: the tool's, the base's (dynamic), the believed one.
        Case{"paper.yaml", R"(inertia_kgm2: 0\.03)", "inertia_kgm2: -0.03", "scenario.tool.inertia_kgm2", false, -0.03, Vec3::Zero()},
        Case{"dynamic_base.yaml", R"(inertia_kgm2: 0\.15)", "inertia_kgm2: 0", "scenario.base.inertia_kgm2", false, 0.0, Vec3::Zero()},
        Case{"paper.yaml", "controller: ehgo", "controller: ehgo\n  controller_model: {inertia_kgm2: .inf}",
             "scenario.tool.controller_model.inertia_kgm2", false, std::numeric_limits<double>::infinity(), Vec3::Zero()},
        // 3-D: each > 0, and the triangle inequality, for the tool, the dynamic base and the believed moments.
        Case{"paper3d.yaml", R"(inertia_kgm2: \[0\.03, 0\.03, 0\.05\])", "inertia_kgm2: [0.03, 0.03, 0.07]",
             "scenario.tool.inertia_kgm2", true, 0, Vec3(0.03, 0.03, 0.07)},
        Case{"paper3d.yaml", R"(inertia_kgm2: \[0\.03, 0\.03, 0\.05\])", "inertia_kgm2: [0.03, 0, 0.05]",
             "scenario.tool.inertia_kgm2", true, 0, Vec3(0.03, 0.0, 0.05)},
        Case{"dynamic_base3d.yaml", R"(inertia_kgm2: \[0\.15, 0\.15, 0\.25\])", "inertia_kgm2: [0.15, 0.15, 0.35]",
             "scenario.base.inertia_kgm2", true, 0, Vec3(0.15, 0.15, 0.35)},
        Case{"dynamic_base3d.yaml", R"(inertia_kgm2: \[0\.15, 0\.15, 0\.25\])", "inertia_kgm2: [0.45, 0.15, 0.25]",
             "scenario.base.inertia_kgm2", true, 0, Vec3(0.45, 0.15, 0.25)},
        Case{"paper3d.yaml", "controller: ehgo", "controller: ehgo\n  controller_model: {inertia_kgm2: [0.03, 0.03, 0.07]}",
             "scenario.tool.controller_model.inertia_kgm2", true, 0, Vec3(0.03, 0.03, 0.07)},
        Case{"paper3d.yaml", "controller: ehgo", "controller: ehgo\n  controller_model: {inertia_kgm2: [-0.03, 0.03, 0.05]}",
             "scenario.tool.controller_model.inertia_kgm2", true, 0, Vec3(-0.03, 0.03, 0.05)}),
    [](const ::testing::TestParamInfo<Case>& info) { return "case" + std::to_string(info.index); });

// The models' validators, given the scenario's prefix, refuse with the same message as the scenario does.
TEST(Inertia, TheModelsValidatorsApplyTheSameRuleUnderTheScenariosKey) {
  const Vec3 bad(0.03, 0.03, 0.07);
  const std::string want = rule("scenario.tool.inertia_kgm2", bad);
  core::RigidBodyParams body;
  body.inertia_kgm2 = bad;
  EXPECT_EQ(error_of([&] { core::validate(body, "scenario.tool"); }), want);
  core::Controller3dParams control;
  control.inertia_kgm2 = bad;
  EXPECT_EQ(error_of([&] { core::validate(control, "scenario.tool"); }), want);
  core::PlanarUavParams planar;
  planar.inertia_kgm2 = -1.0;
  EXPECT_EQ(error_of([&] { core::validate(planar, "scenario.tool"); }), rule("scenario.tool.inertia_kgm2", -1.0));
  // The dynamic base refuses under the scenario's key (it had named "base.body.inertia_kgm2[2]").
  core::DynamicBase3dParams base;
  base.body.inertia_kgm2 = Vec3(0.15, 0.15, 0.35);
  base.catenary = core::CatenaryParams{10.0, 0.5, 9.81};
  EXPECT_EQ(error_of([&] { (void)core::DynamicBase3d(base, Vec3(5.0, 0.0, 0.0)); }),
            rule("scenario.base.inertia_kgm2", Vec3(0.15, 0.15, 0.35)));
}

}  // namespace
