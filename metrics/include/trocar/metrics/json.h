// A small JSON value, parser and writer for the metrics module: scoring rules and metric settings
// are stored with each session as JSON text, and reports print JSON. Not for the hot path.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "trocar/result.h"

namespace trocar::metrics::json {

class Value {
 public:
  enum class Kind { Null, Bool, Number, String, Array, Object };

  Value() = default;
  Value(bool b) : kind_(Kind::Bool), b_(b) {}                 // NOLINT: implicit by design
  Value(double d) : kind_(Kind::Number), d_(d) {}             // NOLINT
  Value(int i) : kind_(Kind::Number), d_(i) {}                // NOLINT
  Value(long i) : kind_(Kind::Number), d_(static_cast<double>(i)) {}        // NOLINT
  Value(long long i) : kind_(Kind::Number), d_(static_cast<double>(i)) {}   // NOLINT
  Value(const char* s) : kind_(Kind::String), s_(s) {}        // NOLINT
  Value(std::string s) : kind_(Kind::String), s_(std::move(s)) {}  // NOLINT
  static Value array() { Value v; v.kind_ = Kind::Array; return v; }
  static Value object() { Value v; v.kind_ = Kind::Object; return v; }

  Kind kind() const { return kind_; }
  bool is_null() const { return kind_ == Kind::Null; }
  bool is_number() const { return kind_ == Kind::Number; }
  bool is_string() const { return kind_ == Kind::String; }
  bool is_array() const { return kind_ == Kind::Array; }
  bool is_object() const { return kind_ == Kind::Object; }

  bool as_bool(bool fallback = false) const { return kind_ == Kind::Bool ? b_ : fallback; }
  double as_number(double fallback = 0.0) const { return kind_ == Kind::Number ? d_ : fallback; }
  /// An integral number in [lo, hi], else `fallback` (no narrowing of out-of-range doubles).
  int as_int(int fallback, int lo, int hi) const {
    if (kind_ != Kind::Number || !(d_ >= lo && d_ <= hi) || d_ != static_cast<double>(static_cast<long long>(d_)))
      return fallback;
    return static_cast<int>(d_);
  }
  const std::string& as_string() const { return s_; }
  const std::vector<Value>& items() const { return items_; }
  /// Object members in insertion order (keys stay in the order they were set: stable output).
  const std::vector<std::pair<std::string, Value>>& members() const { return members_; }

  /// Object access: returns the member or a shared null value.
  const Value& operator[](const std::string& key) const;
  bool has(const std::string& key) const;
  /// Sets (or replaces) an object member; turns a null value into an object.
  Value& set(const std::string& key, Value v);
  /// Appends to an array; turns a null value into an array.
  Value& push(Value v);

  /// Compact JSON text (indent < 0) or pretty-printed with `indent` spaces.
  std::string dump(int indent = -1) const;

 private:
  void dump_to(std::string& out, int indent, int depth) const;
  Kind kind_ = Kind::Null;
  bool b_ = false;
  double d_ = 0.0;
  std::string s_;
  std::vector<Value> items_;
  std::vector<std::pair<std::string, Value>> members_;
};

/// Parses JSON text; `where` names the source in error messages (e.g. "session 12 scoring rules").
Result<Value> parse(const std::string& text, const std::string& where = "json");

/// Appends `s` as a quoted, escaped JSON string.
void append_quoted(std::string& out, const std::string& s);

/// Shortest text that round-trips a double ("%.17g" trimmed); non-finite numbers become null.
std::string number_text(double d);

}  // namespace trocar::metrics::json
