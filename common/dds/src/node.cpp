#include "tandem/dds/node.hpp"
#include "tandem/core/wire_bounds.hpp"

#include <chrono>
#include <string>

namespace tandem::dds {

const char* participant_name(Role r) {
  switch (r) {
    case Role::kGroundStation: return "tandem-ground-station";
    case Role::kBase: return "tandem-base-uav";
    case Role::kTool: return "tandem-tool-uav";
    case Role::kCable: return "tandem-cable-sim";
  }
  return "?";
}

std::optional<Role> role_from_name(const std::string& n) {
  for (Role r : {Role::kGroundStation, Role::kBase, Role::kTool, Role::kCable})
    if (n == participant_name(r)) return r;
  return std::nullopt;
}

const char* security_role(Role r) {
  switch (r) {
    case Role::kGroundStation: return "ground_station";
    case Role::kBase: return "base_uav";
    case Role::kTool: return "tool_uav";
    case Role::kCable: return "cable_sim";
  }
  return "?";
}

std::string run_control_topic(Role r) { return std::string(kRunControlTopicBase) + "/" + security_role(r); }

const char* to_string(Mode m) { return m == Mode::kLockstep ? "lockstep" : "realtime"; }

// ---------------------------------------------------------------------------------------------------------

Session::Session(Participant& p, Role self, std::mutex& mu, std::condition_variable& cv, spdlog::logger& log,
                 double left_grace_s)
    : p_(p), self_(self), mu_(mu), cv_(cv), log_(log), left_grace_s_(left_grace_s) {
  out_.role(static_cast<msg::RunRole>(self));
  out_.ok(true);
  own_guid_ = p.guid_prefix();
  // Samples are taken only from this participant's peers (the one it accepts under each role: once its run is
  // locked, the run's): those of another run on the domain never enter this run. Run control itself is not
  // filtered: it is how the peers are chosen.
  p.take_members_only();
  p.set_run_members({own_guid_});
  writer_ = std::make_unique<Writer<msg::RunControlPubSubType>>(p, run_control_topic(self), run_control_writer_qos());
  // This role's own topic: any other writer is another participant claiming the role (a second launch). With
  // DDS-Security the permissions grant each role only its own writer there (deploy/security/policy.conf), so a
  // secure participant does not read it; the lock on the run's peers (lock_peers) still keeps a run its own.
  if (!p.secure()) {
    own_role_reader_ = std::make_unique<Reader<msg::RunControlPubSubType>>(
        p, run_control_topic(self), run_control_reader_qos(),
        Reader<msg::RunControlPubSubType>::InfoCallback([this](const msg::RunControl& m, const fdds::SampleInfo& info) {
          on_sample(m, self_, writer_participant(info));
        }),
        Samples::kAll);
  }
  for (Role r : {Role::kGroundStation, Role::kBase, Role::kTool, Role::kCable}) {
    if (r == self) continue;
    readers_.push_back(std::make_unique<Reader<msg::RunControlPubSubType>>(
        p, run_control_topic(r), run_control_reader_qos(),
        Reader<msg::RunControlPubSubType>::InfoCallback(
            [this, r](const msg::RunControl& m, const fdds::SampleInfo& info) { on_sample(m, r, writer_participant(info)); }),
        Samples::kAll));
  }
  p_.set_peer_callback([this](const std::string& n, const std::string& g, PeerEvent e, const std::string& d) {
    on_peer(n, g, e, d);
  });
}

Session::~Session() {
  p_.set_peer_callback({});
  readers_.clear();
  own_role_reader_.reset();
  writer_.reset();
}

void Session::set_identity(const std::string& scenario_hash, Mode mode, const std::string& controller) {
  {
    std::lock_guard<std::mutex> lk(mu_);
    run_hash_ = scenario_hash;
  }
  std::lock_guard<std::mutex> lk(out_mu_);
  out_.scenario_hash(scenario_hash);
  out_.mode(to_string(mode));
  out_.controller(controller);
}

void Session::set_run_id(const std::string& run_id) {
  std::lock_guard<std::mutex> lk(out_mu_);
  out_.run_id(run_id);
}

void Session::set_start_time_ns(std::int64_t ns) {
  std::lock_guard<std::mutex> lk(out_mu_);
  out_.start_time_ns(ns);
}

std::int64_t system_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::chrono::steady_clock::time_point steady_from_system_ns(std::int64_t system_ns) {
  const auto now_steady = std::chrono::steady_clock::now();
  return now_steady + std::chrono::nanoseconds(system_ns - system_now_ns());
}

void Session::set_progress(std::int64_t step, double t_s) {
  std::lock_guard<std::mutex> lk(out_mu_);
  out_.step(step);
  out_.t_s(t_s);
}

void Session::publish(msg::RunState state, const std::string& message, bool ok, const NodeStats* stats) {
  std::lock_guard<std::mutex> lk(out_mu_);
  if (state == msg::RUN_DONE || state == msg::RUN_ABORT || state == msg::RUN_STOP) ending_.store(true);
  out_.state(state);
  out_.message(message.substr(0, core::wire::kMaxMessageChars));  // the IDL bound
  out_.ok(ok);
  if (stats) {
    out_.dropped_samples(stats->dropped);
    out_.duplicate_samples(stats->duplicates);
    out_.stale_samples(stats->stale);
    out_.resends(stats->resends);
    out_.deadline_misses(stats->deadline_misses);
    out_.ticks(stats->ticks);
    out_.max_overrun_s(stats->max_overrun_s);
    out_.max_sample_age_s(stats->max_sample_age_s);
    out_.mean_sample_age_s(stats->age_samples ? stats->sum_sample_age_s / static_cast<double>(stats->age_samples) : 0.0);
    out_.wall_time_s(stats->wall_time_s);
    out_.step(stats->steps);
  }
  if (!writer_->write(out_)) log_.warn("run control: could not publish state {}", static_cast<int>(state));
  // Final words must reach the peers before this participant goes away: up to 1 s, in short waits. One long
  // wait holds up this participant's handling of a peer's lost lease until it times out (a dead peer never
  // acknowledges), which delayed the ground station's report of a killed participant by the whole second.
  if (state == msg::RUN_DONE || state == msg::RUN_ABORT || state == msg::RUN_STOP) {
    for (int i = 0; i < 50 && !writer_->wait_acked(0.02); ++i) {
    }
  }
}

void Session::on_sample(const msg::RunControl& m, Role topic_role, const std::string& writer_guid) {
  const auto r = static_cast<std::uint32_t>(m.role());
  if (r != static_cast<std::uint32_t>(topic_role)) {
    // Permissions are per topic: a sample claiming another role than its topic's is a forgery or a bug.
    std::uint64_t n = 0;
    {
      std::lock_guard<std::mutex> lk(mu_);
      n = ++wrong_topic_;
    }
    if (n == 1 || n % 1000 == 0)
      log_.warn("run control: dropped {} sample(s) whose role {} disagrees with topic {}", n, r, run_control_topic(topic_role));
    return;
  }
  if (topic_role == self_) {
    if (writer_guid == own_guid_) return;
    {
      std::lock_guard<std::mutex> lk(mu_);
      same_role_[writer_guid] = m;
    }
    cv_.notify_all();
    return;
  }
  std::string ignored;
  std::string aborted;  // a peer's reason for aborting the run, logged as it arrives
  {
    std::lock_guard<std::mutex> lk(mu_);
    auto& peer = peers_[r];
    if (const std::string hash = m.scenario_hash().to_string(); !run_hash_.empty() && hash != run_hash_) {
      // A participant given other run parameters (another scenario, controller, mode or timing: another launch on
      // this domain, or one started by hand with other options) is never this run's peer. Noted, so that a
      // participant still waiting for that role can say whom it saw instead.
      peer.other_run = "run hash " + hash + (m.controller().size() == 0 ? "" : ", controller " + m.controller().to_string()) +
                       ", mode " + m.mode().to_string() + "; this one's " + run_hash_;
      if (!other_run_.insert(writer_guid).second) return;
      ignored = std::string(participant_name(static_cast<Role>(r))) + " " + writer_guid + " (" + peer.other_run +
                "): it belongs to another run";
    } else if (peer.proven && peer.guid != writer_guid) {
      // Another participant writing this role's run control. Once the run is locked it is never the run's: the one
      // exception is a ground station replacing a lost one in this very run (real-time rejoin). Unlocked, a live
      // peer already in a run (stepping, started, done) is not displaced either: a second launch on the domain
      // must not take over a run in progress.
      bool keep = false;
      if (locked_) {
        keep = !(peer.lost && r == static_cast<std::uint32_t>(Role::kGroundStation) && m.state() == msg::RUN_START &&
                 m.run_id().to_string() == locked_run_id_);
      } else if (!peer.lost && peer.last) {
        const auto st = peer.last->state();
        keep = st == msg::RUN_RUNNING || st == msg::RUN_START || st == msg::RUN_DONE;
      }
      if (keep) {
        if (ignored_.insert(writer_guid).second)
          ignored = std::string(participant_name(static_cast<Role>(r))) + " " + writer_guid + " (run '" +
                    m.run_id().to_string() + "'): the role is held by " + peer.guid +
                    (locked_ ? " in run " + locked_run_id_ : " in a run in progress");
        else
          return;
      }
    }
    if (ignored.empty()) {
      if (peer.guid != writer_guid) {
        // A (re)started participant of this role: from now on it is the one whose loss counts.
        peer.discovered = true;
        peer.lost = false;
        peer.left = false;
        peer.lost_detail.clear();
      }
      if (m.state() == msg::RUN_ABORT && !(peer.guid == writer_guid && peer.last && peer.last->state() == msg::RUN_ABORT))
        aborted = m.message().to_string();
      peer.guid = writer_guid;
      peer.proven = true;
      peer.last = m;
      update_members();
      if (r == static_cast<std::uint32_t>(Role::kGroundStation)) {
        if (m.state() == msg::RUN_START && !start_) {
          start_ = m;
          // The run's ground station is the one that started it: from now on only its run control counts.
          locked_ = true;
          locked_run_id_ = m.run_id().to_string();
        }
        if (m.state() == msg::RUN_STOP && !stop_) {
          stop_ = m;
          ending_.store(true);
        }
      }
    }
  }
  if (!ignored.empty()) {
    log_.warn("run control: ignoring {}; its run control is dropped", ignored);
    return;
  }
  // Named here, on the thread that received it, not when this participant's own loop next looks: that loop may be
  // held up (a write to a killed peer's shared-memory port waits up to 1 s for the lock the dead process held), and a
  // peer's report is often the first news of a loss.
  if (!aborted.empty()) log_.warn("peer {} aborted the run: {}", participant_name(static_cast<Role>(r)), aborted);
  cv_.notify_all();
}

void Session::lock_peers() { locked_ = true; }

std::string Session::role_holder() const {
  for (const auto& [guid, m] : same_role_) {
    const auto st = m.state();
    if (st != msg::RUN_RUNNING && st != msg::RUN_START && st != msg::RUN_DONE) continue;
    return std::string(participant_name(self_)) + " " + guid + " already holds this role in run " +
           m.run_id().to_string() + " (in progress on this domain)";
  }
  return "";
}

void Session::accept_locked(Role r, const std::string& guid) {
  auto& p = peers_[static_cast<int>(r)];
  if (p.proven && p.guid != guid) return;  // another participant with that name: its run control decides
  // Two live participants of one name (another launch's on the domain): the one discovered first stays the peer until
  // run control proves one of them, so that the other's departure is never taken for this peer's.
  if (!p.guid.empty() && p.guid != guid && p.discovered && !p.lost && !p.left) return;
  p.discovered = true;
  p.lost = false;
  p.left = false;
  p.guid = guid;
  update_members();
}

void Session::update_members() {
  std::vector<std::string> members{own_guid_};
  for (const auto& peer : peers_)
    if (!peer.guid.empty()) members.push_back(peer.guid);
  p_.set_run_members(members);
}

void Session::on_peer(const std::string& name, const std::string& guid, PeerEvent e, const std::string& detail) {
  const bool secure = p_.secure();
  if (e == PeerEvent::kAuthorized || e == PeerEvent::kUnauthorized) {
    std::string claimed;
    bool repeated = false;
    {
      std::lock_guard<std::mutex> lk(mu_);
      const auto known = auth_.find(guid);
      repeated = known != auth_.end() && known->second == (e == PeerEvent::kAuthorized);
      auth_[guid] = e == PeerEvent::kAuthorized;
      if (auto it = pending_.find(guid); it != pending_.end()) {
        claimed = participant_name(it->second);
        if (e == PeerEvent::kAuthorized) accept_locked(it->second, guid);
        pending_.erase(it);
      }
    }
    if (repeated) {
      // DDS retries the handshake about once a second: log a participant's outcome once.
    } else if (e == PeerEvent::kUnauthorized) {
      log_.warn("DDS-Security: participant {}{} failed authentication (intrusion attempt or wrong credentials); ignored",
                guid, claimed.empty() ? "" : " claiming to be " + claimed);
    } else {
      log_.info("DDS-Security: participant {}{} authenticated", guid, claimed.empty() ? "" : " (" + claimed + ")");
    }
    cv_.notify_all();
    return;
  }
  const auto role = role_from_name(name);
  const bool gone = e == PeerEvent::kLost || e == PeerEvent::kLeft;
  if (role && *role == self_ && gone) {  // another participant of this role went away
    {
      std::lock_guard<std::mutex> lk(mu_);
      same_role_.erase(guid);
    }
    cv_.notify_all();
    return;
  }
  if (!role || *role == self_) return;  // e.g. a discovery server, a tool, ourselves
  bool counted = true;
  {
    std::lock_guard<std::mutex> lk(mu_);
    auto& p = peers_[static_cast<int>(*role)];
    if (e == PeerEvent::kDiscovered) {
      const auto a = auth_.find(guid);
      if (!secure || (a != auth_.end() && a->second)) accept_locked(*role, guid);
      else if (a == auth_.end()) pending_[guid] = *role;  // decided by the authentication event
      counted = false;
    } else if (p.discovered && p.guid == guid) {
      p.gone(e, detail, std::chrono::steady_clock::now());
    } else {
      pending_.erase(guid);
      counted = false;  // not the participant we accepted under this name (an intruder, a stale one)
    }
  }
  if (gone) {
    if (!counted) log_.info("participant '{}' ({}) that was never accepted left: {}", name, guid, detail);
    else if (ending_.load()) log_.info("peer {} gone: {}", name, detail);  // the run is over: expected
    else log_.warn("peer {} lost: {}", name, detail);
  }
  cv_.notify_all();
}

std::string Session::lost_peer(const std::vector<Role>& roles) const {
  // A peer that left ended on purpose, usually because it lost another: the cause first. Every peer whose lease
  // expired is named: after a stall of this participant a live peer's lease may expire together with a dead
  // one's, and the first in the list is then not the cause.
  std::string expired;
  for (Role r : roles) {
    const auto& p = peers_[static_cast<int>(r)];
    if (p.lost && !p.left) expired += (expired.empty() ? "" : "; ") + std::string(participant_name(r)) + ": " + p.lost_detail;
  }
  if (!expired.empty()) return expired;
  for (Role r : roles) {
    const auto& p = peers_[static_cast<int>(r)];
    if (p.lost && p.in_state(msg::RUN_ABORT))
      return std::string(participant_name(r)) + " stopped: " + p.last->message().to_string();
  }
  const auto now = std::chrono::steady_clock::now();
  for (Role r : roles) {
    const auto& p = peers_[static_cast<int>(r)];
    if (p.lost && std::chrono::duration<double>(now - p.lost_at).count() >= left_grace_s_)
      return std::string(participant_name(r)) + ": " + p.lost_detail;
  }
  return "";
}

}  // namespace tandem::dds
