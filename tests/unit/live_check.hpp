#pragma once
// What the live channels' tests share: a JSON Schema check of a message, the checks of a whole step's messages and
// the rotation of a scene quaternion.
#include <gtest/gtest.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tandem/io/live_channels.hpp"

namespace tandem::test_support {

// The subset of JSON Schema (draft-07) the channels' schemas use: type, properties, required,
// additionalProperties false, items, enum, const, oneOf, minimum, maximum. Returns "" or the first error.
inline std::string check(const nlohmann::json& schema, const nlohmann::json& v, const std::string& at = "$") {
  if (schema.contains("type")) {
    const std::string t = schema["type"];
    const bool ok = (t == "object" && v.is_object()) || (t == "array" && v.is_array()) ||
                    (t == "string" && v.is_string()) || (t == "boolean" && v.is_boolean()) ||
                    (t == "integer" && v.is_number_integer()) || (t == "number" && v.is_number());
    if (!ok) return at + ": not of type " + t + ": " + v.dump();
  }
  if (schema.contains("enum")) {
    bool found = false;
    for (const auto& e : schema["enum"]) found = found || e == v;
    if (!found) return at + ": not in enum: " + v.dump();
  }
  if (schema.contains("const") && schema["const"] != v) return at + ": not the const";
  if (schema.contains("oneOf")) {
    int matched = 0;
    for (const auto& s : schema["oneOf"]) matched += check(s, v, at).empty() ? 1 : 0;
    if (matched != 1) return at + ": matches " + std::to_string(matched) + " of oneOf";
  }
  if (schema.contains("minimum") && v.get<double>() < schema["minimum"].get<double>()) return at + ": below minimum";
  if (schema.contains("maximum") && v.get<double>() > schema["maximum"].get<double>()) return at + ": above maximum";
  if (v.is_object()) {
    const nlohmann::json props = schema.value("properties", nlohmann::json::object());
    for (const auto& r : schema.value("required", nlohmann::json::array()))
      if (!v.contains(r.get<std::string>())) return at + ": missing " + r.get<std::string>();
    for (const auto& [k, x] : v.items()) {
      if (props.contains(k)) {
        if (std::string e = check(props[k], x, at + "." + k); !e.empty()) return e;
      } else if (schema.contains("additionalProperties") && schema["additionalProperties"] == false) {
        return at + ": unexpected " + k;
      }
    }
  }
  if (v.is_array() && schema.contains("items")) {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (std::string e = check(schema["items"], v[i], at + "[" + std::to_string(i) + "]"); !e.empty()) return e;
  }
  return "";
}

// A whole step's messages: one per step stream, in id order, at t_ns, each valid against its schema in channels.
inline void expect_step_valid(const std::vector<io::live::Message>& out, const std::vector<io::live::Channel>& channels,
                              std::uint64_t t_ns) {
  ASSERT_EQ(out.size(), 7u);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const io::live::Channel& c = channels[out[i].channel - 1];
    EXPECT_EQ(out[i].channel, i + 1);
    EXPECT_EQ(out[i].t_ns, t_ns);
    EXPECT_EQ(check(nlohmann::json::parse(c.schema), nlohmann::json::parse(out[i].json)), "") << c.topic << ": " << out[i].json;
  }
}

// The same record encoded twice gives the same bytes; returns the first encoding.
template <class Record>
std::vector<io::live::Message> expect_same_bytes_twice(const Record& r) {
  std::vector<io::live::Message> a, b;
  io::live::encode_step(r, a);
  io::live::encode_step(r, b);
  EXPECT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) EXPECT_EQ(a[i].json, b[i].json);
  return a;
}

// Rotates v by the unit quaternion q: v' = q v q*.
inline io::live::Vec3d rotate(const io::live::Quat& q, const io::live::Vec3d& v) {
  const double tx = 2 * (q.y * v.z - q.z * v.y), ty = 2 * (q.z * v.x - q.x * v.z), tz = 2 * (q.x * v.y - q.y * v.x);
  return {v.x + q.w * tx + (q.y * tz - q.z * ty), v.y + q.w * ty + (q.z * tx - q.x * tz),
          v.z + q.w * tz + (q.x * ty - q.y * tx)};
}

}  // namespace tandem::test_support
