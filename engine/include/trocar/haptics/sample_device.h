// SampleDevice: plays back a recorded list of device readings. This is the hook for the `replay`
// device: the metrics layer loads a stored session into a std::vector<DeviceInput> and builds one.
// read(now) returns the last sample with time <= now (zero-order, as recorded: a replay must give
// the simulation exactly the inputs of the session), and forces written are counted and dropped.
#pragma once

#include <string>
#include <vector>

#include "trocar/haptics/device.h"
#include "trocar/result.h"

namespace trocar::haptics {

class SampleDevice final : public Device {
 public:
  /// `samples` must be non-empty with non-decreasing times (use make()).
  static Result<SampleDevice> make(std::vector<DeviceInput> samples, std::string name = "replay",
                                   DeviceLimits limits = {});

  const char* name() const override { return name_.c_str(); }
  DeviceLimits limits() const override { return limits_; }
  DeviceStatus read(double now, DeviceInput* out) override;
  DeviceStatus write(const DeviceOutput& out) override;
  std::uint64_t writes() const { return writes_; }

 private:
  SampleDevice(std::vector<DeviceInput> samples, std::string name, DeviceLimits limits);
  std::vector<DeviceInput> samples_;
  std::string name_;
  DeviceLimits limits_;
  std::size_t next_ = 0;
  std::uint64_t writes_ = 0;
};

}  // namespace trocar::haptics
