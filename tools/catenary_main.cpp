// tandem-catenary: JSON-lines calculator for the quasi-static catenary (tandem::core::solve_catenary) and
// the lumped-mass cable's static equilibrium (tandem::core::solve_cable_statics).
//
// Thin adapter: read a line -> validate every key (naming it) -> convert -> call the core -> write a line.
// One output line per input line, flushed, and a bad line never stops the stream.
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "tandem/core/cable.hpp"
#include "tandem/core/catenary.hpp"

namespace {

using nlohmann::json;
using nlohmann::ordered_json;
using tandem::core::Vec2;
using tandem::core::Vec3;

constexpr const char* kUsage =
    "usage: tandem-catenary [--help]\n"
    "\n"
    "Reads one JSON object per line on stdin and writes one JSON object per line on stdout (flushed).\n"
    "\n"
    "Input keys:\n"
    "  p_base, p_tool       [x, y] (y up) or [x, y, z] (z up), metres; both of the same dimension\n"
    "  length_m             cable length L > 0\n"
    "  lambda_kgpm          mass per unit length > 0\n"
    "  g_mps2               gravity > 0 (optional, default 9.81)\n"
    "  segments             optional integer N >= 1: static equilibrium of the N-segment lumped-mass\n"
    "                       cable instead of the catenary\n"
    "  axial_stiffness_n    optional EA > 0 with segments (default: inextensible)\n"
    "\n"
    "Output:\n"
    "  {\"status\":\"ok\", \"a_m\":a, \"horizontal_tension_n\":H, \"force_on_tool_n\":[..],\n"
    "   \"force_on_base_n\":[..]}   plus \"vertex_m\" (2-D catenary) or \"segments\" and \"nodes_m\"\n"
    "  {\"status\":\"taut\"|\"invalid\", \"error\":\"line N: ...\"}\n"
    "Forces are those the cable exerts on each end (N, world frame). With segments, a_m = H / (lambda g).\n"
    "\n"
    "Example:\n"
    "  echo '{\"p_base\":[0,0],\"p_tool\":[7,2],\"length_m\":10,\"lambda_kgpm\":0.5}' | tandem-catenary\n";

// Longest input line [bytes], newline excluded; longest part of an input quoted in an error [bytes].
constexpr std::size_t kMaxLineBytes = 4096;
constexpr std::size_t kMaxQuoteBytes = 40;

// A number in an error message: at most 6 significant digits (1e+300, never 300 digits).
std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// At most kMaxQuoteBytes of `text` (not cutting a UTF-8 sequence), then "…".
std::string bounded(const std::string& text) {
  if (text.size() <= kMaxQuoteBytes) return text;
  std::size_t n = kMaxQuoteBytes;
  while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80) --n;
  return text.substr(0, n) + "\u2026";
}

// Every '...' span of a library message cut to kMaxQuoteBytes (nlohmann quotes the token it stopped at,
// which can be a whole line of digits).
std::string bound_quotes(const std::string& msg) {
  std::string out;
  std::size_t i = 0;
  while (i < msg.size()) {
    const std::size_t open = msg.find('\'', i);
    if (open == std::string::npos) break;
    const std::size_t close = msg.find('\'', open + 1);
    if (close == std::string::npos) break;
    out += msg.substr(i, open + 1 - i) + bounded(msg.substr(open + 1, close - open - 1)) + "'";
    i = close + 1;
  }
  return out + (i < msg.size() ? bounded(msg.substr(i)) : "");
}

// A rejected line: the message names the key and the value.
struct LineError : std::runtime_error {
  const char* status;
  LineError(const std::string& msg, const char* st = "invalid") : std::runtime_error(msg), status(st) {}
};

const char* type_name(const json& j) {
  if (j.is_boolean()) return "boolean";
  return j.type_name();
}

std::string value_text(const json& j) {
  if (j.is_number_float()) return fmt(j.get<double>());
  return bounded(j.dump(-1, ' ', false, json::error_handler_t::replace));
}

