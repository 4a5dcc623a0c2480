// JSON and Lua emitters of the manifest tree (manifest.h). Numbers are written with 9
// significant digits (0.1 um at 0.1 m); NaN and infinities become null / nil.
#include "trocar/assets/manifest.h"

#include <cmath>
#include <cstdio>
#include <fstream>

namespace trocar::assets {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string quoted(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x",
                    static_cast<unsigned>(static_cast<unsigned char>(c)));
      o += buf;
    } else {
      o += c;
    }
  }
  return o + "\"";
}

// Lua 5.4 string: decimal escapes \ddd for control characters (Lua has no \u{} below 5.3 rules
// that JSON would share)
std::string lua_quoted(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      o += '\\';
      o += std::to_string(static_cast<unsigned>(static_cast<unsigned char>(c)));
    } else {
      o += c;
    }
  }
  return o + "\"";
}

bool is_identifier(const std::string& k) {
  if (k.empty() || (k[0] >= '0' && k[0] <= '9')) return false;
  for (char c : k) {
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) {
      return false;
    }
  }
  return true;
}

// a short array of numbers stays on one line (coordinates, colours)
bool is_flat(const std::vector<Doc>& items) {
  if (items.size() > 4) return false;
  for (const Doc& d : items) {
    if (d.type() != Doc::Type::kNumber) return false;
  }
  return true;
}

}  // namespace

Doc Doc::boolean(bool b) {
  Doc d;
  d.type_ = Type::kBool;
  d.bool_ = b;
  return d;
}
Doc Doc::number(double v) {
  Doc d;
  if (!std::isfinite(v)) return d;
  d.type_ = Type::kNumber;
  d.number_ = v;
  return d;
}
Doc Doc::string(std::string s) {
  Doc d;
  d.type_ = Type::kString;
  d.string_ = std::move(s);
  return d;
}
Doc Doc::array() {
  Doc d;
  d.type_ = Type::kArray;
  return d;
}
Doc Doc::object() {
  Doc d;
  d.type_ = Type::kObject;
  return d;
}
Doc Doc::vec3(const Vec3& v) {
  return array().push(number(v.x)).push(number(v.y)).push(number(v.z));
}
Doc& Doc::push(Doc value) {
  items_.push_back(std::move(value));
  return *this;
}
Doc& Doc::set(const std::string& key, Doc value) {
  fields_.emplace_back(key, std::move(value));
  return *this;
}

std::string Doc::to_json() const {
  std::string out;
  json(out, 0);
  return out + "\n";
}
std::string Doc::to_lua() const {
  std::string out =
      "-- written by trocar asset build (docs/anatomy.md); units m, scene frame\nreturn ";
  lua(out, 0);
  return out + "\n";
}

void Doc::json(std::string& out, int indent) const {
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  switch (type_) {
    case Type::kNull:
      out += "null";
      return;
    case Type::kBool:
      out += bool_ ? "true" : "false";
      return;
    case Type::kNumber:
      out += num(number_);
      return;
    case Type::kString:
      out += quoted(string_);
      return;
    case Type::kArray:
      if (items_.empty()) {
        out += "[]";
      } else if (is_flat(items_)) {
        out += "[";
        for (std::size_t i = 0; i < items_.size(); ++i) {
          if (i > 0) out += ", ";
          out += num(items_[i].number_);
        }
        out += "]";
      } else {
        out += "[\n";
        for (std::size_t i = 0; i < items_.size(); ++i) {
          out += pad;
          items_[i].json(out, indent + 2);
          out += i + 1 < items_.size() ? ",\n" : "\n";
        }
        out += std::string(static_cast<std::size_t>(indent), ' ') + "]";
      }
      return;
    case Type::kObject:
      out += "{\n";
      for (std::size_t i = 0; i < fields_.size(); ++i) {
        out += pad;
        out += quoted(fields_[i].first);
        out += ": ";
        fields_[i].second.json(out, indent + 2);
        out += i + 1 < fields_.size() ? ",\n" : "\n";
      }
      out += std::string(static_cast<std::size_t>(indent), ' ') + "}";
      return;
  }
}

void Doc::lua(std::string& out, int indent) const {
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  switch (type_) {
    case Type::kNull:
      out += "nil";
      return;
    case Type::kBool:
      out += bool_ ? "true" : "false";
      return;
    case Type::kNumber:
      out += num(number_);
      return;
    case Type::kString:
      out += lua_quoted(string_);
      return;
    case Type::kArray:
      if (is_flat(items_)) {
        out += "{";
        for (std::size_t i = 0; i < items_.size(); ++i) {
          if (i > 0) out += ", ";
          out += num(items_[i].number_);
        }
        out += "}";
      } else {
        out += "{\n";
        for (const Doc& d : items_) {
          out += pad;
          d.lua(out, indent + 2);
          out += ",\n";
        }
        out += std::string(static_cast<std::size_t>(indent), ' ') + "}";
      }
      return;
    case Type::kObject:
      out += "{\n";
      for (const auto& [k, v] : fields_) {
        if (v.type() == Type::kNull) continue;  // a nil field is an absent field in Lua
        out += pad;
        if (is_identifier(k)) {
          out += k;
        } else {
          out += '[';
          out += lua_quoted(k);
          out += ']';
        }
        out += " = ";
        v.lua(out, indent + 2);
        out += ",\n";
      }
      out += std::string(static_cast<std::size_t>(indent), ' ') + "}";
      return;
  }
}

Result<void> write_text_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) return make_error(path, "cannot open the file for writing");
  f << text;
  if (!f) return make_error(path, "write error");
  return {};
}

}  // namespace trocar::assets
