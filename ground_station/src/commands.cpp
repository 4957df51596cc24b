#include "commands.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace tandem::ground_station {

const char* const kCommandHelp =
    "commands:\n"
    "  waypoint X Y DURATION [X Y DURATION ...]       append waypoints (world frame m, durations s)\n"
    "  hold                                           drop the pending segments and hold\n"
    "  disturb x|y sin AMP FREQ_RADPS PHASE_RAD [START_S]  base disturbance A sin(w (t - t0) + phi)\n"
    "  disturb x|y step AMP [START_S]                 base disturbance A from t0 on\n"
    "  disturb x|y off [START_S]                      axis undisturbed\n"
    "  status                                         latest recorded step\n"
    "  stop                                           stop the run\n"
    "  help                                           this text\n"
    "START_S is simulation time; default: the latest recorded time.\n";

namespace {

bool number(const std::string& w, double* out) {
  char* end = nullptr;
  *out = std::strtod(w.c_str(), &end);
  return !w.empty() && end && *end == '\0' && std::isfinite(*out);
}

}  // namespace

ParseResult parse_command(const std::string& line) {
  std::istringstream in(line.substr(0, line.find('#')));
  std::vector<std::string> w;
  for (std::string s; in >> s;) w.push_back(s);
  ParseResult r;
  if (w.empty()) return r;
  auto fail = [&](const std::string& msg) {
    r.error = w[0] + ": " + msg;
    return r;
  };
  auto num = [&](std::size_t i, const char* what, double* out) {
    if (i >= w.size()) {
      r.error = w[0] + ": missing " + what;
      return false;
    }
    if (!number(w[i], out)) {
      r.error = w[0] + ": " + what + " = '" + w[i] + "' is not a finite number";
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
    else {
      core::TrajectoryCommand c;
      c.hold = true;
      r.command = c;
    }
    return r;
  }
  if (verb == "waypoint") {
    if (w.size() < 4 || (w.size() - 1) % 3 != 0) return fail("expected X Y DURATION [X Y DURATION ...]");
    core::TrajectoryCommand c;
    for (std::size_t i = 1; i + 2 < w.size(); i += 3) {
      double x = 0, y = 0, d = 0;
      if (!num(i, "X", &x) || !num(i + 1, "Y", &y) || !num(i + 2, "DURATION", &d)) return r;
      if (!(d > 0.0)) return fail("DURATION = " + w[i + 2] + ": must be > 0");
      c.waypoints.push_back(core::Waypoint{core::Vec2(x, y), d});
    }
    r.command = c;
    return r;
  }
  if (verb == "disturb") {
    if (w.size() < 3) return fail("expected AXIS (x|y) and KIND (sin|step|off)");
    DisturbanceRequest d;
    if (w[1] == "x") d.cmd.axis = 0;
    else if (w[1] == "y") d.cmd.axis = 1;
    else return fail("AXIS = '" + w[1] + "': must be x or y");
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
      return fail("KIND = '" + w[2] + "': must be sin, step or off");
    }
    if (w.size() > start_at + 1) return fail("too many arguments");
    if (w.size() == start_at + 1) {
      if (!num(start_at, "START_S", &a.start_s)) return r;
      if (a.start_s < 0) return fail("START_S = " + w[start_at] + ": must be >= 0");
      d.start_given = true;
    }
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
  } else if (const auto* d = std::get_if<DisturbanceRequest>(&c)) {
    const auto& a = d->cmd.disturbance;
    o << "disturb " << (d->cmd.axis == 0 ? "x" : "y") << ' ' << core::to_string(a.kind);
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
