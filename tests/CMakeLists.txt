# Unit, integration and validation tests. Every TEST is one ctest test
# (gtest_discover_tests).
include(GoogleTest)

# Helpers every binary shares (scratch folders, running the CLI, shared
# data) and the CT cases several stages' tests build.
add_library(cranio_test_support STATIC test_support.cpp)
target_link_libraries(cranio_test_support PUBLIC cranio_core GTest::gtest)
target_compile_definitions(cranio_test_support PUBLIC
  CRANIO_SHARED_DATA_DIR="${CRANIO_SHARED_DATA_DIR}"
  CRANIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CRANIO_BINARY="$<TARGET_FILE:cranio>"
  CRANIO_FUZZ_DIR="$<TARGET_FILE_DIR:fuzz_mesh_readers>")
cranio_target(cranio_test_support)
add_library(cranio_test_ct_cases STATIC ct_cases.cpp)
target_link_libraries(cranio_test_ct_cases PUBLIC cranio_test_support cranio_segmentation cranio_surface cranio_synth)
cranio_target(cranio_test_ct_cases)

# One test binary per stage, plus the pipeline, CLI and validation binaries.
# cranio_test_binary(NAME [DICOM] SOURCES ... LIBS ...): DICOM binaries start
# with DCMTK's log off, as the app does.
function(cranio_test_binary name)
  cmake_parse_arguments(T "DICOM" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} test_main.cpp ${T_SOURCES})
  target_link_libraries(${name} PRIVATE cranio_test_support ${T_LIBS})
  if(T_DICOM)
    target_compile_definitions(${name} PRIVATE CRANIO_TEST_DICOM)
    target_link_libraries(${name} PRIVATE cranio_segmentation)
  endif()
  # The CLI tests run the cranio binary and the fuzz replays.
  add_dependencies(${name} cranio fuzz_mesh_readers fuzz_landmarks fuzz_config fuzz_dicom_series)
  cranio_target(${name})
  set(CRANIO_TEST_BINARIES ${CRANIO_TEST_BINARIES} ${name} PARENT_SCOPE)
endfunction()

cranio_test_binary(cranio_core_tests SOURCES test_parallel_for.cpp test_mesh_info.cpp
  LIBS cranio_core cranio_io cranio_synth)
cranio_test_binary(cranio_io_tests SOURCES test_mesh_io.cpp test_mesh_io_errors.cpp test_obj_texture.cpp
  LIBS cranio_io cranio_synth VTK::IOImage VTK::CommonDataModel)
cranio_test_binary(cranio_synth_tests SOURCES test_synth.cpp LIBS cranio_synth cranio_surface)
cranio_test_binary(cranio_segmentation_tests DICOM SOURCES test_segmentation.cpp test_series_selection.cpp
  LIBS cranio_segmentation)
cranio_test_binary(cranio_surface_tests SOURCES test_surface_ops.cpp test_features.cpp test_parallel_sort.cpp
  LIBS cranio_surface cranio_test_ct_cases)
cranio_test_binary(cranio_registration_tests SOURCES test_registration.cpp test_mirror_symmetry.cpp
  LIBS cranio_registration cranio_pipeline)
cranio_test_binary(cranio_atlas_tests DICOM SOURCES test_atlas.cpp test_atlas_quality.cpp test_atlas_spread.cpp
  test_store_durability.cpp test_store_face.cpp
  LIBS cranio_atlas cranio_test_ct_cases SQLite::SQLite3)
cranio_test_binary(cranio_compare_tests DICOM SOURCES test_compare.cpp test_compare_quality.cpp test_auto_frame.cpp
  test_landmark_frame.cpp test_clinical_standards.cpp test_growth_reference.cpp test_frame_metrics.cpp
  test_flatness_profiles.cpp test_ct_face.cpp
  LIBS cranio_compare cranio_pipeline cranio_test_ct_cases)
cranio_test_binary(cranio_report_tests SOURCES test_report.cpp test_html_report.cpp
  LIBS cranio_report cranio_io cranio_synth VTK::IOImage VTK::CommonDataModel)
cranio_test_binary(cranio_pipeline_tests DICOM SOURCES test_config.cpp test_pipeline.cpp test_privacy.cpp
  test_settings_reach.cpp test_ingest.cpp test_pacs.cpp test_pacs_tls.cpp test_pki.cpp orthanc_server.cpp test_reliability.cpp test_real_files.cpp
  test_ct_surface.cpp test_mesh_tools.cpp test_findings.cpp test_dicom_results.cpp
  LIBS cranio_pipeline cranio_test_ct_cases SQLite::SQLite3 DCMTK::dcmsr DCMTK::dcmdata)