double get_positive(const json& obj, const char* key, std::optional<double> fallback) {
  const auto it = obj.find(key);
  if (it == obj.end()) {
    if (fallback) return *fallback;
    throw LineError(std::string("missing key ") + key);
  }
  if (!it->is_number()) {
    throw LineError(std::string(key) + " = " + value_text(*it) + ": expected a number, got " + type_name(*it));
  }
  const double v = it->get<double>();
  if (!std::isfinite(v)) throw LineError(std::string(key) + " = " + fmt(v) + ": must be finite");
  if (!(v > 0.0)) throw LineError(std::string(key) + " = " + value_text(*it) + ": must be > 0");
  return v;
}

std::vector<double> get_point(const json& obj, const char* key) {
  const auto it = obj.find(key);
  if (it == obj.end()) throw LineError(std::string("missing key ") + key);
  const std::string expect = std::string(key) + ": expected an array of 2 or 3 numbers";
  if (!it->is_array()) throw LineError(expect + ", got " + type_name(*it));
  if (it->size() != 2 && it->size() != 3) {
    throw LineError(expect + ", got " + std::to_string(it->size()) + " elements");
  }
  std::vector<double> p;
  for (std::size_t i = 0; i < it->size(); ++i) {
    const json& e = (*it)[i];
    const std::string name = std::string(key) + "[" + std::to_string(i) + "]";
    if (!e.is_number()) throw LineError(expect + "; " + name + " is a " + type_name(e));
    const double v = e.get<double>();
    if (!std::isfinite(v)) throw LineError(name + " = " + fmt(v) + ": must be finite");
    p.push_back(v);
  }
  return p;
}

ordered_json vec_json(const Vec2& v) { return ordered_json::array({v.x(), v.y()}); }
ordered_json vec_json(const Vec3& v) { return ordered_json::array({v.x(), v.y(), v.z()}); }

const char* status_name(tandem::core::CableStatus s) {
  using tandem::core::CableStatus;
  if (s == CableStatus::kOk) return "ok";
  if (s == CableStatus::kTaut) return "taut";
  return "invalid";
}

// The lumped-mass statics in the vertical plane through both ends (planar solver), mapped back to 3-D.
ordered_json solve_segments(const std::vector<double>& pb, const std::vector<double>& pt,
                            const tandem::core::CableParams& cp) {
  try {
    tandem::core::validate(cp, "cable");
  } catch (const std::invalid_argument& e) {
    throw LineError(e.what());
  }
  const bool three_d = pb.size() == 3;
  Vec2 base2;
  Vec2 tool2;
  double ux = 1.0;  // unit horizontal direction base -> tool (3-D)
  double uy = 0.0;
  if (three_d) {
    const double dx = pt[0] - pb[0];
    const double dy = pt[1] - pb[1];
    const double rho = std::hypot(dx, dy);
    if (rho > 0.0 && std::isfinite(rho)) {
      ux = dx / rho;
      uy = dy / rho;
    }
    base2 = Vec2(0.0, pb[2]);
    tool2 = Vec2(std::isfinite(rho) ? rho : std::numeric_limits<double>::max(), pt[2]);
  } else {
    base2 = Vec2(pb[0], pb[1]);
    tool2 = Vec2(pt[0], pt[1]);
  }
  tandem::core::CableStatics st;
  try {
    st = tandem::core::solve_cable_statics(cp, base2, tool2);
  } catch (const std::exception& e) {
    throw LineError(std::string("cable statics: ") + e.what());
  }
  if (st.status != tandem::core::CableStatus::kOk) {
    throw LineError(std::string("cable statics: ") + tandem::core::to_string(st.status), status_name(st.status));
  }
  const double w = cp.lambda_kgpm * cp.g_mps2;
  ordered_json out;
  out["status"] = "ok";
  out["a_m"] = std::fabs(st.force_on_tool_n.x()) / w;
  out["horizontal_tension_n"] = std::fabs(st.force_on_tool_n.x());
  ordered_json nodes = ordered_json::array();
  if (three_d) {
    const auto lift = [&](const Vec2& v2, double x0, double y0) {
      return Vec3(x0 + v2.x() * ux, y0 + v2.x() * uy, v2.y());
    };
    out["force_on_tool_n"] = vec_json(lift(st.force_on_tool_n, 0.0, 0.0));
    out["force_on_base_n"] = vec_json(lift(st.force_on_base_n, 0.0, 0.0));
    for (const Vec2& n : st.nodes_m) nodes.push_back(vec_json(lift(n, pb[0], pb[1])));
  } else {
    out["force_on_tool_n"] = vec_json(st.force_on_tool_n);
    out["force_on_base_n"] = vec_json(st.force_on_base_n);
    for (const Vec2& n : st.nodes_m) nodes.push_back(vec_json(n));
  }
  out["segments"] = cp.segments;
  out["nodes_m"] = std::move(nodes);
  return out;
}

