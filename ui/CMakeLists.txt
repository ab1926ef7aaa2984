# imutrace_ui: Qt 6 widgets over the core. Holds no algorithm: it calls the core as the CLI does.
set(CMAKE_AUTOMOC ON)
add_library(imutrace_ui STATIC
  src/main_window.cpp
  src/stream_health_model.cpp
  src/trajectory_scene.cpp
  src/vtk_view.cpp
  include/imutrace/ui/main_window.hpp
  include/imutrace/ui/stream_health_model.hpp
  include/imutrace/ui/trajectory_scene.hpp
  include/imutrace/ui/vtk_view.hpp
)
add_library(imutrace::ui ALIAS imutrace_ui)
target_include_directories(imutrace_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(imutrace_ui
  PUBLIC imutrace::core Qt6::Widgets Qt6::Charts Qt6::OpenGLWidgets ${VTK_LIBRARIES})
imutrace_target_settings(imutrace_ui)
# The library's own sources create VTK objects: without this the factories hand back abstract
# classes (a vtkRenderWindow that renders nothing).
vtk_module_autoinit(TARGETS imutrace_ui MODULES ${VTK_LIBRARIES})
