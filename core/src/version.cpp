#include "imutrace/version.hpp"

namespace imutrace {

std::string_view imutraceVersion() {
  return IMUTRACE_VERSION;
}

}  // namespace imutrace
