# The `cranio` command-line program: a thin layer over the stage libraries
# with one error boundary (main.cpp).

# Presets are compiled in so that `--preset NAME` works wherever the binary is.
set(CRANIO_PRESETS default thesis)
set(preset_entries "")
foreach(preset IN LISTS CRANIO_PRESETS)
  set(preset_file ${PROJECT_SOURCE_DIR}/configs/${preset}.toml)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${preset_file})
  file(READ ${preset_file} preset_text)
  string(APPEND preset_entries "    {\"${preset}\", R\"cranio_preset(${preset_text})cranio_preset\"},\n")
endforeach()
configure_file(presets.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/presets.cpp @ONLY)

add_library(cranio_app_lib STATIC
  settings.cpp
  cli_support.cpp
  cmd/cmd_mesh.cpp
  cmd/cmd_demo.cpp
  cmd/cmd_register.cpp
  cmd/cmd_features.cpp
  cmd/cmd_compare.cpp
  cmd/cmd_surface.cpp
  cmd/cmd_phantom.cpp
  cmd/cmd_atlas.cpp
  ct_to_surface.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/presets.cpp)
target_include_directories(cranio_app_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cranio_app_lib
  PUBLIC cranio_core cranio_fixtures cranio_registration cranio_segmentation cranio_surface cranio_atlas cranio_compare cranio_report CLI11::CLI11 nlohmann_json::nlohmann_json)
cranio_target(cranio_app_lib)

add_executable(cranio main.cpp)
target_link_libraries(cranio PRIVATE cranio_app_lib)
cranio_target(cranio)
target_compile_definitions(cranio_app_lib PRIVATE CRANIO_SHARED_DATA_DIR="${CRANIO_SHARED_DATA_DIR}")
