// ReplayTrack: a stored session's tool samples, per instrument and in time order, for a replay
// device (the haptics module plays them back as if a trainee were holding the tools) and for
// recomputing metrics offline.
#pragma once

#include <cstdint>
#include <vector>

#include "trocar/metrics/records.h"
#include "trocar/metrics/store.h"

namespace trocar::metrics {

class ReplayTrack {
 public:
  /// Reads all samples of `session` (Store::samples) and splits them by instrument.
  static Result<ReplayTrack> load(Store& store, std::int64_t session);
  /// Builds a track from samples in memory (any order).
  static ReplayTrack from_samples(std::vector<ToolSample> samples);

  int instrument_count() const { return static_cast<int>(tracks_.size()); }
  /// Time-ordered samples of one instrument (empty if it has none).
  const std::vector<ToolSample>& samples(int instrument) const;
  /// s, first and last sample time over all instruments (0 when empty).
  double t_begin() const { return t0_; }
  double t_end() const { return t1_; }
  /// The latest sample of `instrument` with t <= `t` (zero-order hold, as a device would report
  /// it); the first sample before the track starts; nullptr if the instrument has no samples.
  /// O(log n).
  const ToolSample* at(int instrument, double t) const;

 private:
  std::vector<std::vector<ToolSample>> tracks_;
  double t0_ = 0.0, t1_ = 0.0;
};

}  // namespace trocar::metrics
