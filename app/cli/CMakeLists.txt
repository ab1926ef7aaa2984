# imutrace-cli: headless, links the core only (no Qt, no VTK), so it runs with no display.
find_package(CLI11 REQUIRED)
add_executable(imutrace-cli main.cpp info_command.cpp simulate_command.cpp allan_command.cpp calibrate_command.cpp
  process_command.cpp study_command.cpp input_options.cpp)
target_link_libraries(imutrace-cli PRIVATE imutrace::core CLI11::CLI11)
target_compile_definitions(imutrace-cli PRIVATE IMUTRACE_VERSION="${PROJECT_VERSION}")
imutrace_target_settings(imutrace-cli)
install(TARGETS imutrace-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
