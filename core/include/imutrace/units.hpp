#pragma once
/// \file units.hpp
/// The one place where file units become SI (see conventions.hpp).

#include <optional>
#include <string>
#include <string_view>

namespace imutrace {

/// What a unit measures; a reading is only accepted for a sensor that measures the same.
enum class Quantity {
  Acceleration,
  AngularRate,
  MagneticField,
  Pressure,
  Temperature,
  Time,
  Angle,
  Dimensionless,
  Other
};

/// si_value = scale * file_value + offset (offset only for temperatures in °C).
struct UnitConversion {
  Quantity quantity = Quantity::Other;
  double scale = 1.0;
  double offset = 0.0;
  std::string si_unit;  ///< e.g. "m/s^2"
};

/// Recognises unit labels as MetaBase and common CSV exports write them: g, m/s^2, m/s², deg/s,
/// dps, °/s, rad/s, T, mT, uT, µT, nT, G, mG, Pa, hPa, kPa, mbar, C, °C, K, s, ms, us, ns, deg,
/// °, rad, and "number" (MetaBase's label for a quaternion's dimensionless components).
/// Returns nothing for a label it does not know.
[[nodiscard]] std::optional<UnitConversion> unitConversion(std::string_view label);

[[nodiscard]] std::string_view quantityName(Quantity q);

}  // namespace imutrace
