// RunRecorder: a new run folder, its rows and their flushing. Resuming a folder is in resume.cpp, the row
// layout in csv_rows.cpp, the metrics in metrics.cpp.
#include "tandem/io/recorder.hpp"

#include <stdexcept>

#include "tandem/io/csv_rows.hpp"
#include "tandem/io/live_recording.hpp"

namespace tandem::io {

namespace {

constexpr std::int64_t kFlushEvery = 1000;

OutFile open_csv(const std::filesystem::path& p, const std::string& header) {
  OutFile f(p, OutFile::Mode::kTruncate);
  f.write(header);
  f.write("\n");
  return f;
}

std::filesystem::path make_run_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create run folder '" + dir.string() + "': " + ec.message());
  return dir;
}

// Closes every file and the recording, even when one fails, so that the others' rows still reach the disk; the
// first error is returned ("" when none).
std::string close_all(std::initializer_list<OutFile*> files, live::McapRecording* mcap) {
  std::string error;
  const auto checked = [&](auto&& close) {
    try {
      close();
    } catch (const std::runtime_error& e) {
      if (error.empty()) error = e.what();
    }
  };
  for (OutFile* f : files) checked([f] { f->close(); });
  checked([mcap] { mcap->close(); });
  return error;
}

}  // namespace

RunRecorder::RunRecorder(const std::filesystem::path& dir, const core::Scenario& scenario)
    : dir_(make_run_dir(dir)),
      segments_(scenario.cable.segments),
      metrics_(scenario.metrics.window_start_s, scenario.metrics.window_end_s) {
  tool_ = open_csv(dir_ / "tool.csv", csv::tool_header());
  base_ = open_csv(dir_ / "base.csv", csv::base_header());
  cable_ = open_csv(dir_ / "cable.csv", csv::cable_header(segments_));
  live::remove_mcap_segments(dir_);  // a folder written over: no segment of the earlier run stays beside run.mcap
  mcap_ = std::make_unique<live::McapRecording>(live::mcap_segment_path(dir_, false), live::planned_path(scenario));
  buf_.reserve(1024);
}

RunRecorder::~RunRecorder() = default;  // each OutFile flushes and closes; call close() to see an error

void RunRecorder::record(const core::StepRecord& r) {
  csv::tool_row(buf_, r.tool, r.telemetry, &r.cable.force_on_tool_n);
  tool_.write(buf_);
  csv::base_row(buf_, r.base, &r.cable.force_on_base_n);
  base_.write(buf_);
  csv::cable_row(buf_, r.cable, segments_);
  cable_.write(buf_);
  mcap_->record(r);
  metrics_.add(r);
  count_row();
}

void RunRecorder::record(const PartialRecord& r) {
  if (r.tool && r.telemetry) {
    csv::tool_row(buf_, *r.tool, *r.telemetry, r.cable ? &r.cable->force_on_tool_n : nullptr);
    tool_.write(buf_);
    metrics_.add(*r.tool, *r.telemetry, r.cable ? std::optional(r.cable->force_on_tool_n) : std::nullopt,
                 r.base ? std::optional(r.base->p_m) : std::nullopt);
  } else {
    ++gaps_.tool;
  }
  if (r.base) {
    csv::base_row(buf_, *r.base, r.cable ? &r.cable->force_on_base_n : nullptr);
    base_.write(buf_);
  } else {
    ++gaps_.base;
  }
  if (r.cable) {
    csv::cable_row(buf_, *r.cable, segments_);
    cable_.write(buf_);
  } else {
    ++gaps_.cable;
  }
  mcap_->record(r);
  count_row();
}

void RunRecorder::record_event(const live::Event& e) { mcap_->record(e); }

void RunRecorder::set_desired_path(std::vector<core::Vec2> path) { mcap_->set_desired_path(std::move(path)); }

const std::filesystem::path& RunRecorder::mcap_path() const { return mcap_->path(); }

void RunRecorder::count_row() {
  if (++since_flush_ >= kFlushEvery) flush();
}

