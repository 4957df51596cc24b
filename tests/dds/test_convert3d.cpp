// The 3-D types of the DDS layer without a participant: core -> msg -> core keeps every double's bits, and
// each refusal of a received 3-D sample names its field.
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "tandem/dds/convert.hpp"
#include "tandem/dds/validate.hpp"

namespace td = tandem::dds;
namespace core = tandem::core;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

::testing::AssertionResult same_bits(const core::Vec3& a, const core::Vec3& b) {
  for (int i = 0; i < 3; ++i)
    if (!same_bits(a[i], b[i])) return ::testing::AssertionFailure() << "component " << i << " differs";
  return ::testing::AssertionSuccess();
}

constexpr double kPeriod = 0.001;

// Values that a lossy conversion would change: subnormals, odd last bits, negative zero.
core::VehicleSample3 vehicle3(std::int64_t k, core::VehicleId id) {
  core::VehicleSample3 s;
  s.step = k;
  s.t_s = core::SimClock{kPeriod}.t_of(k);
  s.vehicle = id;
  s.p_m = core::Vec3(5.0 + 1e-15, -0.0, std::nextafter(2.0, 3.0));
  s.v_mps = core::Vec3(1e-310, -1.0 / 3.0, 0.1);
  s.q_wb = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, core::Vec3(1.0, 2.0, -0.5).normalized()));
  s.omega_radps = core::Vec3(0.7, -1e-300, 3.0);
  return s;
}

core::CableSample3 cable3(int nodes) {
  core::CableSample3 c;
  c.step = 42;
  c.t_s = core::SimClock{kPeriod}.t_of(42);
  c.force_on_base_n = core::Vec3(9.6, -0.0, -40.1);
  c.force_on_tool_n = core::Vec3(-9.6, 1.0 / 7.0, -8.9);
  c.status = core::CableStatus::kTaut;
  for (int i = 0; i < nodes; ++i) c.nodes_m.emplace_back(0.5 * i, 1e-17 * i, -0.1 * i * i);
  return c;
}

td::SampleLimits limits() {
  td::SampleLimits l;
  l.period_s = kPeriod;
  return l;
}

// The refusal's verdict and that its reason starts with the field.
void expect_refused(td::Verdict got, const std::string& why, td::Verdict verdict, const std::string& field) {
  EXPECT_EQ(got, verdict) << why;
  EXPECT_EQ(why.rfind(field, 0), 0u) << "reason '" << why << "' does not start with " << field;
}

}  // namespace

TEST(Convert3d, VehicleState3RoundTripIsBitExact) {
  for (const core::VehicleId id : {core::VehicleId::kBase, core::VehicleId::kTool}) {
    const core::VehicleSample3 in = vehicle3(1234, id);
    tandem::msg::VehicleState3 m;
    td::to_msg(in, m);
    EXPECT_EQ(m.vehicle_id(), static_cast<std::uint8_t>(id));
    const core::VehicleSample3 out = td::from_msg(m);
    EXPECT_EQ(out.vehicle, id);
    EXPECT_EQ(out.step, in.step);
    EXPECT_TRUE(same_bits(out.t_s, in.t_s));
    EXPECT_TRUE(same_bits(out.p_m, in.p_m));
    EXPECT_TRUE(same_bits(out.v_mps, in.v_mps));
    EXPECT_TRUE(same_bits(out.omega_radps, in.omega_radps));
    for (int i = 0; i < 4; ++i) EXPECT_TRUE(same_bits(out.q_wb.coeffs()[i], in.q_wb.coeffs()[i])) << i;
    EXPECT_TRUE(same_bits(m.q_wb().w(), in.q_wb.w()));  // the wire's w is the quaternion's w, not Eigen's coeffs()[0]
  }
}

TEST(Convert3d, CableState3RoundTripIsBitExact) {
  const core::CableSample3 in = cable3(11);
  tandem::msg::CableState3 m;
  td::to_msg(in, m);
  core::CableSample3 out;
  td::from_msg(m, out);
  EXPECT_EQ(out.step, in.step);
  EXPECT_TRUE(same_bits(out.t_s, in.t_s));
  EXPECT_EQ(out.status, core::CableStatus::kTaut);
  EXPECT_TRUE(same_bits(out.force_on_base_n, in.force_on_base_n));
  EXPECT_TRUE(same_bits(out.force_on_tool_n, in.force_on_tool_n));
  ASSERT_EQ(out.nodes_m.size(), in.nodes_m.size());
  for (std::size_t i = 0; i < in.nodes_m.size(); ++i) EXPECT_TRUE(same_bits(out.nodes_m[i], in.nodes_m[i])) << i;
}

