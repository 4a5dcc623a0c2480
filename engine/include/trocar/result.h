// Result<T>: the engine's second error tier, for content errors (meshes, materials, scenario data).
//
// Programmer errors assert; numeric trouble at run time is reported in StepReport flags; anything a
// user can get wrong in a file or a definition comes back as a Result whose message names the
// file (or object) and the problem. No exception crosses the engine's public API.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace trocar {

/// A human-readable content error. `where` names the file, object or field; `what` the problem.
struct Error {
  std::string where;
  std::string what;
  /// "where: what", the form every tool prints.
  std::string message() const { return where.empty() ? what : where + ": " + what; }
};

template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}  // NOLINT: implicit by design
  Result(Error error) : v_(std::move(error)) {}  // NOLINT

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() & { return std::get<0>(v_); }
  const T& value() const& { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  T* operator->() { return &std::get<0>(v_); }
  const T* operator->() const { return &std::get<0>(v_); }
  T& operator*() & { return std::get<0>(v_); }
  const T& operator*() const& { return std::get<0>(v_); }
  const Error& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

/// Result<void>: success or an Error.
template <>
class [[nodiscard]] Result<void> {
 public:
  Result() = default;
  Result(Error error) : e_(std::move(error)) {}  // NOLINT
  bool ok() const { return !e_.has_value(); }
  explicit operator bool() const { return ok(); }
  const Error& error() const { return *e_; }

 private:
  std::optional<Error> e_;
};

inline Error make_error(std::string where, std::string what) {
  return Error{std::move(where), std::move(what)};
}

}  // namespace trocar
