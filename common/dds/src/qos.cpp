#include "tandem/dds/qos.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include "tandem/dds/security.hpp"

namespace tandem::dds {

namespace {

eprosima::fastrtps::Duration_t duration(double s) {
  const auto sec = static_cast<std::int32_t>(std::floor(s));
  const auto ns = static_cast<std::uint32_t>(std::llround((s - sec) * 1e9));
  return eprosima::fastrtps::Duration_t(sec, ns);
}

constexpr double kHeartbeatPeriodS = 0.005;

}  // namespace

std::string resolve_profile_file(const std::string& cli_value) {
  if (!cli_value.empty()) return cli_value;
  const char* env = std::getenv("TANDEM_DDS_PROFILE");
  return env ? std::string(env) : std::string();
}

namespace {
fdds::DomainParticipantQos base_participant_qos(const ParticipantConfig& cfg, std::string* origin);
}

int choose_participant_id(int domain, int slot, const std::string& shm_dir) {
  for (int g = 0; g < 30; ++g) {
    const int id = slot + kRoleSlots * g;
    bool used = false;
    for (const int offset : {10, 11}) {
      const int port = 7400 + 250 * domain + offset + 2 * id;
      used = used || std::filesystem::exists(shm_dir + "/fastrtps_port" + std::to_string(port));
    }
    if (!used) return id;
  }
  return slot;  // every generation taken: leave it to Fast DDS's own handling of the old segments
}

fdds::DomainParticipantQos participant_qos(const ParticipantConfig& cfg, std::string* origin) {
  fdds::DomainParticipantQos qos = base_participant_qos(cfg, origin);
  if (cfg.role_slot >= 0 && qos.wire_protocol().participant_id < 0) {
    qos.wire_protocol().participant_id = choose_participant_id(cfg.domain, cfg.role_slot);
    if (origin) *origin += "; participant id " + std::to_string(qos.wire_protocol().participant_id);
  }
  if (cfg.security_dir.empty()) return qos;
  if (cfg.security_role.empty()) throw std::runtime_error("security: no role given for " + cfg.name);
  if (const std::string err = validate_security_dir(cfg.security_dir, cfg.security_role); !err.empty()) {
    throw std::runtime_error(err);
  }
  add_security_properties(qos, cfg.security_dir, cfg.security_role);
  if (origin) *origin += "; DDS-Security from " + cfg.security_dir + " as " + cfg.security_role;
  return qos;
}

namespace {
fdds::DomainParticipantQos base_participant_qos(const ParticipantConfig& cfg, std::string* origin) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (!cfg.profile_file.empty()) {
    if (factory->load_XML_profiles_file(cfg.profile_file) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot load DDS profile file '" + cfg.profile_file + "'");
    }
    if (factory->get_participant_qos_from_profile("tandem_participant", qos) == ReturnCode_t::RETCODE_OK) {
      if (origin) *origin = "profile 'tandem_participant' of " + cfg.profile_file;
    } else {
      factory->get_default_participant_qos(qos);
      if (origin) *origin = "default participant profile of " + cfg.profile_file;
    }
    qos.name(cfg.name);
    return qos;
  }
  factory->get_default_participant_qos(qos);
  qos.name(cfg.name);
  auto& disc = qos.wire_protocol().builtin.discovery_config;
  disc.leaseDuration = duration(cfg.lease_duration_s);
  disc.leaseDuration_announcementperiod = duration(cfg.announcement_period_s);
  qos.transport().use_builtin_transports = false;
  auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
  // A full port drops messages (best effort) or forces repairs (reliable): room for the recorder's lag.
  shm->port_queue_capacity(4096);
  shm->segment_size(4 * 1024 * 1024);
  qos.transport().user_transports.push_back(shm);
  if (origin) *origin = "built-in: shared memory only, lease " + std::to_string(cfg.lease_duration_s) + " s";
  return qos;
}

}  // namespace