TEST(Convert3d, CableState3SendsAtMostTheBound) {
  tandem::msg::CableState3 m;
  td::to_msg(cable3(static_cast<int>(td::kMaxCableNodes) + 3), m);
  EXPECT_EQ(m.nodes_m().size(), td::kMaxCableNodes);
}

TEST(Convert3d, TelemetryRoundTripIsBitExact) {
  core::ToolTelemetry3 in;
  in.step = 9;
  in.t_s = core::SimClock{kPeriod}.t_of(9);
  in.p_desired_m = core::Vec3(5.0, 1e-320, -3.0);
  in.yaw_reference_rad = -1.0 / 3.0;
  in.actuation.thrust_n = std::nextafter(19.62, 0.0);
  in.actuation.torque_nm = core::Vec3(1e-3, -0.0, 2e-7);
  in.actuation.tilt_clamped = true;
  in.actuation.saturation.torque = true;
  in.sigma_true_mps2 = core::Vec3(0.1, 0.2, 0.3);
  in.sigma_hat_mps2 = core::Vec3(-0.1, 1.0 / 9.0, 0.0);
  in.velocity_error_hat_mps = core::Vec3(1.0 / 7.0, -0.0, 2e-300);
  in.catenary_tension_n = core::Vec3(-9.6, 0.0, 8.9);
  in.catenary_status = core::CatenaryStatus::kTaut;
  tandem::msg::ToolTelemetry3 m;
  td::to_msg(in, m);
  const core::ToolTelemetry3 out = td::from_msg(m);
  EXPECT_EQ(out.step, in.step);
  EXPECT_TRUE(same_bits(out.t_s, in.t_s));
  EXPECT_TRUE(same_bits(out.p_desired_m, in.p_desired_m));
  EXPECT_TRUE(same_bits(out.yaw_reference_rad, in.yaw_reference_rad));
  EXPECT_TRUE(same_bits(out.actuation.thrust_n, in.actuation.thrust_n));
  EXPECT_TRUE(same_bits(out.actuation.torque_nm, in.actuation.torque_nm));
  EXPECT_TRUE(out.actuation.tilt_clamped);
  EXPECT_FALSE(out.actuation.saturation.thrust);
  EXPECT_TRUE(out.actuation.saturation.torque);
  EXPECT_TRUE(same_bits(out.sigma_true_mps2, in.sigma_true_mps2));
  EXPECT_TRUE(same_bits(out.sigma_hat_mps2, in.sigma_hat_mps2));
  EXPECT_TRUE(same_bits(out.velocity_error_hat_mps, in.velocity_error_hat_mps));
  EXPECT_TRUE(same_bits(out.catenary_tension_n, in.catenary_tension_n));
  EXPECT_EQ(out.catenary_status, core::CatenaryStatus::kTaut);

  core::BaseTelemetry3 b;
  b.step = 3;
  b.t_s = core::SimClock{kPeriod}.t_of(3);
  b.actuation = in.actuation;
  b.actuation.saturation.thrust = true;
  tandem::msg::BaseTelemetry3 bm;
  td::to_msg(b, bm);
  const core::BaseTelemetry3 bout = td::from_msg(bm);
  EXPECT_EQ(bout.step, 3);
  EXPECT_TRUE(same_bits(bout.t_s, b.t_s));
  EXPECT_TRUE(same_bits(bout.actuation.thrust_n, b.actuation.thrust_n));
  EXPECT_TRUE(same_bits(bout.actuation.torque_nm, b.actuation.torque_nm));
  EXPECT_TRUE(bout.actuation.saturation.thrust);
  EXPECT_TRUE(bout.actuation.saturation.torque);
}

TEST(Validate3d, GoodSamplesPass) {
  std::string why;
  EXPECT_EQ(td::check(vehicle3(5, core::VehicleId::kTool), core::VehicleId::kTool, limits(), &why), td::Verdict::kOk)
      << why;
  core::CableSample3 c = cable3(11);
  EXPECT_EQ(td::check(c, limits(), &why), td::Verdict::kOk) << why;
  EXPECT_TRUE(why.empty());
}

