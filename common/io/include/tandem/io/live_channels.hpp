#pragma once
/// @file live_channels.hpp
/// The live channels of a run: what the ground station streams over the Foxglove WebSocket protocol and what
/// every run writes to run.mcap — the same topics, the same JSON schemas, the same encoding of each step. One
/// list, so that a live view and a replay of the recording show the same thing.
///
/// Planar runs are drawn in the x–z plane of the 3-D scene: planar (x, y) is scene (x, 0, y), and the planar
/// pitch β (counter-clockwise from the x axis towards y, as in core/uav.cpp) is a rotation of −β about the
/// scene's y axis (scene_rotation()). A dimension: 3 run is drawn in its own x, y, z (z up) with the vehicles'
/// attitudes, on space_channels(). The scene's fixed frame is "world"; the vehicles' frames are "base" and
/// "tool".
///
/// The JSON is deterministic: fields in a fixed order, doubles in shortest round-trip form (std::to_chars, the
/// same text as the CSV files), integers as integers. JSON has no NaN: a non-finite double is written as null
/// (such a message does not validate; it can only occur on the step at which a run fails).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/core/dimension.hpp"
#include "tandem/core/samples3d.hpp"
#include "tandem/core/scenario.hpp"
#include "tandem/core/types.hpp"
#include "tandem/io/recorder.hpp"

namespace tandem::io::live {

/// One channel. ids start at 1 and are stable for the life of the program (MCAP channel ids, WebSocket
/// channel ids). The schema is JSON Schema text with an object root; the encoding is always "json".
struct Channel {
  std::uint16_t id{0};
  std::string topic;        ///< e.g. "/tool/state"
  std::string schema_name;  ///< e.g. "tandem.ToolState" or "foxglove.SceneUpdate"
  std::string schema;       ///< JSON Schema (draft-07), object root; the foxglove.* ones are Foxglove's own
};

/// One message on a channel: simulation time of the step in nanoseconds and the JSON text.
struct Message {
  std::uint16_t channel{0};
  std::uint64_t t_ns{0};
  std::string json;
};

/// The channel ids, in order (channels()[id - 1].id == id).
enum ChannelId : std::uint16_t {
  kToolState = 1,  ///< "/tool/state"      tandem.ToolState      tool and telemetry present
  kToolTelemetry,  ///< "/tool/telemetry"  tandem.ToolTelemetry  tool and telemetry present
  kBaseState,      ///< "/base/state"      tandem.BaseState      base present
  kCable,          ///< "/cable"           tandem.CableState     cable present
  kScene,          ///< "/scene"           foxglove.SceneUpdate  any of tool, base, cable present
  kBaseFrame,      ///< "/tf/base"         foxglove.FrameTransform world → base, base present
  kToolFrame,      ///< "/tf/tool"         foxglove.FrameTransform world → tool, tool present
  kEvents,         ///< "/events"          tandem.Event          alarms, commands, acknowledgements
};

/// Every channel, in id order, including "/events" (alarms, commands, acknowledgements), which carries no step data.
const std::vector<Channel>& channels();
/// The channel with this topic, or nullptr.
const Channel* find_channel(std::string_view topic);
/// The channels of a dimension: 3 run: the ids and topics of channels(), the tandem.* step schemas in their 3-D
/// form ("tandem.ToolState3", "tandem.ToolTelemetry3", "tandem.BaseState3", "tandem.CableState3": vectors
/// {x, y, z}, attitudes as unit quaternions {w, x, y, z}); the foxglove.* and "/events" channels as channels().
const std::vector<Channel>& space_channels();

/// The desired path drawn in the scene, in the plane: the tool's start, then each waypoint (core::Trajectory
/// goes along straight segments between them).
using Path = std::vector<core::Vec2>;
/// The path the scenario plans: scenario.tool.initial_position_m, then scenario.tool.waypoints.
Path planned_path(const core::Scenario& scenario);

/// The desired path of a dimension: 3 run: scenario.space.tool_initial_position_m, then each waypoint.
using Path3 = std::vector<core::Vec3>;
Path3 planned_path3(const core::Scenario& scenario);

/// Simulation time of a step in nanoseconds: t_s * 1e9 rounded to the nearest integer (0 for t_s < 0 or NaN).
std::uint64_t t_ns_of(double t_s);

/// Appends the messages of one step, as far as it arrived, to out, in channel id order: one message per step
/// stream whose parts are present (see ChannelId). With desired_path, the scene also draws that path as a line
/// strip (entity "desired_path"); the desired point itself is always drawn when telemetry is present.
/// Deterministic: the same record (and path) gives the same bytes. Time stamps: t_ns_of() of the step's time.
void encode_step(const PartialRecord& r, std::vector<Message>& out, const Path* desired_path = nullptr);
/// The same for a whole step (every part present), without copying it into a PartialRecord.
void encode_step(const core::StepRecord& r, std::vector<Message>& out, const Path* desired_path = nullptr);
/// The same for a step of a dimension: 3 run, on space_channels(): every step stream, in id order. The vehicles'
/// attitude is core::quaternion_of(r_wb) (w >= 0), tool.csv's qw..qz; the scene and the frames use it as it is.
void encode_step(const core::StepRecord3& r, std::vector<Message>& out, const Path3* desired_path = nullptr);

/// The live channels of a run of dimension D, for the code above them written once over D (the live server, the
/// recorder): the channels, the desired path's type and the scenario's planned path, and the step record the live
/// view takes (a planar step as far as it arrived; a 3-D run's complete steps).
template <class D>
struct ChannelTable;

template <>
struct ChannelTable<core::Planar> {
  using Record = PartialRecord;
  using Path = live::Path;
  static const std::vector<Channel>& channels() { return live::channels(); }
  static Path planned_path(const core::Scenario& s) { return live::planned_path(s); }
};

template <>
struct ChannelTable<core::Spatial> {
  using Record = core::StepRecord3;
  using Path = Path3;
  static const std::vector<Channel>& channels() { return space_channels(); }
  static Path planned_path(const core::Scenario& s) { return planned_path3(s); }
};

/// An event of the run that is not a step: an alarm raised or cleared, a command and its acknowledgement.
struct Event {
  std::int64_t step{0};      ///< step at which it happened (t = clock.t_of(step))
  double t_s{0.0};
  std::string kind;          ///< "alarm", "alarm_cleared", "command", "ack", "refused"
  std::string text;          ///< human-readable, e.g. "waypoint 7 2 5" or the refusal's reason
  std::uint64_t command_id{0};
};
/// The message of an event on the events channel. Throws std::invalid_argument naming the kind when it is
/// not one of the five above. Text that is not valid UTF-8 has each bad byte replaced by U+FFFD.
Message encode_event(const Event& e);

/// Scene geometry, exposed for its tests: planar point → scene point (x, 0, y).
struct Vec3d {
  double x, y, z;
};
Vec3d scene_point(const core::Vec2& p);
/// The unit quaternion (x, y, z, w) that turns the scene's body axes by the planar pitch β: a rotation of −β
/// about the scene's y axis, so that the body's up axis (scene z) goes to (−sin β, 0, cos β), the scene image
/// of the planar thrust direction (−sin β, cos β).
struct Quat {
  double x, y, z, w;
};
Quat scene_rotation(double beta_rad);

}  // namespace tandem::io::live
