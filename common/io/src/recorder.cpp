// BasicRunRecorder<D>: a new run folder, its rows and their flushing, written once over the dimension; the rows of
// D's samples come from the row table (recorder_rows.hpp). Resuming a folder is in resume.cpp, the row layout in
// csv_rows.cpp, the metrics in metrics.cpp.
#include "tandem/io/recorder.hpp"

#include <stdexcept>

#include "recorder_rows.hpp"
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

}  // namespace

template <class D>
BasicRunRecorder<D>::BasicRunRecorder(const std::filesystem::path& dir, const core::Scenario& scenario)
    : dir_(make_run_dir(dir)),
      segments_(scenario.cable.segments),
      dynamic_base_(scenario.base.mode == core::BaseMode::kDynamic),
      tool_(open_csv(dir_ / "tool.csv", rows::Rows<D>::tool_header())),
      base_(open_csv(dir_ / "base.csv", rows::Rows<D>::base_header(dynamic_base_))),
      cable_(open_csv(dir_ / "cable.csv", rows::Rows<D>::cable_header(segments_))),
      metrics_(scenario.metrics.window_start_s, scenario.metrics.window_end_s) {
  live::remove_mcap_segments(dir_);  // a folder written over: no segment of the earlier run stays beside run.mcap
  mcap_ = std::make_unique<live::McapRecording>(live::mcap_segment_path(dir_, false),
                                                live::ChannelTable<D>::planned_path(scenario));
  buf_.reserve(2048);
}

template <class D>
BasicRunRecorder<D>::~BasicRunRecorder() = default;  // each OutFile flushes and closes; call close() to see an error

template <class D>
void BasicRunRecorder<D>::record(const StepRecord& r) {
  using R = rows::Rows<D>;
  R::tool_row(buf_, r);
  tool_.write(buf_);
  R::base_row(buf_, r, dynamic_base_);
  base_.write(buf_);
  R::cable_row(buf_, r, segments_);
  cable_.write(buf_);
  mcap_->record(r);
  metrics_.add(r);
  R::count(saturation_, base_saturation_, r);
  count_row();
}

template <class D>
void BasicRunRecorder<D>::record(const Partial& p) {
  using R = rows::Rows<D>;
  if (R::complete(p)) return record(R::whole(p, dynamic_base_));
  const auto& f = R::filled(p, dynamic_base_);
  if (p.tool && p.telemetry) {
    R::tool_row(buf_, p, f);
    tool_.write(buf_);
    R::add_metrics(metrics_, p, f);
    R::count_tool(saturation_, f);
  } else {
    ++gaps_.tool;
  }
  if (R::base_row(buf_, p, f, dynamic_base_)) base_.write(buf_);
  else ++gaps_.base;
  if (p.base_telemetry) R::count_base(base_saturation_, f);
  if (p.cable) {
    R::cable_row(buf_, p, f, segments_);
    cable_.write(buf_);
  } else {
    ++gaps_.cable;
  }
  R::record_live(*mcap_, p);
  count_row();
}

template <class D>
void BasicRunRecorder<D>::record_event(const live::Event& e) {
  mcap_->record(e);
}

template <class D>
void BasicRunRecorder<D>::set_desired_path(Path path) {
  mcap_->set_desired_path(std::move(path));
}

template <class D>
const std::filesystem::path& BasicRunRecorder<D>::mcap_path() const {
  return mcap_->path();
}

template <class D>
void BasicRunRecorder<D>::count_row() {
  if (++since_flush_ >= kFlushEvery) flush();
}

template <class D>
void BasicRunRecorder<D>::flush() {
  since_flush_ = 0;
  tool_.flush();
  base_.flush();
  cable_.flush();
  mcap_->flush();
}

template <class D>
void BasicRunRecorder<D>::close() {
  since_flush_ = 0;
  // All of them, even when one fails: the others' rows still reach the disk. The first error is reported.
  std::string error;
  const auto checked = [&](auto&& close) {
    try {
      close();
    } catch (const std::runtime_error& e) {
      if (error.empty()) error = e.what();
    }
  };
  for (OutFile* f : {&tool_, &base_, &cable_}) checked([f] { f->close(); });
  checked([this] { mcap_->close(); });
  if (!error.empty()) throw std::runtime_error(error);
}

core::StepRecord3 rows::Rows<core::Spatial>::filled(const PartialRecord3& p, bool dynamic_base) {
  core::StepRecord3 r;
  r.step = p.step();
  r.t_s = p.tool ? p.tool->t_s : p.base ? p.base->t_s : p.cable ? p.cable->t_s : p.telemetry ? p.telemetry->t_s
        : p.base_telemetry ? p.base_telemetry->t_s : 0.0;
  if (p.tool) r.tool = *p.tool;
  if (p.base) r.base = *p.base;
  if (p.telemetry) r.telemetry = *p.telemetry;
  if (p.base_telemetry && dynamic_base) r.base_telemetry = *p.base_telemetry;  // a kinematic base's: zero
  if (p.cable) r.cable = *p.cable;
  return r;
}

template class BasicRunRecorder<core::Planar>;
template class BasicRunRecorder<core::Spatial>;

template <>
nlohmann::json recorder_summary(const BasicRunRecorder<core::Planar>&, const core::Scenario&) {
  return nlohmann::json::object();
}

template <>
nlohmann::json recorder_summary(const BasicRunRecorder<core::Spatial>& rec, const core::Scenario& scenario) {
  const auto counts = [](const SaturationCounts& sat) {
    return nlohmann::json{{"thrust_steps", sat.thrust_steps},
                          {"torque_steps", sat.torque_steps},
                          {"tilt_clamped_steps", sat.tilt_clamped_steps}};
  };
  nlohmann::json out = {{"saturation", counts(rec.saturation())}};
  if (scenario.base.mode == core::BaseMode::kDynamic) out["base_saturation"] = counts(rec.base_saturation());
  return out;
}

}  // namespace tandem::io
