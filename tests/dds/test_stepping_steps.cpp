// The participants' steps, written once over the dimension (ToolStep<D>, BaseStep<D>, CableStep<D>: what the
// nodes run), in three lockstep shells on the in-memory bus (memory_bus.hpp), each sample through D's wire types
// and the validators as the nodes' readers and writers pass it: the run equals sim::run_in_process<D> bit for bit,
// planar and 3-D (kinematic and dynamic base, the scenario's controller and the other one, also under loss).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "base_step.hpp"
#include "cable_step.hpp"
#include "memory_bus.hpp"
#include "tandem/dds/reader_checks.hpp"
#include "tandem/dds/stepping_shell.hpp"
#include "tandem/dds/wire.hpp"
#include "tandem/io/scenario_yaml.hpp"
#include "tandem/sim/lockstep.hpp"
#include "tandem/tool_uav/tool_step.hpp"

namespace td = tandem::dds;
namespace tc = tandem::core;
using tandem_test::Finishers;
using tandem_test::MemoryLink;
using tandem_test::quiet_logger;
using tandem_test::Topic;

namespace {

template <class D>
using VehicleMsg = typename td::Wire<D>::VehicleMsg::type;
template <class D>
using CableMsg = typename td::Wire<D>::CableMsg::type;

template <class D>
struct Bus {
  Topic<VehicleMsg<D>> base_state, tool_state;
  Topic<CableMsg<D>> cable_state;
  void close() {
    base_state.close();
    tool_state.close();
    cable_state.close();
  }
};

/// What a node's reader callback does: from_msg, the validators (a vehicle's wire id against its stream), accept.
template <class M, class T, std::size_t N>
void deliver_vehicle(td::SteppingShell& shell, td::Input<T, N>& in, const M& m, tc::VehicleId stream,
                     const td::SampleLimits& lim) {
  const T s = td::from_msg(m);
  std::string why;
  shell.accept(in, td::check_received(m, s, stream, lim, &why), s);
}
template <class M, class T, std::size_t N>
void deliver_cable(td::SteppingShell& shell, td::Input<T, N>& in, const M& m, const td::SampleLimits& lim) {
  T s;
  td::from_msg(m, s);
  std::string why;
  const td::Verdict v = td::check(s, lim, &why);
  shell.accept(in, v, std::move(s));
}

/// What a node's writer does: to_msg, write.
template <class M, class T>
void publish(Topic<M>& topic, const T& s) {
  M m;
  td::to_msg(s, m);
  topic.publish(m);
}

template <class D>
std::string input_name(const char* type, const char* of) {
  return std::string(type) + " of the " + of;
}

template <class D>
class Tool final : public td::StepProcess {
 public:
  Tool(const td::ShellConfig& cfg, td::NodeSync& sync, spdlog::logger& log, const tc::Scenario& sc,
       tc::ControllerKind kind, Topic<VehicleMsg<D>>& out_topic)
      : shell(cfg, sync, log), step_(tandem::tool_uav::ToolDimension<D>::params(sc), kind, cfg.steps),
        cable(shell.add_input<typename D::CableSample>({.name = td::Wire<D>::kCableType, .from = td::Role::kCable})),
        base(shell.add_input<typename D::VehicleSample>(
            {.name = input_name<D>(td::Wire<D>::kVehicleType, "base"), .from = td::Role::kBase})),
        out_topic_(out_topic), out_(shell.mutex()) {}
  std::string unmatched_endpoints() const override { return ""; }
  void open_step(std::int64_t) override {
    const typename D::VehicleSample s = step_.open();
    out_.keep(s);
    states.push_back(s);
    publish(out_topic_, s);
  }
  std::string step(std::int64_t k) override { return step_.step(k, base.sample(), cable.sample()); }
  void close_step(std::int64_t) override { telemetry.push_back(step_.telemetry()); }
  void resend_latest() override {
    for (const auto& s : shell.resends(out_, {-1, 0})) publish(out_topic_, s);
  }

  td::SteppingShell shell;
  std::vector<typename D::VehicleSample> states;  // opened steps 0 ...
  std::vector<typename D::ToolTelemetry> telemetry;

 private:
  tandem::tool_uav::ToolStep<D> step_;

 public:
  td::Input<typename D::CableSample>& cable;
  td::Input<typename D::VehicleSample>& base;

