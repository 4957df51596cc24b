// Model error: scenario.tool.controller_model, what the tool's controller believes of its mass, inertia and cable,
// apart from the plant. Checked against closed forms of the control law (3a)/(10a) and the plant (eq. 2).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tandem/core/catenary.hpp"
#include "scenario_text.hpp"
#include "tandem/io/scenario_yaml.hpp"
#include "tandem/sim/lockstep.hpp"
#include "tandem/tool_uav/tool_logic.hpp"

using namespace tandem;
using core::Vec2;

namespace {

std::string paper_text() { return test::scenario_text("paper.yaml"); }

// paper.yaml with `section` (indented YAML lines) inserted into its tool section, after its inertia.
std::string with_tool_lines(const std::string& section) {
  const std::string text = paper_text();
  const std::string out = std::regex_replace(text, std::regex("  inertia_kgm2: 0.03\n"), "  inertia_kgm2: 0.03\n" + section,
                                             std::regex_constants::format_first_only);
  EXPECT_NE(out, text);
  return out;
}

std::string error_of(const std::string& yaml) { return test::scenario_error(yaml); }

std::vector<core::StepRecord> run(const core::Scenario& s, core::ControllerKind kind) {
  std::vector<core::StepRecord> out;
  const sim::RunResult r = sim::run_in_process<core::Planar>(s, kind, [&](const core::StepRecord& rec) { out.push_back(rec); });
  EXPECT_TRUE(r.ok) << r.error;
  return out;
}

// The tool hovering at its initial position (5, 0) under a base held still at the origin, its cable the true
// quasi-static catenary (ToolLogic<Planar>::catenary_cable): the plant's cable force is then T(p) exactly, a closed
// form, and the only model error is the scenario's controller_model.
struct Hover {
  core::Scenario s;
  explicit Hover(core::Scenario base) : s(std::move(base)) {
    s.tool.waypoints.clear();
    s.base.disturbance = core::PlanarDisturbance{};
  }
  // Steps `seconds` and returns the last step's telemetry; *p_end is where the tool ends.
  core::ToolTelemetry fly(core::ControllerKind kind, double seconds, Vec2* p_end) const {
    core::validate(s);
    tool_uav::ToolLogic<core::Planar> tool(core::tool_uav_params(s), kind);
    core::VehicleSample base;
    base.vehicle = core::VehicleId::kBase;
    base.p_m = Vec2::Zero();
    core::ToolTelemetry tel;
    const long long n = std::llround(seconds / s.control_period_s);
    for (long long k = 0; k < n; ++k) {
      base.step = k;
      base.t_s = s.clock().t_of(k);
      tel = tool.advance(base, tool.catenary_cable(base.p_m));
    }
    *p_end = tool.sample().p_m;
    return tel;
  }
};

core::Scenario paper() { return io::parse_scenario(paper_text()); }

const Vec2 kGoal(5.0, 0.0);
constexpr double kM = 1.5;   // the plant's mass (paper.yaml)
constexpr double kG = 9.81;
constexpr double kK1 = 4.0;  // paper.yaml's k1

// T = -(catenary force on the tool) with the base at the origin.
Vec2 tension(const Vec2& p, double lambda_kgpm) {
  const core::CatenaryResult2 c = core::solve_catenary(Vec2::Zero(), p, core::CatenaryParams{10.0, lambda_kgpm, kG});
  EXPECT_EQ(c.status, core::CatenaryStatus::kOk);
  return -c.force_on_tool_n;
}

}  // namespace

// ---- the keys: defaults, printing, hash ----

TEST(ModelError, WithoutTheKeysTheControllerBelievesThePlant) {
  const core::Scenario s = paper();
  const core::ControllerModel m = core::tool_controller_model(s);
  EXPECT_EQ(m.mass_kg, 1.5);
  EXPECT_EQ(m.inertia_kgm2, 0.03);
  EXPECT_EQ(m.cable_lambda_kgpm, 0.5);
  EXPECT_EQ(m.cable_length_m, 10.0);
  const core::ToolUavParams t = core::tool_uav_params(s);
  EXPECT_EQ(t.controller().mass_kg, 1.5);
  EXPECT_EQ(t.controller().inertia_kgm2, 0.03);
  EXPECT_EQ(t.controller_catenary().lambda_kgpm, 0.5);
  EXPECT_TRUE(s.defaults_used.empty());  // no model error is no default of its own
}

