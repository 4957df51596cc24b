#include "tandem/live/protocol.hpp"

#include <cctype>
#include <limits>
#include <type_traits>

#include <boost/asio/ip/address.hpp>
#include <nlohmann/json.hpp>

namespace tandem::live {

using nlohmann::json;

namespace {

constexpr std::size_t kMaxQuotedOp = 40;

std::string bounded(std::string_view s) {
  std::string out(s.substr(0, kMaxQuotedOp));
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  if (s.size() > kMaxQuotedOp) out += "...";
  return out;
}

/// An unsigned 32-bit integer field of a JSON object, or a reason.
bool u32_field(const json& o, const char* key, const std::string& where, std::uint32_t* out, std::string* why) {
  const auto it = o.find(key);
  if (it == o.end()) {
    *why = where + "." + key + ": missing";
    return false;
  }
  if (!it->is_number_integer() && !it->is_number_unsigned()) {
    *why = where + "." + key + ": must be an integer";
    return false;
  }
  if (it->is_number_unsigned() ? it->get<std::uint64_t>() > std::numeric_limits<std::uint32_t>::max()
                               : (it->get<std::int64_t>() < 0 ||
                                  it->get<std::int64_t>() > std::numeric_limits<std::uint32_t>::max())) {
    *why = where + "." + key + ": must be in 0..4294967295";
    return false;
  }
  *out = static_cast<std::uint32_t>(it->get<std::uint64_t>());
  return true;
}

bool string_field(const json& o, const char* key, const std::string& where, std::string* out, std::string* why) {
  const auto it = o.find(key);
  if (it == o.end() || !it->is_string()) {
    *why = where + "." + key + ": must be a string";
    return false;
  }
  *out = it->get<std::string>();
  return true;
}

/// The array o[key], or a reason.
const json* array_field(const json& o, const char* key, std::string* why) {
  const auto it = o.find(key);
  if (it == o.end() || !it->is_array()) {
    *why = std::string(key) + ": must be an array";
    return nullptr;
  }
  return &*it;
}

bool u32_array(const json& o, const char* key, std::vector<std::uint32_t>* out, std::string* why) {
  const json* a = array_field(o, key, why);
  if (!a) return false;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const json& v = (*a)[i];
    const bool ok = v.is_number_unsigned() ? v.get<std::uint64_t>() <= std::numeric_limits<std::uint32_t>::max()
                    : v.is_number_integer()
                        ? v.get<std::int64_t>() >= 0 && v.get<std::int64_t>() <= std::numeric_limits<std::uint32_t>::max()
                        : false;
    if (!ok) {
      *why = std::string(key) + "[" + std::to_string(i) + "]: must be an integer in 0..4294967295";
      return false;
    }
    out->push_back(static_cast<std::uint32_t>(v.get<std::uint64_t>()));
  }
  return true;
}

template <std::size_t N>
void put_le(std::array<std::uint8_t, N>& a, std::size_t at, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) a[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}

// A subscription and an advertised channel, read from their object; `where` names it in the reason.
bool read_item(const json& e, const std::string& where, Subscription* sub, std::string* why) {
  return u32_field(e, "id", where, &sub->id, why) && u32_field(e, "channelId", where, &sub->channel_id, why);
}

bool read_item(const json& e, const std::string& where, ClientChannel* c, std::string* why) {
  if (!u32_field(e, "id", where, &c->id, why) || !string_field(e, "topic", where, &c->topic, why) ||
      !string_field(e, "encoding", where, &c->encoding, why))
    return false;
  // schemaName is optional here: a JSON /command needs no schema.
  if (const auto sn = e.find("schemaName"); sn != e.end() && sn->is_string()) c->schema_name = sn->get<std::string>();
  return true;
}

/// A client's op (one of the four ClientOps) from its array field `key`: ids (u32_array), or objects each read by
/// read_item, named "OP: KEY[i]" in the reason.
template <class ClientOpT>
ClientText read_op(const json& j, const char* op, const char* key) {
  using Item = typename decltype(ClientOpT::items)::value_type;
  ClientOpT out;
  std::string why;
  if constexpr (std::is_same_v<Item, std::uint32_t>) {
    if (!u32_array(j, key, &out.items, &why)) return Malformed{std::string(op) + ": " + why};
  } else {
    const json* a = array_field(j, key, &why);
    if (!a) return Malformed{std::string(op) + ": " + why};
    for (std::size_t i = 0; i < a->size(); ++i) {
      const json& e = (*a)[i];
      const std::string where = std::string(op) + ": " + key + "[" + std::to_string(i) + "]";
      if (!e.is_object()) return Malformed{where + ": must be an object"};
      Item item{};
      if (!read_item(e, where, &item, &why)) return Malformed{why};
      out.items.push_back(std::move(item));
    }
  }
  return out;
}

}  // namespace

