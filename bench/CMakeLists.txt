# Benchmarks report figures; timing targets live here, never in unit tests.
add_executable(bench_mesh_io bench_mesh_io.cpp)
target_link_libraries(bench_mesh_io PRIVATE cranio_core cranio_io cranio_synth benchmark::benchmark)
cranio_target(bench_mesh_io)

add_executable(bench_registration bench_registration.cpp)
target_link_libraries(bench_registration PRIVATE cranio_registration cranio_surface cranio_synth benchmark::benchmark)
target_compile_definitions(bench_registration PRIVATE CRANIO_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
  CRANIO_BINARY="$<TARGET_FILE:cranio>")
add_dependencies(bench_registration cranio)
# The one-pass floor times the private E-step directly.
target_include_directories(bench_registration PRIVATE ${PROJECT_SOURCE_DIR}/registration/src)
cranio_target(bench_registration)

add_executable(bench_surface bench_surface.cpp)
target_link_libraries(bench_surface PRIVATE cranio_segmentation cranio_surface cranio_synth
  nlohmann_json::nlohmann_json benchmark::benchmark)
target_compile_definitions(bench_surface PRIVATE CRANIO_BINARY="$<TARGET_FILE:cranio>")
add_dependencies(bench_surface cranio)
cranio_target(bench_surface)

add_executable(bench_atlas bench_atlas.cpp)
target_link_libraries(bench_atlas PRIVATE cranio_atlas cranio_synth benchmark::benchmark)
target_compile_definitions(bench_atlas PRIVATE CRANIO_BINARY="$<TARGET_FILE:cranio>")
add_dependencies(bench_atlas cranio)
cranio_target(bench_atlas)

add_executable(bench_compare bench_compare.cpp)
target_link_libraries(bench_compare PRIVATE cranio_compare cranio_pipeline cranio_synth nlohmann_json::nlohmann_json
  benchmark::benchmark)
target_compile_definitions(bench_compare PRIVATE CRANIO_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
  CRANIO_BINARY="$<TARGET_FILE:cranio>")
add_dependencies(bench_compare cranio)
cranio_target(bench_compare)

# cranio mesh decimate against meshlabserver, both as processes on one file.
add_executable(bench_decimate_vs_meshlab bench_decimate_vs_meshlab.cpp)
target_link_libraries(bench_decimate_vs_meshlab PRIVATE cranio_core cranio_io cranio_synth)
target_compile_definitions(bench_decimate_vs_meshlab PRIVATE CRANIO_BINARY="$<TARGET_FILE:cranio>")
add_dependencies(bench_decimate_vs_meshlab cranio)
cranio_target(bench_decimate_vs_meshlab)

# cranio ingest on a generated 20-study archive, as a process (issue 16, item 8).
add_executable(bench_ingest bench_ingest.cpp)
target_link_libraries(bench_ingest PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(bench_ingest PRIVATE CRANIO_BINARY="$<TARGET_FILE:cranio>")
add_dependencies(bench_ingest cranio)
cranio_target(bench_ingest)