TEST(ModelError, EachKeyReachesTheControllerAndTheGuardNotThePlant) {
  const core::Scenario s = io::parse_scenario(with_tool_lines(
      "  controller_model: {mass_kg: 1.8, inertia_kgm2: 0.024, cable_lambda_kgpm: 0.6, cable_length_m: 11.0}\n"));
  const core::ToolUavParams t = core::tool_uav_params(s);
  EXPECT_EQ(t.controller().mass_kg, 1.8);
  EXPECT_EQ(t.controller().inertia_kgm2, 0.024);
  EXPECT_EQ(t.controller_catenary().lambda_kgpm, 0.6);
  EXPECT_EQ(t.controller_catenary().length_m, 11.0);
  EXPECT_EQ(t.guard_context(Vec2::Zero()).mass_kg, 1.8);
  EXPECT_EQ(t.guard_context(Vec2::Zero()).catenary.lambda_kgpm, 0.6);
  // The plant and the cable simulator keep the true values.
  EXPECT_EQ(t.uav().mass_kg, 1.5);
  EXPECT_EQ(t.uav().inertia_kgm2, 0.03);
  EXPECT_EQ(t.catenary().lambda_kgpm, 0.5);
  EXPECT_EQ(t.catenary().length_m, 10.0);
  EXPECT_EQ(core::cable_sim_params(s).model().lambda_kgpm, 0.5);
  EXPECT_EQ(core::base_uav_params(s).cable_lambda_kgpm, 0.5);
}

TEST(ModelError, PrintedAsUsedAndHashed) {
  const core::Scenario plain = paper();
  const core::Scenario partial = io::parse_scenario(with_tool_lines("  controller_model: {mass_kg: 1.2}\n"));
  const nlohmann::json j = io::scenario_to_json(partial).at("tool").at("controller_model");
  EXPECT_EQ(j, nlohmann::json({{"mass_kg", 1.2}, {"inertia_kgm2", 0.03}, {"cable_lambda_kgpm", 0.5}, {"cable_length_m", 10.0}}));
  // A section given in part lists the keys it left at the plant's value.
  EXPECT_EQ(partial.defaults_used,
            (std::vector<std::string>{"scenario.tool.controller_model.inertia_kgm2",
                                      "scenario.tool.controller_model.cable_lambda_kgpm",
                                      "scenario.tool.controller_model.cable_length_m"}));
  // A different model is a different scenario; the plant's values written out are the same scenario.
  EXPECT_NE(io::scenario_hash(partial), io::scenario_hash(plain));
  for (const char* key : {"mass_kg: 1.5", "inertia_kgm2: 0.03", "cable_lambda_kgpm: 0.5", "cable_length_m: 10.0"}) {
    const core::Scenario same = io::parse_scenario(with_tool_lines(std::string("  controller_model: {") + key + "}\n"));
    EXPECT_EQ(io::scenario_hash(same), io::scenario_hash(plain)) << key;
  }
  for (const char* key : {"mass_kg: 1.6", "inertia_kgm2: 0.031", "cable_lambda_kgpm: 0.45", "cable_length_m: 10.5"}) {
    const core::Scenario other = io::parse_scenario(with_tool_lines(std::string("  controller_model: {") + key + "}\n"));
    EXPECT_NE(io::scenario_hash(other), io::scenario_hash(plain)) << key;
  }
}

TEST(ModelError, BadValuesAreRefusedNamingTheKey) {
  const auto bad = [](const std::string& section) { return error_of(with_tool_lines("  controller_model: " + section + "\n")); };
  EXPECT_EQ(bad("{mass_kg: -1}"), "scenario.tool.controller_model.mass_kg = -1: must be > 0 and finite");
  EXPECT_EQ(bad("{mass_kg: 0}"), "scenario.tool.controller_model.mass_kg = 0: must be > 0 and finite");
  EXPECT_EQ(bad("{inertia_kgm2: .nan}"), "scenario.tool.controller_model.inertia_kgm2 = nan: must be > 0 and finite");
  EXPECT_EQ(bad("{cable_lambda_kgpm: .inf}"), "scenario.tool.controller_model.cable_lambda_kgpm = inf: must be > 0 and finite");
  EXPECT_EQ(bad("{cable_length_m: -10}"), "scenario.tool.controller_model.cable_length_m = -10: must be > 0 and finite");
  // The guard keeps goals where the believed catenary is slack.
  EXPECT_EQ(bad("{cable_length_m: 9.5}"),
            "scenario.tool.controller_model.cable_length_m = 9.5: must be > guard.max_distance_m = 9.5 m");
  EXPECT_EQ(bad("{mass_kg: heavy}"), "scenario.tool.controller_model.mass_kg = 'heavy': must be a number");
  EXPECT_EQ(bad("{lambda_kgpm: 0.4}"), "scenario.tool.controller_model.lambda_kgpm: unknown key");
  EXPECT_EQ(bad("1.5"), "scenario.tool.controller_model = '1.5': must be a mapping");
  // The plant's own key is named first when it is the bad one (the model defaults to it).
  EXPECT_EQ(error_of(std::regex_replace(paper_text(), std::regex("mass_kg: 1.5"), "mass_kg: -2")),
            "scenario.tool.mass_kg = -2: must be > 0 and finite");
}