std::string server_info_json(const ServerInfo& info) {
  json j = {{"op", "serverInfo"},
            {"name", info.name},
            {"capabilities", {"clientPublish", "time"}},
            {"supportedEncodings", {"json"}},
            {"metadata", info.metadata},
            {"sessionId", info.session_id}};
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string advertise_json(const std::vector<io::live::Channel>& channels) {
  json list = json::array();
  for (const auto& c : channels)
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", "json"},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", "jsonschema"}});
  return json{{"op", "advertise"}, {"channels", list}}.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string status_json(Level level, const std::string& message) {
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump(
      -1, ' ', false, json::error_handler_t::replace);
}

MessageHeader message_header(std::uint32_t subscription_id, std::uint64_t timestamp_ns) {
  MessageHeader h{};
  h[0] = 0x01;
  put_le(h, 1, subscription_id, 4);
  put_le(h, 5, timestamp_ns, 8);
  return h;
}

TimeFrame time_frame(std::uint64_t timestamp_ns) {
  TimeFrame f{};
  f[0] = 0x02;
  put_le(f, 1, timestamp_ns, 8);
  return f;
}

ClientText parse_client_text(std::string_view text) {
  const json j = json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded()) return Malformed{"not JSON"};
  if (!j.is_object()) return Malformed{"not a JSON object"};
  const auto op_it = j.find("op");
  if (op_it == j.end() || !op_it->is_string()) return Malformed{"no \"op\" string"};
  const std::string op = op_it->get<std::string>();
  if (op == "subscribe") return read_op<Subscribe>(j, "subscribe", "subscriptions");
  if (op == "unsubscribe") return read_op<Unsubscribe>(j, "unsubscribe", "subscriptionIds");
  if (op == "advertise") return read_op<ClientAdvertise>(j, "advertise", "channels");
  if (op == "unadvertise") return read_op<ClientUnadvertise>(j, "unadvertise", "channelIds");
  return UnknownOp{bounded(op)};
}

ClientBinary parse_client_binary(std::string_view bytes) {
  if (bytes.empty()) return Malformed{"empty binary message"};
  const auto op = static_cast<std::uint8_t>(bytes[0]);
  if (op != 0x01) {
    static const char* hex = "0123456789abcdef";
    return UnknownOp{std::string("binary opcode 0x") + hex[op >> 4] + hex[op & 0xF]};
  }
  if (bytes.size() < 5) return Malformed{"client message data of " + std::to_string(bytes.size()) + " bytes: at least 5"};
  std::uint32_t id = 0;
  for (int i = 0; i < 4; ++i) id |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(bytes[1 + i])) << (8 * i);
  return ClientMessage{id, bytes.substr(5)};
}

std::variant<std::string, Malformed> command_line_of(std::string_view payload) {
  const json j = json::parse(payload.begin(), payload.end(), nullptr, false);
  if (j.is_discarded()) return Malformed{"/command message is not JSON; expected {\"command\": \"LINE\"}"};
  if (!j.is_object()) return Malformed{"/command message is not a JSON object; expected {\"command\": \"LINE\"}"};
  const auto it = j.find("command");
  if (it == j.end() || !it->is_string())
    return Malformed{"/command message has no \"command\" string; expected {\"command\": \"LINE\"}"};
  return it->get<std::string>();
}

Level reply_level(const std::string& reply) {
  if (reply.rfind("error:", 0) == 0) return Level::kError;
  if (reply.rfind("ack ", 0) == 0 && reply.find(": refused by ") != std::string::npos) return Level::kError;
  return Level::kInfo;
}

std::string query_value(std::string_view target, std::string_view key) {
  const auto q = target.find('?');
  if (q == std::string_view::npos) return "";
  std::string_view rest = target.substr(q + 1);
  while (!rest.empty()) {
    const auto amp = rest.find('&');
    const std::string_view pair = rest.substr(0, amp);
    rest = amp == std::string_view::npos ? std::string_view{} : rest.substr(amp + 1);
    const auto eq = pair.find('=');
    if (pair.substr(0, eq) != key) continue;
    if (eq == std::string_view::npos) return "";
    std::string out;
    const std::string_view v = pair.substr(eq + 1);
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (v[i] == '%' && i + 2 < v.size() && std::isxdigit(static_cast<unsigned char>(v[i + 1])) &&
          std::isxdigit(static_cast<unsigned char>(v[i + 2]))) {
        out += static_cast<char>(std::stoi(std::string(v.substr(i + 1, 2)), nullptr, 16));
        i += 2;
      } else {
        out += v[i] == '+' ? ' ' : v[i];
      }
    }
    return out;
  }
  return "";
}

