#pragma once
/// \file sensor.hpp
/// Kinds of sensor stream and their stable names (used in files, JSON and the CLI).

#include <optional>
#include <string>
#include <string_view>

#include "imutrace/units.hpp"

namespace imutrace {

enum class SensorKind { Accelerometer, Gyroscope, Magnetometer, Pressure, Temperature, Other };

/// "accelerometer", "gyroscope", "magnetometer", "pressure", "temperature"; "other" for the rest,
/// whose streams carry their own name (e.g. "light", "euler-angles").
[[nodiscard]] std::string_view sensorKindName(SensorKind kind);

/// Inverse of sensorKindName for the five named kinds; nothing otherwise.
[[nodiscard]] std::optional<SensorKind> sensorKindFromName(std::string_view name);

/// The quantity a kind measures (Quantity::Other for SensorKind::Other).
[[nodiscard]] Quantity sensorQuantity(SensorKind kind);

/// Which sensors share an oscillator: the BMI160 clocks accelerometer and gyroscope together, the
/// BMM150 and the barometer have their own. Streams with the same clock group are fitted jointly.
[[nodiscard]] int clockGroup(SensorKind kind);

}  // namespace imutrace