ordered_json solve_line(const json& in) {
  if (!in.is_object()) throw LineError(std::string("expected a JSON object, got ") + type_name(in));
  static constexpr std::string_view kKeys[] = {"p_base",   "p_tool",   "length_m",         "lambda_kgpm",
                                               "g_mps2",   "segments", "axial_stiffness_n"};
  for (const auto& item : in.items()) {
    bool known = false;
    for (const auto k : kKeys) known = known || item.key() == k;
    if (!known) throw LineError("unknown key \"" + bounded(item.key()) + "\"");
  }
  const std::vector<double> pb = get_point(in, "p_base");
  const std::vector<double> pt = get_point(in, "p_tool");
  if (pb.size() != pt.size()) {
    throw LineError("p_base and p_tool must have the same dimension (" + std::to_string(pb.size()) + " vs " +
                    std::to_string(pt.size()) + ")");
  }
  tandem::core::CatenaryParams prm;
  prm.length_m = get_positive(in, "length_m", std::nullopt);
  prm.lambda_kgpm = get_positive(in, "lambda_kgpm", std::nullopt);
  prm.g_mps2 = get_positive(in, "g_mps2", 9.81);

  const auto seg = in.find("segments");
  if (seg != in.end()) {
    if (!seg->is_number_integer() || seg->get<long long>() < 1 ||
        seg->get<long long>() > std::numeric_limits<int>::max()) {
      throw LineError("segments = " + value_text(*seg) + ": must be an integer >= 1");
    }
    tandem::core::CableParams cp;
    cp.length_m = prm.length_m;
    cp.lambda_kgpm = prm.lambda_kgpm;
    cp.g_mps2 = prm.g_mps2;
    cp.segments = static_cast<int>(seg->get<long long>());
    cp.axial_stiffness_n = get_positive(in, "axial_stiffness_n", std::numeric_limits<double>::infinity());
    return solve_segments(pb, pt, cp);
  }
  if (in.contains("axial_stiffness_n")) throw LineError("axial_stiffness_n is only used together with segments");

  ordered_json out;
  // The fields the planar and the 3-D solution share, in this order (the planar one adds its vertex).
  auto solved = [&out](const auto& r) {
    if (r.status != tandem::core::CatenaryStatus::kOk) throw LineError(r.error, to_string(r.status));
    out["status"] = "ok";
    out["a_m"] = r.a_m;
    out["horizontal_tension_n"] = r.horizontal_tension_n;
    out["force_on_tool_n"] = vec_json(r.force_on_tool_n);
    out["force_on_base_n"] = vec_json(r.force_on_base_n);
  };
  if (pb.size() == 2) {
    const auto r = tandem::core::solve_catenary(Vec2(pb[0], pb[1]), Vec2(pt[0], pt[1]), prm);
    solved(r);
    out["vertex_m"] = vec_json(r.vertex_m);
  } else {
    solved(tandem::core::solve_catenary(Vec3(pb[0], pb[1], pb[2]), Vec3(pt[0], pt[1], pt[2]), prm));
  }
  return out;
}

