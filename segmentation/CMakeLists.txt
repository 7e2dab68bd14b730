# cranio_segmentation: DICOM series / volume files -> HU volume -> head mask.
# DCMTK and ITK are private; ITK templates are confined to
# connected_components.cpp and volume_file.cpp.
add_library(cranio_segmentation
  src/connected_components.cpp
  src/dcmtk_setup.cpp
  src/dicom_archive.cpp
  src/dicom_header.cpp
  src/dicom_series.cpp
  src/dicom_writer.cpp
  src/dicomdir_writer.cpp
  src/distance_transform.cpp
  src/head_mask.cpp
  src/working_grid.cpp
  src/otsu_threshold.cpp
  src/pacs_client.cpp
  src/pacs_commitment.cpp
  src/pacs_store.cpp
  src/pacs_tls.cpp
  src/patient_study.cpp
  src/pacs_storage_scp.cpp
  src/read_volume.cpp
  src/series_selection.cpp
  src/slice_stack.cpp
  src/volume_file.cpp)
add_library(cranio::segmentation ALIAS cranio_segmentation)
target_include_directories(cranio_segmentation PUBLIC include PRIVATE src)
target_link_libraries(cranio_segmentation PUBLIC cranio_core
  PRIVATE OpenMP::OpenMP_CXX DCMTK::dcmdata DCMTK::dcmnet DCMTK::dcmtls DCMTK::dcmjpeg DCMTK::dcmjpls DCMTK::oflog DCMTK::ofstd ${ITK_LIBRARIES})
cranio_target(cranio_segmentation)
target_include_directories(cranio_segmentation SYSTEM PRIVATE ${CRANIO_ITK_INCLUDE_DIRS})
# Clang (the asan preset): ITK's detection shim (cmake/clang_itk_compat.h);
# UBSan's pointer-overflow check is off in these two files, where ITK's
# neighborhood iterator offsets a null pointer in its own header code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set_source_files_properties(src/connected_components.cpp src/volume_file.cpp PROPERTIES COMPILE_OPTIONS
    "-fgnuc-version=7.5.0;-Wno-builtin-macro-redefined;-include;${PROJECT_SOURCE_DIR}/cmake/clang_itk_compat.h;-fno-sanitize=pointer-overflow")
endif()