void RunRecorder::flush() {
  since_flush_ = 0;
  tool_.flush();
  base_.flush();
  cable_.flush();
  mcap_->flush();
}

void RunRecorder::close() {
  since_flush_ = 0;
  // All of them, even when one fails: the others' rows still reach the disk. The first error is reported.
  const std::string error = close_all({&tool_, &base_, &cable_}, mcap_.get());
  if (!error.empty()) throw std::runtime_error(error);
}

// ---- dimension: 3 ----

namespace {
void count(SaturationCounts& c, const core::Actuation3& u) {
  c.thrust_steps += u.saturation.thrust;
  c.torque_steps += u.saturation.torque;
  c.tilt_clamped_steps += u.tilt_clamped;
}
}  // namespace

SpaceRunRecorder::SpaceRunRecorder(const std::filesystem::path& dir, const core::Scenario& scenario)
    : dir_(make_run_dir(dir)),
      segments_(scenario.cable.segments),
      dynamic_base_(scenario.base.mode == core::BaseMode::kDynamic),
      tool_(open_csv(dir_ / "tool.csv", csv::tool_header3())),
      base_(open_csv(dir_ / "base.csv", csv::base_header3(dynamic_base_))),
      cable_(open_csv(dir_ / "cable.csv", csv::cable_header3(segments_))),
      metrics_(scenario.metrics.window_start_s, scenario.metrics.window_end_s) {
  live::remove_mcap_segments(dir_);
  mcap_ = std::make_unique<live::McapRecording>(live::mcap_segment_path(dir_, false), live::planned_path3(scenario));
  buf_.reserve(2048);
}

SpaceRunRecorder::~SpaceRunRecorder() = default;

const std::filesystem::path& SpaceRunRecorder::mcap_path() const { return mcap_->path(); }

void SpaceRunRecorder::record(const core::StepRecord3& r) {
  csv::tool_row3(buf_, r);
  tool_.write(buf_);
  csv::base_row3(buf_, r, dynamic_base_);
  base_.write(buf_);
  csv::cable_row3(buf_, r, segments_);
  cable_.write(buf_);
  mcap_->record(r);
  metrics_.add(r);
  count(saturation_, r.telemetry.actuation);
  count(base_saturation_, r.base_telemetry.actuation);
  if (++since_flush_ >= kFlushEvery) {
    since_flush_ = 0;
    for (OutFile* f : {&tool_, &base_, &cable_}) f->flush();
    mcap_->flush();
  }
}

void SpaceRunRecorder::record(const core::StepRecord3& r, const Parts& p) {
  if (p.tool && p.base && p.cable && p.telemetry && p.base_telemetry) return record(r);
  if (p.tool && p.telemetry) {
    csv::tool_row3(buf_, r, p.cable ? &r.cable.force_on_tool_n : nullptr, p.base ? &r.base.p_m : nullptr);
    tool_.write(buf_);
    metrics_.add(r, p.cable, p.base);
    count(saturation_, r.telemetry.actuation);
  } else {
    ++gaps_.tool;
  }
  if (p.base && (p.base_telemetry || !dynamic_base_)) {
    csv::base_row3(buf_, r, dynamic_base_, p.cable ? &r.cable.force_on_base_n : nullptr);
    base_.write(buf_);
  } else {
    ++gaps_.base;
  }
  if (p.base_telemetry) count(base_saturation_, r.base_telemetry.actuation);
  if (p.cable) {
    csv::cable_row3(buf_, r, segments_);
    cable_.write(buf_);
  } else {
    ++gaps_.cable;
  }
  if (++since_flush_ >= kFlushEvery) {
    since_flush_ = 0;
    for (OutFile* f : {&tool_, &base_, &cable_}) f->flush();
    mcap_->flush();
  }
}

void SpaceRunRecorder::close() {
  since_flush_ = 0;
  const std::string error = close_all({&tool_, &base_, &cable_}, mcap_.get());
  if (!error.empty()) throw std::runtime_error(error);
}

}  // namespace tandem::io
