#include "imutrace/sensor.hpp"

#include <array>
#include <utility>

namespace imutrace {
namespace {
constexpr std::array<std::pair<SensorKind, std::string_view>, 5> kNames{{
    {SensorKind::Accelerometer, "accelerometer"},
    {SensorKind::Gyroscope, "gyroscope"},
    {SensorKind::Magnetometer, "magnetometer"},
    {SensorKind::Pressure, "pressure"},
    {SensorKind::Temperature, "temperature"},
}};
}  // namespace

std::string_view sensorKindName(SensorKind kind) {
  for (const auto& [k, name] : kNames)
    if (k == kind) return name;
  return "other";
}

std::optional<SensorKind> sensorKindFromName(std::string_view name) {
  for (const auto& [k, n] : kNames)
    if (n == name) return k;
  return std::nullopt;
}

Quantity sensorQuantity(SensorKind kind) {
  switch (kind) {
    case SensorKind::Accelerometer:
      return Quantity::Acceleration;
    case SensorKind::Gyroscope:
      return Quantity::AngularRate;
    case SensorKind::Magnetometer:
      return Quantity::MagneticField;
    case SensorKind::Pressure:
      return Quantity::Pressure;
    case SensorKind::Temperature:
      return Quantity::Temperature;
    case SensorKind::Other:
      break;
  }
  return Quantity::Other;
}

int clockGroup(SensorKind kind) {
  switch (kind) {
    case SensorKind::Accelerometer:
    case SensorKind::Gyroscope:
      return 0;  // BMI160
    case SensorKind::Magnetometer:
      return 1;  // BMM150
    case SensorKind::Pressure:
    case SensorKind::Temperature:
      return 2;  // BMP280 / BME280
    case SensorKind::Other:
      break;
  }
  return 3;
}

}  // namespace imutrace
