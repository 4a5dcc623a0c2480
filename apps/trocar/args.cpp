#include "args.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "command.h"

namespace trocar::app {

Args::Args(std::string command, std::set<std::string> flags, std::set<std::string> options)
    : command_(std::move(command)), flags_(std::move(flags)), options_(std::move(options)) {
  flags_.insert("--help");
}

bool Args::parse(const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-h") {
      flags_set_.insert("--help");
      continue;
    }
    if (a.rfind("--", 0) != 0 || a == "--") {
      positional_.push_back(a);
      continue;
    }
    std::string name = a, value;
    bool inline_value = false;
    if (auto eq = a.find('='); eq != std::string::npos) {
      name = a.substr(0, eq);
      value = a.substr(eq + 1);
      inline_value = true;
    }
    if (flags_.count(name)) {
      if (inline_value) {
        error_ = "flag " + name + " takes no value";
        return false;
      }
      flags_set_.insert(name);
    } else if (options_.count(name)) {
      if (!inline_value) {
        if (i + 1 >= args.size()) {
          error_ = "option " + name + " needs a value";
          return false;
        }
        value = args[++i];
      }
      values_[name] = value;
      all_values_[name].push_back(value);
    } else {
      error_ = "unknown option '" + name + "'";
      return false;
    }
  }
  return true;
}

std::optional<std::string> Args::get(const std::string& option) const {
  auto it = values_.find(option);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::vector<std::string> Args::get_all(const std::string& option) const {
  auto it = all_values_.find(option);
  return it == all_values_.end() ? std::vector<std::string>{} : it->second;
}

std::string Args::get_or(const std::string& option, const std::string& fallback) const {
  auto v = get(option);
  return v ? *v : fallback;
}

bool Args::get_double(const std::string& option, double fallback, double* out) {
  auto v = get(option);
  if (!v) {
    *out = fallback;
    return true;
  }
  char* end = nullptr;
  errno = 0;
  double d = std::strtod(v->c_str(), &end);
  if (v->empty() || *end != '\0' || errno != 0 || !std::isfinite(d)) {
    error_ = "option " + option + " expects a finite number, got '" + *v + "'";
    return false;
  }
  *out = d;
  return true;
}

bool Args::get_int(const std::string& option, long fallback, long* out) {
  auto v = get(option);
  if (!v) {
    *out = fallback;
    return true;
  }
  char* end = nullptr;
  errno = 0;
  long d = std::strtol(v->c_str(), &end, 10);
  if (v->empty() || *end != '\0' || errno != 0) {
    error_ = "option " + option + " expects an integer, got '" + *v + "'";
    return false;
  }
  *out = d;
  return true;
}

int usage_error(const std::string& command, const std::string& message) {
  std::fprintf(stderr, "trocar %s: %s\n(see 'trocar %s --help')\n", command.c_str(), message.c_str(),
               command.c_str());
  return kExitUsage;
}

}  // namespace trocar::app
