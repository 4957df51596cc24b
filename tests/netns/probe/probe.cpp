// tandem-netns-probe: a minimal Fast DDS participant for checking the deployment material without the
// Tandem executables — an XML profile (loaded the way the executables load it: participant profile
// "tandem_participant"), optionally DDS-Security from a security directory (tandem/dds/security.hpp),
// writers and readers on named topics, peer discovery / loss / authentication events.
//
// Every sample carries a plaintext marker ("TANDEM-PROBE-PLAINTEXT ...") so that a packet capture can
// show whether payloads travel in clear.
//
// Output: one "probe KEY=VALUE ..." line per event, on stdout (line-buffered), for the test scripts.
// Exit status: 0 ok; 1 usage; 2 participant not created; 3 an endpoint was denied (create_* returned
// nullptr); 4 --until-recv / --min-recv not reached within --duration; 5 a peer was lost and
// --exit-on-lost was given.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/dds/log/Log.hpp>

#include "tandem/dds/security.hpp"

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

using Clock = std::chrono::steady_clock;
const Clock::time_point g_start = Clock::now();
std::mutex g_out_mu;

double elapsed_s() { return std::chrono::duration<double>(Clock::now() - g_start).count(); }
long long epoch_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

void emit(const std::string& line) {
  std::lock_guard<std::mutex> lk(g_out_mu);
  std::printf("probe %s t=%.3f epoch_ms=%lld\n", line.c_str(), elapsed_s(), epoch_ms());
  std::fflush(stdout);
}

// ---- a hand-written type: no fastddsgen needed ----
struct Blob {
  std::uint64_t seq{0};
  std::string sender;
  std::string text;
};
constexpr std::uint32_t kMaxString = 255;

