#pragma once
/// \file device_models.hpp
/// IMUs whose datasheet figures stand in for the settings' defaults (a BMI160, the MetaWear
/// boards'). A trial file's "device" names one: its noise densities and the σ an uncalibrated
/// device needs (a chip as it comes), before a noise file, the trial's "filter" object and the
/// command line, which override it in that order. An MPU6050 as it comes is off by up to 3 % in
/// scale and 80 mg in zero-g: with a BMI160's σ (0.6 %, 36 mg) its trajectories' σ claim more
/// than the device can give.

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "imutrace/diagnostic.hpp"
#include "imutrace/nav/filter_settings.hpp"

namespace imutrace::nav {

struct DeviceModel {
  std::string_view name;                                      ///< as a trial file's "device" gives it
  std::string_view label;                                     ///< for a menu: "Bosch BMI160 (MetaWear boards)"
  std::string_view description;                               ///< the chip, and where its figures come from
  std::vector<std::pair<std::string_view, double>> settings;  ///< by setting name (filter_settings.hpp)
};

/// Every device known, the default (bmi160) first.
[[nodiscard]] const std::vector<DeviceModel>& deviceModels();

/// Applies the device `name`; fails naming the devices known. `where` names the source in messages.
[[nodiscard]] std::optional<Diagnostic> applyDevice(FilterSettings& settings, std::string_view name,
                                                    const std::string& where);

}  // namespace imutrace::nav
