#include "tandem/io/recorder.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string_view>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <spawn.h>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>
#include <unordered_set>
#include <vector>

#include "tandem/io/scenario_yaml.hpp"

extern char** environ;  // posix_spawnp passes the environment on

namespace tandem::io {

namespace {

constexpr std::int64_t kFlushEvery = 1000;

void put(std::string& b, double v) {
  char tmp[32];
  const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);  // shortest round-trip form
  b.append(tmp, r.ptr);
  b.push_back(',');
}
void put(std::string& b, std::int64_t v) {
  char tmp[24];
  const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
  b.append(tmp, r.ptr);
  b.push_back(',');
}
void put(std::string& b, const core::Vec2& v) {
  put(b, v.x());
  put(b, v.y());
}
/// A missing value: nothing between the commas.
void put_empty(std::string& b, int fields) { b.append(static_cast<std::size_t>(fields), ','); }
void put(std::string& b, const core::Vec2* v) {
  if (v) put(b, *v);
  else put_empty(b, 2);
}
void end_row(std::string& b) { b.back() = '\n'; }

std::string tool_header() {
  return "step,t_s,xd_m,yd_m,x_m,y_m,ex_m,ey_m,error_m,beta_rad,beta_c_rad,thrust_n,torque_nm,"
         "sigma_x_true_mps2,sigma_y_true_mps2,sigma_x_hat_mps2,sigma_y_hat_mps2,sigma_beta_hat_radps2,"
         "catenary_tx_n,catenary_ty_n,cable_fx_on_tool_n,cable_fy_on_tool_n,base_x_m,base_y_m,"
         "catenary_status";
}
std::string base_header() {
  return "step,t_s,x_m,y_m,vx_mps,vy_mps,beta_rad,omega_radps,cable_fx_on_base_n,cable_fy_on_base_n";
}
std::string cable_header(int segments) {
  std::string h = "step,t_s,fx_on_base_n,fy_on_base_n,fx_on_tool_n,fy_on_tool_n,status";
  for (int i = 0; i <= segments; ++i) {
    const std::string idx = std::to_string(i);
    h.append(",node").append(idx).append("_x_m,node").append(idx).append("_y_m");
  }
  return h;
}

// The row writers take the cable force as a pointer: null writes empty fields. record(StepRecord) and
// record(PartialRecord) share them, so a complete partial record gives the same bytes.
void tool_row(std::string& b, const core::VehicleSample& t, const core::ToolTelemetry& tl,
              const core::Vec2* force_on_tool_n) {
  b.clear();
  put(b, t.step);
  put(b, t.t_s);
  put(b, tl.p_desired_m);
  put(b, t.p_m);
  const core::Vec2 e = tl.p_desired_m - t.p_m;
  put(b, e);
  put(b, e.norm());
  put(b, t.beta_rad);
  put(b, tl.beta_c_rad);
  put(b, tl.thrust_n);
  put(b, tl.torque_nm);
  put(b, tl.sigma_true_mps2);
  put(b, tl.sigma_hat_mps2);
  put(b, tl.sigma_beta_hat_radps2);
  put(b, tl.catenary_tension_n);
  put(b, force_on_tool_n);
  put(b, tl.base_position_used_m);
  b += core::to_string(tl.catenary_status);
  b.push_back(',');
  end_row(b);
}

void base_row(std::string& b, const core::VehicleSample& base, const core::Vec2* force_on_base_n) {
  b.clear();
  put(b, base.step);
  put(b, base.t_s);
  put(b, base.p_m);
  put(b, base.v_mps);
  put(b, base.beta_rad);
  put(b, base.omega_radps);
  put(b, force_on_base_n);
  end_row(b);
}

void cable_row(std::string& b, const core::CableSample& c, int segments) {
  b.clear();
  put(b, c.step);
  put(b, c.t_s);
  put(b, c.force_on_base_n);
  put(b, c.force_on_tool_n);
  b += core::to_string(c.status);
  b.push_back(',');
  for (int i = 0; i <= segments; ++i) {
    const auto idx = static_cast<std::size_t>(i);
    put(b, idx < c.nodes_m.size() ? c.nodes_m[idx] : core::Vec2(NAN, NAN));
  }
  end_row(b);
}

OutFile open_csv(const std::filesystem::path& p, const std::string& header) {
  OutFile f(p, OutFile::Mode::kTruncate);
  f.write(header);
  f.write("\n");
  return f;
}

OutFile open_for_append(const std::filesystem::path& p) { return OutFile(p, OutFile::Mode::kAppend); }

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t from = 0;
  for (;;) {
    const std::size_t comma = line.find(',', from);
    out.push_back(line.substr(from, comma == std::string_view::npos ? std::string_view::npos : comma - from));
    if (comma == std::string_view::npos) return out;
    from = comma + 1;
  }
}

