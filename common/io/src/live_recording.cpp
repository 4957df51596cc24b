// run.mcap: the live channels of every step and the events, through the MCAP writer.
#include "tandem/io/live_recording.hpp"

#include <map>
#include <stdexcept>

namespace tandem::io::live {

McapRecording::McapRecording(const std::filesystem::path& path, Path desired_path)
    : writer_(path), path_(std::move(desired_path)) {
  add_channels(channels());
}

McapRecording::McapRecording(const std::filesystem::path& path, Path3 desired_path)
    : writer_(path), path3_(std::move(desired_path)) {
  add_channels(space_channels());
}

void McapRecording::add_channels(const std::vector<Channel>& cs) {
  // One schema record per schema name (both frame channels share foxglove.FrameTransform); channel ids as live's.
  std::map<std::string, std::uint16_t> schema_ids;
  for (const Channel& c : cs) {
    auto it = schema_ids.find(c.schema_name);
    if (it == schema_ids.end())
      it = schema_ids.emplace(c.schema_name, writer_.add_schema(c.schema_name, "jsonschema", c.schema)).first;
    if (writer_.add_channel(it->second, c.topic, "json") != c.id)
      throw std::logic_error("MCAP channel ids out of step with the live channels");
  }
  pending_.reserve(cs.size());
}

void McapRecording::write_pending() {
  for (const Message& m : pending_) writer_.write(m.channel, m.t_ns, m.json);
  pending_.clear();
}

void McapRecording::record(const PartialRecord& r) {
  encode_step(r, pending_, &path_);
  write_pending();
}

void McapRecording::record(const core::StepRecord& r) {
  encode_step(r, pending_, &path_);
  write_pending();
}

void McapRecording::record(const core::StepRecord3& r) {
  encode_step(r, pending_, &path3_);
  write_pending();
}

void McapRecording::record(const Event& e) {
  const Message m = encode_event(e);
  writer_.write(m.channel, m.t_ns, m.json);
}

std::filesystem::path mcap_segment_path(const std::filesystem::path& dir, bool resumed) {
  if (!resumed) return dir / "run.mcap";
  for (int n = 1;; ++n) {
    const std::filesystem::path p = dir / ("run." + std::to_string(n) + ".mcap");
    std::error_code ec;
    if (!std::filesystem::exists(p, ec) && !ec) return p;
    if (ec) throw std::runtime_error("cannot look at '" + p.string() + "': " + ec.message());
  }
}

void remove_mcap_segments(const std::filesystem::path& dir) {
  for (int n = 1;; ++n) {
    const std::filesystem::path p = dir / ("run." + std::to_string(n) + ".mcap");
    std::error_code ec;
    if (!std::filesystem::remove(p, ec)) {
      if (ec) throw std::runtime_error("cannot remove '" + p.string() + "': " + ec.message());
      return;  // segments are numbered without gaps
    }
  }
}

}  // namespace tandem::io::live
