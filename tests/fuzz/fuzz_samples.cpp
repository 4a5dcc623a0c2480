// Fuzz target: the sample-block decoder (metrics/src/sample_codec.h), as store.cpp calls it with
// the columns of a possibly altered sample_blocks row. Input: int64 count, int64 instrument, then
// the blob.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "../../metrics/src/sample_codec.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 16) return 0;
  std::int64_t count = 0, instrument = 0;
  std::memcpy(&count, data, 8);
  std::memcpy(&instrument, data + 8, 8);
  std::vector<trocar::metrics::ToolSample> out;
  const std::size_t bytes = size - 16;
  // the blob in its own allocation, so a read past it is caught by the sanitizer
  std::vector<std::uint8_t> blob(data + 16, data + size);
  // the format column too: 1 (read-only, 62 bytes) or 2 (74 bytes), from the low bit of the count
  const int format = (count & 1) ? 1 : trocar::metrics::detail::kSampleFormat;
  const bool ok = trocar::metrics::detail::unpack_samples(format, bytes ? blob.data() : nullptr, bytes, count, 0.5,
                                                          instrument, out);
  if (ok && out.size() != static_cast<std::size_t>(count)) __builtin_trap();
  if (!ok && !out.empty()) __builtin_trap();
  return 0;
}