namespace {

/// RELIABLE writer with the given durability and history (depth 0: KEEP_ALL), heartbeat period, immediate
/// NACK response, data sharing off (the transports carry every sample).
fdds::DataWriterQos reliable_writer(fdds::DurabilityQosPolicyKind durability, int depth, double heartbeat_s) {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = durability;
  q.history().kind = depth > 0 ? fdds::KEEP_LAST_HISTORY_QOS : fdds::KEEP_ALL_HISTORY_QOS;
  if (depth > 0) q.history().depth = depth;
  q.reliable_writer_qos().times.heartbeatPeriod = duration(heartbeat_s);
  q.reliable_writer_qos().times.nackResponseDelay = duration(0.0);
  q.data_sharing().off();
  return q;
}

/// RELIABLE reader (depth 0: KEEP_ALL) that answers heartbeats at once.
fdds::DataReaderQos reliable_reader(fdds::DurabilityQosPolicyKind durability, int depth) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = durability;
  q.history().kind = depth > 0 ? fdds::KEEP_LAST_HISTORY_QOS : fdds::KEEP_ALL_HISTORY_QOS;
  if (depth > 0) q.history().depth = depth;
  q.reliable_reader_qos().times.heartbeatResponseDelay = duration(0.0);
  q.data_sharing().off();
  return q;
}

/// A step stream's history: kStepHistorySamples per instance (one instance per writer), allocated up front.
template <class Qos>
void step_resource_limits(Qos& q) {
  q.resource_limits().max_samples = 2 * kStepHistorySamples;
  q.resource_limits().max_instances = 2;
  q.resource_limits().max_samples_per_instance = kStepHistorySamples;
  q.resource_limits().allocated_samples = kStepHistorySamples;  // allocated up front, not mid-run
}

}  // namespace

fdds::DataWriterQos step_writer_qos() {
  // KEEP_LAST, not KEEP_ALL: a writer never blocks on a slow or vanished recorder (with KEEP_ALL and
  // thousands of unacknowledged samples, 2.9.1's periodic heartbeat spends its time in the history).
  fdds::DataWriterQos q = reliable_writer(fdds::VOLATILE_DURABILITY_QOS, kStepHistorySamples, kHeartbeatPeriodS);
  q.reliability().max_blocking_time = duration(0.05);
  step_resource_limits(q);
  // One heartbeat period of NACK suppression: a lagging recorder's repairs do not set off a storm of
  // heartbeat / NACK pairs (docs/PERFORMANCE.md, namespaces).
  q.reliable_writer_qos().times.nackSupressionDuration = duration(kHeartbeatPeriodS);
  q.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
  return q;
}

fdds::DataReaderQos step_reader_qos(bool reliable) {
  if (reliable) {
    fdds::DataReaderQos q = reliable_reader(fdds::VOLATILE_DURABILITY_QOS, kStepHistorySamples);
    step_resource_limits(q);
    return q;
  }
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 16;
  q.data_sharing().off();
  return q;
}

fdds::DataWriterQos command_writer_qos() { return reliable_writer(fdds::VOLATILE_DURABILITY_QOS, 0, 0.05); }

fdds::DataReaderQos command_reader_qos() { return reliable_reader(fdds::VOLATILE_DURABILITY_QOS, 0); }

fdds::DataWriterQos run_control_writer_qos() { return reliable_writer(fdds::TRANSIENT_LOCAL_DURABILITY_QOS, 1, 0.05); }

fdds::DataReaderQos run_control_reader_qos() { return reliable_reader(fdds::TRANSIENT_LOCAL_DURABILITY_QOS, 8); }

fdds::DataWriterQos plan_writer_qos() {
  return reliable_writer(fdds::TRANSIENT_LOCAL_DURABILITY_QOS, kPlanHistory, 0.05);
}

fdds::DataReaderQos plan_reader_qos() { return reliable_reader(fdds::TRANSIENT_LOCAL_DURABILITY_QOS, kPlanHistory); }

}  // namespace tandem::dds
