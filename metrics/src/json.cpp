// JSON value, parser (recursive descent, RFC 8259 subset without surrogate-pair decoding of \u
// escapes beyond the BMP) and writer.
#include "trocar/metrics/json.h"

#include "trocar/json_writer.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace trocar::metrics::json {

const Value& Value::operator[](const std::string& key) const {
  static const Value null_value;
  for (const auto& m : members_)
    if (m.first == key) return m.second;
  return null_value;
}

bool Value::has(const std::string& key) const {
  for (const auto& m : members_)
    if (m.first == key) return true;
  return false;
}

Value& Value::set(const std::string& key, Value v) {
  if (kind_ == Kind::Null) kind_ = Kind::Object;
  for (auto& m : members_) {
    if (m.first == key) {
      m.second = std::move(v);
      return m.second;
    }
  }
  members_.emplace_back(key, std::move(v));
  return members_.back().second;
}

Value& Value::push(Value v) {
  if (kind_ == Kind::Null) kind_ = Kind::Array;
  items_.push_back(std::move(v));
  return items_.back();
}

// the text forms are the engine's header-only writer's (trocar/json_writer.h): one escaping and one
// number format for every JSON the project writes
std::string number_text(double d) {
  std::string out;
  trocar::json::append_number(out, d);
  return out;
}

void append_quoted(std::string& out, const std::string& s) { trocar::json::append_quoted(out, s); }

void Value::dump_to(std::string& out, int indent, int depth) const {
  auto newline = [&](int d) {
    if (indent < 0) return;
    out += '\n';
    out.append(static_cast<std::size_t>(indent * d), ' ');
  };
  switch (kind_) {
    case Kind::Null: out += "null"; break;
    case Kind::Bool: out += b_ ? "true" : "false"; break;
    case Kind::Number: trocar::json::append_number(out, d_); break;
    case Kind::String: append_quoted(out, s_); break;
    case Kind::Array:
      out += '[';
      for (std::size_t i = 0; i < items_.size(); ++i) {
        if (i) out += ',';
        newline(depth + 1);
        items_[i].dump_to(out, indent, depth + 1);
      }
      if (!items_.empty()) newline(depth);
      out += ']';
      break;
    case Kind::Object:
      out += '{';
      for (std::size_t i = 0; i < members_.size(); ++i) {
        if (i) out += ',';
        newline(depth + 1);
        append_quoted(out, members_[i].first);
        out += indent < 0 ? ":" : ": ";
        members_[i].second.dump_to(out, indent, depth + 1);
      }
      if (!members_.empty()) newline(depth);
      out += '}';
      break;
  }
}

std::string Value::dump(int indent) const {
  std::string out;
  dump_to(out, indent, 0);
  return out;
}

namespace {

struct Parser {
  const std::string& text;
  std::size_t i = 0;
  std::string error;

