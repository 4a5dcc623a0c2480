// Playback of recorded device readings (trocar/haptics/sample_device.h).
#include "trocar/haptics/sample_device.h"

#include <cmath>
#include <utility>

namespace trocar::haptics {

SampleDevice::SampleDevice(std::vector<DeviceInput> samples, std::string name, DeviceLimits limits)
    : samples_(std::move(samples)), name_(std::move(name)), limits_(limits) {}

Result<SampleDevice> SampleDevice::make(std::vector<DeviceInput> samples, std::string name,
                                        DeviceLimits limits) {
  if (samples.empty()) return make_error(name, "no samples to play back");
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!std::isfinite(samples[i].time) || (i > 0 && samples[i].time < samples[i - 1].time)) {
      return make_error(name, "sample " + std::to_string(i) + ": time is not finite or goes back");
    }
  }
  return SampleDevice(std::move(samples), std::move(name), limits);
}

DeviceStatus SampleDevice::read(double now, DeviceInput* out) {
  if (next_ > 0 && samples_[next_ - 1].time > now) next_ = 0;  // time went back: restart
  while (next_ < samples_.size() && samples_[next_].time <= now) ++next_;
  *out = samples_[next_ == 0 ? 0 : next_ - 1];
  return DeviceStatus::kOk;
}

DeviceStatus SampleDevice::write(const DeviceOutput&) {
  ++writes_;
  return DeviceStatus::kOk;
}

}  // namespace trocar::haptics