std::size_t column_of(const std::string& header, std::string_view name) {
  const auto names = split(header);
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return i;
  throw std::logic_error("recorder header has no column " + std::string(name));
}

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

void MetricsAccumulator::add(const core::StepRecord& r) {
  add(r.tool, r.telemetry, r.cable.force_on_tool_n, r.base.p_m);
}

void MetricsAccumulator::add(const core::VehicleSample& tool, const core::ToolTelemetry& telemetry,
                             const std::optional<core::Vec2>& cable_force_on_tool_n,
                             const std::optional<core::Vec2>& p_base_m) {
  const double e = (telemetry.p_desired_m - tool.p_m).norm();
  if (!std::isfinite(e) || !telemetry.sigma_hat_mps2.allFinite() || !std::isfinite(telemetry.thrust_n) ||
      (cable_force_on_tool_n && !cable_force_on_tool_n->allFinite()) || (p_base_m && !p_base_m->allFinite())) {
    ++non_finite_;
    return;
  }
  sum_sq_ += e * e;
  ++n_;
  if (e > max_) max_ = e;
  last_ = e;
  // Window [5 s, 10 s], robust to rounding of k * T.
  if (tool.t_s >= 5.0 - 1e-9 && tool.t_s <= 10.0 + 1e-9) {
    sum_sq_5_10_ += e * e;
    ++n_5_10_;
  }
}

TrackingMetrics MetricsAccumulator::result() const {
  TrackingMetrics m;
  m.steps = n_ + non_finite_;
  m.non_finite_values = non_finite_;
  m.rms_error_m = n_ ? std::sqrt(sum_sq_ / static_cast<double>(n_)) : 0.0;
  m.rms_error_5_10_m = n_5_10_ ? std::sqrt(sum_sq_5_10_ / static_cast<double>(n_5_10_)) : 0.0;
  m.max_error_m = max_;
  m.final_error_m = last_;
  return m;
}

nlohmann::json to_json(const TrackingMetrics& m) {
  return {{"rms_error_m", m.rms_error_m},         {"max_error_m", m.max_error_m},
          {"rms_error_5_10_m", m.rms_error_5_10_m}, {"final_error_m", m.final_error_m},
          {"steps", m.steps},                      {"non_finite_values", m.non_finite_values}};
}

RunRecorder::RunRecorder(const std::filesystem::path& dir, const core::Scenario& scenario)
    : dir_(dir), segments_(scenario.cable.segments) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw std::runtime_error("cannot create run folder '" + dir_.string() + "': " + ec.message());
  tool_ = open_csv(dir_ / "tool.csv", tool_header());
  base_ = open_csv(dir_ / "base.csv", base_header());
  cable_ = open_csv(dir_ / "cable.csv", cable_header(segments_));
  buf_.reserve(1024);
}

RunRecorder::RunRecorder(Resumed, const std::filesystem::path& dir, const core::Scenario& scenario)
    : dir_(dir),
      segments_(scenario.cable.segments),
      tool_(open_for_append(dir / "tool.csv")),
      base_(open_for_append(dir / "base.csv")),
      cable_(open_for_append(dir / "cable.csv")) {
  buf_.reserve(1024);
}

