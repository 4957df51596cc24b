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

#include "tandem/io/csv_rows.hpp"
#include "tandem/io/live_recording.hpp"

namespace tandem::io {

namespace {

using csv::column_of;
using csv::split;

OutFile open_for_append(const std::filesystem::path& p) { return OutFile(p, OutFile::Mode::kAppend); }

/// Why a found header is not the expected one, for the error message.
std::string header_difference(const std::string& found, const std::string& expected) {
  const auto f = split(found), e = split(expected);
  for (std::size_t i = 0; i < f.size() && i < e.size(); ++i)
    if (f[i] != e[i])
      return "column " + std::to_string(i + 1) + " is '" + std::string(f[i]) + "' where this recorder writes '" +
             std::string(e[i]) + "'";
  return std::to_string(f.size()) + " columns where this recorder writes " + std::to_string(e.size());
}

/// A run file checked for resuming: its header is the expected one, and `complete` bytes end in '\n'.
struct CsvState {
  std::filesystem::path path;
  std::string header;
  std::uintmax_t size{0}, complete{0};
};

CsvState inspect_csv(const std::filesystem::path& p, const std::string& header) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec))
    throw std::runtime_error("cannot resume: '" + p.string() + "' does not exist");
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot resume: cannot read '" + p.string() + "'");
  std::string first;
  // A header without its '\n' was cut off while being written: it is not the header this recorder writes.
  const bool whole_line = static_cast<bool>(std::getline(in, first)) && !in.eof();
  if (!whole_line || first != header) {
    const std::string why = first.empty() && !whole_line ? "the file is empty"
                            : !whole_line                 ? "the header line is incomplete"
                                                          : header_difference(first, header);
    throw std::runtime_error("cannot resume: '" + p.string() + "': header differs from the one this recorder writes (" +
                             why + ")");
  }
  CsvState s{p, header, std::filesystem::file_size(p), 0};
  // The last '\n', searched from the end: the files can be large and only their tail matters here.
  char buf[4096];
  std::uintmax_t end = s.size;
  while (end > 0 && s.complete == 0) {
    const std::uintmax_t n = std::min<std::uintmax_t>(sizeof buf, end);
    in.clear();
    in.seekg(static_cast<std::streamoff>(end - n));
    if (!in.read(buf, static_cast<std::streamsize>(n)))
      throw std::runtime_error("cannot resume: cannot read '" + p.string() + "'");
    for (std::uintmax_t i = n; i-- > 0;) {
      if (buf[i] == '\n') {
        s.complete = end - n + i + 1;
        break;
      }
    }
    end -= n;
  }
  return s;  // complete >= header.size() + 1: the header line ends in '\n'
}

/// The complete rows of a checked run file, one at a time, with parse errors naming file, line and column.
class CsvRows {
 public:
  explicit CsvRows(const CsvState& f) : f_(f), names_(split(f_.header)), in_(f.path, std::ios::binary) {
    std::string header;
    std::getline(in_, header);
    pos_ = header.size() + 1;
  }

  bool next() {
    if (pos_ >= f_.complete || !std::getline(in_, line_)) return false;  // stops before a partial last line
    pos_ += line_.size() + 1;
    ++line_no_;
    fields_ = split(line_);
    if (fields_.size() != names_.size())
      fail("has " + std::to_string(fields_.size()) + " fields, the header " + std::to_string(names_.size()));
    return true;
  }
  bool empty_at(std::size_t col) const { return fields_[col].empty(); }
  std::int64_t int_at(std::size_t col) const { return number<std::int64_t>(col); }
  double double_at(std::size_t col) const { return number<double>(col); }

 private:
  template <class T>
  T number(std::size_t col) const {
    const std::string_view s = fields_[col];
    T v{};
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || r.ec != std::errc{} || r.ptr != s.data() + s.size())
      fail("column " + std::string(names_[col]) + " = '" + std::string(s) + "' is not a number");
    return v;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("cannot resume: '" + f_.path.string() + "' line " + std::to_string(line_no_) + ": " + what);
  }

  const CsvState& f_;
  std::vector<std::string_view> names_;
  std::ifstream in_;
  std::string line_;
  std::vector<std::string_view> fields_;
  std::uintmax_t pos_{0};
  std::int64_t line_no_{1};  // the header is line 1
};

}  // namespace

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
