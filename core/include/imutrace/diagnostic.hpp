#pragma once
/// \file diagnostic.hpp
/// Expected failures (bad files, unusable data) are values, not exceptions or exits: a
/// Diagnostic says where and what, and Expected<T> carries either a result or one.

#include <cstddef>
#include <exception>
#include <new>
#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace imutrace {

/// A message about a place in an input: "file:line: message" (line 0 = the file as a whole).
struct Diagnostic {
  std::string file;
  std::size_t line = 0;
  std::string message;
  /// The work was asked to stop (the workbench drops a stale run): no fault of the input, and
  /// told by this, not by the message.
  bool cancelled = false;

  [[nodiscard]] std::string str() const;
};

/// Either a value or the Diagnostic that explains why there is none.
template <typename T>
class Expected {
 public:
  Expected(T value) : state_(std::move(value)) {}           // NOLINT(google-explicit-constructor)
  Expected(Diagnostic error) : state_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  [[nodiscard]] bool ok() const { return std::holds_alternative<T>(state_); }
  explicit operator bool() const { return ok(); }
  [[nodiscard]] T& value() { return std::get<T>(state_); }
  [[nodiscard]] const T& value() const { return std::get<T>(state_); }
  [[nodiscard]] T& operator*() { return value(); }
  [[nodiscard]] const T& operator*() const { return value(); }
  [[nodiscard]] T* operator->() { return &value(); }
  [[nodiscard]] const T* operator->() const { return &value(); }
  [[nodiscard]] const Diagnostic& error() const { return std::get<Diagnostic>(state_); }

 private:
  std::variant<T, Diagnostic> state_;
};

/// What `work` threw, as a message, or nothing when it returned: for the program's boundaries (a
/// command, a background job of the workbench, a trial of a study), where no input may end the
/// program. The work itself reports its failures as Diagnostics; this is for what slips past.
template <typename Work>
[[nodiscard]] std::optional<std::string> failureThrownBy(Work&& work) {
  try {
    std::forward<Work>(work)();
    return std::nullopt;
  } catch (const std::bad_alloc&) {
    return "out of memory";
  } catch (const std::exception& e) {
    return std::string("internal error: ") + e.what();
  } catch (...) {
    return "internal error: an exception of unknown type";
  }
}

}  // namespace imutrace
