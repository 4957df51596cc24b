#include "tandem/app/options.hpp"

#include <cmath>
#include <cstdlib>
#include <iostream>

#include "tandem/core/controller_kind.hpp"
#include "tandem/dds/participant.hpp"

namespace tandem::app {

namespace {

bool parse_double(const std::string& s, double* out) {
  char* end = nullptr;
  *out = std::strtod(s.c_str(), &end);
  return !s.empty() && end && *end == '\0' && std::isfinite(*out);
}
bool parse_int(const std::string& s, int* out) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || !end || *end != '\0' || v < -1000000 || v > 1000000) return false;
  *out = static_cast<int>(v);
  return true;
}

}  // namespace

std::optional<NodeOptions> parse_node_options(int argc, char** argv, dds::Role role, const std::string& usage,
                                              int* exit_code) {
  NodeOptions o;
  const std::string prog = dds::participant_name(role);
  auto fail = [&](const std::string& msg) -> std::optional<NodeOptions> {
    std::cerr << prog << ": " << msg << "\n\n" << usage;
    *exit_code = 2;
    return std::nullopt;
  };
  const bool gs = role == dds::Role::kGroundStation;
  std::string profile;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string* v) {
      if (i + 1 >= argc) return false;
      *v = argv[++i];
      return true;
    };
    std::string v;
    if (a == "--help" || a == "-h") {
      std::cout << usage;
      *exit_code = 0;
      return std::nullopt;
    }
    if (a == "--no-stdin" && gs) {
      o.read_stdin = false;
      continue;
    }
    const bool known = a == "--scenario" || a == "--domain" || a == "--mode" || a == "--log-dir" ||
                       a == "--dds-profile" || a == "--security-dir" || a == "--lease-s" || a == "--peer-timeout-s" || a == "--join-timeout-s" ||
                       a == "--resend-interval-s" || a == "--stale-after-s" || (a == "--rt-priority" && !gs) || a == "--controller" ||
                       (gs && (a == "--out" || a == "--command-port" || a == "--commands"));
    if (!known) return fail("unknown option '" + a + "'");
    if (!value(&v)) return fail(a + " needs a value");
    if (a == "--scenario") o.scenario_path = v;
    else if (a == "--domain") {
      if (!parse_int(v, &o.domain) || o.domain < 0 || o.domain > 232) return fail("--domain = '" + v + "': must be 0..232");
    } else if (a == "--mode") {
      if (v == "lockstep") o.mode = dds::Mode::kLockstep;
      else if (v == "realtime") o.mode = dds::Mode::kRealtime;
      else return fail("--mode = '" + v + "': must be lockstep or realtime");
    } else if (a == "--controller") {
      if (!core::parse_controller_kind(v)) return fail("--controller = '" + v + "': must be " + core::controller_names());
      o.controller = v;
    } else if (a == "--log-dir") o.log_dir = v;
    else if (a == "--dds-profile") profile = v;
    else if (a == "--security-dir") o.security_dir = v;
    else if (a == "--lease-s") {
      if (!parse_double(v, &o.lease_s) || !(o.lease_s >= 0.1 && o.lease_s <= 3600.0))
        return fail("--lease-s = '" + v + "': must be a number of seconds in 0.1..3600");
    } else if (a == "--peer-timeout-s" || a == "--join-timeout-s" || a == "--resend-interval-s" || a == "--stale-after-s") {
      double d = 0;
      if (!parse_double(v, &d) || d <= 0) return fail(a + " = '" + v + "': must be a number > 0");
      (a == "--peer-timeout-s"      ? o.peer_timeout_s
       : a == "--join-timeout-s"    ? o.join_timeout_s
       : a == "--stale-after-s"     ? o.stale_after_s
                                    : o.resend_interval_s) = d;
    } else if (a == "--rt-priority") {
      if (!parse_int(v, &o.rt_priority) || o.rt_priority < 0 || o.rt_priority > 99)
        return fail("--rt-priority = '" + v + "': must be 0..99");
    } else if (a == "--out") o.out_dir = v;
    else if (a == "--command-port") {
      if (!parse_int(v, &o.command_port) || o.command_port < 0 || o.command_port > 65535)
        return fail("--command-port = '" + v + "': must be 0..65535");
    } else if (a == "--commands") o.commands_file = v;
  }
  if (o.scenario_path.empty()) return fail("--scenario FILE is required");
  o.dds_profile = dds::resolve_profile_file(profile);
  if (o.security_dir.empty()) {
    if (const char* env = std::getenv("TANDEM_SECURITY_DIR")) o.security_dir = env;
  }
  return o;
}

std::string stepping_usage(dds::Role role, const SteppingUsage& u) {
  const std::string name = dds::participant_name(role);
  return "usage: " + name + " --scenario FILE [options]\n" +
         "\n" + u.about +
         "\n"
         "options:\n"
         "  --scenario FILE         scenario (YAML); all four participants must load the same one\n"
         "  --domain N              DDS domain id (default 17)\n"
         "  --mode lockstep|realtime  lockstep (default): step k+1 waits for the cable's forces of step k;\n"
         "                          realtime: paced at the control period, latest samples used\n" +
         "  --controller " + core::controller_names("|", "|") +
         "    the run's tracking controller (default: the scenario's tool.controller); a\n"
         "                          run parameter: the four participants must be given the same\n" +
         u.own_options +
         "  --log-dir DIR           also log to DIR/" + name + ".log\n" +
         "  --dds-profile FILE      Fast DDS XML profile for the participant (else $TANDEM_DDS_PROFILE, else\n"
         "                          shared memory only with a 1 s lease)\n"
         "  --security-dir DIR      DDS-Security material of this role, DIR/" + std::string(dds::security_role(role)) +
         "/ and the shared files\n"
         "                          (deploy/security/make_security.sh DIR; else $TANDEM_SECURITY_DIR; none: no\n"
         "                          DDS-Security unless the profile sets it)\n"
         "  --lease-s S             the built-in QoS's lease: a peer silent for S seconds is lost (default 1;\n"
         "                          a profile sets its own)\n"
         "  --peer-timeout-s S      lockstep: a peer silent for S seconds stops the run with an error (default 2)\n"
         "  --join-timeout-s S      give up waiting for the peers / the start after S seconds (default 30)\n"
         "  --resend-interval-s S   lockstep: re-publish " + u.resent + " after S seconds without progress (0.002)\n" +
         "  --stale-after-s S       real time: " + u.stale_after +
         "  --rt-priority N         SCHED_FIFO priority of every thread of this process, 0 = normal scheduling\n"
         "                          (default 20; without the permission it runs normally and says so). Lockstep:\n"
         "                          a hand-off is not preempted half-way; real time: periods are kept under load\n"
         "  --help                  this text\n"
         "exit status: 0 run completed, 1 run failed, 2 bad command line or scenario\n";
}

}  // namespace tandem::app
