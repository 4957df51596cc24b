#include "tandem/sweep/results.hpp"

#include <charconv>
#include <utility>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace tandem::sweep {

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::kOk: return "ok";
    case RunStatus::kSaturated: return "saturated";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kRefused: return "refused";
    case RunStatus::kError: return "error";
  }
  return "error";
}

std::optional<RunStatus> parse_status(std::string_view s) {
  for (const RunStatus r : {RunStatus::kOk, RunStatus::kSaturated, RunStatus::kDiverged, RunStatus::kRefused, RunStatus::kError})
    if (s == to_string(r)) return r;
  return std::nullopt;
}

std::string format_number(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string csv_field(std::string_view text) {
  std::string t(text);
  for (char& c : t)
    if (c == '\n' || c == '\r') c = ' ';
  if (t.find_first_of(",\"") == std::string::npos) return t;
  std::string out = "\"";
  for (const char c : t) {
    out.push_back(c);
    if (c == '"') out.push_back('"');
  }
  return out + "\"";
}

std::vector<std::string> split_csv(std::string_view line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back().push_back('"');
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back().push_back(c);
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back().push_back(c);
    }
  }
  if (quoted) throw std::invalid_argument("unterminated quoted field");
  return out;
}

std::string results_header(const std::vector<std::string>& value_columns, const std::string& window_column) {
  std::string h = "run";
  for (const auto& c : value_columns) {
    h += ',';
    h += csv_field(c);
  }
  h += ",status,event_step,steps,rms_error_m,max_error_m,";
  h += window_column;
  h += ",final_error_m,peak_tension_n,peak_thrust_n,peak_tilt_rad,reason";
  return h;
}

std::string results_row(std::int64_t run, const std::vector<std::string>& value_texts, const RunOutcome& r) {
  std::string b = std::to_string(run);
  const auto field = [&b](const std::string& f) {
    b += ',';
    b += f;
  };
  for (const auto& v : value_texts) field(csv_field(v));
  field(to_string(r.status));
  field(r.event_step ? std::to_string(*r.event_step) : std::string());
  field(std::to_string(r.steps));
  const bool measured = r.status == RunStatus::kOk || r.status == RunStatus::kSaturated;
  // A failed run has no metrics; a value that means nothing (no step in the window) is empty too.
  const io::TrackingMetrics& m = r.metrics;
  for (const auto& [meant, v] : {std::pair{m.tracked(), m.rms_error_m}, std::pair{m.tracked(), m.max_error_m},
                                 std::pair{m.window_tracked(), m.rms_error_5_10_m}, std::pair{m.tracked(), m.final_error_m},
                                 std::pair{true, r.peak_tension_n}, std::pair{true, r.peak_thrust_n},
                                 std::pair{true, r.peak_tilt_rad}})
    field(measured && meant ? format_number(v) : std::string());
  field(csv_field(r.reason));
  b += '\n';
  return b;
}

ResultsTable read_results(const std::filesystem::path& path, const std::string& header, bool allow_partial_tail,
                          std::string* dropped) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open '" + path.string() + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const auto fail = [&](std::size_t line, const std::string& why) -> std::runtime_error {
    return std::runtime_error(path.string() + ":" + std::to_string(line) + ": " + why);
  };
  ResultsTable t;
  const std::size_t first = text.find('\n');
  if (first == std::string::npos) throw fail(1, "no header line");
  t.header = text.substr(0, first);
  if (t.header != header) throw fail(1, "the header is not this sweep's (results of another sweep?)");
  const std::size_t fields = split_csv(header).size();
  std::size_t pos = first + 1, line = 1;
  while (pos < text.size()) {
    ++line;
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) {
      if (!allow_partial_tail) throw fail(line, "the last line is incomplete (no line break)");
      if (dropped) *dropped = "an incomplete last line (line " + std::to_string(line) + ")";
      break;
    }
    const std::string_view row(text.data() + pos, nl - pos);
    std::vector<std::string> f;
    try {
      f = split_csv(row);
    } catch (const std::invalid_argument& e) {
      throw fail(line, e.what());
    }
    if (f.size() != fields)
      throw fail(line, std::to_string(f.size()) + " fields, the header has " + std::to_string(fields));
    std::int64_t id = -1;
    const auto r = std::from_chars(f[0].data(), f[0].data() + f[0].size(), id);
    if (r.ec != std::errc() || r.ptr != f[0].data() + f[0].size() || id < 0) throw fail(line, "run id '" + f[0] + "' is not a number");
    if (!parse_status(f[fields - 11])) throw fail(line, "status '" + f[fields - 11] + "' unknown");
    if (!t.rows.emplace(id, std::string(row) + "\n").second) throw fail(line, "run " + f[0] + " appears twice");
    pos = nl + 1;
  }
  return t;
}

std::string results_text(const ResultsTable& t) {
  std::string out = t.header + "\n";
  for (const auto& [id, row] : t.rows) out += row;
  return out;
}

ResultsTable merge_results(const std::vector<ResultsTable>& parts, std::int64_t total) {
  ResultsTable out;
  if (parts.empty()) throw std::invalid_argument("nothing to merge");
  out.header = parts.front().header;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    if (parts[p].header != out.header) throw std::invalid_argument("part " + std::to_string(p + 1) + " has another header");
    for (const auto& [id, row] : parts[p].rows)
      if (!out.rows.emplace(id, row).second)
        throw std::invalid_argument("run " + std::to_string(id) + " appears in two of the parts");
  }
  if (total >= 0) {
    std::string missing;
    std::int64_t n_missing = 0;
    for (std::int64_t id = 0; id < total; ++id) {
      if (out.rows.count(id)) continue;
      if (++n_missing <= 5) missing += (missing.empty() ? "" : ", ") + std::to_string(id);
    }
    if (n_missing > 0)
      throw std::invalid_argument(std::to_string(n_missing) + " of " + std::to_string(total) + " runs missing (runs " +
                                  missing + (n_missing > 5 ? ", ..." : "") + ")");
    if (!out.rows.empty() && out.rows.rbegin()->first >= total)
      throw std::invalid_argument("run " + std::to_string(out.rows.rbegin()->first) + " is beyond the sweep's " +
                                  std::to_string(total) + " runs");
  }
  return out;
}

}  // namespace tandem::sweep
