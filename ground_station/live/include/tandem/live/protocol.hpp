#pragma once
/// @file protocol.hpp
/// The Foxglove WebSocket protocol (subprotocol foxglove.websocket.v1), the parts the ground station speaks:
/// what the server sends (serverInfo, advertise, status, message data and time frames) and what it reads from a
/// client (subscribe, unsubscribe, the client's advertise and unadvertise of its channels, client message data).
/// Pure: no sockets, no threads. Integers in binary frames are little-endian.
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "tandem/io/live_channels.hpp"

namespace tandem::live {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";
/// The topic a client publishes operator commands on: JSON {"command": "waypoint 7 2 5"}.
inline constexpr const char* kCommandTopic = "/command";

/// Status levels.
enum class Level : int { kInfo = 0, kWarning = 1, kError = 2 };

struct ServerInfo {
  std::string name;
  std::map<std::string, std::string> metadata;
  std::string session_id;
};
/// {"op":"serverInfo", name, capabilities ["clientPublish","time"], supportedEncodings ["json"], metadata, sessionId}
std::string server_info_json(const ServerInfo& info);
/// {"op":"advertise","channels":[{id, topic, encoding "json", schemaName, schema, schemaEncoding "jsonschema"}]}
std::string advertise_json(const std::vector<io::live::Channel>& channels);
/// {"op":"status", level, message}
std::string status_json(Level level, const std::string& message);

/// Message data: 0x01 | u32 subscription id | u64 timestamp [ns]; the payload follows.
using MessageHeader = std::array<std::uint8_t, 13>;
MessageHeader message_header(std::uint32_t subscription_id, std::uint64_t timestamp_ns);
/// Time: 0x02 | u64 timestamp [ns].
using TimeFrame = std::array<std::uint8_t, 9>;
TimeFrame time_frame(std::uint64_t timestamp_ns);

// ---- from a client ----

struct Subscription {
  std::uint32_t id;
  std::uint32_t channel_id;
};
struct ClientChannel {
  std::uint32_t id;
  std::string topic, encoding, schema_name;
};
/// One of a client's ops, each a list: Op (a tag) tells them apart in ClientText.
template <class Op, class Item>
struct ClientOp {
  std::vector<Item> items;
};
using Subscribe = ClientOp<struct SubscribeOp, Subscription>;            ///< "subscriptions"
using Unsubscribe = ClientOp<struct UnsubscribeOp, std::uint32_t>;       ///< "subscriptionIds"
using ClientAdvertise = ClientOp<struct AdvertiseOp, ClientChannel>;     ///< "channels"
using ClientUnadvertise = ClientOp<struct UnadvertiseOp, std::uint32_t>; ///< "channelIds"
/// A text message the server does not take: its op, as sent (bounded).
struct UnknownOp {
  std::string op;
};
/// A message that is not what the protocol says: why, naming the field.
struct Malformed {
  std::string why;
};
using ClientText = std::variant<Subscribe, Unsubscribe, ClientAdvertise, ClientUnadvertise, UnknownOp, Malformed>;

/// Parses one text message from a client. Never throws.
ClientText parse_client_text(std::string_view text);

/// Client message data: 0x01 | u32 client channel id | payload.
struct ClientMessage {
  std::uint32_t channel_id;
  std::string_view payload;  ///< points into the frame parsed
};
using ClientBinary = std::variant<ClientMessage, UnknownOp, Malformed>;
/// Parses one binary message from a client (UnknownOp for an opcode other than 0x01). Never throws.
ClientBinary parse_client_binary(std::string_view bytes);

/// The operator line of a message on /command: the JSON object {"command": "LINE"} (other keys ignored).
/// Malformed when the payload is not such an object. Never throws.
std::variant<std::string, Malformed> command_line_of(std::string_view payload);

/// Where a command's answers go on the WebSocket: the ground station's replies ("error: …", "command 3 sent …",
/// "ack 3: refused by …") as status levels: an error or a refusal is kError, anything else kInfo.
Level reply_level(const std::string& reply);

/// The value of `key` in the query of a request target ("/?token=abc&x=1" → "abc"), percent-decoded;
/// "" when absent.
std::string query_value(std::string_view target, std::string_view key);

/// True when `offered` (a Sec-WebSocket-Protocol header: a comma-separated list) names foxglove.websocket.v1.
bool offers_subprotocol(std::string_view offered);

/// Equal strings, compared in time independent of where they differ (the token).
bool same_secret(std::string_view a, std::string_view b);

// ---- who may watch, who may command (docs/ARCHITECTURE.md, "Live server", "Security") ----

/// Whether a request's Host header names this server: "localhost", a loopback address ("127.0.0.1", "[::1]"),
/// or `local_address`, the address the connection came in on (the bind address; for a wildcard bind, the
/// interface's). Any port: DNS rebinding forges the name, and an SSH tunnel or a proxy may forward another port.
/// Anything else, an empty or missing Host included, is not this server.
bool host_names_this_server(std::string_view host, std::string_view local_address);

/// A request's Origin header against this server: absent (a native client: Foxglove desktop, a script), this
/// server's own ("http://" + the Host the request was sent to: the page it served), one listed by
/// --live-allow-origin, or foreign (any other page, "null" included). Compared without regard to case.
enum class Origin { kNone, kOwn, kAllowed, kForeign };
Origin classify_origin(bool present, std::string_view origin, std::string_view host,
                       const std::vector<std::string>& allowed);

/// "" when `origin` is a valid --live-allow-origin value (scheme://host[:port], no path: what a browser sends),
/// else why not.
std::string check_allowed_origin(std::string_view origin);

/// Who may connect and who may command. A client that gives a token must give the right one (else it is refused,
/// so that a typo is seen at once), and it may command. With a token configured no other client may command,
/// loopback or not. Without one, a client on loopback whose Origin is absent or this server's own may command.
/// Any other client may watch only: `watch_only` says why and how to command, starting "watch only: ".
struct Admission {
  bool connect{false};
  bool command{false};
  std::string watch_only;
};
Admission admit(bool loopback, Origin origin, std::string_view server_token, std::string_view given_token);

}  // namespace tandem::live
