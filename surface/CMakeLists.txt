# cranio_surface: mask -> outer skin surface (VTK flying edges and windowed
# sinc, CGAL cleanup, Embree outer shell, meshoptimizer decimation) and
# per-vertex features. CGAL templates live in mesh_cleanup.cpp only.
add_library(cranio_surface
  src/boundary_loops.cpp
  src/compute_features.cpp
  src/extract_head_surface.cpp
  src/hole_filling.cpp
  src/iso_surface.cpp
  src/jet_curvature.cpp
  src/laplacian_smoothing.cpp
  src/mesh_cleanup.cpp
  src/manifold_check.cpp
  src/mesh_topology.cpp
  src/normals_and_areas.cpp
  src/one_ring_curvature.cpp
  src/orient_outward.cpp
  src/outer_shell.cpp
  src/plane_crop.cpp
  src/sphere_crop.cpp
  src/face_cut.cpp
  src/quadric_decimation.cpp
  src/vertex_attributes.cpp
  src/windowed_sinc_smoothing.cpp)
add_library(cranio::surface ALIAS cranio_surface)
target_include_directories(cranio_surface PUBLIC include PRIVATE src)
target_link_libraries(cranio_surface PUBLIC cranio_core
  PRIVATE OpenMP::OpenMP_CXX CGAL::CGAL embree meshoptimizer::meshoptimizer
          VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore)
cranio_target(cranio_surface)
