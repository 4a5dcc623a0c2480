// labels.csv: a strict reader, every field checked (label_table.h).
#include "trocar/assets/label_table.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace trocar::assets {

namespace {

constexpr std::size_t kMaxTableBytes = 64 * 1024;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

bool valid_name(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

const Label* LabelTable::find(std::uint8_t id) const {
  for (const Label& l : labels) {
    if (l.id == id) return &l;
  }
  return nullptr;
}

const Label* LabelTable::find(const std::string& name) const {
  for (const Label& l : labels) {
    if (l.name == name) return &l;
  }
  return nullptr;
}

const std::vector<std::string>& texture_names() {
  static const std::vector<std::string> names{"peritoneum", "muscle", "fascia", "artery",
                                              "vein",       "bone",   "fat",    "cord"};
  return names;
}

const std::vector<std::string>& defect_variants() {
  static const std::vector<std::string> names{"indirect", "direct", "femoral"};
  return names;
}

const char* kind_name(LabelKind kind) {
  return kind == LabelKind::kRigid ? "rigid" : "deformable";
}

Result<LabelTable> parse_label_table(const std::string& text, const std::string& source) {
  if (text.size() > kMaxTableBytes) {
    return make_error(source,
                      "label table larger than 64 KiB (" + std::to_string(text.size()) + " bytes)");
  }
  LabelTable table;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::string where = source + ":" + std::to_string(line_no);
    if (!header) {
      if (line != "id,name,kind,color,texture,variant") {
        return make_error(where, "the header must be 'id,name,kind,color,texture,variant'");
      }
      header = true;
      continue;
    }
    const std::vector<std::string> f = split(line);
    if (f.size() != 6) {
      return make_error(where, "expected 6 fields (id,name,kind,color,texture,variant), got " +
                                   std::to_string(f.size()));
    }
    Label l;
    long id = -1;
    if (!f[0].empty() && f[0].size() <= 3 &&
        std::all_of(f[0].begin(), f[0].end(), [](char c) { return c >= '0' && c <= '9'; })) {
      id = std::stol(f[0]);
    }
    if (id < 1 || id > 255) {
      return make_error(where, "label id must be an integer 1..255 (0 is background), got '" +
                                   f[0].substr(0, 16) + "'");
    }
    l.id = static_cast<std::uint8_t>(id);
    if (table.find(l.id) != nullptr) {
      return make_error(where, "label id " + std::to_string(id) + " is listed twice");
    }
    if (!valid_name(f[1])) {
      return make_error(where, "label name must be 1-64 characters of a-z, 0-9 and _, got '" +
                                   f[1].substr(0, 64) + "'");
    }
    if (table.find(f[1]) != nullptr)
      return make_error(where, "label name '" + f[1] + "' is listed twice");
    l.name = f[1];
    if (f[2] == "rigid") {
      l.kind = LabelKind::kRigid;
    } else if (f[2] == "deformable") {
      l.kind = LabelKind::kDeformable;
    } else {
      return make_error(where,
                        "kind must be 'rigid' or 'deformable', got '" + f[2].substr(0, 32) + "'");
    }
    if (f[3].size() != 7 || f[3][0] != '#' ||
        !std::all_of(f[3].begin() + 1, f[3].end(), [](char c) { return hex_digit(c) >= 0; })) {
      return make_error(where, "color must be #rrggbb, got '" + f[3].substr(0, 16) + "'");
    }
    for (int k = 0; k < 3; ++k) {
      l.rgb[k] =
          static_cast<std::uint8_t>(hex_digit(f[3][1 + 2 * k]) * 16 + hex_digit(f[3][2 + 2 * k]));
    }
    const auto& tex = texture_names();
    if (std::find(tex.begin(), tex.end(), f[4]) == tex.end()) {
      return make_error(where, "unknown texture '" + f[4].substr(0, 32) +
                                   "' (peritoneum, muscle, fascia, artery, vein, bone, fat, cord)");
    }
    l.texture = f[4];
    const auto& var = defect_variants();
    if (!f[5].empty() && std::find(var.begin(), var.end(), f[5]) == var.end()) {
      return make_error(where, "unknown variant '" + f[5].substr(0, 32) +
                                   "' (empty, indirect, direct or femoral)");
    }
    l.variant = f[5];
    table.labels.push_back(std::move(l));
  }
  if (!header) return make_error(source, "empty label table (no header line)");
  if (table.labels.empty()) return make_error(source, "the label table lists no labels");
  return table;
}

Result<LabelTable> load_label_table(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return make_error(path, "cannot open the label table (missing or not a regular file)");
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size > kMaxTableBytes)
    return make_error(path, "label table missing or larger than 64 KiB");
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return parse_label_table(s.str(), path);
}

}  // namespace trocar::assets
