# cranio_synth: deterministic synthetic shapes with analytic ground truth.
add_library(cranio_synth
  src/analytic_shapes.cpp
  src/ct_phantom.cpp
  src/flatten_patch.cpp
  src/geodesic_sphere.cpp
  src/head_face.cpp
  src/infant_head.cpp)
add_library(cranio::synth ALIAS cranio_synth)
target_include_directories(cranio_synth PUBLIC include PRIVATE src)
target_link_libraries(cranio_synth PUBLIC cranio_core cranio_io PRIVATE OpenMP::OpenMP_CXX)
cranio_target(cranio_synth)
