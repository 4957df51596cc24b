#pragma once
/// @file run_types.hpp
/// The vocabulary of a participant's run, free of any transport: roles, modes, the configuration a participant
/// runs with, its statistics, its synchronisation, the outcome of joining a run. (The run-control session over
/// DDS that uses them: tandem/dds/node.hpp.)
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

namespace tandem::dds {

enum class Role { kGroundStation = 0, kBase = 1, kTool = 2, kCable = 3 };
/// Participant / executable name: "tandem-ground-station", "tandem-base-uav", "tandem-tool-uav", "tandem-cable-sim".
const char* participant_name(Role r);
std::optional<Role> role_from_name(const std::string& participant_name);
/// Role name in topic names and in the security material: "ground_station", "base_uav", "tool_uav", "cable_sim".
const char* security_role(Role r);
/// "tandem/run_control/<security_role(r)>": each role writes only its own.
std::string run_control_topic(Role r);

enum class Mode { kLockstep, kRealtime };
const char* to_string(Mode m);

/// What the transport needs of a participant's configuration: the DDS settings, the run-control timing and
/// the identity it announces. The process shell (tandem/app) fills it from the command line and the scenario;
/// the transport never reads a file or parses a scenario itself.
struct NodeConfig {
  int domain{17};
  Mode mode{Mode::kLockstep};
  std::string dds_profile;  ///< resolved: --dds-profile, else $TANDEM_DDS_PROFILE
  std::string security_dir; ///< resolved: --security-dir, else $TANDEM_SECURITY_DIR ("" = no DDS-Security by code)
  /// The built-in QoS's participant lease (--lease-s; an XML profile sets its own): a peer silent this long is
  /// lost. Announcements go out four times per lease.
  double lease_s{1.0};
  double peer_timeout_s{2.0};
  double join_timeout_s{30.0};
  double resend_interval_s{0.002};  ///< lockstep resend after this wait (see lockstep.hpp: a lost sample costs one interval)
  /// Real time: an input stream whose newest sample is older than this has stopped (the tool then flies on its
  /// catenary estimate; the ground station raises an alarm).
  double stale_after_s{0.05};
  int rt_priority{20};  ///< SCHED_FIFO priority of the process's threads once it joins its run (0 = normal)
  /// The run hash (app::run_hash: every parameter of the run as run, the scenario with --controller applied and
  /// the options that change the run), announced on RunControl (its scenario_hash field) and compared with the
  /// peers' as a string: run control of a participant announcing another is never taken for a peer's.
  std::string scenario_hash;
};

/// Age [s] of an input sample of step `sample_step` used at step `step` (never negative: the processes'
/// clocks start a fraction of a period apart).
inline double sample_age_s(std::int64_t step, std::int64_t sample_step, double period_s) {
  return step > sample_step ? static_cast<double>(step - sample_step) * period_s : 0.0;
}

/// Counters a node reports with RUN_DONE / RUN_ABORT (and the ground station puts in summary.json).
struct NodeStats {
  std::uint64_t dropped{0}, duplicates{0}, resends{0};
  std::uint64_t stale{0};  ///< lockstep: samples of steps already used (late resends): ignored, not an error
  std::uint64_t deadline_misses{0}, ticks{0};
  double max_overrun_s{0.0};
  double max_sample_age_s{0.0}, sum_sample_age_s{0.0};
  std::uint64_t age_samples{0};
  double wall_time_s{0.0};
  std::int64_t steps{0};
};

/// Everything a node's thread waits on shares one mutex and one condition variable.
struct NodeSync {
  std::mutex mu;
  std::condition_variable cv;
  std::atomic<bool> interrupted{false};  ///< SIGINT / SIGTERM received
};

struct JoinResult {
  bool ok{false};
  std::string error;   ///< why the run could not start
  std::string run_id;  ///< from the ground station's RUN_START
  /// The run in progress is not this node's (its role is held by another participant, or the run started
  /// without it): the node leaves it alone, publishes nothing more and exits 2.
  bool refused{false};
  int exit_status() const { return ok ? 0 : refused ? 2 : 1; }
  /// Real time: when step 0 runs (the ground station's start time, mapped onto the steady clock).
  std::chrono::steady_clock::time_point t0{};
};

}  // namespace tandem::dds