// "parse error at column C: <reason>" from nlohmann's message.
std::string parse_error_text(const json::parse_error& e) {
  const std::string what = e.what();
  std::string reason = what;
  const auto col = what.find("column ");
  if (col != std::string::npos) {
    const auto colon = what.find(": ", col);
    if (colon != std::string::npos) reason = what.substr(colon + 2);
  }
  return "parse error at column " + std::to_string(e.byte) + ": " + reason;
}

// "" or why the line's bytes are refused before parsing: NUL and other control bytes (tab excepted).
std::string check_bytes(const std::string& line) {
  for (std::size_t i = 0; i < line.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(line[i]);
    if ((c < 0x20 && c != '\t') || c == 0x7f) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "control byte 0x%02x at column %zu: refused", c, i + 1);
      return buf;
    }
  }
  return "";
}

std::string error_line(long long line_no, const std::string& msg) {
  ordered_json out = ordered_json::object();
  out["status"] = "invalid";
  out["error"] = "line " + std::to_string(line_no) + ": " + msg;
  return out.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string process_line(std::string line, long long line_no) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::string prefix = "line " + std::to_string(line_no) + ": ";
  ordered_json out;
  try {
    if (line.size() > kMaxLineBytes)
      throw LineError("line of " + std::to_string(line.size()) + " bytes: at most " + std::to_string(kMaxLineBytes));
    if (std::string why = check_bytes(line); !why.empty()) throw LineError(why);
    if (line.find_first_not_of(" \t") == std::string::npos) throw LineError("empty line");
    json in;
    try {
      in = json::parse(line);
    } catch (const json::parse_error& e) {
      throw LineError(bound_quotes(parse_error_text(e)));
    } catch (const json::exception& e) {  // e.g. out_of_range.406: number overflow parsing '1e999'
      const std::string what = e.what();
      const auto close = what.find("] ");
      throw LineError("parse error: " + bound_quotes(close == std::string::npos ? what : what.substr(close + 2)));
    }
    out = solve_line(in);
  } catch (const LineError& e) {
    out = ordered_json::object();
    out["status"] = e.status;
    out["error"] = prefix + e.what();
  } catch (const std::exception& e) {  // anything unexpected still yields exactly one line
    out = ordered_json::object();
    out["status"] = "invalid";
    out["error"] = prefix + "internal error: " + e.what();
  }
  // Invalid UTF-8 in an echoed key or value must not abort the stream: replace it.
  return out.dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    }
    std::cerr << "tandem-catenary: unknown argument '" << a << "'\n\n" << kUsage;
    return 2;
  }
  // Lines are read with bounded memory: at most kMaxLineBytes + 1 bytes ("\r") are held; a longer line
  // gets one refusal, as soon as it passes the limit, and is skipped up to its newline.
  std::string line;
  long long line_no = 0;
  bool skipping = false;
  char chunk[65536];
  for (;;) {
    const ssize_t got = ::read(STDIN_FILENO, chunk, sizeof chunk);  // what is there: replies stay per line
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;  // end of input (or a read error)
    const std::size_t n = static_cast<std::size_t>(got);
    for (std::size_t i = 0; i < n; ++i) {
      const char c = chunk[i];
      if (c == '\n') {
        ++line_no;
        if (!skipping) std::cout << process_line(std::move(line), line_no) << '\n' << std::flush;
        line.clear();
        skipping = false;
        continue;
      }
      if (skipping) continue;
      if (line.size() == kMaxLineBytes + 1) {
        std::cout << error_line(line_no + 1, "line longer than " + std::to_string(kMaxLineBytes) +
                                                 " bytes refused (skipped up to its newline): '" + bounded(line) + "'")
                  << '\n' << std::flush;
        std::string().swap(line);
        skipping = true;
        continue;
      }
      line += c;
    }
  }
  if (!skipping && !line.empty()) std::cout << process_line(std::move(line), ++line_no) << '\n' << std::flush;
  return 0;
}
