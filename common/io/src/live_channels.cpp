// The live channels: their list and schemas, the one encoding of a step in both dimensions (encode_parts<D>), the
// JSON of a planar step's tandem.* messages and of an event. The 3-D tandem.* JSON is in live_channels3d.cpp, the
// foxglove.* scene and frames in live_scene.cpp.
#include "tandem/io/live_channels.hpp"

#include <array>
#include <optional>
#include <cmath>
#include <stdexcept>

#include "live_json.hpp"
#include "live_scene.hpp"

namespace tandem::io::live {

namespace {

Channel make_channel(ChannelId id, const char* topic, const char* schema_name) {
  const std::string_view text = detail::schema_text(schema_name);
  if (text.empty()) throw std::logic_error(std::string("no JSON schema compiled in for ") + schema_name);
  return Channel{id, topic, schema_name, std::string(text)};
}

constexpr std::array<const char*, 5> kEventKinds = {"alarm", "alarm_cleared", "command", "ack", "refused"};

/// Length of the valid UTF-8 sequence at s[i], 0 if it is not one (overlong forms, surrogates, > U+10FFFF refused).
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned c = b(i);
  std::size_t n;
  unsigned lo = 0x80, hi = 0xBF;  // bounds of the second byte
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) n = 2;
  else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;
    if (c == 0xED) hi = 0x9F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  if (b(i + 1) < lo || b(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (b(i + k) < 0x80 || b(i + k) > 0xBF) return 0;
  return n;
}

}  // namespace

namespace detail {

template <class V>
std::string cable_json(std::int64_t step, double t_s, const V& force_on_base_n, const V& force_on_tool_n,
                       const char* status, const std::vector<V>& nodes_m) {
  std::string out;
  out.reserve(64 + 24 * static_cast<std::size_t>(V::RowsAtCompileTime) * nodes_m.size());
  Json j(out);
  j.begin().field("step", step).field("t_s", t_s).field("force_on_base_n", force_on_base_n);
  j.field("force_on_tool_n", force_on_tool_n).field("tension_base_n", force_on_base_n.norm());
  j.field("tension_tool_n", force_on_tool_n.norm()).field("status", status);
  j.key("nodes_m").begin_array();
  for (const V& p : nodes_m) j.point(p);
  j.end_array().end();
  return out;
}
template std::string cable_json(std::int64_t, double, const core::Vec2&, const core::Vec2&, const char*,
                                const std::vector<core::Vec2>&);
template std::string cable_json(std::int64_t, double, const core::Vec3&, const core::Vec3&, const char*,
                                const std::vector<core::Vec3>&);

// The planar tandem.* messages: each part's own step and time.

std::string tool_state_json(const Parts<core::Planar>& r) {
  const core::VehicleSample& t = *r.tool;
  const core::ToolTelemetry& tl = *r.telemetry;
  std::string out;
  Json j(out);
  j.begin().field("step", t.step).field("t_s", t.t_s).field("p_m", t.p_m).field("v_mps", t.v_mps);
  j.field("beta_rad", t.beta_rad).field("omega_radps", t.omega_radps).field("p_desired_m", tl.p_desired_m).end();
  return out;
}

std::string tool_telemetry_json(const Parts<core::Planar>& r) {
  const core::VehicleSample& t = *r.tool;
  const core::ToolTelemetry& tl = *r.telemetry;
  const core::Vec2 e = tl.p_desired_m - t.p_m;  // as tool.csv computes it: the same doubles
  std::string out;
  Json j(out);
  j.begin().field("step", t.step).field("t_s", t.t_s).field("error_m", e).field("error_norm_m", e.norm());
  j.field("beta_c_rad", tl.beta_c_rad).field("thrust_n", tl.thrust_n).field("torque_nm", tl.torque_nm);
  j.field("sigma_true_mps2", tl.sigma_true_mps2).field("sigma_hat_mps2", tl.sigma_hat_mps2);
  j.field("sigma_beta_hat_radps2", tl.sigma_beta_hat_radps2).field("velocity_error_hat_mps", tl.velocity_error_hat_mps);
  j.field("catenary_tension_n", tl.catenary_tension_n).field("catenary_status", core::to_string(tl.catenary_status));
  j.field("base_position_used_m", tl.base_position_used_m).field("cable_estimated", tl.cable_estimated);
  j.field("base_sample_step", tl.base_sample_step).end();
  return out;
}

std::string base_state_json(const Parts<core::Planar>& r) {
  const core::VehicleSample& b = *r.base;
  std::string out;
  Json j(out);
  j.begin().field("step", b.step).field("t_s", b.t_s).field("p_m", b.p_m).field("v_mps", b.v_mps);
  j.field("beta_rad", b.beta_rad).field("omega_radps", b.omega_radps).end();
  return out;
}

std::string cable_state_json(const Parts<core::Planar>& r) {
  const core::CableSample& c = *r.cable;
  return cable_json(c.step, c.t_s, c.force_on_base_n, c.force_on_tool_n, core::to_string(c.status), c.nodes_m);
}

void Json::string_raw(std::string_view v) {
  static constexpr char kHex[] = "0123456789abcdef";
  s_.push_back('"');
  for (std::size_t i = 0; i < v.size();) {
    const unsigned char c = static_cast<unsigned char>(v[i]);
    if (c == '"' || c == '\\') {
      s_.push_back('\\');
      s_.push_back(static_cast<char>(c));
    } else if (c == '\n') {
      s_ += "\\n";
    } else if (c == '\t') {
      s_ += "\\t";
    } else if (c < 0x20 || c == 0x7F) {
      s_ += "\\u00";
      s_.push_back(kHex[c >> 4]);
      s_.push_back(kHex[c & 0xF]);
    } else if (c >= 0x80) {
      const std::size_t n = utf8_length(v, i);
      if (n == 0) {
        s_ += "\xEF\xBF\xBD";  // U+FFFD for a byte that is not UTF-8
        ++i;
      } else {
        s_.append(v.substr(i, n));
        i += n;
      }
      continue;
    } else {
      s_.push_back(static_cast<char>(c));
    }
    ++i;
  }
  s_.push_back('"');
}

}  // namespace detail

const std::vector<Channel>& channels() {
  static const std::vector<Channel> kChannels = {
      make_channel(kToolState, "/tool/state", "tandem.ToolState"),
      make_channel(kToolTelemetry, "/tool/telemetry", "tandem.ToolTelemetry"),
      make_channel(kBaseState, "/base/state", "tandem.BaseState"),
      make_channel(kCable, "/cable", "tandem.CableState"),
      make_channel(kScene, "/scene", "foxglove.SceneUpdate"),
      make_channel(kBaseFrame, "/tf/base", "foxglove.FrameTransform"),
      make_channel(kToolFrame, "/tf/tool", "foxglove.FrameTransform"),
      make_channel(kEvents, "/events", "tandem.Event"),
  };
  return kChannels;
}

const std::vector<Channel>& space_channels() {
  static const std::vector<Channel> kChannels = [] {
    std::vector<Channel> cs = channels();
    for (Channel& c : cs)  // the tandem.* step streams: their 3-D schemas, named with a 3
      if (c.id <= kCable) c = make_channel(static_cast<ChannelId>(c.id), c.topic.c_str(), (c.schema_name + "3").c_str());
    return cs;
  }();
  return kChannels;
}

const Channel* find_channel(std::string_view topic) {
  for (const Channel& c : channels())
    if (c.topic == topic) return &c;
  return nullptr;
}

Path planned_path(const core::Scenario& scenario) {
  Path p{scenario.tool.initial_position_m};
  for (const core::Waypoint& w : scenario.tool.waypoints) p.push_back(w.p_m);
  return p;
}

std::uint64_t t_ns_of(double t_s) {
  if (!(t_s > 0.0)) return 0;
  return static_cast<std::uint64_t>(std::llround(t_s * 1e9));
}

namespace {

/// The one encoding of a step, in both dimensions: one message per step stream whose parts are present, in channel
/// id order (ChannelId), stamped with the step's time.
template <class D>
void encode_parts(const detail::Parts<D>& r, std::vector<Message>& out,
                  const std::vector<typename D::Vec>* desired_path) {
  const std::uint64_t t_ns = t_ns_of(r.t_s);
  if (r.tool && r.telemetry) {
    out.push_back({kToolState, t_ns, detail::tool_state_json(r)});
    out.push_back({kToolTelemetry, t_ns, detail::tool_telemetry_json(r)});
  }
  if (r.base) out.push_back({kBaseState, t_ns, detail::base_state_json(r)});
  if (r.cable) out.push_back({kCable, t_ns, detail::cable_state_json(r)});
  if (r.tool || r.base || r.cable) out.push_back({kScene, t_ns, detail::scene_json(r, desired_path, t_ns)});
  if (r.base) out.push_back({kBaseFrame, t_ns, detail::frame_json(*r.base, "base", t_ns)});
  if (r.tool) out.push_back({kToolFrame, t_ns, detail::frame_json(*r.tool, "tool", t_ns)});
}

template <class T>
const T* ptr(const std::optional<T>& o) {
  return o ? &*o : nullptr;
}

/// A planar step's time: that of its first part present (every part present belongs to it).
double step_time(const PartialRecord& r) {
  if (r.tool) return r.tool->t_s;
  if (r.base) return r.base->t_s;
  if (r.cable) return r.cable->t_s;
  return r.telemetry ? r.telemetry->t_s : 0.0;
}

}  // namespace

void encode_step(const PartialRecord& r, std::vector<Message>& out, const Path* desired_path) {
  encode_parts<core::Planar>({ptr(r.tool), ptr(r.base), ptr(r.cable), ptr(r.telemetry), r.step(), step_time(r)}, out,
                             desired_path);
}

void encode_step(const core::StepRecord& r, std::vector<Message>& out, const Path* desired_path) {
  encode_parts<core::Planar>({&r.tool, &r.base, &r.cable, &r.telemetry, r.tool.step, r.tool.t_s}, out, desired_path);
}

void encode_step(const core::StepRecord3& r, std::vector<Message>& out, const Path3* desired_path) {
  encode_parts<core::Spatial>({&r.tool, &r.base, &r.cable, &r.telemetry, r.step, r.t_s}, out, desired_path);
}

Message encode_event(const Event& e) {
  bool known = false;
  for (const char* k : kEventKinds) known = known || e.kind == k;
  if (!known)
    throw std::invalid_argument("live event kind '" + e.kind + "': must be alarm, alarm_cleared, command, ack or refused");
  Message m{kEvents, t_ns_of(e.t_s), {}};
  detail::Json j(m.json);
  j.begin().field("step", e.step).field("t_s", e.t_s).field("kind", std::string_view(e.kind));
  j.field("text", std::string_view(e.text)).field("command_id", e.command_id).end();
  return m;
}

}  // namespace tandem::io::live