std::unique_ptr<RunRecorder> RunRecorder::resume(const std::filesystem::path& dir, const core::Scenario& scenario,
                                                 std::int64_t* last_step) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw std::runtime_error("cannot resume: run folder '" + dir.string() + "' does not exist");
  // Everything is checked and parsed before any file is changed, so a refused resume leaves the folder as it was.
  const CsvState tool = inspect_csv(dir / "tool.csv", tool_header());
  const CsvState base = inspect_csv(dir / "base.csv", base_header());
  const CsvState cable = inspect_csv(dir / "cable.csv", cable_header(scenario.cable.segments));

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

  MetricsAccumulator metrics;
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

RunRecorder::~RunRecorder() = default;  // each OutFile flushes and closes; call close() to see an error

void RunRecorder::record(const core::StepRecord& r) {
  tool_row(buf_, r.tool, r.telemetry, &r.cable.force_on_tool_n);
  tool_.write(buf_);
  base_row(buf_, r.base, &r.cable.force_on_base_n);
  base_.write(buf_);
  cable_row(buf_, r.cable, segments_);
  cable_.write(buf_);
  metrics_.add(r);
  count_row();
}

void RunRecorder::record(const PartialRecord& r) {
  if (r.tool && r.telemetry) {
    tool_row(buf_, *r.tool, *r.telemetry, r.cable ? &r.cable->force_on_tool_n : nullptr);
    tool_.write(buf_);
    metrics_.add(*r.tool, *r.telemetry, r.cable ? std::optional(r.cable->force_on_tool_n) : std::nullopt,
                 r.base ? std::optional(r.base->p_m) : std::nullopt);
  } else {
    ++gaps_.tool;
  }
  if (r.base) {
    base_row(buf_, *r.base, r.cable ? &r.cable->force_on_base_n : nullptr);
    base_.write(buf_);
  } else {
    ++gaps_.base;
  }
  if (r.cable) {
    cable_row(buf_, *r.cable, segments_);
    cable_.write(buf_);
  } else {
    ++gaps_.cable;
  }
  count_row();
}

void RunRecorder::count_row() {
  if (++since_flush_ >= kFlushEvery) flush();
}

void RunRecorder::flush() {
  since_flush_ = 0;
  tool_.flush();
  base_.flush();
  cable_.flush();
}

void RunRecorder::close() {
  since_flush_ = 0;
  // All three, even when one fails: the others' rows still reach the disk. The first error is reported.
  std::string error;
  for (OutFile* f : {&tool_, &base_, &cable_}) {
    try {
      f->close();
    } catch (const std::runtime_error& e) {
      if (error.empty()) error = e.what();
    }
  }
  if (!error.empty()) throw std::runtime_error(error);
}

void write_summary(const std::filesystem::path& dir, const core::Scenario& scenario,
                   const std::map<std::string, TrackingMetrics>& per_controller, const nlohmann::json& extra) {
  nlohmann::json j;
  j["scenario"] = scenario.name;
  j["scenario_hash"] = scenario_hash(scenario);
  nlohmann::json ctl = nlohmann::json::object();
  for (const auto& [name, m] : per_controller) ctl[name] = to_json(m);
  j["controllers"] = ctl;
  if (per_controller.count("sf") && per_controller.count("ehgo") && per_controller.at("ehgo").rms_error_m > 0.0) {
    j["sf_over_ehgo_rms_ratio"] = per_controller.at("sf").rms_error_m / per_controller.at("ehgo").rms_error_m;
  }
  j["parameters"] = scenario_to_json(scenario);
  j["defaults_used"] = scenario.defaults_used;
  for (auto it = extra.begin(); extra.is_object() && it != extra.end(); ++it) j[it.key()] = it.value();
  write_file_atomically(dir / "summary.json", j.dump(2) + "\n");
}

