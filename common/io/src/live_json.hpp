#pragma once
// A small JSON writer for the live channels: the caller writes fields in a fixed order, so the same values give
// the same bytes; doubles in shortest round-trip form (the CSV files' text), non-finite ones as null.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "tandem/core/types.hpp"

namespace tandem::io::live::detail {

class Json {
 public:
  /// Appends one JSON value to out.
  explicit Json(std::string& out) : s_(out) {}

  Json& begin() { return open('{'); }
  Json& end() { return close('}'); }
  Json& begin_array() { return open('['); }
  Json& end_array() { return close(']'); }
  /// Starts the member "k": the next value, begin() or begin_array() is its value.
  Json& key(std::string_view k) {
    comma();
    string_raw(k);
    s_.push_back(':');
    after_key_ = true;
    return *this;
  }
  Json& value(double v) {
    comma();
    if (!std::isfinite(v)) {
      s_ += "null";
    } else {
      char tmp[32];
      const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
      s_.append(tmp, static_cast<std::size_t>(r.ptr - tmp));
    }
    return *this;
  }
  Json& value(std::int64_t v) { return integer(v); }
  Json& value(std::uint64_t v) { return integer(v); }
  Json& value(int v) { return integer(static_cast<std::int64_t>(v)); }
  Json& value(bool v) {
    comma();
    s_ += v ? "true" : "false";
    return *this;
  }
  Json& value(std::string_view v) {
    comma();
    string_raw(v);
    return *this;
  }
  Json& value(const char* v) { return value(std::string_view(v)); }

  template <class T>
  Json& field(std::string_view k, const T& v) {
    return key(k).value(v);
  }
  /// Inserts members written before by a Json of their own ("k":v,"k2":v2), as if written here.
  Json& member(std::string_view text) {
    comma();
    s_.append(text);
    return *this;
  }
  /// {"x": v.x, "y": v.y}
  Json& field(std::string_view k, const core::Vec2& v) { return key(k).point(v); }
  Json& point(const core::Vec2& v) { return begin().field("x", v.x()).field("y", v.y()).end(); }
  /// {"x": v.x, "y": v.y, "z": v.z}
  Json& field(std::string_view k, const core::Vec3& v) { return key(k).point(v); }
  Json& point(const core::Vec3& v) { return begin().field("x", v.x()).field("y", v.y()).field("z", v.z()).end(); }
  /// {"sec": t_ns / 1e9, "nsec": t_ns % 1e9}
  Json& time(std::string_view k, std::uint64_t t_ns) {
    return key(k).begin().field("sec", t_ns / 1'000'000'000u).field("nsec", t_ns % 1'000'000'000u).end();
  }

 private:
  Json& open(char c) {
    comma();
    s_.push_back(c);
    first_ = true;
    return *this;
  }
  Json& close(char c) {
    s_.push_back(c);
    first_ = false;
    return *this;
  }
  template <class I>
  Json& integer(I v) {
    comma();
    char tmp[24];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    s_.append(tmp, static_cast<std::size_t>(r.ptr - tmp));
    return *this;
  }
  // Before a value or key: a comma unless it opens its container or follows its key.
  void comma() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (!first_) s_.push_back(',');
    first_ = false;
  }
  void string_raw(std::string_view v);

  std::string& s_;
  bool first_{true};
  bool after_key_{false};
};

}  // namespace tandem::io::live::detail
