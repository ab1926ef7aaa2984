# imutrace_ui: Qt 6 widgets over the core. Holds no algorithm: it calls the core as the CLI does.
set(CMAKE_AUTOMOC ON)
add_library(imutrace_ui STATIC
  src/axis_ticks.cpp
  src/calibration_panel.cpp
  src/calibration_scene.cpp
  src/chart_data.cpp
  src/decimation.cpp
  src/plot_clipping.cpp
  src/export_dialog.cpp
  src/filter_panel.cpp
  src/help.cpp
  src/main_window.cpp
  src/offscreen_render.cpp
  src/phase_panel.cpp
  src/results_panel.cpp
  src/signal_charts.cpp
  src/study_panel.cpp
  src/time_chart_view.cpp
  src/stream_health_model.cpp
  src/trajectory_scene.cpp
  src/trial_document.cpp
  src/trial_panel.cpp
  src/vtk_view.cpp
  include/imutrace/ui/axis_ticks.hpp
  include/imutrace/ui/calibration_panel.hpp
  include/imutrace/ui/calibration_scene.hpp
  include/imutrace/ui/chart_data.hpp
  include/imutrace/ui/decimation.hpp
  include/imutrace/ui/export_dialog.hpp
  include/imutrace/ui/filter_panel.hpp
  include/imutrace/ui/help.hpp
  include/imutrace/ui/main_window.hpp
  include/imutrace/ui/offscreen_render.hpp
  include/imutrace/ui/phase_panel.hpp
  include/imutrace/ui/results_panel.hpp
  include/imutrace/ui/signal_charts.hpp
  include/imutrace/ui/study_panel.hpp
  include/imutrace/ui/time_chart_view.hpp
  include/imutrace/ui/stream_health_model.hpp
  include/imutrace/ui/trajectory_scene.hpp
  include/imutrace/ui/trial_document.hpp
  include/imutrace/ui/trial_panel.hpp
  include/imutrace/ui/vtk_view.hpp
)
add_library(imutrace::ui ALIAS imutrace_ui)
target_include_directories(imutrace_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(imutrace_ui
  PUBLIC imutrace::core Qt6::Widgets Qt6::Charts Qt6::OpenGLWidgets Qt6::Concurrent Qt6::Svg ${VTK_LIBRARIES})
imutrace_target_settings(imutrace_ui)
# The library's own sources create VTK objects: without this the factories hand back abstract
# classes (a vtkRenderWindow that renders nothing).
vtk_module_autoinit(TARGETS imutrace_ui MODULES ${VTK_LIBRARIES})
target_compile_definitions(imutrace_ui PRIVATE IMUTRACE_VERSION="${PROJECT_VERSION}")
# Help > User guide: the README and its pictures, bundled.
file(GLOB guide_pictures CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.png)
qt_add_resources(imutrace_ui guide PREFIX /guide BASE ${PROJECT_SOURCE_DIR} FILES ${PROJECT_SOURCE_DIR}/README.md ${guide_pictures})
