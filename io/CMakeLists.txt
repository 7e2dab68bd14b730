# cranio_io: the mesh and landmark formats users bring (PLY, OBJ with its
# texture, STL, OFF, VTP/VTK; Slicer markups, FCSV, CSV). VTK is private here.
add_library(cranio_io
  src/landmark_io.cpp
  src/mesh_io.cpp
  src/obj_io.cpp
  src/obj_texture.cpp
  src/off_io.cpp
  src/ply_io.cpp
  src/stl_io.cpp
  src/vtk_io.cpp
  src/vtk_legacy_check.cpp
  src/vtp_check.cpp
  src/vtp_strings.cpp)
add_library(cranio::io ALIAS cranio_io)
target_include_directories(cranio_io PUBLIC include PRIVATE src)
target_link_libraries(cranio_io
  PUBLIC cranio_core
  PRIVATE nlohmann_json::nlohmann_json VTK::CommonCore VTK::CommonDataModel VTK::IOXML
          VTK::IOLegacy VTK::IOImage ZLIB::ZLIB)
cranio_target(cranio_io)
