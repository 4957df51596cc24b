#pragma once
// The recorder's row table: what BasicRunRecorder<D> (recorder.hpp) asks of the run's dimension, the rest of the
// recorder (files, flushing, gaps, resume's checks, run.mcap) being written once. Rows<core::Planar> and
// Rows<core::Spatial> hold the headers and rows of csv_rows.hpp, the metrics' and saturation counts' inputs and, for
// resuming (resume.cpp), what the rows of tool.csv and base.csv rebuild.
#include <cstdint>
#include <string>

#include "resume_csv.hpp"
#include "tandem/core/dimension.hpp"
#include "tandem/core/scenario.hpp"
#include "tandem/io/csv_rows.hpp"
#include "tandem/io/live_recording.hpp"
#include "tandem/io/metrics.hpp"
#include "tandem/io/partial_record.hpp"
#include "tandem/io/recorder.hpp"

namespace tandem::io::rows {

/// What resuming rebuilds from a folder's rows.
struct Rebuilt {
  MetricsAccumulator metrics;
  SaturationCounts saturation, base_saturation;
  std::int64_t last_step{-1};
};

template <class D>
struct Rows;

template <>
struct Rows<core::Planar> {
  using Record = core::StepRecord;
  using Partial = PartialRecord;
  static std::string tool_header() { return csv::tool_header(); }
  static std::string base_header(bool /*dynamic*/) { return csv::base_header(); }
  static std::string cable_header(int segments) { return csv::cable_header(segments); }

  static void tool_row(std::string& b, const Record& r) { csv::tool_row(b, r.tool, r.telemetry, &r.cable.force_on_tool_n); }
  static void base_row(std::string& b, const Record& r, bool) { csv::base_row(b, r.base, &r.cable.force_on_base_n); }
  static void cable_row(std::string& b, const Record& r, int segments) { csv::cable_row(b, r.cable, segments); }
  static void count(SaturationCounts&, SaturationCounts&, const Record&) {}  // no bounds in the planar samples

  /// Every part of the step streams present (a planar run has no base-telemetry stream).
  static bool complete(const Partial& p) { return p.tool && p.base && p.cable && p.telemetry; }
  static Record whole(const Partial& p, bool) { return Record{*p.tool, *p.base, *p.cable, *p.telemetry}; }
  /// The planar rows are written from the parts themselves.
  static const Partial& filled(const Partial& p, bool) { return p; }
  /// Precondition: p.tool and p.telemetry.
  static void tool_row(std::string& b, const Partial& p, const Partial&) {
    csv::tool_row(b, *p.tool, *p.telemetry, p.cable ? &p.cable->force_on_tool_n : nullptr);
  }
  static void add_metrics(MetricsAccumulator& m, const Partial& p, const Partial&) {
    m.add(*p.tool, *p.telemetry, p.cable ? std::optional(p.cable->force_on_tool_n) : std::nullopt,
          p.base ? std::optional(p.base->p_m) : std::nullopt);
  }
  static bool base_row(std::string& b, const Partial& p, const Partial&, bool) {
    if (!p.base) return false;
    csv::base_row(b, *p.base, p.cable ? &p.cable->force_on_base_n : nullptr);
    return true;
  }
  static void cable_row(std::string& b, const Partial& p, const Partial&, int segments) {
    csv::cable_row(b, *p.cable, segments);
  }
  static void count_tool(SaturationCounts&, const Partial&) {}
  static void count_base(SaturationCounts&, const Partial&) {}
  static void record_live(live::McapRecording& mcap, const Partial& p) { mcap.record(p); }

  static Rebuilt rebuild(const resume_csv::CsvState& tool, const resume_csv::CsvState& base,
                         const core::Scenario& scenario);
};

template <>
struct Rows<core::Spatial> {
  using Record = core::StepRecord3;
  using Partial = PartialRecord3;
  static std::string tool_header() { return csv::tool_header3(); }
  static std::string base_header(bool dynamic) { return csv::base_header3(dynamic); }
  static std::string cable_header(int segments) { return csv::cable_header3(segments); }

  static void tool_row(std::string& b, const Record& r) { csv::tool_row3(b, r); }
  static void base_row(std::string& b, const Record& r, bool dynamic) { csv::base_row3(b, r, dynamic); }
  static void cable_row(std::string& b, const Record& r, int segments) { csv::cable_row3(b, r, segments); }
  static void count(SaturationCounts& tool, SaturationCounts& base, const Record& r) {
    add(tool, r.telemetry.actuation);
    add(base, r.base_telemetry.actuation);
  }

  static bool complete(const Partial& p) { return p.tool && p.base && p.cable && p.telemetry && p.base_telemetry; }
  static Record whole(const Partial& p, bool dynamic_base) {
    return core::record_of(*p.tool, *p.base, *p.cable, *p.telemetry, *p.base_telemetry, dynamic_base);
  }
  /// The 3-D rows are written from a record: the parts present in it, the others default (their columns are
  /// left empty or their rows not written). step and t_s: those of the parts present.
  static Record filled(const Partial& p, bool dynamic_base);
  static void tool_row(std::string& b, const Partial& p, const Record& f) {
    csv::tool_row3(b, f, p.cable ? &f.cable.force_on_tool_n : nullptr, p.base ? &f.base.p_m : nullptr);
  }
  static void add_metrics(MetricsAccumulator& m, const Partial& p, const Record& f) {
    m.add(f, p.cable.has_value(), p.base.has_value());
  }
  static bool base_row(std::string& b, const Partial& p, const Record& f, bool dynamic) {
    if (!(p.base && (p.base_telemetry || !dynamic))) return false;
    csv::base_row3(b, f, dynamic, p.cable ? &f.cable.force_on_base_n : nullptr);
    return true;
  }
  static void cable_row(std::string& b, const Partial&, const Record& f, int segments) {
    csv::cable_row3(b, f, segments);
  }
  static void count_tool(SaturationCounts& c, const Record& f) { add(c, f.telemetry.actuation); }
  static void count_base(SaturationCounts& c, const Record& f) { add(c, f.base_telemetry.actuation); }
  static void record_live(live::McapRecording&, const Partial&) {}  // run.mcap takes complete 3-D steps only

  static Rebuilt rebuild(const resume_csv::CsvState& tool, const resume_csv::CsvState& base,
                         const core::Scenario& scenario);

 private:
  static void add(SaturationCounts& c, const core::Actuation3& u) {
    c.thrust_steps += u.saturation.thrust;
    c.torque_steps += u.saturation.torque;
    c.tilt_clamped_steps += u.tilt_clamped;
  }
};

}  // namespace tandem::io::rows
