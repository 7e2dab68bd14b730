# cranio_surface: per-vertex features now; CT surface extraction with issue 3.
add_library(cranio_surface
  src/compute_features.cpp
  src/jet_curvature.cpp
  src/normals_and_areas.cpp
  src/one_ring_curvature.cpp)
add_library(cranio::surface ALIAS cranio_surface)
target_include_directories(cranio_surface PUBLIC include PRIVATE src)
target_link_libraries(cranio_surface PUBLIC cranio_core PRIVATE OpenMP::OpenMP_CXX)
cranio_target(cranio_surface)
