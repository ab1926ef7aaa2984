// Must not compile: imutrace_core sees Eigen, nlohmann/json and the standard library only.
// The test core_cannot_include_qt builds this with core's settings and expects failure.
#include <QString>

#include "imutrace/trial.hpp"

QString probe() {
  return QString();
}