 private:
  Topic<VehicleMsg<D>>& out_topic_;
  td::Output<typename D::VehicleSample> out_;
};

template <class D>
class Base final : public td::StepProcess {
 public:
  Base(const td::ShellConfig& cfg, td::NodeSync& sync, spdlog::logger& log, const tc::Scenario& sc,
       Topic<VehicleMsg<D>>& out_topic)
      : shell(cfg, sync, log), step_(tandem::base_uav::BaseModel<D>::params(sc), sc.catenary(), cfg.steps),
        cable(shell.add_input<typename D::CableSample>({.name = td::Wire<D>::kCableType, .from = td::Role::kCable})),
        tool(step_.reads_tool() ? &shell.add_input<typename D::VehicleSample>(
                                      {.name = input_name<D>(td::Wire<D>::kVehicleType, "tool"), .from = td::Role::kTool})
                                : nullptr),
        out_topic_(out_topic), out_(shell.mutex()) {}
  std::string unmatched_endpoints() const override { return ""; }
  void open_step(std::int64_t) override {
    const typename D::VehicleSample s = step_.open();
    out_.keep(s);
    states.push_back(s);
    publish(out_topic_, s);
  }
  std::string step(std::int64_t k) override { return step_.step(k, cable.sample(), tool ? &tool->sample() : nullptr); }
  void close_step(std::int64_t) override {
    if constexpr (std::is_same_v<D, tc::Spatial>) telemetry.push_back(step_.logic().model().telemetry());
  }
  void resend_latest() override {
    for (const auto& s : shell.resends(out_, {-1, 0})) publish(out_topic_, s);
  }

  td::SteppingShell shell;
  std::vector<typename D::VehicleSample> states;
  std::vector<tc::BaseTelemetry3> telemetry;  // 3-D: the hover law's (BaseTelemetry3); the planar wire has none

 private:
  tandem::base_uav::BaseStep<D> step_;

 public:
  td::Input<typename D::CableSample>& cable;
  td::Input<typename D::VehicleSample>* tool;

 private:
  Topic<VehicleMsg<D>>& out_topic_;
  td::Output<typename D::VehicleSample> out_;
};

template <class D>
class Cable final : public td::StepProcess {
 public:
  Cable(const td::ShellConfig& cfg, td::NodeSync& sync, spdlog::logger& log, const tc::Scenario& sc,
        Topic<CableMsg<D>>& out_topic)
      : shell(cfg, sync, log), step_(tandem::cable_sim::CableDimension<D>::params(sc)),
        base(shell.add_input<typename D::VehicleSample>(
            {.name = input_name<D>(td::Wire<D>::kVehicleType, "base"), .from = td::Role::kBase})),
        tool(shell.add_input<typename D::VehicleSample>(
            {.name = input_name<D>(td::Wire<D>::kVehicleType, "tool"), .from = td::Role::kTool})),
        out_topic_(out_topic), out_(shell.mutex()) {}
  std::string unmatched_endpoints() const override { return ""; }
  std::string step(std::int64_t k) override {
    std::string error = step_.step(k, base.sample(), tool.sample());
    out_.keep(step_.result());
    return error;
  }
  void close_step(std::int64_t) override {
    results.push_back(step_.result());
    publish(out_topic_, step_.result());
  }
  void resend_latest() override {
    for (const auto& s : shell.resends(out_, {-2, -1})) publish(out_topic_, s);
  }

  td::SteppingShell shell;
  std::vector<typename D::CableSample> results;

 private:
  tandem::cable_sim::CableStep<D> step_;

 public:
  td::Input<typename D::VehicleSample>& base;
  td::Input<typename D::VehicleSample>& tool;

 private:
  Topic<CableMsg<D>>& out_topic_;
  td::Output<typename D::CableSample, 4> out_;
};

tc::Scenario scenario(const std::string& name) {
  return tandem::io::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/deploy/scenarios/" + name);
}

td::ShellConfig lockstep_config(td::Role role, const tc::Scenario& sc, std::int64_t steps) {
  td::ShellConfig c;
  c.role = role;
  c.mode = td::Mode::kLockstep;
  c.steps = steps;
  c.period_s = sc.control_period_s;
  c.peer_timeout_s = 5.0;
  c.resend_interval_s = 0.002;
  c.flow_controlled = role != td::Role::kCable;
  return c;
}

/// The three shells of one lockstep run of the scenario's first n steps, wired on `bus` as the nodes are.
template <class D>
struct Team {
  td::NodeSync base_sync, tool_sync, cable_sync;
  std::shared_ptr<spdlog::logger> log = quiet_logger("shell-steps");
  td::SampleLimits limits;
  Bus<D> bus;
  Base<D> base;
  Tool<D> tool;
  Cable<D> cable;
  Finishers finishers{.expected = 3};
  MemoryLink base_link{1 << 30, &finishers}, tool_link{1 << 30, &finishers}, cable_link{1 << 30, &finishers};
  int base_rc{-1}, tool_rc{-1}, cable_rc{-1};

