# cranio_core: plain data types, errors, mesh measures, config. It links no
# VTK: the file formats are the io stage.
configure_file(src/cranio_version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/cranio_version.h @ONLY)

add_library(cranio_core
  src/area_centroid.cpp
  src/completed_tenth_months.cpp
  src/durable.cpp
  src/atomic_file.cpp
  src/civil_date.cpp
  src/closest_point.cpp
  src/config.cpp
  src/dicom_uid.cpp
  src/error.cpp
  src/head_size.cpp
  src/kd_tree.cpp
  src/landmarks.cpp
  src/mesh.cpp
  src/mesh_info.cpp
  src/mesh_texture.cpp
  src/mesh_units.cpp
  src/parallel_for.cpp
  src/point_samples.cpp
  src/principal_axes.cpp
  src/series_key.cpp
  src/share_on_surface.cpp
  src/sha256.cpp
  src/similarity_fit.cpp
  src/text_format.cpp)
add_library(cranio::core ALIAS cranio_core)
target_include_directories(cranio_core
  PUBLIC include
  PRIVATE src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(cranio_core
  PUBLIC Eigen3::Eigen
  PRIVATE OpenMP::OpenMP_CXX tomlplusplus::tomlplusplus nanoflann::nanoflann)
cranio_target(cranio_core)
