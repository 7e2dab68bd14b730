# cranio_pipeline: what the commands orchestrate (CT -> surface, comparison
# and its outputs, atlas add, the demo), over the stage libraries.

# Presets are compiled in so that `--preset NAME` works wherever the binary is.
set(CRANIO_PRESETS default thesis)
set(preset_entries "")
foreach(preset IN LISTS CRANIO_PRESETS)
  set(preset_file ${PROJECT_SOURCE_DIR}/configs/${preset}.toml)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${preset_file})
  file(READ ${preset_file} preset_text)
  string(APPEND preset_entries "    {\"${preset}\", R\"cranio_preset(${preset_text})cranio_preset\"},\n")
endforeach()
configure_file(src/presets.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/presets.cpp @ONLY)

add_library(cranio_pipeline
  src/atlas/atlas_add.cpp
  src/atlas/member_measures.cpp
  src/atlas/atlas_commands.cpp
  src/atlas/atlas_rekey.cpp
  src/atlas/atlas_report.cpp
  src/compare/compare_metrics.cpp
  src/compare/compare_outputs.cpp
  src/compare/compare_report.cpp
  src/compare/compare_report_parts.cpp
  src/compare/compare_run.cpp
  src/compare/compare_standards.cpp
  src/compare/compare_findings.cpp
  src/ct_to_surface.cpp
  src/dicom/results_codes.cpp
  src/dicom/results_dicom.cpp
  src/demo/demo.cpp
  src/features_run.cpp
  src/follow_up/follow_up_report.cpp
  src/follow_up/follow_up_run.cpp
  src/ingest/ingest_plan.cpp
  src/ingest/ingest_run.cpp
  src/ingest/ingest_status.cpp
  src/ingest/ingest_steps.cpp
  src/ingest/ingest_study.cpp
  src/ingest/ingest_text.cpp
  src/input_frame.cpp
  src/io_checks.cpp
  src/mesh_tools.cpp
  src/outputs.cpp
  src/ingest/pacs_ingest.cpp
  src/ingest/retrieval_spool.cpp
  src/ingest/pacs_text.cpp
  src/ingest/phantom_archive.cpp
  src/phantom_run.cpp
  src/register_run.cpp
  src/result_json.cpp
  src/settings.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/presets.cpp)
add_library(cranio::pipeline ALIAS cranio_pipeline)
target_include_directories(cranio_pipeline PUBLIC include PRIVATE src)
target_link_libraries(cranio_pipeline
  PUBLIC cranio_core cranio_io cranio_synth cranio_segmentation cranio_surface cranio_registration cranio_atlas
         cranio_compare cranio_report nlohmann_json::nlohmann_json
  PRIVATE OpenMP::OpenMP_CXX)
cranio_target(cranio_pipeline)
