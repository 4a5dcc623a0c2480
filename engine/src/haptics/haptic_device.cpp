// Device base class and the null device (trocar/haptics/device.h).
#include "trocar/haptics/device.h"

namespace trocar::haptics {

Device::~Device() = default;

DeviceStatus NullDevice::read(double now, DeviceInput* out) {
  *out = DeviceInput{};
  out->time = now;
  return DeviceStatus::kOk;
}

DeviceStatus NullDevice::write(const DeviceOutput&) { return DeviceStatus::kOk; }

}  // namespace trocar::haptics
