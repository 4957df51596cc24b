#pragma once
/// @file live_channels.hpp
/// The live channels of a run: what the ground station streams over the Foxglove WebSocket protocol and what
/// every run writes to run.mcap — the same topics, the same JSON schemas, the same encoding of each step. One
/// list, so that a live view and a replay of the recording show the same thing.
///
/// Planar runs are drawn in the x–z plane of the 3-D scene (planar y is scene z, scene y is 0).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/io/recorder.hpp"

namespace tandem::io::live {

/// One channel. ids start at 1 and are stable for the life of the program (MCAP channel ids, WebSocket
/// channel ids). The schema is JSON Schema text with an object root; the encoding is always "json".
struct Channel {
  std::uint16_t id{0};
  std::string topic;        ///< e.g. "/tool/state"
  std::string schema_name;  ///< e.g. "tandem.VehicleState" or "foxglove.SceneUpdate"
  std::string schema;       ///< JSON Schema (draft 2020-12 or 07), object root
};

/// One message on a channel: simulation time of the step in nanoseconds and the JSON text.
struct Message {
  std::uint16_t channel{0};
  std::uint64_t t_ns{0};
  std::string json;
};

/// Every channel, in id order, including "/events" (alarms, commands, acknowledgements), which carries no step data.
const std::vector<Channel>& channels();
/// The channel with this topic, or nullptr.
const Channel* find_channel(std::string_view topic);

/// Appends the messages of one step, as far as it arrived, to out: one message per step stream whose parts are
/// present (tool state and desired trajectory, base state, cable forces and nodes, tool telemetry, the scene and
/// the frame transforms). Deterministic: the same record gives the same bytes.
void encode_step(const PartialRecord& r, std::vector<Message>& out);

/// An event of the run that is not a step: an alarm raised or cleared, a command and its acknowledgement.
struct Event {
  std::int64_t step{0};      ///< step at which it happened (t = clock.t_of(step))
  double t_s{0.0};
  std::string kind;          ///< "alarm", "alarm_cleared", "command", "ack", "refused"
  std::string text;          ///< human-readable, e.g. "waypoint 7 2 5" or the refusal's reason
  std::uint64_t command_id{0};
};
/// The message of an event on the events channel.
Message encode_event(const Event& e);

}  // namespace tandem::io::live
