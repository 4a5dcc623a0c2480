// Helpers of the 1D/2D thesis validation cases (bench/src/validation_thesis_1d2d*.cpp), public so
// tests/param and tests/validation can assert the same numbers: Appendix E Fourier coefficients, the linearised
// transverse solve of a flat preloaded network, mesh refinement and asset lookup.
#pragma once

#include "trocar/bench/assets.h"

#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "trocar/tissue_model.h"
#include "trocar/vec3.h"

namespace trocar::bench::thesis1d2d {

/// Key of a Fourier coefficient of (7.11)/(7.12): kind 'a'/'b' (cos 2phi: cos/sin modes) or
/// 'c'/'d' (cos 4phi), mode m (alpha), n (beta).
using FourierKey = std::tuple<char, int, int>;

/// Appendix E table (E.1)-(E.51) for a spring at polar angle alpha_i and azimuth beta_i.
/// `printed` uses the printed ratios of (E.23), (E.32), (E.42), (E.50) (-3/2, 3/8) instead of the
/// corrected ones (-2/3, 1/6).
std::map<FourierKey, double> appendix_e_table(double alpha_i, double beta_i, bool printed);

/// The same coefficients by a 2D DFT of cos 2phi and cos 4phi on an n x n grid of (alpha, beta) in
/// [0, 2pi)^2, cos phi = n(alpha, beta) . e_i. Exact for n >= 10 (band limit 4). Every mode with
/// m in {0..4}, |n| <= 4 is returned (m = 0: n >= 0), including those the table omits.
std::map<FourierKey, double> appendix_e_numeric(double alpha_i, double beta_i, int grid);

/// Small-deflection out-of-plane solve of a flat (z = 0) spring network at rest: the z stiffness
/// is the geometric one, K_zz = sum_s (P_s / L_s) (w_b - w_a)^2 (k does not enter; a spring with no
/// preload gives none). Nodes with `fixed` set have w = 0. Returns w (m) for the nodal z forces
/// `fz` (N), or an empty vector if K is singular/indefinite on the free nodes.
std::vector<double> transverse_linear_solve(const TissueModel& model,
                                            const std::vector<char>& fixed,
                                            const std::vector<double>& fz);

/// Uniform refinement: every triangle into four. Midpoints of boundary edges whose ends both lie
/// on the circle (center, radius) (within 1e-9 relative) are projected onto it (radius <= 0: none).
void refine_triangles(std::vector<Vec3>& nodes, std::vector<Triangle>& triangles,
                      const Vec3& center, double radius);

/// Path of a repository file: $TROCAR_SOURCE_DIR/relative if set, else the compiled-in source
/// directory, else relative to the working directory or up to four parents.
using trocar::bench::asset_path;  // bench/include/trocar/bench/assets.h

}  // namespace trocar::bench::thesis1d2d
