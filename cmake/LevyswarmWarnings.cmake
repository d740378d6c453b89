# Warnings are PRIVATE to each target (STYLE.md, item 10). -DLEVYSWARM_WERROR=ON (CI: .ci/run)
# turns them into errors.
option(LEVYSWARM_WERROR "Treat compiler warnings as errors" OFF)

function(levyswarm_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion -Werror=return-type)
  # GCC 12 reports these middle-end checks after inlining, at libstdc++'s own lines
  # (std::vector/std::string copies: GCC PRs 105329, 105651, 107852), and system-header
  # suppression does not reach them; here they are false positives only. Memory errors in our
  # code are the sanitizers' job (tests/fuzz).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-array-bounds -Wno-restrict -Wno-stringop-overflow
                                             -Wno-stringop-overread)
  endif()
  if(LEVYSWARM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
