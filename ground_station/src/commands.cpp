#include "commands.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <vector>

namespace tandem::ground_station {

const char* const kCommandHelp =
    "commands:\n"
    "  waypoint X Y DURATION [X Y DURATION ...]       append waypoints (world frame m, durations s)\n"
    "  waypoint X Y Z DURATION [YAW]                  3-D run: one waypoint; YAW (rad) reached at it, else kept\n"
    "  hold                                           drop the pending segments and hold\n"
    "  disturb AXIS sin AMP FREQ_RADPS PHASE_RAD [START_S]  base disturbance A sin(w (t - t0) + phi)\n"
    "  disturb AXIS step AMP [START_S]                base disturbance A from t0 on\n"
    "  disturb AXIS off [START_S]                     axis undisturbed\n"
    "AXIS is x or y; in a 3-D run x, y or z.\n"
    "  status                                         latest recorded step\n"
    "  stop                                           stop the run\n"
    "  help                                           this text\n"
    "START_S is simulation time; default: the latest recorded time.\n";

namespace {

const char* const kAxisName[] = {"x", "y", "z"};  // DisturbanceCommand::axis 0, 1, 2

bool number(const std::string& w, double* out) {
  // The whole word must be the number: strtod stops at the first byte it cannot use (the line was
  // checked for NUL and control bytes before, so c_str() holds all of it).
  char* end = nullptr;
  *out = std::strtod(w.c_str(), &end);
  return !w.empty() && end == w.c_str() + w.size() && std::isfinite(*out);
}

}  // namespace

std::string bounded_quote(const std::string& text, std::size_t max_bytes) {
  std::size_t n = std::min(text.size(), max_bytes);
  // Do not cut a UTF-8 sequence: back up to the start of the character that would be cut.
  if (n < text.size())
    while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80) --n;
  std::string out = "'";
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += static_cast<char>(c);
    }
  }
  out += n < text.size() ? "\u2026'" : "'";
  return out;
}

std::string check_line_bytes(const std::string& line) {
  if (line.size() > kMaxLineBytes)
    return "line of " + std::to_string(line.size()) + " bytes: at most " + std::to_string(kMaxLineBytes);
  for (std::size_t i = 0; i < line.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(line[i]);
    if ((c < 0x20 && c != '\t') || c == 0x7f) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "control byte 0x%02x at column %zu", c, i + 1);
      return std::string(buf) + ": refused";
    }
  }
  return "";
}

LineReader::LineReader(OnLine on_line, OnError on_error, std::size_t max_line_bytes)
    : on_line_(std::move(on_line)), on_error_(std::move(on_error)), max_(max_line_bytes) {}

void LineReader::feed(const char* data, std::size_t n) {
  // At most max_ + 1 bytes are held: the line and a "\r" before its newline.
  for (std::size_t i = 0; i < n;) {
    const char* nl = static_cast<const char*>(std::memchr(data + i, '\n', n - i));
    const std::size_t end = nl ? static_cast<std::size_t>(nl - data) : n;
    if (!discarding_) {
      const std::size_t take = end - i;
      if (buf_.size() + take > max_ + 1) {
        buf_.append(data + i, max_ + 1 - buf_.size());
        on_error_("line longer than " + std::to_string(max_) + " bytes refused (discarded up to its newline): " +
                  bounded_quote(buf_));
        std::string().swap(buf_);
        discarding_ = true;
      } else {
        buf_.append(data + i, take);
      }
    }
    if (!nl) return;
    if (!discarding_) {
      std::string line;
      line.swap(buf_);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.size() > max_)
        on_error_("line longer than " + std::to_string(max_) + " bytes refused: " + bounded_quote(line));
      else
        on_line_(line);
    }
    discarding_ = false;
    i = end + 1;
  }
}