  void skip_ws() {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\n' || text[i] == '\r' || text[i] == '\t')) ++i;
  }
  bool fail(const std::string& what) {
    if (error.empty()) error = what + " at offset " + std::to_string(i);
    return false;
  }
  bool literal(const char* word) {
    const std::size_t n = std::strlen(word);
    if (text.compare(i, n, word) != 0) return fail("unexpected token");
    i += n;
    return true;
  }
  bool parse_string(std::string& out) {
    if (i >= text.size() || text[i] != '"') return fail("expected a string");
    ++i;
    while (i < text.size()) {
      char c = text[i++];
      if (c == '"') return true;
      if (c != '\\') {
        out += c;
        continue;
      }
      if (i >= text.size()) break;
      char e = text[i++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          if (i + 4 > text.size()) return fail("short \\u escape");
          unsigned code = 0;
          for (int k = 0; k < 4; ++k) {
            const char h = text[i + static_cast<std::size_t>(k)];
            const int d = h >= '0' && h <= '9' ? h - '0'
                          : h >= 'a' && h <= 'f' ? h - 'a' + 10
                          : h >= 'A' && h <= 'F' ? h - 'A' + 10 : -1;
            if (d < 0) return fail("bad \\u escape");
            code = code * 16 + static_cast<unsigned>(d);
          }
          i += 4;
          // UTF-8 encode a BMP code point
          if (code < 0x80) {
            out += static_cast<char>(code);
          } else if (code < 0x800) {
            out += static_cast<char>(0xC0 | (code >> 6));
            out += static_cast<char>(0x80 | (code & 0x3F));
          } else {
            out += static_cast<char>(0xE0 | (code >> 12));
            out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (code & 0x3F));
          }
          break;
        }
        default: return fail("bad escape");
      }
    }
    return fail("unterminated string");
  }
  bool parse_value(Value& out, int depth) {
    if (depth > 64) return fail("nesting too deep");
    skip_ws();
    if (i >= text.size()) return fail("unexpected end");
    const char c = text[i];
    if (c == 'n') { out = Value(); return literal("null"); }
    if (c == 't') { out = Value(true); return literal("true"); }
    if (c == 'f') { out = Value(false); return literal("false"); }
    if (c == '"') {
      std::string s;
      if (!parse_string(s)) return false;
      out = Value(std::move(s));
      return true;
    }
    if (c == '[') {
      ++i;
      out = Value::array();
      skip_ws();
      if (i < text.size() && text[i] == ']') { ++i; return true; }
      for (;;) {
        Value item;
        if (!parse_value(item, depth + 1)) return false;
        out.push(std::move(item));
        skip_ws();
        if (i < text.size() && text[i] == ',') { ++i; continue; }
        if (i < text.size() && text[i] == ']') { ++i; return true; }
        return fail("expected ',' or ']'");
      }
    }
    if (c == '{') {
      ++i;
      out = Value::object();
      skip_ws();
      if (i < text.size() && text[i] == '}') { ++i; return true; }
      for (;;) {
        skip_ws();
        std::string key;
        if (!parse_string(key)) return false;
        skip_ws();
        if (i >= text.size() || text[i] != ':') return fail("expected ':'");
        ++i;
        Value item;
        if (!parse_value(item, depth + 1)) return false;
        out.set(key, std::move(item));
        skip_ws();
        if (i < text.size() && text[i] == ',') { ++i; continue; }
        if (i < text.size() && text[i] == '}') { ++i; return true; }
        return fail("expected ',' or '}'");
      }
    }
    // number: the JSON grammar -?(0|[1-9]d*)(.d+)?([eE][+-]?d+)? checked first (strtod alone would
    // take inf, nan, hex and leading spaces), and the value must be finite
    const std::size_t start = i;
    std::size_t j = i;
    auto digits = [&] {
      const std::size_t k = j;
      while (j < text.size() && text[j] >= '0' && text[j] <= '9') ++j;
      return j > k;
    };
    if (j < text.size() && text[j] == '-') ++j;
    if (j < text.size() && text[j] == '0') ++j;
    else if (!digits()) return fail("unexpected character");
    if (j < text.size() && text[j] == '.') {
      ++j;
      if (!digits()) return fail("bad number");
    }
    if (j < text.size() && (text[j] == 'e' || text[j] == 'E')) {
      ++j;
      if (j < text.size() && (text[j] == '+' || text[j] == '-')) ++j;
      if (!digits()) return fail("bad number");
    }
    if (j - start > 400) return fail("number too long");
    const std::string num = text.substr(start, j - start);
    const double d = std::strtod(num.c_str(), nullptr);
    if (!std::isfinite(d)) return fail("number out of range");
    i = j;
    out = Value(d);
    return true;
  }
};

}  // namespace

Result<Value> parse(const std::string& text, const std::string& where) {
  Parser p{text};
  Value v;
  if (!p.parse_value(v, 0)) return make_error(where, "invalid JSON: " + p.error);
  p.skip_ws();
  if (p.i != text.size()) return make_error(where, "invalid JSON: trailing text at offset " + std::to_string(p.i));
  return v;
}

}  // namespace trocar::metrics::json
