// The ground station's 3-D record is tandem-sim's by construction: the step's samples, sent through their msg::*3
// types (bit-exact), filed into the station's StepAssembler3 in an arbitrary arrival order and written with
// core::record_of, give the same tool.csv, base.csv, cable.csv and run.mcap bytes as run_in_process<Spatial>'s records.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tandem/core/samples3d.hpp"
#include "tandem/dds/convert.hpp"
#include "tandem/ground_station/station_folder.hpp"
#include "tandem/ground_station/step_assembly.hpp"
#include "tandem/io/csv_rows.hpp"
#include "tandem/io/recorder.hpp"
#include "tandem/io/scenario_yaml.hpp"
#include "tandem/sim/lockstep.hpp"

namespace tandem {
namespace {

namespace fs = std::filesystem;
namespace td = tandem::dds;
namespace gs = tandem::ground_station;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

template <class Core, class Msg>
Core wire(const Core& in) {
  Msg m;
  td::to_msg(in, m);
  return td::from_msg(m);
}
core::CableSample3 wire(const core::CableSample3& in) {
  msg::CableState3 m;
  td::to_msg(in, m);
  core::CableSample3 out;
  td::from_msg(m, out);
  return out;
}

class Record3Wire : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    std::string name = (fs::temp_directory_path() / "tandem_record3_XXXXXX").string();
    ASSERT_NE(::mkdtemp(name.data()), nullptr);
    dir_ = name;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir_;
};

TEST_P(Record3Wire, StationFolderFromTheWireIsTheInProcessFolder) {
  const core::Scenario s = io::load_scenario(fs::path(TANDEM_SOURCE_DIR) / "deploy/scenarios" / GetParam());
  ASSERT_EQ(s.dimension, 3);
  const bool dynamic = s.base.mode == core::BaseMode::kDynamic;
  gs::StepAssembler3 assembly({s.steps(), false, 1});
  std::int64_t rows = 0, checked_rows = 0;
  std::string error;
  {
    io::SpaceRunRecorder sim_rec(dir_ / "sim", s), station_rec(dir_ / "station", s);
    std::string a, b;
    const sim::RunResult r = sim::run_in_process<core::Spatial>(s, core::ControllerKind::kEhgo, [&](const core::StepRecord3& rec) {
      sim_rec.record(rec);
      // The samples as the station receives them, the telemetries first, the base last.
      const core::BaseTelemetry3 btel = wire<core::BaseTelemetry3, msg::BaseTelemetry3>(rec.base_telemetry);
      const core::ToolTelemetry3 tel = wire<core::ToolTelemetry3, msg::ToolTelemetry3>(rec.telemetry);
      const core::CableSample3 cable = wire(rec.cable);
      const core::VehicleSample3 tool = wire<core::VehicleSample3, msg::VehicleState3>(rec.tool);
      const core::VehicleSample3 base = wire<core::VehicleSample3, msg::VehicleState3>(rec.base);
      // record_of of the received samples: the same rows.
      if (rec.step % 97 == 0) {
        const core::StepRecord3 again = core::record_of(tool, base, cable, tel, btel, dynamic);
        io::csv::tool_row3(a, rec);
        io::csv::tool_row3(b, again);
        EXPECT_EQ(a, b) << rec.step;
        io::csv::base_row3(a, rec, dynamic);
        io::csv::base_row3(b, again, dynamic);
        EXPECT_EQ(a, b) << rec.step;
        io::csv::cable_row3(a, rec, s.cable.segments);
        io::csv::cable_row3(b, again, s.cable.segments);
        EXPECT_EQ(a, b) << rec.step;
        ++checked_rows;
      }
      EXPECT_EQ(assembly.file_base_telemetry(btel), gs::Filed::kStored);
      EXPECT_EQ(assembly.file_telemetry(tel), gs::Filed::kStored);
      EXPECT_EQ(assembly.file_cable(cable), gs::Filed::kStored);
      EXPECT_EQ(assembly.file_tool(tool), gs::Filed::kStored);
      EXPECT_EQ(assembly.file_base(base), gs::Filed::kCompletesNext);
      std::vector<gs::PartialRecord3> ready = assembly.release(false);
      rows += static_cast<std::int64_t>(ready.size());
      if (const std::string e = gs::write_rows(station_rec, std::move(ready), dynamic); !e.empty()) error = e;
    });
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(error, "");
    sim_rec.close();
    station_rec.close();
    EXPECT_EQ(station_rec.saturation().thrust_steps, sim_rec.saturation().thrust_steps);
    EXPECT_EQ(station_rec.saturation().tilt_clamped_steps, sim_rec.saturation().tilt_clamped_steps);
    EXPECT_EQ(station_rec.base_saturation().torque_steps, sim_rec.base_saturation().torque_steps);
    EXPECT_EQ(station_rec.metrics().rms_error_m, sim_rec.metrics().rms_error_m);
  }
  EXPECT_EQ(rows, s.steps());
  EXPECT_GT(checked_rows, 100);
  EXPECT_EQ(assembly.next(), s.steps());
  EXPECT_FALSE(assembly.holding());
  for (const char* f : {"tool.csv", "base.csv", "cable.csv", "run.mcap"}) {
    const std::string sim_bytes = slurp(dir_ / "sim" / f);
    EXPECT_GT(sim_bytes.size(), 1000u) << f;
    EXPECT_TRUE(sim_bytes == slurp(dir_ / "station" / f)) << f << " differs";
  }
}

INSTANTIATE_TEST_SUITE_P(Scenarios, Record3Wire, ::testing::Values("paper3d.yaml", "dynamic_base3d.yaml"));

}  // namespace
}  // namespace tandem
