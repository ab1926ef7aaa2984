# Fails (as the test expects) when the probe compiles: then core could reach Qt.
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD_DIR} --target core_qt_probe
                RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
if(result EQUAL 0)
  message(FATAL_ERROR "a Qt include compiled in imutrace_core's context")
endif()
if(NOT output MATCHES "QString")
  message(FATAL_ERROR "the probe failed for another reason than the Qt include:\n${output}")
endif()
message(STATUS "core cannot include Qt, as intended")
