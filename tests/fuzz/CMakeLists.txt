# libFuzzer targets (IMUTRACE_FUZZ, with clang): the importers and the JSON readers. Each one's
# seed corpus is corpus/<target>/; packaging/dev.sh fuzz runs them.
foreach(target fuzz_metabase fuzz_generic_csv fuzz_trial_file fuzz_study_file fuzz_calibration_file
               fuzz_noise_file)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE imutrace::core)
  imutrace_target_settings(${target})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzz_targets DEPENDS fuzz_metabase fuzz_generic_csv fuzz_trial_file fuzz_study_file
                                       fuzz_calibration_file fuzz_noise_file)
