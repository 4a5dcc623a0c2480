// A small, strict command-line parser shared by the subcommands: every flag must be declared, so a
// typo is a usage error (exit 2) instead of being ignored.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace trocar::app {

class Args {
 public:
  /// `flags` take no value (e.g. "--json"); `options` take one (e.g. "--case NAME" or
  /// "--case=NAME"). Anything not starting with "--" is positional.
  Args(std::string command, std::set<std::string> flags, std::set<std::string> options);

  /// Parses; on failure returns false and error() says why.
  bool parse(const std::vector<std::string>& args);
  const std::string& error() const { return error_; }

  bool has(const std::string& flag) const { return flags_set_.count(flag) > 0; }
  /// The last value of an option (an option given twice keeps the second).
  std::optional<std::string> get(const std::string& option) const;
  /// Every value of a repeatable option, in command-line order ("--param a=1 --param b=2").
  std::vector<std::string> get_all(const std::string& option) const;
  std::string get_or(const std::string& option, const std::string& fallback) const;
  /// Parses a numeric option; on a malformed value sets error() and returns false.
  bool get_double(const std::string& option, double fallback, double* out);
  bool get_int(const std::string& option, long fallback, long* out);
  const std::vector<std::string>& positional() const { return positional_; }
  bool help() const { return has("--help"); }

 private:
  std::string command_;
  std::set<std::string> flags_, options_;
  std::set<std::string> flags_set_;
  std::map<std::string, std::string> values_;
  std::map<std::string, std::vector<std::string>> all_values_;
  std::vector<std::string> positional_;
  std::string error_;
};

/// Prints "trocar CMD: MESSAGE" and a pointer to --help on stderr; returns kExitUsage.
int usage_error(const std::string& command, const std::string& message);

}  // namespace trocar::app
