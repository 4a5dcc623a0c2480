// Helpers shared by the 1D and 2D parameterization sources (internal).
#pragma once

#include <algorithm>
#include <cmath>

#include "trocar/tissue_model.h"

namespace trocar::detail {

/// Max |net preload force| over free nodes at rest, N.
inline double max_free_imbalance(const TissueModel& model) {
  const auto f = rest_preload_imbalance(model);
  double worst = 0.0;
  for (size_t i = 0; i < f.size(); ++i) {
    if (model.node_kind[i] != NodeKind::kFree) continue;
    worst = std::max(worst, std::sqrt(f[i].x * f[i].x + f[i].y * f[i].y + f[i].z * f[i].z));
  }
  return worst;
}

}  // namespace trocar::detail
