// The paper's scenario carried to 3-D, closed in one process by direct calls: the tool's 3-D controller and
// rigid body, the 3-D lumped-mass cable and the kinematic base, in the planar runner's order (cable forces
// of step k from the states of step k, then the tool's control and plant over the period, then the base).
// paper3d: the paper's cable and gains, the tool from (5, 0, 0) to (7, 1.5, 2) in 5 s holding to 10 s, the
// base disturbed by 0.1 sin t in x, y and z; actuator bounds 60 N, 2 N m.
// Checked: the EHGO tracks within 2 cm RMS and beats state feedback at least 5x, with no saturation; a run
// in the x-z plane keeps every y exactly 0.0; the scenario turned about z gives the turned results.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "tandem/core/base3d.hpp"
#include "tandem/core/cable.hpp"
#include "tandem/core/catenary.hpp"
#include "tandem/core/controller3d.hpp"
#include "tandem/core/guard3d.hpp"
#include "tandem/core/rigid_body.hpp"
#include "tandem/io/scenario_yaml.hpp"
#include "tandem/sim/lockstep.hpp"

using namespace tandem::core;

namespace {

struct Case {
  CableParams cable{};
  RigidBodyParams tool{};
  Controller3dParams control{};
  double max_distance_m{9.5};
  Vec3 tool_start_m{5.0, 0.0, 0.0};
  Vec3 goal_m{7.0, 1.5, 2.0};
  double move_s{5.0};
  double duration_s{10.0};
  Vec3 hover_m{Vec3::Zero()};
  Vec3 disturbance_amplitude_m{0.1, 0.1, 0.1};  // 0.1 sin t per axis
  double yaw_rad{0.0};
};

Case paper3d() {
  Case c;
  c.cable.length_m = 10.0;
  c.cable.lambda_kgpm = 0.5;
  c.cable.segments = 10;
  c.cable.axial_stiffness_n = 1e5;
  c.cable.damping_ratio = 0.5;
  c.tool.mass_kg = 1.5;
  c.tool.inertia_kgm2 = Vec3(0.03, 0.03, 0.05);
  c.tool.max_thrust_n = 60.0;
  c.tool.max_torque_nm = 2.0;
  c.control.mass_kg = c.tool.mass_kg;
  c.control.inertia_kgm2 = c.tool.inertia_kgm2;
  c.control.period_s = 0.001;
  c.control.max_tilt_rad = M_PI / 2.0 - 0.2;
  c.control.gains = TrackingGains{4.0, 4.0, 400.0, 40.0};
  c.control.ehgo.epsilon_s = 0.01;
  return c;
}

// The same scenario turned about z by `a`: positions, the disturbance's displacement and the yaw.
Case turned(Case c, double a) {
  const Mat3 r = rotation_z(a);
  c.tool_start_m = r * c.tool_start_m;
  c.goal_m = r * c.goal_m;
  c.hover_m = r * c.hover_m;
  c.disturbance_amplitude_m = r * c.disturbance_amplitude_m;
  c.yaw_rad += a;
  return c;
}

struct Result {
  bool ok{false};
  long long steps{0};
  double rms_m{0.0}, rms_5_10_m{0.0}, final_m{0.0};
  double max_thrust_n{0.0}, max_torque_nm{0.0};
  bool saturated{false}, tilt_clamped{false};
  long long nonzero_y{0};          // y components (bodies, cable) and off-plane attitude entries != 0
  std::vector<Vec3> trace;         // per step: tool, base, every cable node
};

Result run(const Case& c, ControllerKind kind) {
  Result res;
  SpatialDisturbance d;
  for (int i = 0; i < 3; ++i) {
    AxisDisturbance& ax = d.axis[static_cast<std::size_t>(i)];
    if (c.disturbance_amplitude_m[i] == 0.0) continue;
    ax.kind = DisturbanceKind::kSinusoid;
    ax.amplitude = c.disturbance_amplitude_m[i];
    ax.angular_frequency_radps = 1.0;
  }
  const KinematicBase3d base(c.hover_m, d);
  LumpedMassCable3 cable(c.cable);
  CatenaryParams cat_p;
  cat_p.length_m = c.cable.length_m;
  cat_p.lambda_kgpm = c.cable.lambda_kgpm;
  cat_p.g_mps2 = c.cable.g_mps2;

  const RigidBodyState base0 = base.state_at(0.0);
  GuardContext3 guard;
  guard.base_m = base0.p_m;
  guard.catenary = cat_p;
  guard.mass_kg = c.control.mass_kg;
  guard.g_mps2 = c.control.g_mps2;
  guard.max_distance_m = c.max_distance_m;
  guard.max_tilt_rad = c.control.max_tilt_rad;
  Trajectory3 plan;
  EXPECT_EQ(check_guard3d(Trajectory3(c.tool_start_m), {Waypoint3{c.goal_m, c.move_s}}, 0.0, guard, &plan), "");
  if (cable.init_static(base0.p_m, c.tool_start_m) != CableStatus::kOk) return res;

  const auto controller = make_controller3d(kind, c.control);
  RigidBodyState tool;
  tool.p_m = c.tool_start_m;
  Vec3 tension = Vec3::Zero();
  const auto input = [&](double t, const Vec3& p_base) {
    ControlInput3 in;
    in.t_s = t;
    in.p_m = tool.p_m;
    in.r_wb = tool.r_wb;
    in.v_mps = tool.v_mps;
    in.omega_radps = tool.omega_radps;
    in.desired = plan.evaluate(t);
    in.yaw_rad = c.yaw_rad;
    const CatenaryResult3 cat = solve_catenary(p_base, tool.p_m, cat_p);
    if (cat.status == CatenaryStatus::kOk) tension = -cat.force_on_tool_n;  // else hold the last valid one
    in.catenary_tension_n = tension;
    return in;
  };
  // Trim: at rest with R = R_d of the initial configuration.
  ControlInput3 in0 = input(0.0, base0.p_m);
  tool.r_wb = commanded_attitude(commanded_force(c.control, in0, Vec3::Zero(), Vec3::Zero()), c.yaw_rad,
                                 c.control.max_tilt_rad);
  in0.r_wb = tool.r_wb;
  controller->reset(in0);

  const double T = c.control.period_s;
  const long long n = std::llround(c.duration_s / T);
  double sum_sq = 0.0, sum_sq_window = 0.0;
  long long n_window = 0;
  const auto count_y = [&](const Vec3& v) { res.nonzero_y += v.y() != 0.0; };
  for (long long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * T;
    const RigidBodyState b = base.state_at(t);
    const CableOutput3 f = cable.step(CableEnds3{b.p_m, b.v_mps, tool.p_m, tool.v_mps}, T);
    if (f.status != CableStatus::kOk) return res;
    const ControlInput3 in = input(t, b.p_m);
    const ControlOutput3 u = controller->update(in);
    const double e2 = (in.desired.p_m - tool.p_m).squaredNorm();
    sum_sq += e2;
    if (t >= 5.0 && t <= 10.0) {
      sum_sq_window += e2;
      ++n_window;
    }
    res.final_m = std::sqrt(e2);
    res.max_thrust_n = std::max(res.max_thrust_n, u.thrust_n);
    res.max_torque_nm = std::max(res.max_torque_nm, u.torque_nm.cwiseAbs().maxCoeff());
    res.tilt_clamped = res.tilt_clamped || u.tilt_clamped;
    res.trace.push_back(tool.p_m);
    res.trace.push_back(b.p_m);
    for (const Vec3& q : cable.nodes_m()) res.trace.push_back(q);
    for (const Vec3& v : {tool.p_m, tool.v_mps, b.p_m, b.v_mps, f.force_on_tool_n, f.force_on_base_n,
                          in.catenary_tension_n, u.force_n, u.sigma_hat_mps2})
      count_y(v);
    for (std::size_t i = 0; i < cable.nodes_m().size(); ++i) {
      count_y(cable.nodes_m()[i]);
      count_y(cable.velocities_mps()[i]);
    }
    // In the plane the tool pitches about y only.
    res.nonzero_y += (tool.r_wb(0, 1) != 0.0) + (tool.r_wb(1, 0) != 0.0) + (tool.r_wb(1, 2) != 0.0) +
                     (tool.r_wb(2, 1) != 0.0) + (tool.omega_radps.x() != 0.0) + (tool.omega_radps.z() != 0.0) +
                     (u.torque_nm.x() != 0.0) + (u.torque_nm.z() != 0.0);
    RigidBodyInput cmd;
    cmd.thrust_n = u.thrust_n;
    cmd.torque_nm = u.torque_nm;
    cmd.external_force_n = f.force_on_tool_n;
    const auto [next, sat] = step_rigid_body(c.tool, tool, cmd, T);
    tool = next;
    res.saturated = res.saturated || sat.any();
    if (!tool.p_m.allFinite()) return res;
    ++res.steps;
  }
  res.rms_m = std::sqrt(sum_sq / static_cast<double>(n));
  res.rms_5_10_m = n_window ? std::sqrt(sum_sq_window / static_cast<double>(n_window)) : 0.0;
  res.ok = true;
  return res;
}

}  // namespace

