#pragma once
/// @file participant.hpp
/// Thin RAII wrappers over a Fast DDS participant and its typed writers and readers.
///
/// Threading: reader callbacks run on Fast DDS's threads: convert, validate, file, never throw. In lockstep the one
/// completing a step's inputs runs that step (physics, publishing) through the StepGate. Discovery events likewise.
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>

#include "tandem/dds/safe_type.hpp"
#include <stdexcept>
#include <string>
#include <set>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "tandem/dds/qos.hpp"
#include "tandem/dds/topics.hpp"

namespace tandem::dds {

/// Topic names, read from the manifest (topics.hpp, the one list). DDS-Security grants act on topic names, never on
/// keys, so a type that more than one role writes has one topic per writer ("<type topic>/<role>"); a reader drops a
/// sample whose key disagrees with its topic. deploy/security/policy.conf grants the manifest's roles
/// (tests/dds/test_topic_manifest.cpp checks it).
inline constexpr const char* kVehicleStateBaseTopic = topic_name(TopicId::kVehicleStateBase);  ///< vehicle_id 0 only
inline constexpr const char* kVehicleStateToolTopic = topic_name(TopicId::kVehicleStateTool);  ///< vehicle_id 1 only
inline constexpr const char* kCableStateTopic = topic_name(TopicId::kCableState);
inline constexpr const char* kToolTelemetryTopic = topic_name(TopicId::kToolTelemetry);
inline constexpr const char* kTrajectoryCommandTopic = topic_name(TopicId::kTrajectoryCommand);
inline constexpr const char* kDisturbanceCommandTopic = topic_name(TopicId::kDisturbanceCommand);
inline constexpr const char* kCommandAckTopic = topic_name(TopicId::kCommandAck);
/// The step topics of a dimension: 3 run (the msg::*3 types; a planar run never writes them).
inline constexpr const char* kVehicleState3BaseTopic = topic_name(TopicId::kVehicleState3Base);  ///< vehicle_id 0
inline constexpr const char* kVehicleState3ToolTopic = topic_name(TopicId::kVehicleState3Tool);  ///< vehicle_id 1
inline constexpr const char* kCableState3Topic = topic_name(TopicId::kCableState3);
inline constexpr const char* kToolTelemetry3Topic = topic_name(TopicId::kToolTelemetry3);
inline constexpr const char* kBaseTelemetry3Topic = topic_name(TopicId::kBaseTelemetry3);
inline constexpr const char* kTrajectoryCommand3Topic = topic_name(TopicId::kTrajectoryCommand3);
// kRunControlTopicBase ("tandem/run_control/<role>") is in topics.hpp, beside the four run-control rows.

/// kLost: its lease expired (it crashed, or its network is gone); kLeft: it deleted its participant (it ended).
enum class PeerEvent { kDiscovered, kLost, kLeft, kAuthorized, kUnauthorized };
/// Called on a Fast DDS thread with the remote participant's name and GUID prefix. kAuthorized / kUnauthorized:
/// DDS-Security's authentication outcome (name empty: DDS reports only the GUID there).
using PeerCallback =
    std::function<void(const std::string& name, const std::string& guid, PeerEvent event, const std::string& detail)>;

class Participant {
 public:
  /// Creates the participant, one publisher and one subscriber. Throws std::runtime_error.
  explicit Participant(const ParticipantConfig& cfg);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// The topic for a generated PubSubType, created (and its type registered) on first use.
  template <class PubSubT>
  fdds::Topic* topic(const std::string& name) {
    std::lock_guard<std::mutex> lk(mu_);
    auto it = topics_.find(name);
    if (it != topics_.end()) return it->second;
    fdds::TypeSupport type(new SafeType<PubSubT>());
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot register type for topic " + name);
    }
    fdds::Topic* t = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (!t) throw std::runtime_error("cannot create topic " + name);
    topics_[name] = t;
    return t;
  }

  /// Replaces the peer discovery callback (empty: none). Thread-safe.
  void set_peer_callback(PeerCallback cb);

  fdds::Publisher* publisher() { return publisher_; }
  fdds::Subscriber* subscriber() { return subscriber_; }
  fdds::DomainParticipant* get() { return participant_; }
  const std::string& qos_origin() const { return qos_origin_; }
  /// True if the participant runs with DDS-Security (from --security-dir or a secure profile).
  bool secure() const { return secure_; }
  /// This participant's GUID prefix, spelled as writer_participant() and the peer callback spell others'.
  std::string guid_prefix() const;

  // ---- the participants of this one's run (set by the run-control session, tandem/dds/node.hpp) ----
  /// From now on this participant's readers (all but the run-control ones) take samples only from the members
  /// set by set_run_members (none until then): a sample written by a participant of another run on the domain
  /// is never taken for this run's. Without it (a participant with no session: a benchmark) every sample is taken.
  void take_members_only();
  /// The GUID prefixes (as guid_prefix() spells them) of the participants whose samples are taken: the session's
  /// peer of each role and this participant. Thread-safe; replaces the previous set.
  void set_run_members(const std::vector<std::string>& guid_prefixes);
  /// Whether a sample of writer `writer` (SampleInfo::publication_handle) may be taken; a sample that may not is
  /// counted (foreign_samples()). Called on the readers' threads.
  bool admits(const fdds::InstanceHandle_t& writer);
  /// Samples refused by admits() so far.
  std::uint64_t foreign_samples() const { return foreign_.load(); }