void LineReader::finish() {
  if (!discarding_ && !buf_.empty()) {
    std::string line = std::move(buf_);
    buf_.clear();
    if (line.back() == '\r') line.pop_back();
    on_line_(line);
  }
  buf_.clear();
  discarding_ = false;
}

ParseResult parse_command(const std::string& line, const core::CommandLimits& lim, int dimension) {
  ParseResult r;
  if (std::string why = check_line_bytes(line); !why.empty()) {
    r.error = why;
    return r;
  }
  std::istringstream in(line.substr(0, line.find('#')));
  std::vector<std::string> w;
  for (std::string s; in >> s;) w.push_back(s);
  if (w.empty()) return r;
  const std::string verb_shown = w[0].size() > kMaxQuoteBytes ? bounded_quote(w[0]) : w[0];
  auto fail = [&](const std::string& msg) {
    r.error = verb_shown + ": " + msg;
    return r;
  };
  auto num = [&](std::size_t i, const char* what, double* out) {
    if (i >= w.size()) {
      r.error = verb_shown + ": missing " + what;
      return false;
    }
    if (!number(w[i], out)) {
      r.error = verb_shown + ": " + what + " = " + bounded_quote(w[i]) + " is not a finite number";
      return false;
    }
    return true;
  };
  const std::string& verb = w[0];
  if (verb == "stop" || verb == "help" || verb == "status" || verb == "hold") {
    if (w.size() != 1) return fail("takes no argument");
    if (verb == "stop") r.command = StopCommand{};
    else if (verb == "help") r.command = HelpCommand{};
    else if (verb == "status") r.command = StatusCommand{};
    else if (dimension == 3) {
      core::TrajectoryCommand3 c;
      c.hold = true;
      r.command = c;
    } else {
      core::TrajectoryCommand c;
      c.hold = true;
      r.command = c;
    }
    return r;
  }
  if (verb == "waypoint" && dimension == 3) {
    // One waypoint a line: its yaw is optional (docs/MODEL.md, "Trajectory commands in 3-D").
    if (w.size() != 5 && w.size() != 6) return fail("expected X Y Z DURATION [YAW]");
    double x = 0, y = 0, z = 0, d = 0, yaw = 0;
    if (!num(1, "X", &x) || !num(2, "Y", &y) || !num(3, "Z", &z) || !num(4, "DURATION", &d)) return r;
    core::CommandWaypoint3 wp{core::Waypoint3{core::Vec3(x, y, z), d}, std::nullopt};
    if (w.size() == 6) {
      if (!num(5, "YAW", &yaw)) return r;
      wp.yaw_rad = yaw;
    }
    core::TrajectoryCommand3 c;
    c.waypoints.push_back(wp);
    // The tool's own check (its command id is the station's, given when sent).
    c.command_id = 1;
    if (const std::string why = core::check_command(c, lim.control_period_s); !why.empty()) return fail(why);
    c.command_id = 0;
    r.command = c;
    return r;
  }
  if (verb == "waypoint") {
    if (w.size() < 4 || (w.size() - 1) % 3 != 0) return fail("expected X Y DURATION [X Y DURATION ...]");
    if ((w.size() - 1) / 3 > core::limits::kMaxWaypoints)
      return fail(std::to_string((w.size() - 1) / 3) + " waypoints: at most " +
                  std::to_string(core::limits::kMaxWaypoints) + " per command");
    core::TrajectoryCommand c;
    for (std::size_t i = 1; i + 2 < w.size(); i += 3) {
      double x = 0, y = 0, d = 0;
      if (!num(i, "X", &x) || !num(i + 1, "Y", &y) || !num(i + 2, "DURATION", &d)) return r;
      const core::Waypoint wp{core::Vec2(x, y), d};
      const std::string why = core::check_waypoint(wp, "waypoints[" + std::to_string(c.waypoints.size()) + "]",
                                                   lim.control_period_s);
      if (!why.empty()) return fail(why);
      c.waypoints.push_back(wp);
    }
    r.command = c;
    return r;
  }
  if (verb == "disturb") {
    // The axes are the run's dimension's: x, y planar; x, y, z in 3-D (the base's own check, core::check_command).
    const bool space = dimension == 3;
    if (w.size() < 3) return fail(space ? "expected AXIS (x|y|z) and KIND (sin|step|off)"
                                        : "expected AXIS (x|y) and KIND (sin|step|off)");
    DisturbanceRequest d;
    if (w[1] == "x") d.cmd.axis = 0;
    else if (w[1] == "y") d.cmd.axis = 1;
    else if (w[1] == "z" && space) d.cmd.axis = 2;
    else if (w[1] == "z") return fail("AXIS = 'z': a dimension: 2 run's base has the axes x and y only");
    else return fail("AXIS = " + bounded_quote(w[1]) + (space ? ": must be x, y or z" : ": must be x or y"));
    auto& a = d.cmd.disturbance;
    std::size_t start_at = 0;
    if (w[2] == "sin") {
      a.kind = core::DisturbanceKind::kSinusoid;
      if (!num(3, "AMP", &a.amplitude) || !num(4, "FREQ_RADPS", &a.angular_frequency_radps) ||
          !num(5, "PHASE_RAD", &a.phase_rad))
        return r;
      start_at = 6;
    } else if (w[2] == "step") {
      a.kind = core::DisturbanceKind::kStep;
      if (!num(3, "AMP", &a.amplitude)) return r;
      start_at = 4;
    } else if (w[2] == "off") {
      a.kind = core::DisturbanceKind::kOff;
      start_at = 3;
    } else {
      return fail("KIND = " + bounded_quote(w[2]) + ": must be sin, step or off");
    }
    if (w.size() > start_at + 1) return fail("too many arguments");
    if (w.size() == start_at + 1) {
      if (!num(start_at, "START_S", &a.start_s)) return r;
      d.start_given = true;
    }
    const std::string why = core::check_disturbance(a, std::string("disturbance.") + kAxisName[d.cmd.axis], lim);
    if (!why.empty()) return fail(why);
    r.command = d;
    return r;
  }
  return fail("unknown command (try 'help')");
}

