// Escaping text for a terminal: a scenario's error text, hint or event payload may hold terminal
// escape sequences (ESC [ ...), which `run`, `check` and `report` must not print raw.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace trocar {

/// `text` with every control character written as \xNN: C0 (below 0x20) except tab (and newline
/// when `keep_newlines`), DEL, and the UTF-8 encoded C1 controls U+0080..U+009F (CSI among them).
/// Printable text and other UTF-8 pass unchanged.
inline std::string escape_control(std::string_view text, bool keep_newlines = false) {
  std::string out;
  out.reserve(text.size());
  auto hex = [&out](unsigned char c) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned>(c));
    out += buf;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if ((c < 0x20 && c != '\t' && !(keep_newlines && c == '\n')) || c == 0x7f) {
      hex(c);
    } else if (c == 0xc2 && i + 1 < text.size() && static_cast<unsigned char>(text[i + 1]) >= 0x80 &&
               static_cast<unsigned char>(text[i + 1]) <= 0x9f) {
      hex(c);
      hex(static_cast<unsigned char>(text[++i]));
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

}  // namespace trocar
