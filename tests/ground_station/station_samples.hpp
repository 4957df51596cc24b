#pragma once
// For the station logic's tests: samples of one step (every value exactly representable; segments 2, 3 nodes)
// and a fixture that gives each test a fresh directory.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include "tandem/core/samples.hpp"
#include "tandem/io/recorder.hpp"

namespace tandem::ground_station::test {

inline core::StepRecord step_samples(std::int64_t k, double err_x_m = 0.0, double control_period_s = 0.001) {
  const double t = static_cast<double>(k) * control_period_s;
  core::StepRecord r;
  r.tool.step = r.base.step = r.cable.step = r.telemetry.step = k;
  r.tool.t_s = r.base.t_s = r.cable.t_s = r.telemetry.t_s = t;
  r.tool.vehicle = core::VehicleId::kTool;
  r.tool.p_m = core::Vec2(1.0, 2.0);
  r.base.vehicle = core::VehicleId::kBase;
  r.base.p_m = core::Vec2(-7.0, 0.5);
  r.cable.force_on_base_n = core::Vec2(10.5, -20.25);
  r.cable.force_on_tool_n = core::Vec2(-11.5, 21.75);
  r.cable.nodes_m = {core::Vec2(-7.0, 0.5), core::Vec2(-3.0, -1.0), core::Vec2(1.0, 2.0)};
  r.telemetry.p_desired_m = r.tool.p_m + core::Vec2(err_x_m, 0.0);
  r.telemetry.thrust_n = 39.25;
  r.telemetry.base_position_used_m = r.base.p_m;
  r.telemetry.base_sample_step = k;
  return r;
}

/// Every part of the step, as the step assembly releases a complete one.
inline io::PartialRecord whole(const core::StepRecord& r) { return {r.tool, r.base, r.cable, r.telemetry, std::nullopt}; }

/// Each test gets a fresh directory of its own, removed after it.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string name = (std::filesystem::temp_directory_path() / "tandem_station_XXXXXX").string();
    ASSERT_NE(::mkdtemp(name.data()), nullptr);
    dir_ = name;
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

}  // namespace tandem::ground_station::test
