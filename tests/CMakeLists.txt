# Unit and CLI tests. Every TEST is one ctest test (gtest_discover_tests).
include(GoogleTest)

add_executable(cranio_tests
  test_main.cpp
  test_mesh_io.cpp
  test_mesh_io_errors.cpp
  test_mesh_info.cpp
  test_synth.cpp
  test_growth_reference.cpp
  test_clinical_standards.cpp
  test_config.cpp
  test_cli.cpp
  test_recorded_config.cpp
  test_settings_reach.cpp
  test_pipeline.cpp
  test_privacy.cpp
  test_store_durability.cpp
  test_reliability.cpp
  test_fuzz_targets.cpp
  test_mirror_symmetry.cpp
  test_flatness_profiles.cpp
  test_registration.cpp
  test_features.cpp
  test_compare.cpp
  test_report.cpp
  test_html_report.cpp
  test_environment_errors.cpp
  test_ct_surface.cpp
  test_ct_face.cpp
  test_segmentation.cpp
  test_surface_ops.cpp
  test_mesh_tools.cpp
  test_obj_texture.cpp
  test_real_files.cpp
  test_landmark_frame.cpp
  test_auto_frame.cpp
  test_store_face.cpp
  test_atlas.cpp
  test_atlas_spread.cpp
  test_atlas_quality.cpp
  test_compare_quality.cpp
  test_frame_metrics.cpp
  test_ingest.cpp
  test_series_selection.cpp
  test_pacs.cpp
  test_parallel_for.cpp
  test_workflow.cpp
  orthanc_server.cpp
  ct_cases.cpp)
target_link_libraries(cranio_tests PRIVATE cranio_core cranio_synth cranio_pipeline cranio_app_lib cranio_registration cranio_segmentation cranio_surface cranio_atlas cranio_compare cranio_report VTK::IOImage VTK::CommonDataModel SQLite::SQLite3 GTest::gtest)
# White-box tests of registration internals (the E-step's radius grid) and
# of the mask's distance transform.
target_include_directories(cranio_tests PRIVATE ${PROJECT_SOURCE_DIR}/registration/src
  ${PROJECT_SOURCE_DIR}/segmentation/src)
target_compile_definitions(cranio_tests PRIVATE
  CRANIO_SHARED_DATA_DIR="${CRANIO_SHARED_DATA_DIR}"
  CRANIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CRANIO_BINARY="$<TARGET_FILE:cranio>"
  CRANIO_FUZZ_DIR="$<TARGET_FILE_DIR:fuzz_mesh_readers>")
add_dependencies(cranio_tests cranio fuzz_mesh_readers fuzz_landmarks fuzz_config fuzz_dicom_series)
cranio_target(cranio_tests)
# A GTEST_SKIP (a missing tool, with its reason) shows as "Skipped" in
# ctest's list and summary, never as "Passed".
# ctest -j runs two OpenMP processes on two cores: libgomp's default spin-wait
# then burns each other's time slices (a 5 s frame fit took 22 s beside a
# twin); passive waiting keeps it at 7 s. The CLI's children inherit it.
# Per-test limit, seconds (ctest --timeout does not override it); the
# sanitizer preset raises it: its build runs several times slower.
set(CRANIO_TEST_TIMEOUT 600 CACHE STRING "seconds each test may take")
# The suite in three layers (docs/testing.md), as ctest labels:
#   unit         one stage in process, seconds each: `ctest -L unit`
#   integration  the cranio binary, Chromium, Orthanc, Snakemake and Slurm
#   validation   pose matrices, populations and real people's scans
# A new test is a unit test unless its name matches a filter below.
set(CRANIO_VALIDATION_TESTS
  "AutoFrame.*:AtlasSpread.*:FlatnessProfiles.*:*TenPoses:CtFace.*:FrameMetrics.*:SliceSpacing.AReal*:Atlas.RecoversAKnownMean*")
set(CRANIO_INTEGRATION_TESTS
  "Cli*:RecordedConfig.*:SettingsReach.*:Pacs.*:Workflow.*:Ingest.*:Privacy.*:StoreDurability.*:AtlasStore.*:Reliability.*:EnvironmentErrors.*:FailFast.*:FuzzTargets.*:MeshCommands.*:Units.*:StoreFace.Keep*:*Chromium*:HtmlReport.FileNames*:Textures.*:GrowthReference.Compare*:LandmarkFrame.*Take*:CompareQuality.CompareRefuses*:AtlasQuality.AtlasAdd*:OpenSurfaces.*:CtSurface.*:CtSurfaceBadInput.*:SliceSpacing.*")
foreach(layer unit integration validation)
  if(layer STREQUAL "validation")
    set(filter "${CRANIO_VALIDATION_TESTS}")
  elseif(layer STREQUAL "integration")
    set(filter "${CRANIO_INTEGRATION_TESTS}-${CRANIO_VALIDATION_TESTS}")
  else()
    set(filter "*-${CRANIO_INTEGRATION_TESTS}:${CRANIO_VALIDATION_TESTS}")
  endif()
  gtest_discover_tests(cranio_tests TEST_FILTER "${filter}" DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT ${CRANIO_TEST_TIMEOUT} LABELS ${layer} ENVIRONMENT "OMP_WAIT_POLICY=passive"
    SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endforeach()
# Validation on real people's scans (docs/comparison.md, "Calibration on
# real scans"): its own executable and ctest label, run by .ci/run.
add_executable(cranio_validation test_main.cpp validation/real_scans.cpp validation/real_heads_frame.cpp
  validation/real_heads_face_cut.cpp)
target_link_libraries(cranio_validation PRIVATE cranio_core cranio_synth cranio_pipeline cranio_app_lib cranio_atlas cranio_compare cranio_surface GTest::gtest)
target_compile_definitions(cranio_validation PRIVATE
  CRANIO_SHARED_DATA_DIR="${CRANIO_SHARED_DATA_DIR}"
  CRANIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CRANIO_BINARY="$<TARGET_FILE:cranio>"
  CRANIO_FUZZ_DIR="$<TARGET_FILE_DIR:fuzz_mesh_readers>")
add_dependencies(cranio_validation cranio)
cranio_target(cranio_validation)
gtest_discover_tests(cranio_validation DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${CRANIO_TEST_TIMEOUT} LABELS validation
  ENVIRONMENT "OMP_WAIT_POLICY=passive" SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
# Source checks: no stage builds options of its own (scripts/check_nested_options).
add_test(NAME Source.EveryStageTakesItsOptionsFromTheTree COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_nested_options)
set_tests_properties(Source.EveryStageTakesItsOptionsFromTheTree PROPERTIES LABELS unit)