TEST(Validate3d, VehicleRefusalsNameTheField) {
  const td::SampleLimits lim = limits();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::string why;
  expect_refused(td::check(vehicle3(5, core::VehicleId::kBase), core::VehicleId::kTool, lim, &why), why,
                 td::Verdict::kBadId, "VehicleState3.vehicle_id");

  core::VehicleSample3 s = vehicle3(5, core::VehicleId::kTool);
  s.p_m.z() = nan;
  expect_refused(td::check(s, core::VehicleId::kTool, lim, &why), why, td::Verdict::kNonFinite, "VehicleState3.p_m.z");
  s = vehicle3(5, core::VehicleId::kTool);
  s.v_mps.x() = std::numeric_limits<double>::infinity();
  expect_refused(td::check(s, core::VehicleId::kTool, lim, &why), why, td::Verdict::kNonFinite, "VehicleState3.v_mps.x");
  s = vehicle3(5, core::VehicleId::kTool);
  s.omega_radps.y() = 2.0 * lim.max_abs_rate_radps;
  expect_refused(td::check(s, core::VehicleId::kTool, lim, &why), why, td::Verdict::kOutOfRange,
                 "VehicleState3.omega_radps.y");
  s = vehicle3(5, core::VehicleId::kTool);
  s.q_wb.w() = nan;
  expect_refused(td::check(s, core::VehicleId::kTool, lim, &why), why, td::Verdict::kNonFinite, "VehicleState3.q_wb.w");
  s = vehicle3(5, core::VehicleId::kTool);
  s.q_wb.coeffs() *= 1.0 + 10.0 * lim.unit_quaternion_tolerance;
  expect_refused(td::check(s, core::VehicleId::kTool, lim, &why), why, td::Verdict::kOutOfRange, "VehicleState3.q_wb");
  EXPECT_NE(why.find("unit quaternion"), std::string::npos) << why;
  s = vehicle3(5, core::VehicleId::kTool);
  s.q_wb.coeffs() *= 1.0 + 0.1 * lim.unit_quaternion_tolerance;  // within the tolerance
  EXPECT_EQ(td::check(s, core::VehicleId::kTool, lim, &why), td::Verdict::kOk) << why;

  s = vehicle3(5, core::VehicleId::kTool);
  s.step = -1;
  expect_refused(td::check(s, core::VehicleId::kTool, lim, &why), why, td::Verdict::kBadTime, "VehicleState3.step");
  s = vehicle3(5, core::VehicleId::kTool);
  s.t_s += 1e-4;
  expect_refused(td::check(s, core::VehicleId::kTool, lim, &why), why, td::Verdict::kBadTime, "VehicleState3.t_s");
}

TEST(Validate3d, CableRefusalsNameTheField) {
  const td::SampleLimits lim = limits();
  std::string why;
  core::CableSample3 c = cable3(11);
  c.force_on_tool_n.y() = std::numeric_limits<double>::quiet_NaN();
  expect_refused(td::check(c, lim, &why), why, td::Verdict::kNonFinite, "CableState3.force_on_tool_n.y");
  c = cable3(11);
  c.force_on_base_n.z() = -2.0 * lim.max_abs_force_n;
  expect_refused(td::check(c, lim, &why), why, td::Verdict::kOutOfRange, "CableState3.force_on_base_n.z");
  c = cable3(11);
  c.nodes_m[3].x() = std::numeric_limits<double>::infinity();
  expect_refused(td::check(c, lim, &why), why, td::Verdict::kNonFinite, "CableState3.nodes_m[3].x");
  c = cable3(11);
  c.nodes_m[10].z() = 2.0 * lim.max_abs_position_m;
  expect_refused(td::check(c, lim, &why), why, td::Verdict::kOutOfRange, "CableState3.nodes_m[10].z");
  c = cable3(static_cast<int>(lim.max_cable_nodes) + 1);
  expect_refused(td::check(c, lim, &why), why, td::Verdict::kOutOfRange, "CableState3.nodes_m");
  c = cable3(11);
  c.t_s = -c.t_s;
  expect_refused(td::check(c, lim, &why), why, td::Verdict::kBadTime, "CableState3.t_s");
}

TEST(Validate3d, TelemetryChecksItsTimeStamp) {
  const td::SampleLimits lim = limits();
  std::string why;
  core::ToolTelemetry3 t;
  t.step = 4;
  t.t_s = core::SimClock{kPeriod}.t_of(4);
  t.sigma_hat_mps2.x() = std::numeric_limits<double>::quiet_NaN();  // recorded, not refused
  EXPECT_EQ(td::check(t, lim, &why), td::Verdict::kOk) << why;
  t.t_s = std::numeric_limits<double>::infinity();
  expect_refused(td::check(t, lim, &why), why, td::Verdict::kNonFinite, "ToolTelemetry3.t_s");
  core::BaseTelemetry3 b;
  b.step = -2;
  expect_refused(td::check(b, lim, &why), why, td::Verdict::kBadTime, "BaseTelemetry3.step");
}
