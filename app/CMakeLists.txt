# The `cranio` command-line program: flags -> one pipeline call -> printed
# result, with one error boundary (main.cpp).
add_library(cranio_app_lib STATIC
  cli_support.cpp
  cmd/cmd_atlas.cpp
  cmd/cmd_atlas_inspect.cpp
  cmd/cmd_compare.cpp
  cmd/cmd_demo.cpp
  cmd/cmd_features.cpp
  cmd/cmd_follow_up.cpp
  cmd/cmd_ingest.cpp
  cmd/cmd_ingest_steps.cpp
  cmd/cmd_mesh.cpp
  cmd/cmd_mesh_tools.cpp
  cmd/cmd_mesh_edit.cpp
  cmd/cmd_pacs.cpp
  cmd/cmd_phantom.cpp
  cmd/cmd_results_dicom.cpp
  cmd/cmd_register.cpp
  cmd/cmd_surface.cpp)
target_include_directories(cranio_app_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cranio_app_lib PUBLIC cranio_pipeline CLI11::CLI11 nlohmann_json::nlohmann_json)
cranio_target(cranio_app_lib)
target_compile_definitions(cranio_app_lib PRIVATE CRANIO_SHARED_DATA_DIR="${CRANIO_SHARED_DATA_DIR}")

add_executable(cranio main.cpp)
target_link_libraries(cranio PRIVATE cranio_app_lib)
cranio_target(cranio)
