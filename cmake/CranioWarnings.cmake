# High warnings for the project's own targets; errors when CRANIO_WERROR is on.
add_library(cranio_warnings INTERFACE)
target_compile_options(cranio_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
  -Wcast-align -Woverloaded-virtual -Wimplicit-fallthrough
  -Wmisleading-indentation)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(cranio_warnings INTERFACE -Wduplicated-cond -Wlogical-op)
endif()
# GCC 12 reports false -Wrestrict positives inside libstdc++ string code
# at -O2 (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(cranio_warnings INTERFACE -Wno-restrict)
endif()
if(CRANIO_WERROR)
  target_compile_options(cranio_warnings INTERFACE -Werror)
endif()

if(CRANIO_NATIVE)
  # AVX-512 stays off: GCC 12 warns inside its own AVX-512 headers when Eigen
  # inlines them (false -Wuninitialized), and AVX2 already vectorises our loops.
  target_compile_options(cranio_warnings INTERFACE -march=native -mno-avx512f)
endif()

# Every project library and executable calls this.
function(cranio_target name)
  target_link_libraries(${name} PRIVATE cranio_warnings)
endfunction()