class BlobType : public fdds::TopicDataType {
 public:
  BlobType() {
    setName("tandem_probe::Blob");
    m_typeSize = 4 /*encapsulation*/ + 8 + 2 * (4 + kMaxString + 1) + 8 /*alignment*/;
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, rtps::SerializedPayload_t* payload) override {
    auto* b = static_cast<Blob*>(data);
    eprosima::fastcdr::FastBuffer buf(reinterpret_cast<char*>(payload->data), payload->max_size);
    eprosima::fastcdr::Cdr ser(buf, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
    payload->encapsulation = ser.endianness() == eprosima::fastcdr::Cdr::BIG_ENDIANNESS ? CDR_BE : CDR_LE;
    try {
      ser.serialize_encapsulation();
      ser << b->seq << b->sender << b->text;
    } catch (...) {
      return false;
    }
    payload->length = static_cast<std::uint32_t>(ser.getSerializedDataLength());
    return true;
  }
  bool deserialize(rtps::SerializedPayload_t* payload, void* data) override {
    auto* b = static_cast<Blob*>(data);
    eprosima::fastcdr::FastBuffer buf(reinterpret_cast<char*>(payload->data), payload->length);
    eprosima::fastcdr::Cdr deser(buf, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
    try {
      deser.read_encapsulation();
      deser >> b->seq >> b->sender >> b->text;
    } catch (...) {
      return false;
    }
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    auto* b = static_cast<Blob*>(data);
    return [b]() -> std::uint32_t {
      return static_cast<std::uint32_t>(4 + 8 + 4 + b->sender.size() + 1 + 3 + 4 + b->text.size() + 1);
    };
  }
  void* createData() override { return new Blob(); }
  void deleteData(void* data) override { delete static_cast<Blob*>(data); }
  bool getKey(void*, rtps::InstanceHandle_t*, bool) override { return false; }
};

// ---- options ----
struct Options {
  std::string name{"probe"};
  std::string profile;
  int domain{0};
  std::string security_dir;
  std::string role;
  std::vector<std::string> pubs, subs;
  int period_ms{20};
  double duration_s{10.0};
  long until_recv{0};
  long min_recv{0};
  std::string payload{"hello"};
  double linger_s{0.5};
  bool exit_on_lost{false};
  std::vector<std::string> exit_when_lost;  // names; empty: any peer (with exit_on_lost)
  bool best_effort{false};
  bool log_warnings{false};
};

[[noreturn]] void usage(int code) {
  std::cerr << "usage: tandem-netns-probe --name NAME [--dds-profile XML] [--domain N]\n"
               "         [--security-dir DIR --role ROLE] [--pub TOPIC]... [--sub TOPIC]...\n"
               "         [--period-ms MS] [--duration S] [--until-recv N] [--min-recv N] [--payload TEXT]\n"
               "         [--linger S] [--exit-on-lost | --exit-when-lost NAME...] [--best-effort] [--log-warnings]\n"
               "  --until-recv N  stop once every reader has N samples (then keep publishing --linger S, 0.5)\n"
               "  --min-recv N    run the whole --duration; exit 4 if a reader has fewer than N samples\n";
  std::exit(code);
}

Options parse(int argc, char** argv) {
  Options o;
  if (const char* env = std::getenv("TANDEM_DDS_PROFILE")) o.profile = env;
  if (const char* env = std::getenv("TANDEM_SECURITY_DIR")) o.security_dir = env;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "tandem-netns-probe: " << a << " needs a value\n";
        usage(1);
      }
      return argv[++i];
    };
    try {
      if (a == "--name") o.name = next();
      else if (a == "--dds-profile") o.profile = next();
      else if (a == "--domain") o.domain = std::stoi(next());
      else if (a == "--security-dir") o.security_dir = next();
      else if (a == "--role") o.role = next();
      else if (a == "--pub") o.pubs.push_back(next());
      else if (a == "--sub") o.subs.push_back(next());
      else if (a == "--period-ms") o.period_ms = std::stoi(next());
      else if (a == "--duration") o.duration_s = std::stod(next());
      else if (a == "--until-recv") o.until_recv = std::stol(next());
      else if (a == "--min-recv") o.min_recv = std::stol(next());
      else if (a == "--payload") o.payload = next();
      else if (a == "--linger") o.linger_s = std::stod(next());
      else if (a == "--exit-on-lost") o.exit_on_lost = true;
      else if (a == "--exit-when-lost") {
        o.exit_on_lost = true;
        o.exit_when_lost.push_back(next());
      }
      else if (a == "--log-warnings") o.log_warnings = true;
      else if (a == "--best-effort") o.best_effort = true;
      else if (a == "-h" || a == "--help") usage(0);
      else {
        std::cerr << "tandem-netns-probe: unknown argument " << a << "\n";
        usage(1);
      }
    } catch (const std::logic_error&) {
      std::cerr << "tandem-netns-probe: bad value for " << a << "\n";
      usage(1);
    }
  }
  if (o.role.empty()) o.role = o.name;
  if (o.period_ms < 1 || o.duration_s <= 0 || o.domain < 0 || o.domain > 232) usage(1);
  return o;
}

std::string guid_str(const rtps::GUID_t& g) {
  std::ostringstream s;
  s << g;
  return s.str();
}

// ---- listeners ----
std::atomic<bool> g_stop{false};
std::atomic<bool> g_lost{false};
std::mutex g_wait_mu;
std::condition_variable g_wait_cv;

void wake() {
  std::lock_guard<std::mutex> lk(g_wait_mu);
  g_wait_cv.notify_all();
}

class ParticipantListener : public fdds::DomainParticipantListener {
 public:
  /// Names whose loss ends the run (empty: any peer).
  explicit ParticipantListener(std::vector<std::string> watched) : watched_(std::move(watched)) {}
  void lost(const std::string& name) {
    if (!watched_.empty() && std::find(watched_.begin(), watched_.end(), name) == watched_.end()) return;
    g_lost = true;
    wake();
  }
  void on_participant_discovery(fdds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) override {
    using S = rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    const std::string name = info.info.m_participantName.to_string();
    const std::string guid = guid_str(info.info.m_guid);
    switch (info.status) {
      case S::DISCOVERED_PARTICIPANT: emit("peer event=discovered name=" + name + " guid=" + guid); break;
      case S::REMOVED_PARTICIPANT:
        emit("peer event=lost reason=removed name=" + name + " guid=" + guid);
        lost(name);
        break;
      case S::DROPPED_PARTICIPANT:
        emit("peer event=lost reason=dropped name=" + name + " guid=" + guid);
        lost(name);
        break;
      default: break;
    }
  }
#if HAVE_SECURITY
  // The place where DDS reports an intrusion attempt: a remote participant that failed authentication
  // (no credentials, another CA, bad signature) or whose permissions refuse it.
  void onParticipantAuthentication(fdds::DomainParticipant*, rtps::ParticipantAuthenticationInfo&& info) override {
    const bool ok = info.status == rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT;
    emit(std::string("auth status=") + (ok ? "authorized" : "unauthorized") + " guid=" + guid_str(info.guid));
  }
#endif

