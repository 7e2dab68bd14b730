# cranio_core: plain data types, errors, mesh I/O and measures, config.
configure_file(src/cranio_version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/cranio_version.h @ONLY)

add_library(cranio_core
  src/area_centroid.cpp
  src/completed_tenth_months.cpp
  src/durable.cpp
  src/atomic_file.cpp
  src/civil_date.cpp
  src/closest_point.cpp
  src/config.cpp
  src/error.cpp
  src/head_size.cpp
  src/kd_tree.cpp
  src/landmark_io.cpp
  src/mesh.cpp
  src/mesh_info.cpp
  src/mesh_io.cpp
  src/mesh_texture.cpp
  src/mesh_units.cpp
  src/obj_io.cpp
  src/obj_texture.cpp
  src/off_io.cpp
  src/parallel_for.cpp
  src/point_samples.cpp
  src/principal_axes.cpp
  src/series_key.cpp
  src/share_on_surface.cpp
  src/sha256.cpp
  src/similarity_fit.cpp
  src/text_format.cpp
  src/ply_io.cpp
  src/stl_io.cpp
  src/vtk_io.cpp
  src/vtk_legacy_check.cpp
  src/vtp_check.cpp
  src/vtp_strings.cpp)
add_library(cranio::core ALIAS cranio_core)
target_include_directories(cranio_core
  PUBLIC include
  PRIVATE src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(cranio_core
  PUBLIC Eigen3::Eigen
  PRIVATE OpenMP::OpenMP_CXX tomlplusplus::tomlplusplus nanoflann::nanoflann nlohmann_json::nlohmann_json
          VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOLegacy VTK::IOImage ZLIB::ZLIB)
cranio_target(cranio_core)
