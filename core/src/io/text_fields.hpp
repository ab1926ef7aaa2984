#pragma once
// Small text helpers shared by the CSV importers: trimming, field splitting, number parsing.

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace imutrace::detail {

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

/// Trimmed fields of a delimited line, surrounding double quotes removed.
inline void splitFields(std::string_view line, char delimiter, std::vector<std::string_view>& fields) {
  fields.clear();
  for (;;) {
    const std::size_t at = line.find(delimiter);
    std::string_view field = trim(line.substr(0, at));
    if (field.size() >= 2 && field.front() == '"' && field.back() == '"') field = field.substr(1, field.size() - 2);
    fields.push_back(field);
    if (at == std::string_view::npos) return;
    line.remove_prefix(at + 1);
  }
}

/// Plain decimals of at most 15 significant digits ("-0.715", "1568482903468"), the form sensor
/// logs write, without from_chars: mantissa and power of ten are exact doubles, so one correctly
/// rounded division gives the correctly rounded value (Clinger's fast path). False for anything
/// else, which then goes the general way.
inline bool parsePlainDecimal(std::string_view s, double& out) {
  static constexpr double kPowersOfTen[] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                            1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};
  const char* p = s.data();
  const char* const end = p + s.size();
  const bool negative = p != end && *p == '-';
  p += negative ? 1 : 0;
  std::uint64_t mantissa = 0;
  const auto digitsFrom = [&](const char* start) {  // accumulates digits, returns how many
    for (; p != end && static_cast<unsigned>(*p - '0') < 10; ++p)
      mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
    return p - start;
  };
  const auto integer_digits = digitsFrom(p);
  std::ptrdiff_t fraction_digits = 0;
  if (p != end && *p == '.') fraction_digits = digitsFrom(++p);
  const auto digits = integer_digits + fraction_digits;
  if (p != end || digits == 0 || digits > 15) return false;
  const double value = static_cast<double>(mantissa) / kPowersOfTen[fraction_digits];
  out = negative ? -value : value;
  return true;
}

/// A finite decimal number filling the whole of `s` (leading '+' allowed); false otherwise.
inline bool parseNumber(std::string_view s, double& out) {
  if (parsePlainDecimal(s, out)) return true;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

/// As parseNumber, with ',' as the decimal separator.
inline bool parseNumberDecimalComma(std::string_view s, double& out) {
  char buffer[64];
  if (s.size() >= sizeof buffer) return false;
  for (std::size_t i = 0; i < s.size(); ++i) buffer[i] = s[i] == ',' ? '.' : s[i];
  return parseNumber(std::string_view(buffer, s.size()), out);
}

inline std::string lowercase(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
  return out;
}

/// Splits "x-axis (g)" into name "x-axis" and unit "g"; a label without parentheses or
/// brackets has an empty unit.
inline void splitLabelUnit(std::string_view label, std::string_view& name, std::string_view& unit) {
  label = trim(label);
  const std::size_t open = label.find_last_of("([");
  if (open == std::string_view::npos || label.back() != (label[open] == '(' ? ')' : ']')) {
    name = label;
    unit = {};
    return;
  }
  name = trim(label.substr(0, open));
  unit = trim(label.substr(open + 1, label.size() - open - 2));
}

/// A readable excerpt of a field for messages: at most 40 characters, control bytes escaped.
inline std::string excerpt(std::string_view s) {
  std::string out;
  for (const char c : s.substr(0, 40)) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      static constexpr char hex[] = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 15];
    } else {
      out += c;
    }
  }
  if (s.size() > 40) out += "...";
  return out;
}

}  // namespace imutrace::detail