 private:
  std::vector<std::string> watched_;
};

class WriterListener : public fdds::DataWriterListener {
 public:
  explicit WriterListener(std::string topic) : topic_(std::move(topic)) {}
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    emit("match kind=writer topic=" + topic_ + " current=" + std::to_string(s.current_count) +
         " change=" + std::to_string(s.current_count_change));
  }

 private:
  std::string topic_;
};

class ReaderListener : public fdds::DataReaderListener {
 public:
  explicit ReaderListener(std::string topic) : topic_(std::move(topic)) {}
  void on_data_available(fdds::DataReader* r) override {
    Blob b;
    fdds::SampleInfo info;
    while (r->take_next_sample(&b, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const long n = ++count_;
      if (n == 1) emit("recv first topic=" + topic_ + " from=" + b.sender + " seq=" + std::to_string(b.seq));
      std::lock_guard<std::mutex> lk(mu_);
      per_sender_[b.sender]++;
    }
    wake();
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
    emit("match kind=reader topic=" + topic_ + " current=" + std::to_string(s.current_count) +
         " change=" + std::to_string(s.current_count_change));
  }
  long count() const { return count_.load(); }
  std::string summary() {
    std::lock_guard<std::mutex> lk(mu_);
    std::string out;
    for (const auto& [k, v] : per_sender_) out += (out.empty() ? "" : ",") + k + ":" + std::to_string(v);
    return out.empty() ? "none" : out;
  }

 private:
  std::string topic_;
  std::atomic<long> count_{0};
  std::mutex mu_;
  std::map<std::string, long> per_sender_;
};

void on_signal(int) {
  g_stop = true;  // the main loop polls it at least every period
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  // Fast DDS reports failed handshakes and refused permissions partly at warning level.
  if (o.log_warnings) eprosima::fastdds::dds::Log::SetVerbosity(eprosima::fastdds::dds::Log::Kind::Warning);

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  std::string origin = "default QoS";
  if (!o.profile.empty()) {
    if (factory->load_XML_profiles_file(o.profile) != ReturnCode_t::RETCODE_OK) {
      emit("error what=profile_not_loaded file=" + o.profile);
      return 2;
    }
    if (factory->get_participant_qos_from_profile("tandem_participant", qos) != ReturnCode_t::RETCODE_OK) {
      emit("error what=no_tandem_participant_profile file=" + o.profile);
      return 2;
    }
    origin = o.profile;
  } else {
    factory->get_default_participant_qos(qos);
  }
  qos.name(o.name);
  if (!o.security_dir.empty()) {
    const std::string err = tandem::dds::validate_security_dir(o.security_dir, o.role);
    if (!err.empty()) {
      emit("error what=security_dir message=\"" + err + "\"");
      return 2;
    }
    tandem::dds::add_security_properties(qos, o.security_dir, o.role);
  }
  const bool secure = tandem::dds::has_security_properties(qos);

  ParticipantListener plistener(o.exit_when_lost);
  fdds::StatusMask pmask = fdds::StatusMask::none();
  fdds::DomainParticipant* participant = factory->create_participant(o.domain, qos, &plistener, pmask);
  if (!participant) {
    emit("participant status=failed name=" + o.name + " profile=" + origin + (secure ? " secure=1" : " secure=0"));
    return 2;
  }
  emit("participant status=ok name=" + o.name + " domain=" + std::to_string(o.domain) + " profile=" + origin +
       (secure ? " secure=1" : " secure=0") + " guid=" + guid_str(participant->guid()));

  fdds::TypeSupport type(new BlobType());
  type.register_type(participant);
  fdds::Publisher* pub = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::Subscriber* sub = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);

  auto topic_for = [&](const std::string& name) {
    fdds::Topic* t = dynamic_cast<fdds::Topic*>(participant->lookup_topicdescription(name));
    return t ? t : participant->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  };