cranio_test_binary(cranio_cli_tests DICOM SOURCES test_cli.cpp test_recorded_config.cpp test_environment_errors.cpp
  test_fuzz_targets.cpp test_workflow.cpp test_follow_up.cpp test_member_ranges.cpp
  LIBS cranio_pipeline SQLite::SQLite3)
# White-box tests of registration internals (the E-step's radius grid), of
# the mask's distance transform and of the mesh stages' parallel sort.
target_include_directories(cranio_registration_tests PRIVATE ${PROJECT_SOURCE_DIR}/registration/src)
target_include_directories(cranio_segmentation_tests PRIVATE ${PROJECT_SOURCE_DIR}/segmentation/src)
target_include_directories(cranio_surface_tests PRIVATE ${PROJECT_SOURCE_DIR}/surface/src)
target_link_libraries(cranio_surface_tests PRIVATE OpenMP::OpenMP_CXX)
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
  "Cli*:RecordedConfig.*:SettingsReach.*:Pacs.*:PacsTls.*:Workflow.*:Ingest.*:Privacy.*:StoreDurability.*:AtlasStore.*:Reliability.*:EnvironmentErrors.*:FailFast.*:FuzzTargets.*:MeshCommands.*:Units.*:StoreFace.Keep*:*Chromium*:HtmlReport.FileNames*:Textures.*:GrowthReference.Compare*:LandmarkFrame.*Take*:CompareQuality.CompareRefuses*:AtlasQuality.AtlasAdd*:OpenSurfaces.*:CtSurface.*:CtSurfaceBadInput.*:SliceSpacing.*")
foreach(layer unit integration validation)
  if(layer STREQUAL "validation")
    set(filter "${CRANIO_VALIDATION_TESTS}")
  elseif(layer STREQUAL "integration")
    set(filter "${CRANIO_INTEGRATION_TESTS}-${CRANIO_VALIDATION_TESTS}")
  else()
    set(filter "*-${CRANIO_INTEGRATION_TESTS}:${CRANIO_VALIDATION_TESTS}")
  endif()
  foreach(binary ${CRANIO_TEST_BINARIES})
    gtest_discover_tests(${binary} TEST_FILTER "${filter}" DISCOVERY_TIMEOUT 60
      PROPERTIES TIMEOUT ${CRANIO_TEST_TIMEOUT} LABELS ${layer} ENVIRONMENT "OMP_WAIT_POLICY=passive"
      SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
  endforeach()
endforeach()
# Validation on real people's scans (docs/comparison.md, "Calibration on
# real scans"): its own executable and ctest label, run by .ci/run.
add_executable(cranio_validation test_main.cpp validation/real_scans.cpp validation/real_heads_frame.cpp
  validation/real_heads_face_cut.cpp validation/real_heads_commands.cpp validation/real_heads_register.cpp)
target_compile_definitions(cranio_validation PRIVATE CRANIO_TEST_DICOM)
target_link_libraries(cranio_validation PRIVATE cranio_test_support cranio_pipeline)
add_dependencies(cranio_validation cranio)
cranio_target(cranio_validation)
gtest_discover_tests(cranio_validation DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${CRANIO_TEST_TIMEOUT} LABELS validation
  ENVIRONMENT "OMP_WAIT_POLICY=passive" SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
# Source checks: no stage builds options of its own (scripts/check_nested_options).
add_test(NAME Source.EveryStageTakesItsOptionsFromTheTree COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_nested_options)
set_tests_properties(Source.EveryStageTakesItsOptionsFromTheTree PROPERTIES LABELS unit)
# Layering: core links no VTK, public headers no heavy library, one test
# binary per stage (scripts/check_layering).
add_test(NAME Source.TheStagesKeepTheirLayers COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_layering)
set_tests_properties(Source.TheStagesKeepTheirLayers PROPERTIES LABELS unit)
# The README and docs/ describe the product: README under 12,000 bytes, no
# history lines (scripts/check_docs).
add_test(NAME Source.TheDocsDescribeTheProductNotItsHistory COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_docs)
set_tests_properties(Source.TheDocsDescribeTheProductNotItsHistory PROPERTIES LABELS unit)
# The soak (bench/soak.py, docs/reliability.md "Soak") for 2 minutes: an
# ingest killed with -9 and resumed, comparisons and atlas reports against
# the same store at once; then the store, the readers and the spool checked.
add_test(NAME Soak.TwoMinutesOfIngestKilledAndResumedBesideReaders
  COMMAND python3 ${PROJECT_SOURCE_DIR}/bench/soak.py --cranio $<TARGET_FILE:cranio>
    --work ${CMAKE_CURRENT_BINARY_DIR}/soak --minutes 2)
set_tests_properties(Soak.TwoMinutesOfIngestKilledAndResumedBesideReaders PROPERTIES LABELS integration TIMEOUT 900
  ENVIRONMENT "OMP_WAIT_POLICY=passive")