// ---- the runs ----

TEST(ModelError, ThePlantsValuesWrittenOutChangeNoBit) {
  core::Scenario plain = paper();
  core::Scenario same = io::parse_scenario(with_tool_lines(
      "  controller_model: {mass_kg: 1.5, inertia_kgm2: 0.03, cable_lambda_kgpm: 0.5, cable_length_m: 10.0}\n"));
  core::Scenario wrong = io::parse_scenario(with_tool_lines("  controller_model: {mass_kg: 1.55}\n"));
  for (core::Scenario* s : {&plain, &same, &wrong}) s->duration_s = 3.0;
  for (const core::ControllerKind kind : {core::ControllerKind::kStateFeedback, core::ControllerKind::kEhgo}) {
    const auto a = run(plain, kind), b = run(same, kind), c = run(wrong, kind);
    ASSERT_EQ(a.size(), 3000u);
    ASSERT_EQ(b.size(), a.size());
    std::size_t differ = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      const core::ToolTelemetry &ta = a[k].telemetry, &tb = b[k].telemetry;
      ASSERT_EQ(a[k].tool.p_m, b[k].tool.p_m) << k;
      ASSERT_EQ(a[k].tool.beta_rad, b[k].tool.beta_rad) << k;
      ASSERT_EQ(ta.thrust_n, tb.thrust_n) << k;
      ASSERT_EQ(ta.torque_nm, tb.torque_nm) << k;
      ASSERT_EQ(ta.sigma_true_mps2, tb.sigma_true_mps2) << k;
      ASSERT_EQ(ta.sigma_hat_mps2, tb.sigma_hat_mps2) << k;
      ASSERT_EQ(ta.catenary_tension_n, tb.catenary_tension_n) << k;
      ASSERT_EQ(a[k].cable.force_on_tool_n, b[k].cable.force_on_tool_n) << k;
      differ += c[k].telemetry.thrust_n != ta.thrust_n;
    }
    // The control arm: a 3 % wrong mass changes the thrust of (nearly) every step.
    EXPECT_GT(differ, a.size() * 9 / 10) << core::to_string(kind);
  }
}

