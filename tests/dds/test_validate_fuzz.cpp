// Property / fuzz tests of the network-input layer: random bytes through the generated deserialisers,
// and random field values through the validators. Nothing may crash, and whatever a validator lets
// through must be finite and within the limits (the physics only ever sees such samples).
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "tandem/dds/convert.hpp"
#include "tandem/dds/safe_type.hpp"
#include "tandem/dds/validate.hpp"

namespace td = tandem::dds;
namespace core = tandem::core;
using eprosima::fastrtps::rtps::SerializedPayload_t;

namespace {

constexpr int kCases = 20000;

// A double that is often special: NaN, +-Inf, huge, tiny, negative zero, or an ordinary value.
double wild(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> pick(0, 9);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  switch (pick(rng)) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return std::numeric_limits<double>::infinity();
    case 2: return -std::numeric_limits<double>::infinity();
    case 3: return std::ldexp(u(rng), 1000);
    case 4: return std::ldexp(u(rng), -1070);
    case 5: return -0.0;
    default: return u(rng);
  }
}

// Random payloads, with a valid CDR encapsulation header most of the time so the body is parsed.
template <class PubSubType, class Msg>
void fuzz_bytes(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  td::SafeType<PubSubType> type;  // what every topic registers
  Msg msg;
  SerializedPayload_t payload(4096);
  std::uniform_int_distribution<int> len(0, 4000), byte(0, 255);
  int parsed = 0;
  for (int i = 0; i < kCases; ++i) {
    const int n = len(rng);
    for (int j = 0; j < n; ++j) payload.data[j] = static_cast<unsigned char>(byte(rng));
    if (n >= 4 && (i % 4) != 0) {
      payload.data[0] = 0x00;
      payload.data[1] = 0x01;  // CDR little endian
      payload.data[2] = payload.data[3] = 0x00;
    }
    payload.length = static_cast<std::uint32_t>(n);
    payload.pos = 0;
    if (type.deserialize(&payload, &msg)) ++parsed;
  }
  (void)parsed;  // types with sequences rarely parse from random bytes; fixed-size ones: see below
  EXPECT_GT(type.rejected(), 0u) << "no payload made the generated code throw: the wrapper was not exercised";
}

}  // namespace

TEST(FuzzBytes, GeneratedDeserialiserThrowsOnABadHeaderSoTopicsUseSafeType) {
  tandem::msg::VehicleStatePubSubType raw;
  td::SafeType<tandem::msg::VehicleStatePubSubType> safe;
  tandem::msg::VehicleState msg;
  SerializedPayload_t payload(64);
  for (int i = 0; i < 64; ++i) payload.data[i] = 0xff;
  payload.length = 64;
  EXPECT_ANY_THROW(raw.deserialize(&payload, &msg));
  payload.pos = 0;
  EXPECT_FALSE(safe.deserialize(&payload, &msg));
  EXPECT_EQ(safe.rejected(), 1u);
}

TEST(FuzzBytes, DeserialisersNeverCrashOnRandomPayloads) {
  fuzz_bytes<tandem::msg::VehicleStatePubSubType, tandem::msg::VehicleState>(1);
  fuzz_bytes<tandem::msg::CableStatePubSubType, tandem::msg::CableState>(2);
  fuzz_bytes<tandem::msg::ToolTelemetryPubSubType, tandem::msg::ToolTelemetry>(3);
  fuzz_bytes<tandem::msg::TrajectoryCommandPubSubType, tandem::msg::TrajectoryCommand>(4);
  fuzz_bytes<tandem::msg::DisturbanceCommandPubSubType, tandem::msg::DisturbanceCommand>(5);
  SUCCEED();
}

TEST(FuzzBytes, RandomVehicleStatesThatPassAreSafe) {
  // Bytes -> message -> core sample -> validator: anything accepted is finite and in range.
  std::mt19937_64 rng(11);
  tandem::msg::VehicleStatePubSubType type;
  tandem::msg::VehicleState msg;
  SerializedPayload_t payload(256);
  const td::SampleLimits lim;
  std::uniform_int_distribution<int> byte(0, 255);
  int deserialised = 0, accepted = 0;
  for (int i = 0; i < kCases; ++i) {
    payload.data[0] = 0x00;
    payload.data[1] = 0x01;
    payload.data[2] = payload.data[3] = 0x00;
    for (int j = 4; j < 128; ++j) payload.data[j] = static_cast<unsigned char>(byte(rng));
    payload.length = 128;
    payload.pos = 0;
    if (!type.deserialize(&payload, &msg)) continue;
    ++deserialised;
    const core::VehicleSample s = td::from_msg(msg);
    if (td::check(s, s.vehicle, lim) != td::Verdict::kOk) continue;
    ++accepted;
    EXPECT_TRUE(s.p_m.allFinite() && s.v_mps.allFinite() && std::isfinite(s.beta_rad) && std::isfinite(s.omega_radps));
    EXPECT_LE(s.p_m.cwiseAbs().maxCoeff(), lim.max_abs_position_m);
  }
  EXPECT_GT(deserialised, kCases / 2);
  // Random bytes almost never form a consistent (step, t_s) pair: the time check rejects them.
  EXPECT_LT(accepted, deserialised / 100 + 1);
}

