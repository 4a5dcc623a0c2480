// ReplayTrack: per-instrument, time-ordered samples with zero-order-hold lookup.
#include "trocar/metrics/replay.h"

#include <algorithm>

namespace trocar::metrics {

ReplayTrack ReplayTrack::from_samples(std::vector<ToolSample> samples) {
  ReplayTrack r;
  std::stable_sort(samples.begin(), samples.end(), [](const ToolSample& a, const ToolSample& b) { return a.t < b.t; });
  for (const auto& s : samples) {
    if (s.instrument >= r.tracks_.size()) r.tracks_.resize(s.instrument + 1u);
    r.tracks_[s.instrument].push_back(s);
  }
  if (!samples.empty()) {
    r.t0_ = samples.front().t;
    r.t1_ = samples.back().t;
  }
  return r;
}

Result<ReplayTrack> ReplayTrack::load(Store& store, std::int64_t session) {
  auto s = store.samples(session);
  if (!s) return s.error();
  return from_samples(std::move(*s));
}

const std::vector<ToolSample>& ReplayTrack::samples(int instrument) const {
  static const std::vector<ToolSample> empty;
  return instrument >= 0 && instrument < instrument_count() ? tracks_[static_cast<std::size_t>(instrument)] : empty;
}

const ToolSample* ReplayTrack::at(int instrument, double t) const {
  const auto& tr = samples(instrument);
  if (tr.empty()) return nullptr;
  auto it = std::upper_bound(tr.begin(), tr.end(), t, [](double x, const ToolSample& s) { return x < s.t; });
  if (it == tr.begin()) return &tr.front();
  return &*(it - 1);
}

}  // namespace trocar::metrics
