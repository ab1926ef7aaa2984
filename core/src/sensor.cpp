#include "imutrace/sensor.hpp"

#include <array>
#include <utility>

namespace imutrace {
namespace {
constexpr std::array<std::pair<SensorKind, std::string_view>, 12> kNames{{
    {SensorKind::Accelerometer, "accelerometer"},
    {SensorKind::Gyroscope, "gyroscope"},
    {SensorKind::Magnetometer, "magnetometer"},
    {SensorKind::Pressure, "pressure"},
    {SensorKind::Temperature, "temperature"},
    {SensorKind::OrientationQuaternion, "quaternion"},
    {SensorKind::EulerAngles, "euler-angles"},
    {SensorKind::LinearAcceleration, "linear-acceleration"},
    {SensorKind::Gravity, "gravity"},
    {SensorKind::CorrectedAcceleration, "corrected-acceleration"},
    {SensorKind::CorrectedAngularVelocity, "corrected-angular-velocity"},
    {SensorKind::CorrectedMagneticField, "corrected-magnetic-field"},
}};

/// Letters and digits only, lower case: "Linear Acceleration" and "linear-acceleration" meet.
std::string folded(std::string_view s) {
  std::string out;
  for (const char c : s) {
    if (c >= 'A' && c <= 'Z') out += static_cast<char>(c - 'A' + 'a');
    if ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9')) out += c;
  }
  return out;
}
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

std::optional<SensorKind> sensorKindOfLabel(std::string_view label) {
  const std::string f = folded(label);
  for (const auto& [k, n] : kNames)
    if (folded(n) == f) return k;
  // Other spellings seen in exports.
  if (f == "barometer") return SensorKind::Pressure;
  if (f == "euler" || f == "eulerangle") return SensorKind::EulerAngles;
  return std::nullopt;
}

Quantity sensorQuantity(SensorKind kind) {
  switch (kind) {
    case SensorKind::Accelerometer:
    case SensorKind::LinearAcceleration:
    case SensorKind::Gravity:
    case SensorKind::CorrectedAcceleration:
      return Quantity::Acceleration;
    case SensorKind::Gyroscope:
    case SensorKind::CorrectedAngularVelocity:
      return Quantity::AngularRate;
    case SensorKind::Magnetometer:
    case SensorKind::CorrectedMagneticField:
      return Quantity::MagneticField;
    case SensorKind::Pressure:
      return Quantity::Pressure;
    case SensorKind::Temperature:
      return Quantity::Temperature;
    case SensorKind::OrientationQuaternion:
      return Quantity::Dimensionless;
    case SensorKind::EulerAngles:
      return Quantity::Angle;
    case SensorKind::Other:
      break;
  }
  return Quantity::Other;
}

bool isFusionOutput(SensorKind kind) {
  switch (kind) {
    case SensorKind::OrientationQuaternion:
    case SensorKind::EulerAngles:
    case SensorKind::LinearAcceleration:
    case SensorKind::Gravity:
    case SensorKind::CorrectedAcceleration:
    case SensorKind::CorrectedAngularVelocity:
    case SensorKind::CorrectedMagneticField:
      return true;
    default:
      return false;
  }
}

int clockGroup(SensorKind kind) {
  if (kind == SensorKind::Accelerometer || kind == SensorKind::Gyroscope || isFusionOutput(kind)) return 0;  // BMI160
  switch (kind) {
    case SensorKind::Magnetometer:
      return 1;  // BMM150
    case SensorKind::Pressure:
    case SensorKind::Temperature:
      return 2;  // BMP280 / BME280
    default:
      return 3;
  }
}

}  // namespace imutrace
