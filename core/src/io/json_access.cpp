#include "imutrace/io/json_access.hpp"

#include <algorithm>

namespace imutrace {

Expected<nlohmann::json> parseJson(const std::string& text, const std::string& file) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // Syntax errors know their byte; a number out of a double's range (out_of_range 406) does not.
    std::size_t line = 0;
    if (const auto* syntax = dynamic_cast<const nlohmann::json::parse_error*>(&e)) {
      const auto end = text.begin() + static_cast<std::ptrdiff_t>(std::min(syntax->byte, text.size()));
      line = static_cast<std::size_t>(std::count(text.begin(), end, '\n')) + 1;
    }
    const std::string what = e.what();  // "[json.exception.KIND.ID] what"
    return Diagnostic{file, line, "not valid JSON: " + what.substr(what.find(']') + 2)};
  }
}

std::size_t lineOfKey(const std::string& text, const std::string& key) {
  const std::size_t at = text.find("\"" + key + "\"");
  if (at == std::string::npos) return 0;
  return static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n')) + 1;
}

}  // namespace imutrace
