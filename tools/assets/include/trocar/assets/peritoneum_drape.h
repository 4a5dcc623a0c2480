// The peritoneum draped over the posterior inguinal region, as seen from the abdomen.
//
// The phantom has no peritoneum label: in life it is a 0.05-0.1 mm serosa lying on everything the
// laparoscope sees (domain notes; Wang's Ch. 8 draws it as the outermost layer). The drape is a
// height field over the volume's x-y footprint: at each grid point the highest labelled voxel
// (largest z, i.e. nearest the scope) within `reach` of the point, plus `lift`; tented so that no
// slope exceeds `max_slope`, smoothed, and never below the tissue it covers. Written as a regular triangulated grid (a 2D sheet for the MSD
// plate models) with planar texture coordinates.
#pragma once

#include <vector>

#include "trocar/assets/label_volume.h"
#include "trocar/assets/surface_extract.h"
#include "trocar/result.h"

namespace trocar::assets {

struct DrapeOptions {
  double spacing = 0.005;       // m between grid nodes (the flap drill's sheet uses 5 mm)
  double reach = 0.003;         // m, lateral radius a covered structure lifts the sheet over
  double lift = 0.001;          // m above the highest tissue under the sheet
  double max_slope = 0.45;      // rise per run (24 degrees): the sheet tents over high structures
  int smoothing_passes = 2;     // Laplacian passes on the heights
  double texture_tile = 0.02;   // m of sheet per texture repeat
};

/// Drapes a sheet over the labelled voxels of `volume` (label 0 is empty). Errors: a spacing
/// outside [0.5 mm, 2 cm], a slope outside (0, 1], a sheet of more than 20k nodes, an empty volume.
Result<LabelSurface> drape_peritoneum(const LabelVolume& volume, const DrapeOptions& options,
                                      const std::string& where);

}  // namespace trocar::assets
