// The inguinal phantom: a labelled volume of the right posterior inguinal region built from
// published anatomical dimensions (docs/anatomy.md lists each figure and its source), and its
// mirror for the left side. Deterministic: the same options give the same bytes.
//
// Frame (metres), the scene frame of every anatomy asset:
//   origin  the midline at the upper border of the pubic symphysis, on the plane of the
//           transversalis fascia (the inner face of the abdominal wall)
//   +x      the patient's right (lateral for the right side; the left side has x < 0)
//   +y      cranial (inferior -> superior)
//   +z      from the abdominal wall into the abdomen, towards the laparoscope (anatomically
//           posterior: the wall is at z <= 0, the iliac vessels and psoas at z > 0)
#pragma once

#include <string>

#include "trocar/assets/label_table.h"
#include "trocar/assets/label_volume.h"
#include "trocar/result.h"

namespace trocar::assets {

enum class Side { kRight, kLeft };

struct PhantomOptions {
  Side side = Side::kRight;
  double voxel = 0.0005;  // m; 0.0002..0.001 (the brief asks for <= 1 mm)
};

/// The label table the phantom uses (the content of assets/anatomy/labels.csv).
const char* phantom_label_csv();

/// The normal anatomy: walls, bone, ligaments, vessels, cord, femoral canal, iliopsoas, ring.
Result<LabelVolume> make_phantom(const PhantomOptions& options);
/// The hernia sacs of the three defect variants (labels with a `variant`), in the same frame and
/// grid as make_phantom; the sacs do not overlap each other, so one volume holds all three.
Result<LabelVolume> make_phantom_defects(const PhantomOptions& options);

}  // namespace trocar::assets