TEST(Paper3d, EhgoTracksWithinTwoCentimetresAndBeatsStateFeedbackFivefoldUnsaturated) {
  const Case c = paper3d();
  const Result sf = run(c, ControllerKind::kStateFeedback);
  const Result eh = run(c, ControllerKind::kEhgo);
  ASSERT_TRUE(sf.ok);
  ASSERT_TRUE(eh.ok);
  EXPECT_EQ(eh.steps, 10000);
  std::printf("paper3d SF   rms %.5f m (5-10 s %.5f) final %.5f m, max thrust %.2f N, max |torque| %.4f N m\n",
              sf.rms_m, sf.rms_5_10_m, sf.final_m, sf.max_thrust_n, sf.max_torque_nm);
  std::printf("paper3d EHGO rms %.5f m (5-10 s %.5f) final %.5f m, max thrust %.2f N, max |torque| %.4f N m | "
              "SF/EHGO %.2f\n",
              eh.rms_m, eh.rms_5_10_m, eh.final_m, eh.max_thrust_n, eh.max_torque_nm, sf.rms_m / eh.rms_m);
  EXPECT_LE(eh.rms_m, 0.02);
  EXPECT_GE(sf.rms_m / eh.rms_m, 5.0);
  EXPECT_LT(eh.final_m, 0.05);
  for (const Result* r : {&sf, &eh}) {
    EXPECT_FALSE(r->saturated);
    EXPECT_FALSE(r->tilt_clamped);
    EXPECT_LE(r->max_thrust_n, 60.0);
    EXPECT_LE(r->max_torque_nm, 2.0);
  }
}

