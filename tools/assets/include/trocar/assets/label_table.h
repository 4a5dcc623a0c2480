// The label table of an anatomy volume: which voxel value is which structure, whether the
// simulation treats it as rigid or deformable, its colour and its procedural texture. Read from a
// CSV file (assets/anatomy/labels.csv, documented in docs/anatomy.md):
//
//   id,name,kind,color,texture,variant
//   1,transversalis_fascia,deformable,#d8d0c0,fascia,
//   20,sac_indirect,deformable,#e8b0a8,peritoneum,indirect
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "trocar/result.h"

namespace trocar::assets {

enum class LabelKind { kRigid, kDeformable };

struct Label {
  std::uint8_t id = 0;  // voxel value, 1..255 (0 is background)
  std::string name;     // [a-z0-9_]+, unique
  LabelKind kind = LabelKind::kRigid;
  std::uint8_t rgb[3] = {0, 0, 0};
  std::string texture;  // one of texture_names()
  std::string variant;  // "" for normal anatomy, else the defect variant it belongs to
};

struct LabelTable {
  std::vector<Label> labels;  // in file order
  const Label* find(std::uint8_t id) const;
  const Label* find(const std::string& name) const;
};

/// The procedural textures the pipeline can write (textures.h).
const std::vector<std::string>& texture_names();
/// The defect variants a label may belong to: "indirect", "direct", "femoral".
const std::vector<std::string>& defect_variants();

const char* kind_name(LabelKind kind);

/// Parses the CSV text; errors name `source` and the line ("labels.csv:4: ..."): wrong header,
/// wrong field count, an id outside 1..255 or repeated, a bad or repeated name, an unknown kind,
/// colour, texture or variant. At most 255 rows and 64 KiB.
Result<LabelTable> parse_label_table(const std::string& text, const std::string& source);
Result<LabelTable> load_label_table(const std::string& path);

}  // namespace trocar::assets
