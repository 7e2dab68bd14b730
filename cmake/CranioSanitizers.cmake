# Sanitizer and fuzzing builds (docs/reliability.md). Both instrument every
# project target; the Debian libraries (VTK, ITK, DCMTK) are not rebuilt.
#   CRANIO_SANITIZE  e.g. "address,undefined" (the `asan` preset)
#   CRANIO_BUILD_FUZZ  libFuzzer targets in fuzz/ (clang only)
set(CRANIO_SANITIZE "" CACHE STRING "Sanitizers for all project targets, e.g. address,undefined")
option(CRANIO_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang)" OFF)

if(CRANIO_SANITIZE)
  # Stop at the first undefined behaviour so that a run cannot pass with it.
  add_compile_options(-fsanitize=${CRANIO_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${CRANIO_SANITIZE})
endif()

if(CRANIO_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CRANIO_BUILD_FUZZ needs clang (libFuzzer): configure with the fuzz or asan preset")
  endif()
  # Coverage for the fuzzer in every library; the fuzz targets alone link
  # libFuzzer's main (fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
