#pragma once
/// @file command_log.hpp
/// The ground station's record of each operator command for summary.json ("commands"): what was sent and the
/// acknowledgement that came back. The two are written by different threads in no fixed order: the responder's
/// acknowledgement can arrive (DDS thread) before the submitting thread has noted the command as published, so
/// each writer adds its own keys and keeps the other's.
#include <cstdint>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

namespace tandem::ground_station {

/// Not thread-safe: the ground station calls it with its mutex held.
class CommandLog {
 public:
  /// A command about to be published: from now on its acknowledgement is accepted.
  void open(std::uint64_t id) { log_[id]["id"] = id; }
  bool has(std::uint64_t id) const { return log_.count(id) != 0; }
  /// The command as published (or not: published false), at the ground station's step sent_at_step.
  void sent(std::uint64_t id, const std::string& text, std::int64_t sent_at_step, bool published) {
    // Merged, not assigned: the acknowledgement may be in already.
    log_[id].update({{"id", id}, {"command", text}, {"sent_at_step", sent_at_step}, {"published", published}});
  }
  /// The responder's acknowledgement ({"accepted", "reason", "by", "step", "t_s"}); false for an id never opened.
  bool acked(std::uint64_t id, const nlohmann::json& ack) {
    auto it = log_.find(id);
    if (it == log_.end()) return false;
    it->second["ack"] = ack;
    return true;
  }
  /// Every command, by id: {"id", "command", "sent_at_step", "published", "ack" (once acknowledged)}.
  nlohmann::json to_json() const {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& [id, j] : log_) a.push_back(j);
    return a;
  }

 private:
  std::map<std::uint64_t, nlohmann::json> log_;
};

}  // namespace tandem::ground_station
