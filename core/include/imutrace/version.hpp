#pragma once
/// \file version.hpp
/// imutrace's version (the project's, from CMake), named in the outputs so they can be traced.

#include <string_view>

namespace imutrace {

[[nodiscard]] std::string_view imutraceVersion();

}  // namespace imutrace
