# cranio_registration: Coherent Point Drift (rigid with scale, affine, nonrigid).
add_library(cranio_registration
  src/correspondence.cpp
  src/cpd.cpp
  src/em_driver.cpp
  src/estep.cpp
  src/initial_alignment.cpp
  src/levels.cpp
  src/mirror_plane.cpp
  src/models.cpp
  src/mstep.cpp
  src/point_normals.cpp
  src/radius_grid.cpp
  src/refine_registration.cpp
  src/surface_refine.cpp)
add_library(cranio::registration ALIAS cranio_registration)
target_include_directories(cranio_registration PUBLIC include PRIVATE src)
target_link_libraries(cranio_registration
  PUBLIC cranio_core
  PRIVATE OpenMP::OpenMP_CXX)
cranio_target(cranio_registration)