namespace {

/// p as a gnuplot single-quoted string: nothing is special inside one but the quote itself, written twice
/// (no backquote substitution, no macros). A line break would end the command, so it is refused.
bool gnuplot_quoted(const std::filesystem::path& p, std::string* out, std::string* why) {
  const std::string s = p.string();
  if (s.find_first_of("\n\r") != std::string::npos) {
    if (why) *why = "the path '" + s + "' holds a line break, which a gnuplot script cannot quote";
    return false;
  }
  out->assign(1, '\'');
  for (const char c : s) {
    out->push_back(c);
    if (c == '\'') out->push_back('\'');
  }
  out->push_back('\'');
  return true;
}

/// Runs argv (no shell: the arguments reach the program as they are), its stdout and stderr into *output.
/// Returns the exit status, or -1 with *output saying why it could not run or was killed.
int run_program(const std::vector<std::string>& args, std::string* output) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    *output = std::string("pipe: ") + std::strerror(errno);
    return -1;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  if (rc != 0) {
    ::close(fds[0]);
    *output = "cannot start " + args[0] + ": " + std::strerror(rc);
    return -1;
  }
  char buf[512];
  for (;;) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    output->append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      *output += std::string("waitpid: ") + std::strerror(errno);
      return -1;
    }
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  *output += args[0] + " was killed by signal " + std::to_string(WTERMSIG(status));
  return -1;
}

}  // namespace

bool write_tracking_plot(const std::filesystem::path& png, const std::map<std::string, std::filesystem::path>& runs,
                         std::string* why) {
  if (runs.empty()) {
    if (why) *why = "no runs to plot";
    return false;
  }
  const std::filesystem::path script = png.parent_path() / "tracking.gp";
  std::map<std::string, std::string> csv;  // controller -> its quoted tool.csv
  std::string q_png;
  if (!gnuplot_quoted(png, &q_png, why)) return false;
  for (const auto& [name, dir] : runs)
    if (!gnuplot_quoted(dir / "tool.csv", &csv[name], why)) return false;
  std::ostringstream g;
  const std::string& first = csv.begin()->second;
  g << "set terminal pngcairo size 1400,900 font 'sans,10'\n"
    << "set output " << q_png << "\n"
    << "set datafile separator ','\nset key autotitle columnhead\nset grid\n"
    << "set multiplot layout 2,2 title 'Tool UAV tracking'\n"
    << "set xlabel 't [s]'\nset ylabel 'x [m]'\nset title '(a) x tracking'\n"
    << "plot " << first << " using 2:3 with lines lw 2 dt 2 lc 'black' title 'desired'";
  for (const auto& [name, dir] : runs)
    g << ", " << csv[name] << " using 2:5 with lines lw 1.5 title '" << name << "'";
  g << "\nset ylabel 'y [m]'\nset title '(a) y tracking'\n"
    << "plot " << first << " using 2:4 with lines lw 2 dt 2 lc 'black' title 'desired'";
  for (const auto& [name, dir] : runs)
    g << ", " << csv[name] << " using 2:6 with lines lw 1.5 title '" << name << "'";
  int panel = 0;
  for (const auto& [name, dir] : runs) {
    if (panel++ == 2) break;
    g << "\nset ylabel 'error [m]'\nset title '(" << (panel == 1 ? 'b' : 'c') << ") " << name
      << " tracking error'\n"
      << "plot " << csv[name] << " using 2:7 with lines title 'e_x', '' using 2:8 with lines title 'e_y'";
  }
  g << "\nunset multiplot\n";
  write_file_atomically(script, g.str());

  std::error_code ec;
  std::filesystem::remove(png, ec);  // so that a figure gnuplot could not write is not mistaken for this one
  std::string out;
  const int rc = run_program({"gnuplot", script.string()}, &out);
  if (rc != 0) {
    if (why) *why = rc < 0 ? out + " (is gnuplot installed?)" : "gnuplot failed (exit status " + std::to_string(rc) + "): " + out;
    return false;
  }
  if (std::filesystem::file_size(png, ec) == 0 || ec) {
    if (why) *why = "gnuplot wrote no '" + png.string() + "'" + (out.empty() ? std::string() : ": " + out);
    return false;
  }
  return true;
}

}  // namespace tandem::io
