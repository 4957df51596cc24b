// tool.controller_model.inertia_kgm2 in 3-D: the believed principal moments J^ reach the tool's controller
// (SpaceRunParams::controller()), and only its attitude law. Checked against the laws' structure, not against
// earlier output:
// - geometric SF law (Lee et al. 2010): tau = J^ alpha + Omega x J^ Omega, alpha = -K3 e_R - K4 e_Omega -
//   (Omega^ R^T R_d Omega_d - R^T R_d Omega_d') independent of J^ (k_R = K3 J^, k_Omega = K4 J^): alpha taken from
//   the exact model's torque predicts the believed model's for the same states;
// - EHGO, (10b): tau = J^ (K3 z1 + K4 z2^ + sigma_R^), its observer driven by -J^-1 tau, so J^ cancels in the
//   observer: for the same inputs the torque scales by J^ / J per body axis, sample after sample;
// - the translational law uses the believed mass only: thrust and commanded attitude are the exact model's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "scenario_text.hpp"
#include "tandem/core/attitude.hpp"
#include "tandem/core/controller3d.hpp"
#include "tandem/io/scenario_yaml.hpp"

namespace {

using namespace tandem;
using core::Vec3;

const Vec3 kBelieved(0.045, 0.036, 0.07);  // J^ / J = 1.5, 1.2, 1.4 (and within the triangle rule)

core::Controller3dParams controller_of(bool believed) {
  std::string text = test::scenario_text("paper3d.yaml");
  if (believed)
    text = test::replace_first(text, "controller: ehgo",
                               "controller: ehgo\n  controller_model: {inertia_kgm2: [0.045, 0.036, 0.07]}");
  return core::space_run_params(io::parse_scenario(text)).controller();
}

// Sample k of a sequence that turns and moves: off the reference, spinning, a goal that accelerates.
core::ControlInput3 input(int k) {
  core::ControlInput3 in;
  in.t_s = 0.001 * k;
  in.p_m = Vec3(5.0 + 0.01 * k, 0.2, -0.1 * k * 0.01);
  in.r_wb = core::so3_exp(Vec3(0.2 + 0.01 * k, -0.15, 0.4 - 0.02 * k));
  in.v_mps = Vec3(0.3, -0.2, 0.1);
  in.omega_radps = Vec3(1.5 - 0.1 * k, -2.0, 0.7 + 0.05 * k);
  in.catenary_tension_n = Vec3(3.0, 0.5, -4.0);
  in.desired.p_m = Vec3(5.5, 0.4, 0.3 + 0.01 * k);
  in.desired.v_mps = Vec3(0.2, 0.1, 0.0);
  in.desired.a_mps2 = Vec3(0.5 * k, -0.3, 0.2);
  in.yaw_rad = 0.2 + 0.03 * k;
  return in;
}

TEST(ModelError3d, TheBelievedInertiaIsWhatTheControllerIsGivenThePlantKeepsItsOwn) {
  const core::Controller3dParams exact = controller_of(false), wrong = controller_of(true);
  EXPECT_EQ(exact.inertia_kgm2, Vec3(0.03, 0.03, 0.05));
  EXPECT_EQ(wrong.inertia_kgm2, kBelieved);
  EXPECT_EQ(wrong.mass_kg, exact.mass_kg);
}

TEST(ModelError3d, GeometricLawTorqueIsTheBelievedInertiaTimesTheSameAngularAcceleration) {
  const core::Controller3dParams pa = controller_of(false), pb = controller_of(true);
  const Vec3& ja = pa.inertia_kgm2;
  const Vec3& jb = pb.inertia_kgm2;
  const auto a = core::make_controller3d(core::ControllerKind::kStateFeedback, pa);
  const auto b = core::make_controller3d(core::ControllerKind::kStateFeedback, pb);
  a->reset(input(0));
  b->reset(input(0));
  double worst = 0.0, moved = 0.0;
  for (int k = 1; k <= 5; ++k) {  // from the second sample on, Omega_d and Omega_d' are not zero
    const core::ControlInput3 in = input(k);
    const core::ControlOutput3 oa = a->update(in), ob = b->update(in);
    EXPECT_EQ(ob.thrust_n, oa.thrust_n) << k;
    EXPECT_EQ(ob.reference.r_d, oa.reference.r_d) << k;
    const Vec3& w = in.omega_radps;
    const Vec3 alpha = (oa.torque_nm - w.cross(ja.cwiseProduct(w))).cwiseQuotient(ja);
    const Vec3 predicted = jb.cwiseProduct(alpha) + w.cross(jb.cwiseProduct(w));
    worst = std::max(worst, (ob.torque_nm - predicted).lpNorm<Eigen::Infinity>() / ob.torque_nm.norm());
    moved = std::max(moved, (ob.torque_nm - oa.torque_nm).norm() / oa.torque_nm.norm());
  }
  std::printf("SF: believed-inertia torque against J^ alpha + Omega x J^ Omega: worst relative %.2e; differs from "
              "the exact model's by %.0f %%\n", worst, 100.0 * moved);
  EXPECT_LE(worst, 1e-12);
  EXPECT_GE(moved, 0.1);  // the identity is not met by an unchanged torque
}

TEST(ModelError3d, EhgoTorqueScalesByTheInertiaRatioPerBodyAxis) {
  const core::Controller3dParams pa = controller_of(false), pb = controller_of(true);
  const Vec3 ratio = pb.inertia_kgm2.cwiseQuotient(pa.inertia_kgm2);
  const auto a = core::make_controller3d(core::ControllerKind::kEhgo, pa);
  const auto b = core::make_controller3d(core::ControllerKind::kEhgo, pb);
  a->reset(input(0));
  b->reset(input(0));
  double worst = 0.0;
  for (int k = 1; k <= 50; ++k) {
    const core::ControlInput3 in = input(k % 7);
    const core::ControlOutput3 oa = a->update(in), ob = b->update(in);
    EXPECT_EQ(ob.thrust_n, oa.thrust_n) << k;
    const Vec3 predicted = ratio.cwiseProduct(oa.torque_nm);
    worst = std::max(worst, (ob.torque_nm - predicted).lpNorm<Eigen::Infinity>() / ob.torque_nm.norm());
  }
  std::printf("EHGO: believed-inertia torque against (J^/J) tau over 50 samples: worst relative %.2e\n", worst);
  EXPECT_LE(worst, 1e-12);
}

}  // namespace