  Team(const tc::Scenario& sc, tc::ControllerKind kind, std::int64_t n, double loss)
      : limits(td::sample_limits(sc)),
        base(lockstep_config(td::Role::kBase, sc, n), base_sync, *log, sc, bus.base_state),
        tool(lockstep_config(td::Role::kTool, sc, n), tool_sync, *log, sc, kind, bus.tool_state),
        cable(lockstep_config(td::Role::kCable, sc, n), cable_sync, *log, sc, bus.cable_state) {
    using V = VehicleMsg<D>;
    using C = CableMsg<D>;
    unsigned seed = 21;
    bus.base_state.subscribe([this](const V& m) { deliver_vehicle(cable.shell, cable.base, m, tc::VehicleId::kBase, limits); }, loss, seed++);
    bus.tool_state.subscribe([this](const V& m) { deliver_vehicle(cable.shell, cable.tool, m, tc::VehicleId::kTool, limits); }, loss, seed++);
    bus.base_state.subscribe([this](const V& m) { deliver_vehicle(tool.shell, tool.base, m, tc::VehicleId::kBase, limits); }, loss, seed++);
    if (base.tool)
      bus.tool_state.subscribe([this](const V& m) { deliver_vehicle(base.shell, *base.tool, m, tc::VehicleId::kTool, limits); }, loss, seed++);
    bus.cable_state.subscribe([this](const C& m) { deliver_cable(base.shell, base.cable, m, limits); }, loss, seed++);
    bus.cable_state.subscribe([this](const C& m) { deliver_cable(tool.shell, tool.cable, m, limits); }, loss, seed++);
  }
  void run() {
    std::thread tb([this] { base_rc = base.shell.run(base_link, base); });
    std::thread tt([this] { tool_rc = tool.shell.run(tool_link, tool); });
    std::thread tcab([this] { cable_rc = cable.shell.run(cable_link, cable); });
    tb.join();
    tt.join();
    tcab.join();
    bus.close();
  }
};

template <class V>
void expect_bits(const V& a, const V& b, const char* what, std::int64_t k) {
  for (int i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << what << "[" << i << "] at step " << k;
}
void expect_bits(double a, double b, const char* what, std::int64_t k) { ASSERT_EQ(a, b) << what << " at step " << k; }
void expect_bits(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, const char* what, std::int64_t k) {
  ASSERT_EQ(a.coeffs(), b.coeffs()) << what << " at step " << k;
}

template <class S>
void expect_state(const S& s, const S& ref, const char* who, std::int64_t k) {
  ASSERT_EQ(s.step, k) << who;
  expect_bits(s.p_m, ref.p_m, who, k);
  expect_bits(s.v_mps, ref.v_mps, who, k);
  expect_bits(s.omega_radps, ref.omega_radps, who, k);
  if constexpr (std::is_same_v<S, tc::VehicleSample>) expect_bits(s.beta_rad, ref.beta_rad, who, k);
  else expect_bits(s.q_wb, ref.q_wb, who, k);
}

void expect_telemetry(const tc::ToolTelemetry& t, const tc::ToolTelemetry& r, std::int64_t k) {
  ASSERT_EQ(t.step, k);
  expect_bits(t.p_desired_m, r.p_desired_m, "p_desired_m", k);
  expect_bits(t.beta_c_rad, r.beta_c_rad, "beta_c_rad", k);
  expect_bits(t.thrust_n, r.thrust_n, "thrust_n", k);
  expect_bits(t.torque_nm, r.torque_nm, "torque_nm", k);
  expect_bits(t.sigma_true_mps2, r.sigma_true_mps2, "sigma_true_mps2", k);
  expect_bits(t.sigma_hat_mps2, r.sigma_hat_mps2, "sigma_hat_mps2", k);
  expect_bits(t.velocity_error_hat_mps, r.velocity_error_hat_mps, "velocity_error_hat_mps", k);
  expect_bits(t.catenary_tension_n, r.catenary_tension_n, "catenary_tension_n", k);
  expect_bits(t.base_position_used_m, r.base_position_used_m, "base_position_used_m", k);
}
void expect_telemetry(const tc::ToolTelemetry3& t, const tc::ToolTelemetry3& r, std::int64_t k) {
  ASSERT_EQ(t.step, k);
  expect_bits(t.p_desired_m, r.p_desired_m, "p_desired_m", k);
  expect_bits(t.sigma_true_mps2, r.sigma_true_mps2, "sigma_true_mps2", k);
  expect_bits(t.catenary_tension_n, r.catenary_tension_n, "catenary_tension_n", k);
  expect_bits(t.velocity_error_hat_mps, r.velocity_error_hat_mps, "velocity_error_hat_mps", k);
  expect_bits(t.actuation.thrust_n, r.actuation.thrust_n, "tool thrust_n", k);
  expect_bits(t.actuation.torque_nm, r.actuation.torque_nm, "tool torque_nm", k);
}

/// The shells' run of n steps equals run_in_process<D>'s first n records bit for bit (states, cable forces and
/// nodes, the tool's and, in 3-D, the dynamic base's telemetry).
template <class D>
void expect_equals_in_process(const std::string& name, std::int64_t n, double loss,
                              std::optional<tc::ControllerKind> controller = std::nullopt) {
  SCOPED_TRACE(name);
  const tc::Scenario sc = scenario(name);
  const tc::ControllerKind kind = controller.value_or(sc.tool.controller);
  ASSERT_EQ(sc.dimension, D::kDimension);
  ASSERT_LE(n, sc.steps());
  std::vector<typename D::StepRecord> ref;
  tandem::sim::run_in_process<D>(sc, kind, [&](const typename D::StepRecord& r) {
    if (static_cast<std::int64_t>(ref.size()) < n) ref.push_back(r);
  });
  ASSERT_EQ(static_cast<std::int64_t>(ref.size()), n);

  Team<D> team(sc, kind, n, loss);
  team.run();
  ASSERT_EQ(team.base_rc, 0) << team.base_link.finished_message;
  ASSERT_EQ(team.tool_rc, 0) << team.tool_link.finished_message;
  ASSERT_EQ(team.cable_rc, 0) << team.cable_link.finished_message;
  ASSERT_GE(team.tool.states.size(), static_cast<std::size_t>(n));
  ASSERT_GE(team.base.states.size(), static_cast<std::size_t>(n));
  ASSERT_EQ(team.cable.results.size(), static_cast<std::size_t>(n));
  ASSERT_EQ(team.tool.telemetry.size(), static_cast<std::size_t>(n));
  const bool dynamic = sc.base.mode == tc::BaseMode::kDynamic;
  for (std::int64_t k = 0; k < n; ++k) {
    const auto& r = ref[k];
    expect_state(team.tool.states[k], r.tool, "tool", k);
    expect_state(team.base.states[k], r.base, "base", k);
    const auto& c = team.cable.results[k];
    ASSERT_EQ(c.step, k);
    expect_bits(c.force_on_tool_n, r.cable.force_on_tool_n, "force_on_tool_n", k);
    expect_bits(c.force_on_base_n, r.cable.force_on_base_n, "force_on_base_n", k);
    ASSERT_EQ(c.nodes_m.size(), r.cable.nodes_m.size());
    for (std::size_t i = 0; i < c.nodes_m.size(); ++i) expect_bits(c.nodes_m[i], r.cable.nodes_m[i], "nodes_m", k);
    expect_telemetry(team.tool.telemetry[k], r.telemetry, k);
    if constexpr (std::is_same_v<D, tc::Spatial>) {
      ASSERT_EQ(team.base.telemetry.size(), static_cast<std::size_t>(n));
      const tc::BaseTelemetry3& b = team.base.telemetry[k];
      ASSERT_EQ(b.step, k);
      ASSERT_EQ(b.t_s, r.t_s) << k;
      ASSERT_EQ(b.actuation.thrust_n, dynamic ? r.base_telemetry.actuation.thrust_n : 0.0) << k;
      expect_bits(b.actuation.torque_nm, dynamic ? r.base_telemetry.actuation.torque_nm : tc::Vec3::Zero().eval(),
                  "base torque_nm", k);
    }
  }
  EXPECT_EQ(team.tool_link.finished_stats.dropped, 0u);
  EXPECT_EQ(team.base_link.finished_stats.dropped, 0u);
  EXPECT_EQ(team.cable_link.finished_stats.dropped, 0u);
  if (loss > 0.0) {
    EXPECT_GT(team.bus.base_state.lost() + team.bus.tool_state.lost() + team.bus.cable_state.lost(), 0u);
  }
}

tc::ControllerKind other_than(tc::ControllerKind k) {
  return k == tc::ControllerKind::kEhgo ? tc::ControllerKind::kStateFeedback : tc::ControllerKind::kEhgo;
}

TEST(SteppingShellPlanar, KinematicBaseLockstepThroughTheWireEqualsTheInProcessRunBitForBit) {
  expect_equals_in_process<tc::Planar>("paper.yaml", 3000, 0.0);
}

TEST(SteppingShellPlanar, TheScenariosOtherControllerEqualsTheInProcessRunToo) {
  expect_equals_in_process<tc::Planar>("paper.yaml", 2000, 0.0, other_than(scenario("paper.yaml").tool.controller));
}

TEST(SteppingShellPlanar, DynamicBaseLockstepThroughTheWireEqualsTheInProcessRunBitForBit) {
  expect_equals_in_process<tc::Planar>("dynamic_base.yaml", 3000, 0.0);
}

TEST(SteppingShellPlanar, LockstepUnderLossRecoversByResendsAndStaysExact) {
  expect_equals_in_process<tc::Planar>("dynamic_base.yaml", 1000, 0.05);
}

TEST(SteppingShell3d, KinematicBaseLockstepThroughTheWireEqualsTheInProcessRunBitForBit) {
  expect_equals_in_process<tc::Spatial>("paper3d.yaml", 3000, 0.0);
}

TEST(SteppingShell3d, TheScenariosOtherControllerEqualsTheInProcessRunToo) {
  expect_equals_in_process<tc::Spatial>("paper3d.yaml", 2000, 0.0, other_than(scenario("paper3d.yaml").tool.controller));
}

TEST(SteppingShell3d, DynamicBaseLockstepThroughTheWireEqualsTheInProcessRunBitForBit) {
  expect_equals_in_process<tc::Spatial>("dynamic_base3d.yaml", 3000, 0.0);
}

TEST(SteppingShell3d, LockstepUnderLossRecoversByResendsAndStaysExact) {
  expect_equals_in_process<tc::Spatial>("dynamic_base3d.yaml", 1000, 0.05);
}

TEST(SteppingShell3d, AVehicleState3IsCheckedByItsWireIdAgainstItsStream) {
  const td::SampleLimits lim = td::sample_limits(scenario("paper3d.yaml"));
  tc::VehicleSample3 s;
  s.vehicle = tc::VehicleId::kTool;
  tandem::msg::VehicleState3 m;
  td::to_msg(s, m);
  std::string why;
  EXPECT_EQ(td::check_received(m, td::from_msg(m), tc::VehicleId::kTool, lim, &why), td::Verdict::kOk) << why;
  // from_msg reads any non-zero id as the tool's: the wire id itself is what the stream checks.
  m.vehicle_id(7);
  EXPECT_EQ(td::check_received(m, td::from_msg(m), tc::VehicleId::kTool, lim, &why), td::Verdict::kBadId);
  EXPECT_EQ(why, "VehicleState3.vehicle_id = 7: this stream is 1");
  m.vehicle_id(1);
  EXPECT_EQ(td::check_received(m, td::from_msg(m), tc::VehicleId::kBase, lim, &why), td::Verdict::kBadId);
  // A bad field is named.
  m.vehicle_id(0);
  tandem::msg::Vec3 p;
  p.x(std::nan(""));
  m.p_m(p);
  EXPECT_EQ(td::check_received(m, td::from_msg(m), tc::VehicleId::kBase, lim, &why), td::Verdict::kNonFinite);
  EXPECT_NE(why.find("VehicleState3.p_m.x"), std::string::npos) << why;
}

TEST(SteppingShell3d, AFailedCableStepEndsTheRunOfTheVehiclesThatUseIt) {
  tc::CableSample3 c;
  EXPECT_EQ(td::use_error(c), "");
  c.status = tc::CableStatus::kTaut;
  EXPECT_EQ(td::use_error(c), "cable: taut");
}

}  // namespace
