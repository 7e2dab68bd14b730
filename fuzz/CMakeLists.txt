# libFuzzer targets (clang; the asan preset builds them). fuzz/run runs each
# for a given time on its seed corpus (fuzz/make_seeds); docs/reliability.md.
function(cranio_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  cranio_target(${name})
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

cranio_fuzz_target(fuzz_mesh_readers cranio::core)
cranio_fuzz_target(fuzz_landmarks cranio::core)
cranio_fuzz_target(fuzz_config cranio::pipeline)
cranio_fuzz_target(fuzz_dicom_series cranio::segmentation)
