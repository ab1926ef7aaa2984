# Qt Test suites under CTest. Labels: core, numeric, io, cli, ui.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Test)
set(CMAKE_AUTOMOC ON)
set(IMUTRACE_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Real recordings used by tests, if present")

function(imutrace_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE imutrace::core Qt6::Test ${T_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${name} PRIVATE
    IMUTRACE_SHARED_DATA_DIR="${IMUTRACE_SHARED_DATA_DIR}"
    IMUTRACE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    IMUTRACE_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/resources/samples")
  imutrace_target_settings(${name})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}" ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
endfunction()

imutrace_add_test(test_conventions SOURCES core/test_conventions.cpp LABELS "core;numeric")
imutrace_add_test(test_clock_model SOURCES core/test_clock_model.cpp LABELS "core;numeric")
imutrace_add_test(test_metabase_import SOURCES core/test_metabase_import.cpp LABELS "core;io")
imutrace_add_test(test_generic_csv SOURCES core/test_generic_csv.cpp LABELS "core;io")
imutrace_add_test(test_real_exports SOURCES core/test_real_exports.cpp LABELS "core;io")
imutrace_add_test(test_bad_input SOURCES core/test_bad_input.cpp LABELS "core;io")
imutrace_add_test(test_trial_file SOURCES core/test_trial_file.cpp LABELS "core;io")
imutrace_add_test(test_simulator SOURCES core/test_simulator.cpp LABELS "core;numeric")
imutrace_add_test(test_allan SOURCES core/test_allan.cpp LABELS "core;numeric")
imutrace_add_test(test_calibration SOURCES core/test_calibration.cpp LABELS "core;numeric")
imutrace_add_test(test_phases SOURCES core/test_phases.cpp LABELS "core;numeric")
imutrace_add_test(test_strapdown SOURCES core/test_strapdown.cpp LABELS "core;numeric")
imutrace_add_test(test_measurements SOURCES core/test_measurements.cpp LABELS "core;numeric")
imutrace_add_test(test_magnet_field SOURCES core/test_magnet_field.cpp LABELS "core;numeric")
imutrace_add_test(test_bias_linearisation SOURCES core/test_bias_linearisation.cpp LABELS "core;numeric")
imutrace_add_test(test_initial_state SOURCES core/test_initial_state.cpp LABELS "core;numeric")
imutrace_add_test(test_smoother SOURCES core/test_smoother.cpp LABELS "core;numeric")
imutrace_add_test(test_axis_agreement SOURCES core/test_axis_agreement.cpp LABELS "core;numeric")
imutrace_add_test(test_real_rotations SOURCES core/test_real_rotations.cpp LABELS "core;numeric")
imutrace_add_test(test_filter_at_rest SOURCES core/test_filter_at_rest.cpp LABELS "core;numeric")
imutrace_add_test(test_filter SOURCES core/test_filter.cpp LABELS "core;numeric")
imutrace_add_test(test_process_stages SOURCES core/test_process_stages.cpp LABELS "core;numeric")
imutrace_add_test(test_study SOURCES core/test_study.cpp LABELS "core;numeric")
# study.mat read back as Matlab would, with matio's reader.
target_link_libraries(test_study PRIVATE PkgConfig::MATIO)
imutrace_add_test(test_kinetics SOURCES core/test_kinetics.cpp LABELS "core;numeric")
imutrace_add_test(test_cli SOURCES cli/test_cli.cpp LABELS "cli")
target_compile_definitions(test_cli PRIVATE IMUTRACE_CLI="$<TARGET_FILE:imutrace-cli>")
add_dependencies(test_cli imutrace-cli)
if(TARGET imutrace_ui)
  imutrace_add_test(test_main_window SOURCES ui/test_main_window.cpp LIBS imutrace::ui LABELS "ui")
  imutrace_add_test(test_workbench SOURCES ui/test_workbench.cpp LIBS imutrace::ui LABELS "ui")
  imutrace_add_test(test_trajectory_scene SOURCES ui/test_trajectory_scene.cpp LIBS imutrace::ui Qt6::Gui ${VTK_LIBRARIES}
                    LABELS "ui")
  # VTK renders with GLX: the X server of the session (xvfb-run in CI), not Qt's offscreen platform.
  set_tests_properties(test_trajectory_scene PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=xcb")
  imutrace_add_test(test_main_window_3d SOURCES ui/test_main_window_3d.cpp LIBS imutrace::ui LABELS "ui")
  set_tests_properties(test_main_window_3d PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=xcb;QT_XCB_GL_INTEGRATION=xcb_glx")
  imutrace_add_test(test_vtk_view SOURCES ui/test_vtk_view.cpp LIBS imutrace::ui LABELS "ui")
  set_tests_properties(test_vtk_view PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=xcb;QT_XCB_GL_INTEGRATION=xcb_glx")
  imutrace_add_test(test_workbench_stress SOURCES ui/test_workbench_stress.cpp LIBS imutrace::ui LABELS "ui")
  set_tests_properties(test_workbench_stress PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=xcb;QT_XCB_GL_INTEGRATION=xcb_glx"
                       TIMEOUT 300)
  # The real window on the platform of the session (xcb under xvfb-run in CI).
  add_test(NAME gui_starts_renders_and_exits COMMAND ${CMAKE_COMMAND}
           -DGUI=$<TARGET_FILE:imutrace> -DTRIAL=${PROJECT_SOURCE_DIR}/resources/samples/classyglass-sit-to-stand/trial.json
           -DOUT=${CMAKE_CURRENT_BINARY_DIR}/gui_screenshot.png -P ${CMAKE_CURRENT_SOURCE_DIR}/build/gui_screenshot.cmake)
  set_tests_properties(gui_starts_renders_and_exits PROPERTIES LABELS "ui")
  # --help and --version answer without a display (scripts, help2man on a build machine).
  add_test(NAME gui_help_without_a_display COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY
           QT_QPA_PLATFORM=xcb $<TARGET_FILE:imutrace> --help)
  set_tests_properties(gui_help_without_a_display PROPERTIES LABELS "ui" PASS_REGULAR_EXPRESSION
                       "Usage: imutrace \\[options\\] inputs")
endif()

# The layering is enforced by the build: a Qt include in core's context must not compile.
add_library(core_qt_probe OBJECT EXCLUDE_FROM_ALL build/qt_include_in_core.cpp)
target_link_libraries(core_qt_probe PRIVATE imutrace::core)
add_test(NAME core_cannot_include_qt COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/build/qt_include_in_core.cmake)
set_tests_properties(core_cannot_include_qt PROPERTIES LABELS "core")

# Under the sanitizers every test leaves out the leaks of the system libraries Qt loads. Mesa's
# software driver, which the GUI tests draw with, is unloaded before the leak check, and what it
# allocated then has no module to be told by: preloaded, it stays, and lsan.supp names it.
if(IMUTRACE_SANITIZE)
  get_property(every_test DIRECTORY PROPERTY TESTS)
  set_property(TEST ${every_test} APPEND PROPERTY ENVIRONMENT
               "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  find_file(MESA_SOFTWARE_DRIVER swrast_dri.so PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/dri NO_DEFAULT_PATH)
  foreach(t ${every_test})
    get_test_property(${t} LABELS labels)
    if(MESA_SOFTWARE_DRIVER AND "ui" IN_LIST labels)
      set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT "LD_PRELOAD=${MESA_SOFTWARE_DRIVER}")
    endif()
  endforeach()
endif()

if(IMUTRACE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
