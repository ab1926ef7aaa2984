cmake_minimum_required(VERSION 3.25)
# C is needed too: VTK's dependency chain reaches MPI's C target.
project(imutrace VERSION 0.1.0 DESCRIPTION "IMU trajectory workbench for pneumatic-conveying studies"
        LANGUAGES C CXX)

option(IMUTRACE_WERROR "Treat compiler warnings as errors" OFF)
option(IMUTRACE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(IMUTRACE_BUILD_GUI "Build the Qt/VTK workbench (imutrace_ui, imutrace)" ON)
option(IMUTRACE_BUILD_TESTS "Build the test suite" ON)
option(IMUTRACE_BUILD_BENCH "Build the benchmarks (needs Google Benchmark)" ON)
option(IMUTRACE_FUZZ "Build the libFuzzer targets of tests/fuzz, sanitized (needs clang)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(ImutraceTargetSettings)
include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
# Core's two C libraries (in io/): MAT files and SHA-256 digests; the tests read MAT files back.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET GLOBAL matio)
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET GLOBAL nettle)

add_subdirectory(core)
if(IMUTRACE_BUILD_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets Charts OpenGL OpenGLWidgets Svg Concurrent Test)
  # List the components: a bare find_package(VTK) pulls in Debian's Qt 5 module and fails.
  find_package(VTK 9.1 REQUIRED COMPONENTS
    CommonCore CommonDataModel FiltersCore FiltersSources RenderingCore RenderingOpenGL2
    RenderingUI InteractionStyle InteractionWidgets RenderingAnnotation RenderingFreeType IOImage)
  add_subdirectory(ui)
endif()
add_subdirectory(app)

if(IMUTRACE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(IMUTRACE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "IMUTRACE_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
  endif()
  add_subdirectory(tests/fuzz)
endif()

include(packaging/package.cmake)
