// The named regions of the manifest, derived from the labelled voxels (regions.cpp): landmarks,
// the danger triangles, the myopectineal orifice and the defects. Private to the pipeline.
#pragma once

#include <string>
#include <vector>

#include "trocar/assets/label_table.h"
#include "trocar/assets/label_volume.h"
#include "trocar/assets/manifest.h"
#include "trocar/result.h"

namespace trocar::assets::detail {

/// The regions as a manifest array. Needs the phantom's structure names; a missing one is an
/// error naming the region and the label.
Result<Doc> derive_regions(const std::vector<LabelVolume>& volumes, const LabelTable& table);

}  // namespace trocar::assets::detail
