// Devices from spec strings (the --device option and the scenario's `device` field):
//   "null"                      the null device
//   "scripted:PATH.csv"         keyframes from a CSV file (format in scripted_device.h)
//   "plugin:PATH.so[:ARGS]"     a hardware plugin (trocar/device_plugin.h); ARGS go to its open()
// Errors name the spec and the problem (missing file, missing entry symbol, ABI mismatch, ...), so
// the session does not start with a broken device.
#pragma once

#include <memory>
#include <string>

#include "trocar/haptics/device.h"
#include "trocar/result.h"

namespace trocar::haptics {

Result<std::unique_ptr<Device>> make_device(const std::string& spec);

/// Loads a plugin (the "plugin:" form). `args` is passed to the plugin's open().
Result<std::unique_ptr<Device>> load_plugin_device(const std::string& path, const std::string& args);

}  // namespace trocar::haptics
