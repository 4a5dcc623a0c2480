// Packing of tool samples into sample_blocks.data, documented in docs/metrics.md.
// Format 2 (written): per sample, little-endian: float32 dt (s since the block's t0), float32
// pos[3], quat[4], vel[3], tissue force[3], force sent to the device[3], jaw, then uint16 buttons:
// 74 bytes.
// Format 1 (read only, sessions recorded before the device force was stored): the same without the
// device force, 62 bytes. Its force column held the tissue force (the physics force before the
// haptic stages), so it is read back as the tissue force, and as the device force too (which was
// not recorded separately).
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "trocar/metrics/records.h"

namespace trocar::metrics::detail {

static_assert(std::endian::native == std::endian::little, "sample blocks are stored little-endian");

constexpr std::size_t kPackedSampleBytesV1 = 15 * 4 + 2;
constexpr std::size_t kPackedSampleBytes = 18 * 4 + 2;
constexpr int kSampleFormat = 2;

inline void pack_samples(const ToolSample* s, std::size_t n, std::vector<unsigned char>& out) {
  out.resize(n * kPackedSampleBytes);
  unsigned char* p = out.data();
  const double t0 = n ? s[0].t : 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    float f[18];
    f[0] = static_cast<float>(s[i].t - t0);
    std::memcpy(f + 1, s[i].pos, sizeof(float) * 3);
    std::memcpy(f + 4, s[i].quat, sizeof(float) * 4);
    std::memcpy(f + 8, s[i].vel, sizeof(float) * 3);
    std::memcpy(f + 11, s[i].force, sizeof(float) * 3);
    std::memcpy(f + 14, s[i].device_force, sizeof(float) * 3);
    f[17] = s[i].jaw;
    std::memcpy(p, f, sizeof f);
    std::memcpy(p + sizeof f, &s[i].buttons, 2);
    p += kPackedSampleBytes;
  }
}

/// Appends the block's samples to `out`; false if the format is unknown, the blob length does not
/// match `count` or a column is out of range (a damaged or altered row). Checked by division, so an
/// altered `count` cannot wrap the size check around; `count` and `instrument` come straight from
/// the database columns (64-bit) and are range-checked before any narrowing.
inline bool unpack_samples(int format, const void* data, std::size_t bytes, std::int64_t count, double t0,
                           std::int64_t instrument, std::vector<ToolSample>& out) {
  if (format != 1 && format != 2) return false;
  if (count < 0 || instrument < 0 || instrument > 255) return false;
  const std::size_t stride = format == 1 ? kPackedSampleBytesV1 : kPackedSampleBytes;
  if (bytes % stride != 0 || bytes / stride != static_cast<std::uint64_t>(count)) return false;
  if (count > 0 && data == nullptr) return false;
  const auto n = static_cast<std::size_t>(count);
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    float f[18] = {};
    const std::size_t nf = format == 1 ? 15 : 18;
    std::memcpy(f, p, nf * sizeof(float));
    ToolSample s;
    s.t = t0 + static_cast<double>(f[0]);
    std::memcpy(s.pos, f + 1, sizeof(float) * 3);
    std::memcpy(s.quat, f + 4, sizeof(float) * 4);
    std::memcpy(s.vel, f + 8, sizeof(float) * 3);
    std::memcpy(s.force, f + 11, sizeof(float) * 3);
    if (format == 1) {
      std::memcpy(s.device_force, f + 11, sizeof(float) * 3);
      s.jaw = f[14];
    } else {
      std::memcpy(s.device_force, f + 14, sizeof(float) * 3);
      s.jaw = f[17];
    }
    std::memcpy(&s.buttons, p + nf * sizeof(float), 2);
    s.instrument = static_cast<std::uint8_t>(instrument);
    out.push_back(s);
    p += stride;
  }
  return true;
}

}  // namespace trocar::metrics::detail
