# imutrace_core: the algorithms. Eigen, nlohmann/json and the standard library only (and, in io/,
# two C libraries: matio for MAT files, Nettle's SHA-256 for the inputs' digests); nothing of Qt
# or VTK is reachable from here, so an include of theirs fails to compile.
add_library(imutrace_core STATIC
  src/calib/allan.cpp
  src/calib/calibration.cpp
  src/calib/ellipsoid_fit.cpp
  src/calib/static_poses.cpp
  src/diagnostic.cpp
  src/io/atomic_file.cpp
  src/io/calibration_file.cpp
  src/io/file_hash.cpp
  src/io/generic_csv.cpp
  src/io/json_access.cpp
  src/io/mat_file.cpp
  src/io/line_reader.cpp
  src/io/metabase.cpp
  src/io/recordings.cpp
  src/io/simulation_files.cpp
  src/io/study_outputs.cpp
  src/io/study_file.cpp
  src/io/trial_file.cpp
  src/nav/axis_agreement.cpp
  src/nav/baseline.cpp
  src/nav/bias_linearisation.cpp
  src/nav/device_fusion.cpp
  src/nav/device_models.cpp
  src/nav/error_state.cpp
  src/nav/filter.cpp
  src/nav/filter_settings.cpp
  src/nav/initial_state.cpp
  src/nav/kinetics.cpp
  src/nav/magnet_peaks.cpp
  src/nav/measurements.cpp
  src/nav/process.cpp
  src/nav/trial_setup.cpp
  src/nav/rest_stillness.cpp
  src/io/noise_file.cpp
  src/io/process_outputs.cpp
  src/nav/strapdown.cpp
  src/nav/study.cpp
  src/phases/phase_edits.cpp
  src/phases/phases.cpp
  src/phases/stillness.cpp
  src/sensor.cpp
  src/sim/epoch_stamping.cpp
  src/sim/motion.cpp
  src/sim/simulator.cpp
  src/stream.cpp
  src/timing/clock_model.cpp
  src/timing/timing_report.cpp
  src/trial.cpp
  src/units.cpp
  src/version.cpp
)
add_library(imutrace::core ALIAS imutrace_core)
target_include_directories(imutrace_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(imutrace_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
target_link_libraries(imutrace_core PRIVATE PkgConfig::NETTLE PkgConfig::MATIO)
target_compile_definitions(imutrace_core PRIVATE IMUTRACE_VERSION="${PROJECT_VERSION}")
imutrace_target_settings(imutrace_core)
