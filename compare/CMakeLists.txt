# cranio_compare: the comparison framework of thesis chapter 3.
# The reference curves are compiled in (data/normative-growth/, MIT).
file(READ ${PROJECT_SOURCE_DIR}/data/normative-growth/CI.csv CRANIO_CI_CSV)
file(READ ${PROJECT_SOURCE_DIR}/data/normative-growth/who_head_circumference_for_age.csv CRANIO_WHO_HC_CSV)
configure_file(src/builtin_curves.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_curves.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data/normative-growth/CI.csv
  ${PROJECT_SOURCE_DIR}/data/normative-growth/who_head_circumference_for_age.csv)
# So is the bundled template's vault, a reference of the automatic frame
# (data/infant-template/, MIT).
file(READ ${PROJECT_SOURCE_DIR}/data/infant-template/vault_reference.off CRANIO_TEMPLATE_OFF)
configure_file(src/bundled_reference.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/bundled_reference.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/data/infant-template/vault_reference.off)
add_library(cranio_compare
  src/auto_frame.cpp
  src/anatomical_agreement.cpp
  src/nose_tip.cpp
  src/symmetry_plane_search.cpp
  src/compare_surfaces.cpp
  src/measure_head.cpp
  src/registration_quality.cpp
  src/curvature_difference.cpp
  src/false_color.cpp
  src/head_frame.cpp
  src/head_indices.cpp
  src/landmark_frame.cpp
  src/normal_histogram.cpp
  src/clinical_standards.cpp
  src/growth_reference.cpp
  src/sector_volumes.cpp
  src/sphere_fit.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_curves.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/bundled_reference.cpp)
add_library(cranio::compare ALIAS cranio_compare)
target_include_directories(cranio_compare PUBLIC include PRIVATE src)
target_link_libraries(cranio_compare PUBLIC cranio_core cranio_io cranio_surface cranio_registration)
cranio_target(cranio_compare)
