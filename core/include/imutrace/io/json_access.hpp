#pragma once
// Checked reads of JSON: nlohmann's parse(), value() and get() throw (on bad syntax, on a number
// too large for a double, on a member of another type), past the Expected results every reader
// returns. These say where, and which key, instead.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <type_traits>

#include "imutrace/diagnostic.hpp"

namespace imutrace {

/// `text`, the content of `file`, parsed; else the Diagnostic "not valid JSON: ..." at the line
/// of the fault (when the parser knows it).
[[nodiscard]] Expected<nlohmann::json> parseJson(const std::string& text, const std::string& file);

/// Best-effort line of `key`'s first occurrence in the JSON text, for messages (nlohmann keeps no
/// positions); 0 when it is not there.
[[nodiscard]] std::size_t lineOfKey(const std::string& text, const std::string& key);

/// Whether `j` holds a T (a number for double, an unsigned integer for std::size_t, ...).
template <class T>
[[nodiscard]] bool holds(const nlohmann::json& j) {
  if constexpr (std::is_same_v<T, bool>) {
    return j.is_boolean();
  } else if constexpr (std::is_same_v<T, std::string>) {
    return j.is_string();
  } else if constexpr (std::is_same_v<T, std::size_t>) {
    return j.is_number_unsigned();
  } else if constexpr (std::is_same_v<T, double>) {
    return j.is_number();
  } else {
    static_assert(std::is_same_v<T, nlohmann::json>, "holds<T>: bool, std::string, std::size_t, double or json");
    return j.is_object();
  }
}

/// Member `key` of `object` as a T; `fallback` when `object` has no such member (or is not an
/// object); nullopt when the member is there with another type.
template <class T>
[[nodiscard]] std::optional<T> memberOr(const nlohmann::json& object, const std::string& key, T fallback) {
  if (!object.is_object() || !object.contains(key)) return fallback;
  const nlohmann::json& member = object[key];
  if (!holds<T>(member)) return std::nullopt;
  return member.template get<T>();
}

}  // namespace imutrace
