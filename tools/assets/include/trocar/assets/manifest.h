// A small document tree for the anatomy manifest, written both as JSON (manifest.json, for tools)
// and as a Lua table (manifest.lua, `return { ... }`, for the scenario library), so neither reader
// needs a parser for the other's format. Keys keep their insertion order.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "trocar/result.h"
#include "trocar/vec3.h"

namespace trocar::assets {

class Doc {
 public:
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };

  Doc() = default;
  static Doc null() { return Doc(); }
  static Doc boolean(bool b);
  static Doc number(double v);
  static Doc string(std::string s);
  static Doc array();
  static Doc object();
  static Doc vec3(const Vec3& v);  // [x, y, z]

  /// Appends to an array; returns *this.
  Doc& push(Doc value);
  /// Sets a key of an object (appended in order); returns *this.
  Doc& set(const std::string& key, Doc value);

  Type type() const { return type_; }
  std::string to_json() const;
  std::string to_lua() const;

 private:
  void json(std::string& out, int indent) const;
  void lua(std::string& out, int indent) const;
  Type type_ = Type::kNull;
  bool bool_ = false;
  double number_ = 0.0;
  std::string string_;
  std::vector<Doc> items_;
  std::vector<std::pair<std::string, Doc>> fields_;
};

/// Writes text to `path`; errors name the file.
Result<void> write_text_file(const std::string& path, const std::string& text);

}  // namespace trocar::assets