std::string describe(const Command& c) {
  std::ostringstream o;
  if (const auto* t = std::get_if<core::TrajectoryCommand>(&c)) {
    if (t->hold) return "hold";
    o << "waypoint";
    for (const auto& w : t->waypoints) o << " (" << w.p_m.x() << ", " << w.p_m.y() << ") in " << w.duration_s << " s";
  } else if (const auto* t3 = std::get_if<core::TrajectoryCommand3>(&c)) {
    if (t3->hold) return "hold";
    o << "waypoint";
    for (const auto& w : t3->waypoints) {
      const core::Vec3& p = w.waypoint.p_m;
      o << " (" << p.x() << ", " << p.y() << ", " << p.z() << ") in " << w.waypoint.duration_s << " s";
      if (w.yaw_rad) o << ", yaw " << *w.yaw_rad << " rad";
    }
  } else if (const auto* d = std::get_if<DisturbanceRequest>(&c)) {
    const auto& a = d->cmd.disturbance;
    o << "disturb " << (d->cmd.axis >= 0 && d->cmd.axis < 3 ? kAxisName[d->cmd.axis] : "?") << ' '
      << core::to_string(a.kind);
    if (a.kind == core::DisturbanceKind::kSinusoid)
      o << " A=" << a.amplitude << " w=" << a.angular_frequency_radps << " rad/s phi=" << a.phase_rad;
    if (a.kind == core::DisturbanceKind::kStep) o << " A=" << a.amplitude;
    o << " from t=" << a.start_s << " s";
  } else if (std::holds_alternative<StopCommand>(c)) {
    o << "stop";
  } else if (std::holds_alternative<HelpCommand>(c)) {
    o << "help";
  } else {
    o << "status";
  }
  return o.str();
}

}  // namespace tandem::ground_station