  int exit_code = 0;
  struct W {
    std::string topic;
    std::unique_ptr<WriterListener> l;
    fdds::DataWriter* w;
  };
  struct R {
    std::string topic;
    std::unique_ptr<ReaderListener> l;
    fdds::DataReader* r;
  };
  std::vector<W> writers;
  std::vector<R> readers;

  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  wq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  wq.reliability().kind = o.best_effort ? fdds::BEST_EFFORT_RELIABILITY_QOS : fdds::RELIABLE_RELIABILITY_QOS;
  wq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  wq.history().depth = 100;
  wq.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 50'000'000);
  wq.reliable_writer_qos().times.nackResponseDelay = eprosima::fastrtps::Duration_t(0, 0);
  wq.data_sharing().off();
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  rq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  rq.reliability().kind = o.best_effort ? fdds::BEST_EFFORT_RELIABILITY_QOS : fdds::RELIABLE_RELIABILITY_QOS;
  rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  rq.history().depth = 100;
  rq.reliable_reader_qos().times.heartbeatResponseDelay = eprosima::fastrtps::Duration_t(0, 0);
  rq.data_sharing().off();

  for (const auto& t : o.pubs) {
    fdds::Topic* topic = topic_for(t);
    auto l = std::make_unique<WriterListener>(t);
    fdds::DataWriter* w =
        topic ? pub->create_datawriter(topic, wq, l.get(), fdds::StatusMask::publication_matched()) : nullptr;
    emit("writer topic=" + t + (w ? " status=ok" : " status=denied"));
    if (!w) exit_code = 3;
    else writers.push_back({t, std::move(l), w});
  }
  for (const auto& t : o.subs) {
    fdds::Topic* topic = topic_for(t);
    auto l = std::make_unique<ReaderListener>(t);
    fdds::StatusMask m = fdds::StatusMask::data_available();
    m << fdds::StatusMask::subscription_matched();
    fdds::DataReader* r = topic ? sub->create_datareader(topic, rq, l.get(), m) : nullptr;
    emit("reader topic=" + t + (r ? " status=ok" : " status=denied"));
    if (!r) exit_code = 3;
    else readers.push_back({t, std::move(l), r});
  }

  // Publish every period; stop at the deadline, on a signal, when every reader has until_recv samples,
  // or when a peer is lost (--exit-on-lost).
  Blob sample;
  sample.sender = o.name;
  auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(o.duration_s));
  auto next_tick = Clock::now();
  bool reached = o.until_recv <= 0;
  while (!g_stop && Clock::now() < deadline) {
    if (Clock::now() >= next_tick) {
      ++sample.seq;
      sample.text = "TANDEM-PROBE-PLAINTEXT " + o.payload + " seq=" + std::to_string(sample.seq);
      for (auto& w : writers) w.w->write(&sample);
      next_tick += std::chrono::milliseconds(o.period_ms);
    }
    if (o.until_recv > 0 && !readers.empty()) {
      bool all = true;
      for (auto& r : readers) all = all && r.l->count() >= o.until_recv;
      if (all && !reached) {
        // Peers may still be waiting for our samples: keep publishing a little longer.
        reached = true;
        deadline = std::min(deadline, Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                         std::chrono::duration<double>(o.linger_s)));
      }
    }
    if (o.exit_on_lost && g_lost) break;
    std::unique_lock<std::mutex> lk(g_wait_mu);
    g_wait_cv.wait_until(lk, std::min(next_tick, deadline));
  }

  for (auto& w : writers) emit("sent topic=" + w.topic + " count=" + std::to_string(sample.seq));
  for (auto& r : readers) {
    emit("recv topic=" + r.topic + " count=" + std::to_string(r.l->count()) + " from=" + r.l->summary());
  }
  if (exit_code == 0 && o.exit_on_lost && g_lost) exit_code = 5;
  if (exit_code == 0 && !reached && o.until_recv > 0) exit_code = 4;
  for (auto& r : readers) {
    if (exit_code == 0 && o.min_recv > 0 && r.l->count() < o.min_recv) exit_code = 4;
  }
  emit("done exit=" + std::to_string(exit_code));

  for (auto& r : readers) r.r->set_listener(nullptr);
  for (auto& w : writers) w.w->set_listener(nullptr);
  participant->set_listener(nullptr);
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return exit_code;
}
