# cranio_atlas: streaming normative atlas (thesis chapter 4) and its store.
# SQLite is private to this stage.
add_library(cranio_atlas
  src/bins.cpp
  src/atlas_deviation.cpp
  src/atlas_mesh.cpp
  src/ledger.cpp
  src/member.cpp
  src/member_quality.cpp
  src/pseudonym_key.cpp
  src/second_pass_spread.cpp
  src/store_access.cpp
  src/store_add.cpp
  src/store_check.cpp
  src/store_common.cpp
  src/store_init.cpp
  src/store_leftovers.cpp
  src/store_read.cpp
  src/store_rekey.cpp
  src/member_measures.cpp
  src/store_rebuild.cpp
  src/stored_face.cpp
  src/streaming_average.cpp)
add_library(cranio::atlas ALIAS cranio_atlas)
target_include_directories(cranio_atlas PUBLIC include PRIVATE src)
target_link_libraries(cranio_atlas PUBLIC cranio_core cranio_io cranio_registration cranio_surface
  PRIVATE OpenMP::OpenMP_CXX SQLite::SQLite3)
cranio_target(cranio_atlas)
