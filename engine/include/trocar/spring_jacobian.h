// The analytic stiffness of one preloaded spring, shared by the implicit integrator, the static
// solver and the haptic local model.
//
// With d = x_b - x_a, l = |d|, n = d/l and tension T = P + k (l - L), the force on end a is
// f_a = T n and on end b is -T n. Its derivative with respect to x_b is
//   df_a/dx_b = k n n^T + (T / l) (I - n n^T)
// The second term is the geometric stiffness; with a preload it is present even at rest length,
// which is why preloaded springs resist bending (Wang 2005, Ch. 4). df_a/dx_a = -df_a/dx_b.
#pragma once

#include "trocar/vec3.h"

namespace trocar {

/// Force on end a of a spring (a at xa, b at xb), N. Zero if the ends coincide.
Vec3 spring_force_on_a(const Vec3& xa, const Vec3& xb, double rest_length, double stiffness,
                       double preload);

/// df_a/dx_b as above, N/m. `clamp_compression` drops the negative part of the geometric term
/// (keeps the block positive semi-definite for Newton) when true.
Mat3 spring_stiffness_block(const Vec3& xa, const Vec3& xb, double rest_length, double stiffness,
                            double preload, bool clamp_compression = false);

}  // namespace trocar
