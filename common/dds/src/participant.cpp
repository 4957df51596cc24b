#include "tandem/dds/participant.hpp"

#include <algorithm>
#include <sstream>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastrtps/config.h>

#include "tandem/dds/security.hpp"

namespace tandem::dds {

class Participant::Listener : public fdds::DomainParticipantListener {
 public:
  void set(PeerCallback cb) {
    std::lock_guard<std::mutex> lk(mu_);
    cb_ = std::move(cb);
  }
  void on_participant_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    std::lock_guard<std::mutex> lk(mu_);
    if (!cb_) return;
    const std::string name = info.info.m_participantName.to_string();
    std::ostringstream g;
    g << info.info.m_guid.guidPrefix;
    const std::string guid = g.str();
    switch (info.status) {
      case Status::DISCOVERED_PARTICIPANT: cb_(name, guid, PeerEvent::kDiscovered, "discovered"); break;
      case Status::REMOVED_PARTICIPANT: cb_(name, guid, PeerEvent::kLeft, "left the domain"); break;
      case Status::DROPPED_PARTICIPANT: cb_(name, guid, PeerEvent::kLost, "lease expired (no announcement)"); break;
      default: break;
    }
  }
#if HAVE_SECURITY
  // Where DDS reports an intrusion attempt: a remote participant that failed authentication (no credentials,
  // another CA, bad signature). Only the GUID is known here; discovery may already have named it.
  void onParticipantAuthentication(fdds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    using A = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo;
    std::ostringstream g;
    g << info.guid.guidPrefix;
    std::lock_guard<std::mutex> lk(mu_);
    if (!cb_) return;
    if (info.status == A::AUTHORIZED_PARTICIPANT) cb_("", g.str(), PeerEvent::kAuthorized, "authenticated");
    else cb_("", g.str(), PeerEvent::kUnauthorized, "failed DDS-Security authentication");
  }
#endif

 private:
  std::mutex mu_;
  PeerCallback cb_;
};

Participant::Participant(const ParticipantConfig& cfg) : listener_(std::make_unique<Listener>()) {
  const fdds::DomainParticipantQos qos = participant_qos(cfg, &qos_origin_);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Status mask none: data callbacks stay on the readers; discovery callbacks are always delivered.
  secure_ = has_security_properties(qos);
  participant_ = factory->create_participant(cfg.domain, qos, listener_.get(), fdds::StatusMask::none());
  if (!participant_) throw std::runtime_error("cannot create DDS participant on domain " + std::to_string(cfg.domain));
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw std::runtime_error("cannot create DDS publisher/subscriber");
}

std::string writer_participant(const fdds::SampleInfo& info) {
  eprosima::fastrtps::rtps::GUID_t g;
  eprosima::fastrtps::rtps::iHandle2GUID(g, info.publication_handle);
  std::ostringstream o;
  o << g.guidPrefix;
  return o.str();
}

std::string Participant::guid_prefix() const {
  std::ostringstream o;
  o << participant_->guid().guidPrefix;
  return o.str();
}

void Participant::set_peer_callback(PeerCallback cb) { listener_->set(std::move(cb)); }

void Participant::take_members_only() { members_only_.store(true); }

void Participant::set_run_members(const std::vector<std::string>& guid_prefixes) {
  std::lock_guard<std::mutex> lk(members_mu_);
  const std::set<std::string> next(guid_prefixes.begin(), guid_prefixes.end());
  if (next == members_) return;
  members_ = next;
  admitted_.clear();
  refused_.clear();
}

bool Participant::admits(const fdds::InstanceHandle_t& writer) {
  if (!members_only_.load(std::memory_order_relaxed)) return true;
  bool ok = false;
  {
    std::lock_guard<std::mutex> lk(members_mu_);
    // A handful of writers: the ones seen since the members changed are remembered, a new one is looked up once.
    if (std::find(admitted_.begin(), admitted_.end(), writer) != admitted_.end()) return true;
    if (std::find(refused_.begin(), refused_.end(), writer) == refused_.end()) {
      eprosima::fastrtps::rtps::GUID_t g;
      eprosima::fastrtps::rtps::iHandle2GUID(g, writer);
      std::ostringstream o;
      o << g.guidPrefix;
      ok = members_.count(o.str()) > 0;
      (ok ? admitted_ : refused_).push_back(writer);
    }
  }
  if (!ok) foreign_.fetch_add(1, std::memory_order_relaxed);
  return ok;
}

Participant::~Participant() {
  if (!participant_) return;
  participant_->set_listener(nullptr);
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

}  // namespace tandem::dds
