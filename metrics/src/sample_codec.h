// Packing of tool samples into sample_blocks.data (format 1), documented in docs/metrics.md:
// per sample, little-endian: float32 dt (s since the block's t0), float32 pos[3], quat[4], vel[3],
// force[3], jaw, then uint16 buttons: 62 bytes.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "trocar/metrics/records.h"

namespace trocar::metrics::detail {

static_assert(std::endian::native == std::endian::little, "sample blocks are stored little-endian");

constexpr std::size_t kPackedSampleBytes = 15 * 4 + 2;
constexpr int kSampleFormat = 1;

inline void pack_samples(const ToolSample* s, std::size_t n, std::vector<unsigned char>& out) {
  out.resize(n * kPackedSampleBytes);
  unsigned char* p = out.data();
  const double t0 = n ? s[0].t : 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    float f[15];
    f[0] = static_cast<float>(s[i].t - t0);
    std::memcpy(f + 1, s[i].pos, sizeof(float) * 3);
    std::memcpy(f + 4, s[i].quat, sizeof(float) * 4);
    std::memcpy(f + 8, s[i].vel, sizeof(float) * 3);
    std::memcpy(f + 11, s[i].force, sizeof(float) * 3);
    f[14] = s[i].jaw;
    std::memcpy(p, f, sizeof f);
    std::memcpy(p + sizeof f, &s[i].buttons, 2);
    p += kPackedSampleBytes;
  }
}

/// Appends the block's samples to `out`; false if the blob length does not match `count` or a
/// column is out of range (a damaged or altered row). Checked by division, so an altered `count`
/// cannot wrap the size check around; `count` and `instrument` come straight from the database
/// columns (64-bit) and are range-checked before any narrowing.
inline bool unpack_samples(const void* data, std::size_t bytes, std::int64_t count, double t0,
                           std::int64_t instrument, std::vector<ToolSample>& out) {
  if (count < 0 || instrument < 0 || instrument > 255) return false;
  if (bytes % kPackedSampleBytes != 0 || bytes / kPackedSampleBytes != static_cast<std::uint64_t>(count))
    return false;
  if (count > 0 && data == nullptr) return false;
  const auto n = static_cast<std::size_t>(count);
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    float f[15];
    std::memcpy(f, p, sizeof f);
    ToolSample s;
    s.t = t0 + static_cast<double>(f[0]);
    std::memcpy(s.pos, f + 1, sizeof(float) * 3);
    std::memcpy(s.quat, f + 4, sizeof(float) * 4);
    std::memcpy(s.vel, f + 8, sizeof(float) * 3);
    std::memcpy(s.force, f + 11, sizeof(float) * 3);
    s.jaw = f[14];
    std::memcpy(&s.buttons, p + sizeof f, 2);
    s.instrument = static_cast<std::uint8_t>(instrument);
    out.push_back(s);
    p += kPackedSampleBytes;
  }
  return true;
}

}  // namespace trocar::metrics::detail
