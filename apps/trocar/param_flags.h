// --param NAME=VALUE (repeatable) for the commands that load a scenario (run, check, inspect).
#pragma once

#include <map>
#include <string>

#include "args.h"
#include "trocar/lua/scenario.h"

namespace trocar::app {

/// Collects every --param into `out`; returns "" or what is wrong (malformed, or given twice).
inline std::string collect_params(const Args& args, std::map<std::string, std::string>* out) {
  for (const std::string& text : args.get_all("--param")) {
    std::string name, value;
    if (std::string why = lua::parse_param_assignment(text, &name, &value); !why.empty())
      return "--param " + why;
    if (!out->emplace(name, value).second) return "--param " + name + " is given twice";
  }
  return "";
}

}  // namespace trocar::app
