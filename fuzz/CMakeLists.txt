# libFuzzer targets. With clang (the asan preset) they link libFuzzer, and
# fuzz/run runs each for a given time on its seed corpus (fuzz/make_seeds);
# with GCC (the normal build) they link fuzz_replay.cpp instead, and the
# test FuzzTargets.ReplayTheirSeeds runs them once on every seed.
# docs/reliability.md.
function(cranio_fuzz_target name)
  if(CRANIO_BUILD_FUZZ)
    add_executable(${name} ${name}.cpp)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${name} ${name}.cpp fuzz_replay.cpp)
  endif()
  cranio_target(${name})
  target_link_libraries(${name} PRIVATE ${ARGN})
endfunction()

cranio_fuzz_target(fuzz_mesh_readers cranio::io)
cranio_fuzz_target(fuzz_landmarks cranio::io)
cranio_fuzz_target(fuzz_config cranio::pipeline)
cranio_fuzz_target(fuzz_dicom_series cranio::segmentation)
