// SpaceRunRecorder::resume: continuing the run folder of a dimension: 3 run that a killed process left behind
// (a ground station restarted on its real-time run), as RunRecorder::resume continues a planar one.
#include <cmath>
#include <stdexcept>

#include "resume_csv.hpp"
#include "tandem/io/csv_rows.hpp"
#include "tandem/io/live_recording.hpp"
#include "tandem/io/recorder.hpp"

namespace tandem::io {

using csv::column_of;
using resume_csv::CsvRows;
using resume_csv::CsvState;
using resume_csv::inspect_csv;
using resume_csv::open_for_append;

namespace {
core::Vec3 vec3_at(const CsvRows& rows, std::size_t c_x) {
  return core::Vec3(rows.double_at(c_x), rows.double_at(c_x + 1), rows.double_at(c_x + 2));
}
}  // namespace

SpaceRunRecorder::SpaceRunRecorder(Resumed, const std::filesystem::path& dir, const core::Scenario& scenario)
    : dir_(dir),
      segments_(scenario.cable.segments),
      dynamic_base_(scenario.base.mode == core::BaseMode::kDynamic),
      tool_(open_for_append(dir / "tool.csv")),
      base_(open_for_append(dir / "base.csv")),
      cable_(open_for_append(dir / "cable.csv")),
      // A new segment: an earlier one may end without its summary (its process was killed) and stays as it is.
      mcap_(std::make_unique<live::McapRecording>(live::mcap_segment_path(dir, true), live::planned_path3(scenario))),
      metrics_(scenario.metrics.window_start_s, scenario.metrics.window_end_s) {
  buf_.reserve(2048);
}

std::unique_ptr<SpaceRunRecorder> SpaceRunRecorder::resume(const std::filesystem::path& dir,
                                                           const core::Scenario& scenario, std::int64_t* last_step) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw std::runtime_error("cannot resume: run folder '" + dir.string() + "' does not exist");
  const bool dynamic = scenario.base.mode == core::BaseMode::kDynamic;
  // Everything is checked and parsed before any file is changed, so a refused resume leaves the folder as it was.
  const CsvState tool = inspect_csv(dir / "tool.csv", csv::tool_header3());
  const CsvState base = inspect_csv(dir / "base.csv", csv::base_header3(dynamic));
  const CsvState cable = inspect_csv(dir / "cable.csv", csv::cable_header3(scenario.cable.segments));

  // The metrics and the saturation counts from tool.csv's rows, which hold every input of both (the base
  // position it checks is its own base_*_m columns); the dynamic base's counts from base.csv.
  MetricsAccumulator metrics(scenario.metrics.window_start_s, scenario.metrics.window_end_s);
  SaturationCounts saturation, base_saturation;
  std::int64_t last = -1;
  {
    const std::string& h = tool.header;
    const std::size_t c_step = column_of(h, "step"), c_t = column_of(h, "t_s"), c_xd = column_of(h, "xd_m"),
                      c_x = column_of(h, "x_m"), c_thrust = column_of(h, "thrust_n"),
                      c_s = column_of(h, "sigma_x_hat_mps2"), c_f = column_of(h, "cable_fx_on_tool_n"),
                      c_b = column_of(h, "base_x_m"), c_ts = column_of(h, "thrust_saturated"),
                      c_qs = column_of(h, "torque_saturated"), c_tc = column_of(h, "tilt_clamped");
    CsvRows rows(tool);
    while (rows.next()) {
      // The numbers were written in shortest round-trip form, so these are the recorded doubles exactly.
      core::StepRecord3 r;
      r.step = rows.int_at(c_step);
      r.t_s = rows.double_at(c_t);
      r.tool.p_m = vec3_at(rows, c_x);
      r.telemetry.p_desired_m = vec3_at(rows, c_xd);
      r.telemetry.actuation.thrust_n = rows.double_at(c_thrust);
      r.telemetry.sigma_hat_mps2 = vec3_at(rows, c_s);
      const bool with_cable = !rows.empty_at(c_f);  // empty: the cable sample was missing
      if (with_cable) r.cable.force_on_tool_n = vec3_at(rows, c_f);
      const bool with_base = !rows.empty_at(c_b);
      if (with_base) r.base.p_m = vec3_at(rows, c_b);
      metrics.add(r, with_cable, with_base);
      saturation.thrust_steps += rows.int_at(c_ts);
      saturation.torque_steps += rows.int_at(c_qs);
      saturation.tilt_clamped_steps += rows.int_at(c_tc);
      last = std::max(last, r.step);
    }
  }
  if (dynamic) {
    const std::string& h = base.header;
    const std::size_t c_ts = column_of(h, "thrust_saturated"), c_qs = column_of(h, "torque_saturated"),
                      c_tc = column_of(h, "tilt_clamped");
    CsvRows rows(base);
    while (rows.next()) {
      base_saturation.thrust_steps += rows.int_at(c_ts);
      base_saturation.torque_steps += rows.int_at(c_qs);
      base_saturation.tilt_clamped_steps += rows.int_at(c_tc);
    }
  }

  for (const CsvState* f : {&tool, &base, &cable}) {
    if (f->complete == f->size) continue;
    std::filesystem::resize_file(f->path, f->complete, ec);  // cut the line a killed process left half-written
    if (ec) throw std::runtime_error("cannot resume: cannot truncate '" + f->path.string() + "': " + ec.message());
  }
  std::unique_ptr<SpaceRunRecorder> rec(new SpaceRunRecorder(Resumed{}, dir, scenario));
  rec->metrics_ = metrics;
  rec->saturation_ = saturation;
  rec->base_saturation_ = base_saturation;
  if (last_step) *last_step = last;
  return rec;
}

}  // namespace tandem::io
