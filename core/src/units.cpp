#include "imutrace/units.hpp"

#include <array>

#include "imutrace/conventions.hpp"

namespace imutrace {
namespace {

struct KnownUnit {
  std::string_view label;
  UnitConversion conversion;
};

const auto& knownUnits() {
  using Q = Quantity;
  constexpr double deg = kDegree_rad;
  static const auto units = std::to_array<KnownUnit>({
      {"g", {Q::Acceleration, kStandardGravity_mps2, 0, "m/s^2"}},
      {"m/s^2", {Q::Acceleration, 1, 0, "m/s^2"}},
      {"m/s²", {Q::Acceleration, 1, 0, "m/s^2"}},
      {"m/s2", {Q::Acceleration, 1, 0, "m/s^2"}},
      {"mps2", {Q::Acceleration, 1, 0, "m/s^2"}},
      {"mg", {Q::Acceleration, 1e-3 * kStandardGravity_mps2, 0, "m/s^2"}},
      {"deg/s", {Q::AngularRate, deg, 0, "rad/s"}},
      {"°/s", {Q::AngularRate, deg, 0, "rad/s"}},
      {"dps", {Q::AngularRate, deg, 0, "rad/s"}},
      {"rad/s", {Q::AngularRate, 1, 0, "rad/s"}},
      {"T", {Q::MagneticField, 1, 0, "T"}},
      {"mT", {Q::MagneticField, 1e-3, 0, "T"}},
      {"uT", {Q::MagneticField, 1e-6, 0, "T"}},
      {"µT", {Q::MagneticField, 1e-6, 0, "T"}},  // U+00B5 micro sign
      {"μT", {Q::MagneticField, 1e-6, 0, "T"}},  // U+03BC Greek mu
      {"nT", {Q::MagneticField, 1e-9, 0, "T"}},
      {"Gauss", {Q::MagneticField, 1e-4, 0, "T"}},
      {"gauss", {Q::MagneticField, 1e-4, 0, "T"}},
      {"mG", {Q::MagneticField, 1e-7, 0, "T"}},
      {"Pa", {Q::Pressure, 1, 0, "Pa"}},
      {"hPa", {Q::Pressure, 100, 0, "Pa"}},
      {"kPa", {Q::Pressure, 1000, 0, "Pa"}},
      {"mbar", {Q::Pressure, 100, 0, "Pa"}},
      {"C", {Q::Temperature, 1, 273.15, "K"}},
      {"°C", {Q::Temperature, 1, 273.15, "K"}},
      {"degC", {Q::Temperature, 1, 273.15, "K"}},
      {"K", {Q::Temperature, 1, 0, "K"}},
      {"s", {Q::Time, 1, 0, "s"}},
      {"sec", {Q::Time, 1, 0, "s"}},
      {"ms", {Q::Time, 1e-3, 0, "s"}},
      {"us", {Q::Time, 1e-6, 0, "s"}},
      {"µs", {Q::Time, 1e-6, 0, "s"}},
      {"μs", {Q::Time, 1e-6, 0, "s"}},
      {"ns", {Q::Time, 1e-9, 0, "s"}},
      {"deg", {Q::Angle, deg, 0, "rad"}},
      {"°", {Q::Angle, deg, 0, "rad"}},
      {"degrees", {Q::Angle, deg, 0, "rad"}},
      {"rad", {Q::Angle, 1, 0, "rad"}},
      {"number", {Q::Dimensionless, 1, 0, ""}},
  });
  return units;
}

}  // namespace

std::optional<UnitConversion> unitConversion(std::string_view label) {
  while (!label.empty() && label.front() == ' ') label.remove_prefix(1);
  while (!label.empty() && label.back() == ' ') label.remove_suffix(1);
  for (const auto& u : knownUnits())
    if (u.label == label) return u.conversion;
  return std::nullopt;
}

std::string_view quantityName(Quantity q) {
  switch (q) {
    case Quantity::Acceleration:
      return "acceleration";
    case Quantity::AngularRate:
      return "angular rate";
    case Quantity::MagneticField:
      return "magnetic field";
    case Quantity::Pressure:
      return "pressure";
    case Quantity::Temperature:
      return "temperature";
    case Quantity::Time:
      return "time";
    case Quantity::Angle:
      return "angle";
    case Quantity::Dimensionless:
      return "a pure number";
    case Quantity::Other:
      break;
  }
  return "other";
}

}  // namespace imutrace
