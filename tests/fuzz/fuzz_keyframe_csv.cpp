// Fuzz target: the keyframe CSV decoder (engine/src/haptics/haptic_keyframe_csv.cpp) and, for
// files it accepts, the scripted device that plays them.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "trocar/haptics/scripted_device.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto keys = trocar::haptics::parse_keyframes_csv(text, "fuzz.csv");
  if (!keys.ok()) return 0;
  if (!trocar::haptics::validate_keyframes(keys.value(), "fuzz.csv").ok()) return 0;
  trocar::haptics::ScriptedDevice dev(std::move(keys.value()), "fuzz");
  const double d = dev.duration();
  trocar::haptics::DeviceInput in;
  for (double t : {-1.0, 0.0, 0.5 * d, d, d + 1.0}) {
    (void)dev.read(t, &in);
    if (!std::isfinite(in.position.x) || !std::isfinite(in.jaw_angle)) __builtin_trap();
  }
  return 0;
}
