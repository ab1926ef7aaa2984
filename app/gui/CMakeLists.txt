# imutrace: the workbench. Thin: arguments here, everything else in imutrace_ui and the core.
add_executable(imutrace main.cpp)
target_link_libraries(imutrace PRIVATE imutrace::ui Qt6::Widgets ${VTK_LIBRARIES})
target_compile_definitions(imutrace PRIVATE IMUTRACE_VERSION="${PROJECT_VERSION}")
imutrace_target_settings(imutrace)
# Without this VTK's object factories hand back abstract classes (e.g. mappers) at run time.
vtk_module_autoinit(TARGETS imutrace MODULES ${VTK_LIBRARIES})
install(TARGETS imutrace RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