 private:
  class Listener;
  std::unique_ptr<Listener> listener_;
  fdds::DomainParticipant* participant_{nullptr};
  fdds::Publisher* publisher_{nullptr};
  fdds::Subscriber* subscriber_{nullptr};
  std::mutex mu_;
  std::map<std::string, fdds::Topic*> topics_;
  std::string qos_origin_;
  bool secure_{false};
  std::atomic<bool> members_only_{false};
  std::mutex members_mu_;                           // guards the three below
  std::set<std::string> members_;                   // GUID prefixes of the run's participants
  std::vector<fdds::InstanceHandle_t> admitted_;    // writers seen and admitted since the members were set
  std::vector<fdds::InstanceHandle_t> refused_;     // writers seen and refused since then
  std::atomic<std::uint64_t> foreign_{0};
};

/// A typed writer. write() retries while the (KEEP_ALL) history is full, up to `give_up_s`.
template <class PubSubT>
class Writer : public fdds::DataWriterListener {
 public:
  using Msg = typename PubSubT::type;
  Writer(Participant& p, const std::string& topic, const fdds::DataWriterQos& qos) : p_(p), topic_(topic) {
    writer_ = p.publisher()->create_datawriter(p.topic<PubSubT>(topic), qos, this,
                                               fdds::StatusMask::publication_matched());
    if (!writer_) throw std::runtime_error("cannot create writer on " + topic);
  }
  ~Writer() override { p_.publisher()->delete_datawriter(writer_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Returns false if the sample could not be written (history full for longer than give_up_s).
  bool write(const Msg& m, double give_up_s = 2.0) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(give_up_s);
    while (!writer_->write(const_cast<Msg*>(&m))) {
      if (std::chrono::steady_clock::now() > deadline) return false;
    }
    return true;
  }
  /// Waits until every reliable reader acknowledged what was written (false on timeout).
  bool wait_acked(double timeout_s) {
    const auto ns = static_cast<std::int64_t>(timeout_s * 1e9);
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
               static_cast<std::int32_t>(ns / 1000000000), static_cast<std::uint32_t>(ns % 1000000000))) ==
           ReturnCode_t::RETCODE_OK;
  }
  /// Matched readers (including this participant's own readers of the topic).
  int matched() const { return matched_.load(); }
  const std::string& topic() const { return topic_; }

  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    matched_.store(s.current_count);
  }

 private:
  Participant& p_;
  std::string topic_;
  fdds::DataWriter* writer_{nullptr};
  std::atomic<int> matched_{0};
};

/// GUID prefix of the participant that wrote a sample ("xx.xx...", as the peer callback reports it).
std::string writer_participant(const fdds::SampleInfo& info);

/// Which samples a reader takes: by default only those of the run's participants (Participant::take_members_only);
/// the run-control readers, which are how the session learns who those are, take every one, and so do the command and
/// acknowledgement readers: a command file's lines go out as soon as the ground station's peers are ready, which can
/// be before a participant's session has accepted the station (a VOLATILE command dropped then is lost: seen under
/// load, dds.waypoint_refused); a command is checked by the participant's limits whoever sent it.
enum class Samples { kOfRunMembers, kAll };

/// A typed reader calling `on_sample` (on a Fast DDS thread) for every valid sample taken.
template <class PubSubT>
class Reader : public fdds::DataReaderListener {
 public:
  using Msg = typename PubSubT::type;
  using Callback = std::function<void(const Msg&)>;
  /// With the sample's SampleInfo (e.g. to learn which participant wrote it).
  using InfoCallback = std::function<void(const Msg&, const fdds::SampleInfo&)>;
  Reader(Participant& p, const std::string& topic, const fdds::DataReaderQos& qos, Callback on_sample,
         Samples which = Samples::kOfRunMembers)
      : Reader(p, topic, qos, InfoCallback([cb = std::move(on_sample)](const Msg& m, const fdds::SampleInfo&) { cb(m); }),
               which) {}
  Reader(Participant& p, const std::string& topic, const fdds::DataReaderQos& qos, InfoCallback on_sample,
         Samples which = Samples::kOfRunMembers)
      : p_(p), topic_(topic), cb_(std::move(on_sample)), members_only_(which == Samples::kOfRunMembers) {
    reader_ = p.subscriber()->create_datareader(
        p.topic<PubSubT>(topic), qos, this, mask());
    if (!reader_) throw std::runtime_error("cannot create reader on " + topic);
  }
  ~Reader() override {
    reader_->set_listener(nullptr);
    p_.subscriber()->delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// Matched writers.
  int matched() const { return matched_.load(); }
  const std::string& topic() const { return topic_; }

  static fdds::StatusMask mask() {
    fdds::StatusMask m = fdds::StatusMask::data_available();
    m << fdds::StatusMask::subscription_matched();
    return m;
  }

  void on_data_available(fdds::DataReader* r) override {
    // One reused sample object: constructing generated types is not free.
    while (r->take_next_sample(&msg_, &info_) == ReturnCode_t::RETCODE_OK) {
      if (info_.valid_data && (!members_only_ || p_.admits(info_.publication_handle))) cb_(msg_, info_);
    }
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
    matched_.store(s.current_count);
  }

 private:
  Participant& p_;
  std::string topic_;
  InfoCallback cb_;
  bool members_only_;
  fdds::DataReader* reader_{nullptr};
  Msg msg_;
  fdds::SampleInfo info_;
  std::atomic<int> matched_{0};
};

}  // namespace tandem::dds
