// A minimal JSON object writer (header-only) for event payloads and the metrics JSON text: one flat
// object of string, number and boolean members, strings escaped per RFC 8259. The layers below
// metrics (scripting, session) write their JSON through it; metrics::json uses its escaping and
// number text.
//
//   std::string s;
//   json::ObjectWriter w(s);
//   w.string("tissue", name).integer("spring", 3).fixed("strain", 0.41, 6);
//   w.close();   // s == {"tissue":"sheet","spring":3,"strain":0.410000}
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

namespace trocar::json {

/// Appends `s` as a quoted JSON string: quote, backslash and control characters escaped.
inline void append_quoted(std::string& out, std::string_view s) {
  out += '"';
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          static constexpr char kHex[] = "0123456789abcdef";
          out += "\\u00";
          out += kHex[c >> 4];
          out += kHex[c & 0xF];
        } else {
          out += ch;
        }
    }
  }
  out += '"';
}

/// Appends the shortest text that reads back to the same double (integers without a fraction);
/// non-finite numbers become null.
inline void append_number(std::string& out, double d) {
  if (!std::isfinite(d)) {
    out += "null";
    return;
  }
  char buf[40];
  if (d == std::floor(d) && std::fabs(d) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", d);
  } else {
    for (int prec = 15; prec <= 17; ++prec) {
      std::snprintf(buf, sizeof buf, "%.*g", prec, d);
      if (std::strtod(buf, nullptr) == d) break;
    }
  }
  out += buf;
}

/// Appends `d` with a fixed number of decimals (0 to 17); non-finite numbers become null.
inline void append_fixed(std::string& out, double d, int decimals) {
  if (!std::isfinite(d)) {
    out += "null";
    return;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals < 0 ? 0 : (decimals > 17 ? 17 : decimals), d);
  out += buf;
}

/// Writes one JSON object into a string the caller owns (cleared first), member by member; close()
/// ends it. Keys are written as given (escaped); repeating a key is the caller's mistake.
class ObjectWriter {
 public:
  explicit ObjectWriter(std::string& out) : out_(out) {
    out_.clear();
    out_ += '{';
  }
  ObjectWriter(const ObjectWriter&) = delete;
  ObjectWriter& operator=(const ObjectWriter&) = delete;

  ObjectWriter& string(std::string_view key, std::string_view v) {
    this->key(key);
    append_quoted(out_, v);
    return *this;
  }
  ObjectWriter& integer(std::string_view key, std::int64_t v) {
    this->key(key);
    char buf[24];
    std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(v));
    out_ += buf;
    return *this;
  }
  /// Shortest round-trip text (append_number).
  ObjectWriter& number(std::string_view key, double v) {
    this->key(key);
    append_number(out_, v);
    return *this;
  }
  /// Fixed decimals (append_fixed).
  ObjectWriter& fixed(std::string_view key, double v, int decimals) {
    this->key(key);
    append_fixed(out_, v, decimals);
    return *this;
  }
  ObjectWriter& boolean(std::string_view key, bool v) {
    this->key(key);
    out_ += v ? "true" : "false";
    return *this;
  }
  /// Ends the object; the writer must not be used after.
  std::string& close() {
    out_ += '}';
    return out_;
  }

 private:
  void key(std::string_view k) {
    if (!first_) out_ += ',';
    first_ = false;
    append_quoted(out_, k);
    out_ += ':';
  }
  std::string& out_;
  bool first_ = true;
};

}  // namespace trocar::json
