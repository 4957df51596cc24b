// The 3-D process components on their own: each starts where the scenario puts it, steps on what its peers
// would send it at step k, and the exchange of run_in_process<Spatial> gives the records it writes.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tandem/base_uav/base_logic.hpp"
#include "tandem/cable_sim/cable_logic.hpp"
#include "tandem/io/scenario_yaml.hpp"
#include "tandem/sim/lockstep.hpp"
#include "tandem/tool_uav/tool_logic.hpp"

using namespace tandem;

namespace {
core::Scenario scenario3d(const char* name) {
  return io::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/deploy/scenarios/" + name);
}
}  // namespace

TEST(Logic3d, EachComponentStartsWhereTheParamsPutIt) {
  const core::SpaceRunParams p = core::space_run_params(scenario3d("paper3d.yaml"));
  const base_uav::BaseLogic<core::Spatial> base(p);
  const tool_uav::ToolLogic<core::Spatial> tool(p, core::ControllerKind::kEhgo);
  const cable_sim::CableLogic<core::Spatial> cable(p);
  EXPECT_EQ(base.sample().p_m, p.initial_base_position_m());
  EXPECT_EQ(base.sample().vehicle, core::VehicleId::kBase);
  const core::VehicleSample3 t = tool.sample();
  EXPECT_EQ(t.vehicle, core::VehicleId::kTool);
  EXPECT_EQ(t.p_m, p.initial_tool_position_m);
  EXPECT_EQ(t.v_mps, core::Vec3::Zero());
  EXPECT_NEAR(t.q_wb.norm(), 1.0, 1e-15);
  EXPECT_GE(t.q_wb.w(), 0.0);
  EXPECT_EQ(cable.cable().nodes_m().front(), p.initial_base_position_m());
  EXPECT_EQ(cable.cable().nodes_m().back(), p.initial_tool_position_m);
}

TEST(Logic3d, StaticCableCarriesItsWeightAtStepZero) {
  const core::SpaceRunParams p = core::space_run_params(scenario3d("paper3d.yaml"));
  const base_uav::BaseLogic<core::Spatial> base(p);
  const tool_uav::ToolLogic<core::Spatial> tool(p, core::ControllerKind::kStateFeedback);
  cable_sim::CableLogic<core::Spatial> cable(p);
  // Both ends held at rest where the cable was placed (the scenario's base may start moving).
  core::VehicleSample3 base0 = base.sample(), tool0 = tool.sample();
  base0.v_mps.setZero();
  tool0.v_mps.setZero();
  const core::CableSample3 c = cable.step(base0, tool0);
  EXPECT_EQ(c.status, core::CableStatus::kOk);
  EXPECT_EQ(c.step, 0);
  EXPECT_EQ(cable.step(), 1);
  // At rest in equilibrium the end forces hold the whole weight lambda g L between them (the ends' half masses
  // included), and nothing horizontal is left over (equal and opposite horizontal tensions).
  const core::Vec3 sum = c.force_on_base_n + c.force_on_tool_n;
  const double weight = p.cable.lambda_kgpm * p.cable.length_m * p.gravity_mps2;
  EXPECT_NEAR(sum.z(), -weight, 1e-6 * weight);
  EXPECT_NEAR(sum.head<2>().norm(), 0.0, 1e-6 * weight);
  EXPECT_EQ(c.nodes_m.size(), static_cast<std::size_t>(p.cable.segments + 1));
}

TEST(Logic3d, StepsByHandGiveTheInProcessRecords) {
  for (const char* name : {"paper3d.yaml", "dynamic_base3d.yaml"}) {
    const core::Scenario s = scenario3d(name);
    const core::SpaceRunParams p = core::space_run_params(s);
    base_uav::BaseLogic<core::Spatial> base(p);
    tool_uav::ToolLogic<core::Spatial> tool(p, core::ControllerKind::kEhgo);
    cable_sim::CableLogic<core::Spatial> cable(p);
    long long checked = 0;
    sim::run_in_process<core::Spatial>(s, core::ControllerKind::kEhgo, [&](const core::StepRecord3& r) {
      if (r.step >= 200) return;
      const core::VehicleSample3 base_k = base.sample(), tool_k = tool.sample();
      ASSERT_EQ(base_k.step, r.step);
      ASSERT_EQ(tool_k.step, r.step);
      EXPECT_EQ(base_k.p_m, r.base.p_m);
      EXPECT_EQ(tool_k.p_m, r.tool.p_m);
      const core::CableSample3 c = cable.step(base_k, tool_k);
      EXPECT_EQ(c.force_on_tool_n, r.cable.force_on_tool_n);
      EXPECT_EQ(c.force_on_base_n, r.cable.force_on_base_n);
      EXPECT_EQ(c.nodes_m, r.cable.nodes_m);
      const core::ToolTelemetry3 tel = tool.advance(base_k, c);
      EXPECT_EQ(tel.step, r.step);
      EXPECT_EQ(tel.actuation.thrust_n, r.telemetry.actuation.thrust_n);
      EXPECT_EQ(tel.actuation.torque_nm, r.telemetry.actuation.torque_nm);
      EXPECT_EQ(tel.sigma_true_mps2, r.telemetry.sigma_true_mps2);
      EXPECT_EQ(tel.sigma_hat_mps2, r.telemetry.sigma_hat_mps2);
      base.advance(c, tool_k);
      const core::BaseTelemetry3 b = base.model().telemetry();
      EXPECT_EQ(b.actuation.thrust_n, r.base_telemetry.actuation.thrust_n);
      EXPECT_EQ(base.dynamic(), p.base_mode == core::BaseMode::kDynamic);
      ++checked;
    });
    EXPECT_EQ(checked, 200) << name;
  }
}

TEST(Logic3d, TheBaseRefusesABadDisturbanceCommandNamingWhyAndFliesTheScenariosOn) {
  const core::SpaceRunParams p = core::space_run_params(scenario3d("dynamic_base3d.yaml"));
  base_uav::BaseLogic<core::Spatial> base(p);
  base_uav::BaseLogic<core::Spatial> untouched(p);
  core::DisturbanceCommand cmd;
  cmd.command_id = 1;
  cmd.axis = 3;  // x, y, z are 0, 1, 2 (a good command is taken: test_disturbance3d.cpp)
  const core::CommandResult r = base.apply(cmd);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.reason, "axis = 3: must be 0 (x), 1 (y) or 2 (z)");
  // The refused command changed nothing: 100 steps under the same inputs give the untouched base's states.
  core::CableSample3 c;
  core::VehicleSample3 tool;
  tool.p_m = p.initial_tool_position_m;
  for (int k = 0; k < 100; ++k) {
    c.step = tool.step = k;
    base.advance(c, tool);
    untouched.advance(c, tool);
  }
  EXPECT_EQ(base.sample().p_m, untouched.sample().p_m);
  EXPECT_EQ(base.sample().v_mps, untouched.sample().v_mps);
}