bool offers_subprotocol(std::string_view offered) {
  while (!offered.empty()) {
    const auto comma = offered.find(',');
    std::string_view item = offered.substr(0, comma);
    offered = comma == std::string_view::npos ? std::string_view{} : offered.substr(comma + 1);
    while (!item.empty() && (item.front() == ' ' || item.front() == '\t')) item.remove_prefix(1);
    while (!item.empty() && (item.back() == ' ' || item.back() == '\t')) item.remove_suffix(1);
    if (item == kSubprotocol) return true;
  }
  return false;
}

bool same_secret(std::string_view a, std::string_view b) {
  unsigned diff = a.size() == b.size() ? 0u : 1u;
  const std::size_t n = std::max(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff |= static_cast<unsigned>(x ^ y);
  }
  return diff == 0;
}

namespace {
std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}
}  // namespace

bool host_names_this_server(std::string_view host, std::string_view local_address) {
  std::string_view name = host;
  if (!name.empty() && name.front() == '[') {  // [v6]:port
    const auto close = name.find(']');
    if (close == std::string_view::npos) return false;
    const std::string_view after = name.substr(close + 1);
    if (!after.empty() && after.front() != ':') return false;
    name = name.substr(1, close - 1);
  } else if (const auto colon = name.find(':'); colon != std::string_view::npos) {
    name = name.substr(0, colon);
  }
  if (name.empty()) return false;
  const std::string n = lower(name);
  if (n == "localhost") return true;
  boost::system::error_code ec;
  const auto a = boost::asio::ip::make_address(n, ec);
  if (ec) return false;  // a DNS name: what a rebinding attack sends
  if (a.is_loopback()) return true;
  const auto local = boost::asio::ip::make_address(std::string(local_address), ec);
  if (ec) return false;
  auto plain = [](const boost::asio::ip::address& x) {  // ::ffff:1.2.3.4 is 1.2.3.4
    if (x.is_v6() && x.to_v6().is_v4_mapped())
      return boost::asio::ip::address(boost::asio::ip::make_address_v4(boost::asio::ip::v4_mapped, x.to_v6()));
    return x;
  };
  return plain(a) == plain(local);
}

Origin classify_origin(bool present, std::string_view origin, std::string_view host,
                       const std::vector<std::string>& allowed) {
  if (!present) return Origin::kNone;
  const std::string o = lower(origin);
  if (!host.empty() && o == "http://" + lower(host)) return Origin::kOwn;
  for (const std::string& a : allowed)
    if (o == lower(a)) return Origin::kAllowed;
  return Origin::kForeign;
}

std::string check_allowed_origin(std::string_view origin) {
  const auto sep = origin.find("://");
  const std::string_view scheme = origin.substr(0, sep);
  if (sep == std::string_view::npos || (scheme != "http" && scheme != "https"))
    return "an origin is http://HOST[:PORT] or https://HOST[:PORT], as a browser sends it";
  const std::string_view rest = origin.substr(sep + 3);
  if (rest.empty() || rest.find_first_of("/?#@ ") != std::string_view::npos)
    return "an origin has no path, query or trailing '/' (e.g. https://app.foxglove.dev)";
  for (unsigned char c : rest)
    if (c <= 0x20 || c >= 0x7f) return "an origin is printable ASCII";
  return "";
}

Admission admit(bool loopback, Origin origin, std::string_view server_token, std::string_view given_token) {
  if (origin == Origin::kForeign) return {false, false, ""};  // refused before (403); never admitted
  if (!given_token.empty()) {
    const bool right = !server_token.empty() && same_secret(given_token, server_token);
    return {right, right, ""};
  }
  if (!server_token.empty())
    return {true, false,
            "watch only: this ground station takes commands only with its token (--live-token-file), from every "
            "client: connect to ws://HOST:PORT/?token=TOKEN, or open the page as http://HOST:PORT/?token=TOKEN"};
  if (!loopback)
    return {true, false,
            "watch only: this client is not on loopback and the ground station has no token; start it with "
            "--live-token-file FILE and connect to ws://HOST:PORT/?token=TOKEN"};
  if (origin == Origin::kAllowed)
    return {true, false,
            "watch only: a page of an origin listed by --live-allow-origin may watch; it commands only with the "
            "token of --live-token-file (ws://HOST:PORT/?token=TOKEN)"};
  return {true, origin == Origin::kNone || origin == Origin::kOwn, ""};
}

}  // namespace tandem::live
