// BasicRunRecorder<D>::resume: continuing a run folder that a killed process left behind (a ground station
// restarted on its real-time run), written once over the dimension; what the rows of D rebuild (the tracking
// metrics, 3-D also the saturation counts) is the row table's rebuild(), below.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_set>

#include "recorder_rows.hpp"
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

template <class D>
BasicRunRecorder<D>::BasicRunRecorder(Resumed, const std::filesystem::path& dir, const core::Scenario& scenario)
    : dir_(dir),
      segments_(scenario.cable.segments),
      dynamic_base_(scenario.base.mode == core::BaseMode::kDynamic),
      tool_(open_for_append(dir / "tool.csv")),
      base_(open_for_append(dir / "base.csv")),
      cable_(open_for_append(dir / "cable.csv")),
      // A new segment: an earlier one may end without its summary (its process was killed) and stays as it is.
      mcap_(std::make_unique<live::McapRecording>(live::mcap_segment_path(dir, true),
                                                  live::ChannelTable<D>::planned_path(scenario))),
      metrics_(scenario.metrics.window_start_s, scenario.metrics.window_end_s) {
  buf_.reserve(2048);
}

template <class D>
std::unique_ptr<BasicRunRecorder<D>> BasicRunRecorder<D>::resume(const std::filesystem::path& dir,
                                                                 const core::Scenario& scenario,
                                                                 std::int64_t* last_step) {
  using R = rows::Rows<D>;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw std::runtime_error("cannot resume: run folder '" + dir.string() + "' does not exist");
  const bool dynamic = scenario.base.mode == core::BaseMode::kDynamic;
  // Everything is checked and parsed before any file is changed, so a refused resume leaves the folder as it was.
  const CsvState tool = inspect_csv(dir / "tool.csv", R::tool_header());
  const CsvState base = inspect_csv(dir / "base.csv", R::base_header(dynamic));
  const CsvState cable = inspect_csv(dir / "cable.csv", R::cable_header(scenario.cable.segments));
  const rows::Rebuilt rebuilt = R::rebuild(tool, base, scenario);

  for (const CsvState* f : {&tool, &base, &cable}) {
    if (f->complete == f->size) continue;
    std::filesystem::resize_file(f->path, f->complete, ec);  // cut the line a killed process left half-written
    if (ec) throw std::runtime_error("cannot resume: cannot truncate '" + f->path.string() + "': " + ec.message());
  }
  std::unique_ptr<BasicRunRecorder> rec(new BasicRunRecorder(Resumed{}, dir, scenario));
  rec->metrics_ = rebuilt.metrics;
  rec->saturation_ = rebuilt.saturation;
  rec->base_saturation_ = rebuilt.base_saturation;
  if (last_step) *last_step = rebuilt.last_step;
  return rec;
}

// The members defined here, for both dimensions (recorder.hpp declares the class's instantiations extern).
template BasicRunRecorder<core::Planar>::BasicRunRecorder(Resumed, const std::filesystem::path&, const core::Scenario&);
template BasicRunRecorder<core::Spatial>::BasicRunRecorder(Resumed, const std::filesystem::path&,
                                                           const core::Scenario&);
template std::unique_ptr<BasicRunRecorder<core::Planar>> BasicRunRecorder<core::Planar>::resume(
    const std::filesystem::path&, const core::Scenario&, std::int64_t*);
template std::unique_ptr<BasicRunRecorder<core::Spatial>> BasicRunRecorder<core::Spatial>::resume(
    const std::filesystem::path&, const core::Scenario&, std::int64_t*);

namespace rows {

Rebuilt Rows<core::Planar>::rebuild(const CsvState& tool, const CsvState& base, const core::Scenario& scenario) {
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

  Rebuilt out{MetricsAccumulator(scenario.metrics.window_start_s, scenario.metrics.window_end_s), {}, {}, -1};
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
    out.metrics.add(t, tl, force, p_base);
    out.last_step = std::max(out.last_step, t.step);
  }
  return out;
}

namespace {
core::Vec3 vec3_at(const CsvRows& rows, std::size_t c_x) {
  return core::Vec3(rows.double_at(c_x), rows.double_at(c_x + 1), rows.double_at(c_x + 2));
}
/// The saturation flags of a 3-D row (tool.csv's, or a dynamic base's base.csv) from the column of the first.
void add_flags(SaturationCounts& c, const CsvRows& rows, std::size_t c_thrust_saturated) {
  c.thrust_steps += rows.int_at(c_thrust_saturated);
  c.torque_steps += rows.int_at(c_thrust_saturated + 1);
  c.tilt_clamped_steps += rows.int_at(c_thrust_saturated + 2);
}
}  // namespace

Rebuilt Rows<core::Spatial>::rebuild(const CsvState& tool, const CsvState& base, const core::Scenario& scenario) {
  // The metrics and the saturation counts from tool.csv's rows, which hold every input of both (the base
  // position it checks is its own base_*_m columns); the dynamic base's counts from base.csv.
  Rebuilt out{MetricsAccumulator(scenario.metrics.window_start_s, scenario.metrics.window_end_s), {}, {}, -1};
  {
    const std::string& h = tool.header;
    const std::size_t c_step = column_of(h, "step"), c_t = column_of(h, "t_s"), c_xd = column_of(h, "xd_m"),
                      c_x = column_of(h, "x_m"), c_thrust = column_of(h, "thrust_n"),
                      c_s = column_of(h, "sigma_x_hat_mps2"), c_f = column_of(h, "cable_fx_on_tool_n"),
                      c_b = column_of(h, "base_x_m"), c_ts = column_of(h, "thrust_saturated");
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
      out.metrics.add(r, with_cable, with_base);
      add_flags(out.saturation, rows, c_ts);
      out.last_step = std::max(out.last_step, r.step);
    }
  }
  if (scenario.base.mode == core::BaseMode::kDynamic) {
    CsvRows rows(base);
    const std::size_t c_ts = column_of(base.header, "thrust_saturated");
    while (rows.next()) add_flags(out.base_saturation, rows, c_ts);
  }
  return out;
}

}  // namespace rows

}  // namespace tandem::io
