# Per-target compiler settings shared by every imutrace target.
function(imutrace_target_settings target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion -Wno-missing-field-initializers
                                           -Wnon-virtual-dtor)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    # GCC 12 reports std::string concatenation as overlapping memcpy (GCC bug 105329).
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(IMUTRACE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(IMUTRACE_SANITIZE OR IMUTRACE_FUZZ)
    # A report ends the program: a sanitizer finding fails its test instead of scrolling past.
    set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all)
    if(IMUTRACE_FUZZ)
      # Coverage for libFuzzer in every target; the fuzz targets link its driver.
      target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
    endif()
    target_compile_options(${target} PRIVATE ${sanitizers} -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE ${sanitizers})
  endif()
endfunction()
