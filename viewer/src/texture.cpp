// Procedural textures: see trocar/viewer/texture.h.
#include "trocar/viewer/texture.h"

#include <algorithm>
#include <cmath>

namespace trocar::viewer {

namespace {

// a well-mixed 32-bit hash of a lattice point (lowbias32 by C. Wellons)
std::uint32_t hash3(std::uint32_t x, std::uint32_t y, std::uint32_t seed) {
  std::uint32_t h = x * 0x8da6b343u ^ y * 0xd8163841u ^ seed * 0xcb1ab31fu;
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return h;
}

double lattice(int x, int y, int period_x, int period_y, std::uint32_t seed) {
  const int px = ((x % period_x) + period_x) % period_x,
            py = ((y % period_y) + period_y) % period_y;
  return hash3(static_cast<std::uint32_t>(px), static_cast<std::uint32_t>(py), seed) / 4294967295.0;
}

double smooth(double t) {
  return t * t * (3.0 - 2.0 * t);
}

// periodic value noise in [0, 1] at (u, v) in [0, 1)^2 with cells x cells_v lattice cells
double value_noise(double u, double v, int cells_u, int cells_v, std::uint32_t seed) {
  const double x = u * cells_u, y = v * cells_v;
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = smooth(x - x0), fy = smooth(y - y0);
  const double a = lattice(x0, y0, cells_u, cells_v, seed),
               b = lattice(x0 + 1, y0, cells_u, cells_v, seed);
  const double c = lattice(x0, y0 + 1, cells_u, cells_v, seed),
               d = lattice(x0 + 1, y0 + 1, cells_u, cells_v, seed);
  return (a + (b - a) * fx) * (1.0 - fy) + (c + (d - c) * fx) * fy;
}

// three octaves of `base`, 2 base, 4 base lattice cells (times `stretch` along v), in [0, 1]
double fractal(double u, double v, int base, int stretch, std::uint32_t seed) {
  double sum = 0.0, weight = 0.0, amp = 1.0;
  for (int o = 0, cells = base; o < 3; ++o, cells *= 2, amp *= 0.5) {
    sum += amp *
           value_noise(u, v, cells, cells * stretch, seed + static_cast<std::uint32_t>(o) * 7919u);
    weight += amp;
  }
  return sum / weight;
}

std::uint8_t byte_of(double c) {
  return static_cast<std::uint8_t>(std::clamp(c, 0.0, 1.0) * 255.0 + 0.5);
}

Image blank(int size) {
  Image img;
  img.width = img.height = std::clamp(size, 16, 4096);
  img.rgb.resize(static_cast<std::size_t>(img.width) * img.height * 3);
  return img;
}

}  // namespace

Image serosa_texture(int size, std::uint32_t seed) {
  Image img = blank(size);
  const int n = img.width;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double u = (x + 0.5) / n, v = (y + 0.5) / n;
      const double mottle = fractal(u, v, 4, 1, seed);
      // capillaries: where a finer second noise field crosses one half, a thin red line
      const double field = fractal(u, v, 6, 1, seed ^ 0x5bd1e995u);
      const double line = std::max(0.0, 1.0 - std::abs(field - 0.5) / 0.010);
      const double g = 0.82 + 0.18 * mottle;
      std::uint8_t* p = &img.rgb[(static_cast<std::size_t>(y) * n + x) * 3];
      p[0] = byte_of(g * (1.0 - 0.04 * line));
      p[1] = byte_of(g * (1.0 - 0.30 * line));
      p[2] = byte_of(g * (1.0 - 0.26 * line));
    }
  return img;
}

Image fibre_texture(int size, std::uint32_t seed, const double rgb[3]) {
  Image img = blank(size);
  const int n = img.width;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double u = (x + 0.5) / n, v = (y + 0.5) / n;
      // long along u, narrow along v: many lattice cells across the fibres, few along them
      const double f = fractal(u, v, 4, 8, seed);
      const double shade = 0.55 + 0.45 * smooth(std::clamp(1.6 * f - 0.3, 0.0, 1.0));
      std::uint8_t* p = &img.rgb[(static_cast<std::size_t>(y) * n + x) * 3];
      for (int c = 0; c < 3; ++c) p[c] = byte_of(rgb[c] * shade);
    }
  return img;
}

}  // namespace trocar::viewer
