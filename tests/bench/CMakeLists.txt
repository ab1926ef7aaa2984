# Benchmarks: `packaging/dev.sh bench` runs every bench_* and prints its figures. Not part of ctest.
find_package(benchmark REQUIRED)

function(imutrace_add_bench name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE imutrace::core benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  imutrace_target_settings(${name})
endfunction()

imutrace_add_bench(bench_import bench_import.cpp)
imutrace_add_bench(bench_calibration bench_calibration.cpp)
imutrace_add_bench(bench_accuracy bench_accuracy.cpp)
imutrace_add_bench(bench_process bench_process.cpp)
target_compile_definitions(bench_process PRIVATE IMUTRACE_CLI="$<TARGET_FILE:imutrace-cli>")
add_dependencies(bench_process imutrace-cli)
