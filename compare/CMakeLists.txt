# cranio_compare: the comparison framework of thesis chapter 3.
add_library(cranio_compare
  src/auto_frame.cpp
  src/compare_surfaces.cpp
  src/curvature_difference.cpp
  src/false_color.cpp
  src/head_frame.cpp
  src/head_indices.cpp
  src/normal_histogram.cpp
  src/sector_volumes.cpp)
add_library(cranio::compare ALIAS cranio_compare)
target_include_directories(cranio_compare PUBLIC include PRIVATE src)
target_link_libraries(cranio_compare PUBLIC cranio_core cranio_surface cranio_registration)
cranio_target(cranio_compare)
