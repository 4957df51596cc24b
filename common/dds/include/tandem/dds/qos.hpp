#pragma once
/// @file qos.hpp
/// Participant and per-topic QoS of the Tandem topics, in one place, so that the nodes and the bare
/// barrier benchmark use exactly the same set-up (see docs/ARCHITECTURE.md, "Topics and QoS").
///
/// Why these values (measured on a 2-core host, shared/notes/fast-dds-2.9.md):
/// - one host: shared-memory transport only (the builtin transports send every sample over SHM *and* UDP);
/// - lease duration 1.0 s (announcements every 0.25 s, four per lease): every survivor notices a crashed peer
///   within 2 s, not 20 s, even on a loaded host (measured: 0.8-1.3 s; with 1.5 s / 0.4 s, up to 3 s loaded);
/// - durability set explicitly on every endpoint (the 2.9 writer default is TRANSIENT_LOCAL);
/// - step topics: the writer is RELIABLE + KEEP_LAST 1024 with a 5 ms heartbeat and zero response delays,
///   so the ground station's RELIABLE reader records every step (in lockstep the vehicles never run more
///   than kRecorderWindowSteps ahead of the recording); the barrier peers read BEST_EFFORT (no
///   acknowledgement traffic on the critical path) and recover a lost sample by the step-keyed resend
///   of the lockstep protocol (tandem/dds/lockstep.hpp).
#include <cstdint>
#include <string>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace tandem::dds {

namespace fdds = eprosima::fastdds::dds;

/// Lockstep flow control: a vehicle does not advance to step k unless the ground station has recorded
/// step k - kRecorderWindowSteps (it reports its progress every kRecorderProgressEvery steps).
inline constexpr std::int64_t kRecorderWindowSteps = 128;
inline constexpr std::int64_t kRecorderProgressEvery = 32;
/// A step writer's KEEP_LAST history, per instance. Must exceed the recorder's flow-control window with margin:
/// the lockstep vehicles never run further ahead of the ground station's recording than that window, and the
/// resends of a wait are bounded (tandem/dds/lockstep.hpp, resend_ceiling), so a history this deep still holds
/// every sample the recorder may have to repair.
inline constexpr int kStepHistorySamples = 1024;

struct ParticipantConfig {
  std::string name;          ///< participant name, e.g. "tandem-base-uav" (peers are recognised by it)
  int domain{17};            ///< DDS domain id
  std::string profile_file;  ///< optional Fast DDS XML profile file ("" = none)
  double lease_duration_s{1.0};        ///< a peer silent this long is lost (tests/dds/test_kill.sh: <= 2 s)
  double announcement_period_s{0.25};  ///< liveliness announcements: four per lease, a lost one or two is harmless
  /// DDS-Security: directory made by deploy/security/make_security.sh ("" = no security added by code) and
  /// this participant's role in it (base_uav, tool_uav, cable_sim, ground_station).
  std::string security_dir;
  std::string security_role;
  /// The participant's slot among the roles (0..kRoleSlots-1; -1: Fast DDS picks the participant id). With a
  /// slot, the participant id is slot + kRoleSlots * g, g the first "generation" whose unicast ports have no
  /// shared-memory segment in /dev/shm (see choose_participant_id), unless a profile sets the id itself.
  int role_slot{-1};
};

inline constexpr int kRoleSlots = 4;

/// Participant id for `slot` on `domain`: slot + kRoleSlots * g with the smallest g (< 30) for which neither
/// unicast port (7400 + 250 domain + 10 / 11 + 2 id, the RTPS defaults) has a segment /dev/shm/fastrtps_port<N>.
/// Why: a participant killed by SIGKILL leaves its port segments behind, and Fast DDS 2.9 lets a new participant
/// take the same ports while its peers keep writing into the old segments, so a restarted participant (a ground
/// station rejoining a real-time run) would never hear them. Live participants of other roles never share a slot.
int choose_participant_id(int domain, int slot, const std::string& shm_dir = "/dev/shm");

/// Participant QoS. Without a profile: SHM transport only, short lease. With a profile file (XML), the
/// participant QoS is the profile's — the profile named "tandem_participant" if the file has one, else the
/// file's default participant profile — and the code changes nothing but the name, so that transport,
/// discovery and security come from the file alone. Throws std::runtime_error if the file cannot be loaded.
/// With cfg.security_dir set, the security plugin properties of that directory are added last (after the
/// profile), so that `--security-dir` works with any plain profile; a missing file throws a readable error.
fdds::DomainParticipantQos participant_qos(const ParticipantConfig& cfg, std::string* origin);

/// Resolves the profile file: --dds-profile if given, else $TANDEM_DDS_PROFILE, else "".
std::string resolve_profile_file(const std::string& cli_value);

/// Per-step stream writers (VehicleState, CableState, ToolTelemetry).
fdds::DataWriterQos step_writer_qos();
/// Readers of the step streams: best_effort for the lockstep peers, reliable for the recorder.
fdds::DataReaderQos step_reader_qos(bool reliable);
/// Commands (TrajectoryCommand, DisturbanceCommand) and their acknowledgements: reliable, volatile, keep all.
fdds::DataWriterQos command_writer_qos();
fdds::DataReaderQos command_reader_qos();
/// RunControl: reliable, transient local, keep last 1 per role (each role's latest state; late joiners
/// see it).
fdds::DataWriterQos run_control_writer_qos();
fdds::DataReaderQos run_control_reader_qos();
/// ToolPlan(3), the plan the tool flies: reliable, transient local, keep last kPlanHistory (a late joiner gets the
/// newest plans in order, the last one the plan flown now).
inline constexpr int kPlanHistory = 16;
fdds::DataWriterQos plan_writer_qos();
fdds::DataReaderQos plan_reader_qos();

}  // namespace tandem::dds
