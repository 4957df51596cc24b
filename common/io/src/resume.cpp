// RunRecorder::resume: continuing a run folder that a killed process left behind.
#include "tandem/io/recorder.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string_view>
#include <unordered_set>
#include <vector>

#include "resume_csv.hpp"
#include "tandem/io/csv_rows.hpp"
#include "tandem/io/live_recording.hpp"

namespace tandem::io {

using csv::column_of;
using resume_csv::CsvRows;
using resume_csv::CsvState;
using resume_csv::inspect_csv;
using resume_csv::open_for_append;

RunRecorder::RunRecorder(Resumed, const std::filesystem::path& dir, const core::Scenario& scenario)
    : dir_(dir),
      segments_(scenario.cable.segments),
      tool_(open_for_append(dir / "tool.csv")),
      base_(open_for_append(dir / "base.csv")),
      cable_(open_for_append(dir / "cable.csv")),
      // A new segment: an earlier one may end without its summary (its process was killed) and stays as it is.
      mcap_(std::make_unique<live::McapRecording>(live::mcap_segment_path(dir, true), live::planned_path(scenario))) {
  buf_.reserve(1024);
}

std::unique_ptr<RunRecorder> RunRecorder::resume(const std::filesystem::path& dir, const core::Scenario& scenario,
                                                 std::int64_t* last_step) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw std::runtime_error("cannot resume: run folder '" + dir.string() + "' does not exist");
  // Everything is checked and parsed before any file is changed, so a refused resume leaves the folder as it was.
  const CsvState tool = inspect_csv(dir / "tool.csv", csv::tool_header());
  const CsvState base = inspect_csv(dir / "base.csv", csv::base_header());
  const CsvState cable = inspect_csv(dir / "cable.csv", csv::cable_header(scenario.cable.segments));

  // The metrics' finite check on the base position reads base.csv. Only the steps where it fails matter
  // (a finite or a missing base position passes), so only those are kept, not every row.
  std::unordered_set<std::int64_t> non_finite_base;
  {
    const std::size_t c_step = column_of(base.header, "step"), c_x = column_of(base.header, "x_m"),
                      c_y = column_of(base.header, "y_m");
    CsvRows rows(base);
    while (rows.next()) {
      const std::int64_t step = rows.int_at(c_step);
      if (!std::isfinite(rows.double_at(c_x)) || !std::isfinite(rows.double_at(c_y))) non_finite_base.insert(step);
    }
  }

  MetricsAccumulator metrics(scenario.metrics.window_start_s, scenario.metrics.window_end_s);
  std::int64_t last = -1;
  {
    const std::string& h = tool.header;
    const std::size_t c_step = column_of(h, "step"), c_t = column_of(h, "t_s"), c_xd = column_of(h, "xd_m"),
                      c_yd = column_of(h, "yd_m"), c_x = column_of(h, "x_m"), c_y = column_of(h, "y_m"),
                      c_thrust = column_of(h, "thrust_n"), c_sx = column_of(h, "sigma_x_hat_mps2"),
                      c_sy = column_of(h, "sigma_y_hat_mps2"), c_fx = column_of(h, "cable_fx_on_tool_n"),
                      c_fy = column_of(h, "cable_fy_on_tool_n");
    CsvRows rows(tool);
    while (rows.next()) {
      // The numbers were written in shortest round-trip form, so these are the recorded doubles exactly.
      core::VehicleSample t;
      t.step = rows.int_at(c_step);
      t.t_s = rows.double_at(c_t);
      t.p_m = core::Vec2(rows.double_at(c_x), rows.double_at(c_y));
      core::ToolTelemetry tl;
      tl.p_desired_m = core::Vec2(rows.double_at(c_xd), rows.double_at(c_yd));
      tl.thrust_n = rows.double_at(c_thrust);
      tl.sigma_hat_mps2 = core::Vec2(rows.double_at(c_sx), rows.double_at(c_sy));
      std::optional<core::Vec2> force;  // both fields empty: the cable sample was missing
      if (!rows.empty_at(c_fx) || !rows.empty_at(c_fy)) force = core::Vec2(rows.double_at(c_fx), rows.double_at(c_fy));
      std::optional<core::Vec2> p_base;
      if (non_finite_base.count(t.step)) p_base = core::Vec2(NAN, NAN);
      metrics.add(t, tl, force, p_base);
      last = std::max(last, t.step);
    }
  }

  for (const CsvState* f : {&tool, &base, &cable}) {
    if (f->complete == f->size) continue;
    std::filesystem::resize_file(f->path, f->complete, ec);  // cut the line a killed process left half-written
    if (ec) throw std::runtime_error("cannot resume: cannot truncate '" + f->path.string() + "': " + ec.message());
  }
  std::unique_ptr<RunRecorder> rec(new RunRecorder(Resumed{}, dir, scenario));
  rec->metrics_ = metrics;
  if (last_step) *last_step = last;
  return rec;
}

}  // namespace tandem::io
