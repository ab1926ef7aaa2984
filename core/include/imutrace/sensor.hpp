#pragma once
/// \file sensor.hpp
/// Kinds of sensor stream and their stable names (used in files, JSON and the CLI).
///
/// The raw sensors (accelerometer, gyroscope, magnetometer) are what imutrace calibrates and
/// integrates. The board's own sensor fusion (Bosch's, on MetaMotion boards) outputs derived
/// streams instead: an attitude (quaternion, Euler angles), the linear acceleration and gravity
/// it separates, and corrected (board-calibrated) acceleration, angular velocity and magnetic
/// field. While fusion runs the raw sensors cannot be streamed, so the corrected ones are then a
/// recording's only inertial inputs. A derived stream is never taken for a raw sensor.

#include <optional>
#include <string>
#include <string_view>

#include "imutrace/units.hpp"

namespace imutrace {

enum class SensorKind {
  Accelerometer,
  Gyroscope,
  Magnetometer,
  Pressure,
  Temperature,
  OrientationQuaternion,     ///< the fusion's attitude (its q_world_imu), w x y z
  EulerAngles,               ///< the fusion's attitude as pitch, roll, yaw, heading
  LinearAcceleration,        ///< the fusion's acceleration without gravity, IMU frame
  Gravity,                   ///< the fusion's gravity, IMU frame
  CorrectedAcceleration,     ///< the fusion's calibrated accelerometer (specific force)
  CorrectedAngularVelocity,  ///< the fusion's calibrated gyroscope
  CorrectedMagneticField,    ///< the fusion's calibrated magnetometer
  Other,                     ///< anything else, by its own name (e.g. "humidity")
};

/// "accelerometer", "gyroscope", "magnetometer", "pressure", "temperature", "quaternion",
/// "euler-angles", "linear-acceleration", "gravity", "corrected-acceleration",
/// "corrected-angular-velocity", "corrected-magnetic-field"; "other" for the rest, whose streams
/// carry their own name.
[[nodiscard]] std::string_view sensorKindName(SensorKind kind);

/// Inverse of sensorKindName for the named kinds; nothing otherwise.
[[nodiscard]] std::optional<SensorKind> sensorKindFromName(std::string_view name);

/// The kind a sensor's name in a file or app denotes, whatever its spelling: "Linear
/// Acceleration", "LinearAcceleration", "linear-acceleration", "Euler Angles"; nothing for names
/// of no known kind.
[[nodiscard]] std::optional<SensorKind> sensorKindOfLabel(std::string_view label);

/// The quantity a kind measures (Quantity::Other for SensorKind::Other).
[[nodiscard]] Quantity sensorQuantity(SensorKind kind);

/// True for the outputs of the board's sensor fusion.
[[nodiscard]] bool isFusionOutput(SensorKind kind);

/// Which sensors share an oscillator: the BMI160 clocks accelerometer and gyroscope together (and
/// the fusion, which runs on their samples), the BMM150 and the barometer have their own.
/// Streams with the same clock group are fitted jointly.
[[nodiscard]] int clockGroup(SensorKind kind);

}  // namespace imutrace