TEST(FuzzFields, VehicleValidatorAcceptsExactlyTheFiniteInRangeSamples) {
  std::mt19937_64 rng(7);
  const td::SampleLimits lim;
  std::uniform_int_distribution<std::int64_t> step(-5, 1000000);
  int ok = 0, bad = 0;
  for (int i = 0; i < kCases; ++i) {
    core::VehicleSample s;
    s.step = step(rng);
    s.t_s = (i % 5 == 0) ? wild(rng) : static_cast<double>(s.step) * lim.period_s;
    s.vehicle = core::VehicleId::kTool;
    s.p_m = core::Vec2(wild(rng), wild(rng));
    s.v_mps = core::Vec2(wild(rng), wild(rng));
    s.beta_rad = wild(rng);
    s.omega_radps = wild(rng);
    const bool finite = s.p_m.allFinite() && s.v_mps.allFinite() && std::isfinite(s.beta_rad) &&
                        std::isfinite(s.omega_radps) && std::isfinite(s.t_s);
    const bool in_range = finite && s.p_m.cwiseAbs().maxCoeff() <= lim.max_abs_position_m &&
                          s.v_mps.cwiseAbs().maxCoeff() <= lim.max_abs_velocity_mps &&
                          std::abs(s.beta_rad) <= lim.max_abs_angle_rad && std::abs(s.omega_radps) <= lim.max_abs_rate_radps;
    const bool time_ok = s.step >= 0 && std::isfinite(s.t_s) &&
                         std::abs(s.t_s - static_cast<double>(s.step) * lim.period_s) <= 1e-9 * (1.0 + std::abs(s.t_s));
    const td::Verdict v = td::check(s, core::VehicleId::kTool, lim);
    if (v == td::Verdict::kOk) {
      ++ok;
      EXPECT_TRUE(in_range && time_ok) << "accepted a bad sample, case " << i;
    } else {
      ++bad;
      EXPECT_FALSE(in_range && time_ok) << "dropped a good sample (" << td::to_string(v) << "), case " << i;
    }
    // A sample for the other vehicle is never accepted on this stream.
    EXPECT_NE(td::check(s, core::VehicleId::kBase, lim), td::Verdict::kOk);
  }
  EXPECT_GT(ok, 100);
  EXPECT_GT(bad, 100);
}

TEST(FuzzFields, CableValidatorNeverPassesNonFiniteForcesOrNodes) {
  std::mt19937_64 rng(9);
  const td::SampleLimits lim;
  std::uniform_int_distribution<int> nodes(0, 300);
  int ok = 0;
  for (int i = 0; i < kCases / 4; ++i) {
    core::CableSample c;
    c.step = i;
    c.t_s = static_cast<double>(i) * lim.period_s;
    c.force_on_base_n = core::Vec2(wild(rng), wild(rng));
    c.force_on_tool_n = core::Vec2(wild(rng), wild(rng));
    const int n = nodes(rng);
    for (int j = 0; j < n; ++j) c.nodes_m.emplace_back(j % 7 == 0 ? wild(rng) : 0.1 * j, -0.2 * j);
    if (td::check(c, lim) != td::Verdict::kOk) continue;
    ++ok;
    EXPECT_TRUE(c.force_on_base_n.allFinite() && c.force_on_tool_n.allFinite());
    EXPECT_LE(c.force_on_tool_n.cwiseAbs().maxCoeff(), lim.max_abs_force_n);
    EXPECT_LE(c.nodes_m.size(), lim.max_cable_nodes);
    for (const auto& p : c.nodes_m) EXPECT_TRUE(p.allFinite());
  }
  EXPECT_GT(ok, 10);
}

TEST(FuzzFields, CommandsWithWildValuesAreRefusedWithAReason) {
  std::mt19937_64 rng(5);
  const td::SampleLimits lim;
  for (int i = 0; i < kCases / 4; ++i) {
    core::TrajectoryCommand t;
    t.command_id = static_cast<std::uint64_t>(i + 1);
    t.waypoints.push_back({core::Vec2(wild(rng), wild(rng)), wild(rng)});
    const std::string why = td::check(t, lim);
    const auto& w = t.waypoints[0];
    const bool good = w.p_m.allFinite() && std::isfinite(w.duration_s) && w.duration_s > 0.0 &&
                      w.p_m.cwiseAbs().maxCoeff() <= lim.max_abs_position_m;
    if (!good) {
      EXPECT_FALSE(why.empty()) << "accepted waypoint " << w.p_m.transpose() << " in " << w.duration_s;
    }

    core::DisturbanceCommand d;
    d.command_id = static_cast<std::uint64_t>(i + 1);
    d.axis = i % 3;
    d.disturbance.kind = core::DisturbanceKind::kSinusoid;
    d.disturbance.amplitude = wild(rng);
    d.disturbance.angular_frequency_radps = wild(rng);
    d.disturbance.start_s = wild(rng);
    const bool dgood = d.axis < 2 && std::isfinite(d.disturbance.amplitude) &&
                       std::isfinite(d.disturbance.angular_frequency_radps) && d.disturbance.angular_frequency_radps >= 0 &&
                       std::isfinite(d.disturbance.start_s) && d.disturbance.start_s >= 0;
    if (!dgood) {
      EXPECT_FALSE(td::check(d, lim).empty()) << "accepted a bad disturbance, case " << i;
    }
  }
}