// SF, hover, a wrong believed mass M^ and cable density lambda^ (and inertia I^, which cannot matter at rest).
// At rest (e2 = 0, beta = beta^c, so the thrust vector is the commanded force F), the plant balances
//   F = T(p) + M g e_y,
// and (3a) with q1d'' = 0 gives F = M^ K1 e1 + T^c(p) + M^ g e_y; so the offset e1 = q1d - p solves
//   e1 = [T(p) - T^c(p) + (M - M^) g e_y] / (M^ K1),   p = q1d - e1,
// with T from the true cable and T^c from the believed one. With only the mass wrong T = T^c and
// e1 = (0, (M - M^) g / (M^ K1)): 0.1752 m of sag for M^ = 1.4 kg.
TEST(ModelError, StateFeedbackHoversAtTheClosedFormOffset) {
  struct Case {
    double m_hat, lambda_hat;
  };
  for (const Case c : {Case{1.4, 0.5}, Case{1.8, 0.5}, Case{1.5, 0.4}, Case{1.2, 0.6}}) {
    Hover h(paper());
    h.s.tool.controller_model.mass_kg = c.m_hat;
    h.s.tool.controller_model.inertia_kgm2 = 0.036;
    h.s.tool.controller_model.cable_lambda_kgpm = c.lambda_hat;
    Vec2 e1 = Vec2::Zero();  // the fixed point, by iteration (a contraction: the catenaries' stiffness << M^ K1)
    for (int i = 0; i < 200; ++i)
      e1 = (tension(kGoal - e1, 0.5) - tension(kGoal - e1, c.lambda_hat) + Vec2(0.0, (kM - c.m_hat) * kG)) / (c.m_hat * kK1);
    if (c.lambda_hat == 0.5) {
      EXPECT_NEAR(e1.y(), (kM - c.m_hat) * kG / (c.m_hat * kK1), 1e-15);
    }
    Vec2 p;
    const core::ToolTelemetry tel = h.fly(core::ControllerKind::kStateFeedback, 40.0, &p);
    const std::string what = "M^ = " + std::to_string(c.m_hat) + ", lambda^ = " + std::to_string(c.lambda_hat);
    EXPECT_NEAR((kGoal - p).x(), e1.x(), 1e-9) << what;
    EXPECT_NEAR((kGoal - p).y(), e1.y(), 1e-9) << what;
    // The thrust is what the true plant needs there, |T(p) + M g e_y|: the feed-forward's force error,
    // (T - T^c) + (M - M^) g e_y, is carried by the feedback M^ K1 e1.
    EXPECT_NEAR(tel.thrust_n, (tension(p, 0.5) + Vec2(0.0, kM * kG)).norm(), 1e-8) << what;
    // sigma true, the residual the law leaves uncancelled, is that force error over M^ (SF does not estimate it).
    const Vec2 sigma = (tension(p, 0.5) - tension(p, c.lambda_hat) + Vec2(0.0, (kM - c.m_hat) * kG)) / c.m_hat;
    EXPECT_NEAR((tel.sigma_true_mps2 - sigma).norm(), 0.0, 1e-8) << what;
    EXPECT_NEAR((tel.sigma_true_mps2 - kK1 * e1).norm(), 0.0, 1e-8) << what;
    EXPECT_EQ(tel.sigma_hat_mps2, Vec2::Zero());
  }
}

// EHGO, hover, every believed value wrong: the observer's z3 takes up the constant residual, so the tool hovers at
// the goal (e1 -> 0) and sigma^ -> sigma, the acceleration the believed model gives the applied thrust minus the
// plant's. At rest at the goal the thrust vector is F = T(q1d) + M g e_y, so
//   sigma = (F - T^c)/M^ - g e_y - 0 = (T - T^c)/M^ + (M - M^) g e_y / M^   at p = q1d.
TEST(ModelError, EhgoAbsorbsAConstantModelErrorIntoSigmaHat) {
  struct Case {
    double m_hat, i_hat, lambda_hat;
  };
  for (const Case c : {Case{1.2, 0.024, 0.6}, Case{1.8, 0.036, 0.4}, Case{1.5, 0.03, 0.45}}) {
    Hover h(paper());
    h.s.tool.controller_model.mass_kg = c.m_hat;
    h.s.tool.controller_model.inertia_kgm2 = c.i_hat;
    h.s.tool.controller_model.cable_lambda_kgpm = c.lambda_hat;
    const Vec2 sigma = (tension(kGoal, 0.5) - tension(kGoal, c.lambda_hat) + Vec2(0.0, (kM - c.m_hat) * kG)) / c.m_hat;
    Vec2 p;
    const core::ToolTelemetry tel = h.fly(core::ControllerKind::kEhgo, 40.0, &p);
    const std::string what = "M^ = " + std::to_string(c.m_hat) + ", lambda^ = " + std::to_string(c.lambda_hat);
    EXPECT_LT((kGoal - p).norm(), 1e-9) << what;
    EXPECT_NEAR((tel.sigma_hat_mps2 - sigma).norm(), 0.0, 1e-8) << what << ": sigma^ " << tel.sigma_hat_mps2.transpose();
    EXPECT_NEAR((tel.sigma_true_mps2 - sigma).norm(), 0.0, 1e-8) << what;
    EXPECT_GT(sigma.norm(), 0.3) << what;  // a residual worth absorbing
  }
}

// With the model exact the residual is the cable's dynamic part alone, (T - T^c)/M (the telemetry's former
// definition): here the lumped-mass cable against the catenary, along the paper's run.
TEST(ModelError, SigmaTrueWithAnExactModelIsTheCablesDynamicPart) {
  core::Scenario s = paper();
  s.duration_s = 2.0;
  for (const core::StepRecord& r : run(s, core::ControllerKind::kEhgo)) {
    const Vec2 t = -r.cable.force_on_tool_n;
    ASSERT_EQ(r.telemetry.sigma_true_mps2, (t - r.telemetry.catenary_tension_n) / kM) << r.telemetry.step;
  }
}