TEST(Paper3d, MotionInTheXzPlaneKeepsEveryYExactlyZero) {
  Case c = paper3d();
  c.goal_m = Vec3(7.0, 0.0, 2.0);
  c.disturbance_amplitude_m = Vec3(0.1, 0.0, 0.1);
  for (const ControllerKind k : {ControllerKind::kStateFeedback, ControllerKind::kEhgo}) {
    const Result r = run(c, k);
    ASSERT_TRUE(r.ok) << to_string(k);
    EXPECT_EQ(r.nonzero_y, 0) << to_string(k);
    std::printf("x-z plane %s: rms %.5f m, non-zero y values %lld\n", to_string(k), r.rms_m, r.nonzero_y);
  }
  // The count can fail: the paper3d run (goal 1.5 m in y) has non-zero y everywhere.
  EXPECT_GT(run(paper3d(), ControllerKind::kEhgo).nonzero_y, 10000);
}

TEST(Paper3d, TurnedAboutZGivesTheTurnedResults) {
  const Case c = paper3d();
  for (const ControllerKind k : {ControllerKind::kStateFeedback, ControllerKind::kEhgo}) {
    const Result ref = run(c, k);
    ASSERT_TRUE(ref.ok);
    for (const double a : {0.7, M_PI / 2.0, 2.5, -1.2}) {
      const Result r = run(turned(c, a), k);
      ASSERT_TRUE(r.ok) << a;
      ASSERT_EQ(r.trace.size(), ref.trace.size());
      const Mat3 rz = rotation_z(a);
      double worst = 0.0;
      for (std::size_t i = 0; i < r.trace.size(); ++i) worst = std::max(worst, (r.trace[i] - rz * ref.trace[i]).norm());
      std::printf("turned by %+.4f rad (%s): worst difference from the turned run %.2e m (tool, base, 11 nodes, "
                  "10000 steps)\n", a, to_string(k), worst);
      EXPECT_LE(worst, 1e-7) << a;
      EXPECT_NEAR(r.rms_m, ref.rms_m, 1e-9) << a;
    }
  }
}

TEST(Paper3d, InTheXzPlaneItFliesThePlanarPaperRun) {
  // The planar paper.yaml run (planar y <-> 3-D z) and the 3-D run restricted to the x-z plane share the
  // cable, the gains and the references; the attitude laws differ only at second order in the attitude
  // error (sin vs angle: the error stays ~1e-4 rad) and the tool's J_yy is the planar I: the paths coincide.
  const Scenario planar = tandem::io::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/deploy/scenarios/paper.yaml");
  Case c = paper3d();
  c.goal_m = Vec3(7.0, 0.0, 2.0);
  c.disturbance_amplitude_m = Vec3(0.1, 0.0, 0.1);
  for (const ControllerKind k : {ControllerKind::kStateFeedback, ControllerKind::kEhgo}) {
    std::vector<Vec2> path;
    tandem::sim::run_in_process<Planar>(planar, k, [&](const StepRecord& r) { path.push_back(r.tool.p_m); });
    const Result r = run(c, k);
    ASSERT_TRUE(r.ok);
    ASSERT_EQ(path.size() * 13, r.trace.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < path.size(); ++i) {
      const Vec3& q = r.trace[13 * i];
      worst = std::max(worst, std::hypot(q.x() - path[i].x(), q.z() - path[i].y()));
    }
    std::printf("x-z plane %s vs planar paper run: worst tool position difference %.2e m\n", to_string(k), worst);
    EXPECT_LT(worst, 1e-9) << to_string(k);  // measured 9e-14 (SF) and 7e-12 m (EHGO)
  }
}
