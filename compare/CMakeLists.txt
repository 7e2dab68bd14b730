# cranio_compare: the comparison framework of thesis chapter 3.
# The reference curves are compiled in (data/normative-growth/, MIT).
file(READ ${PROJECT_SOURCE_DIR}/data/normative-growth/CI.csv CRANIO_CI_CSV)
configure_file(src/builtin_curves.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_curves.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data/normative-growth/CI.csv)
add_library(cranio_compare
  src/auto_frame.cpp
  src/compare_surfaces.cpp
  src/curvature_difference.cpp
  src/false_color.cpp
  src/head_frame.cpp
  src/head_indices.cpp
  src/landmark_frame.cpp
  src/normal_histogram.cpp
  src/growth_reference.cpp
  src/sector_volumes.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_curves.cpp)
add_library(cranio::compare ALIAS cranio_compare)
target_include_directories(cranio_compare PUBLIC include PRIVATE src)
target_link_libraries(cranio_compare PUBLIC cranio_core cranio_surface cranio_registration)
cranio_target(cranio_compare)
