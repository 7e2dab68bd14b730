# cranio_report: pictures and pages of comparison results (VTK private, for
# PNG files; DCMTK private, for the results as DICOM objects): histogram heat maps, SVG plots, the self-contained HTML report
# with its three.js viewer, and, through headless Chromium, the still
# pictures of the surfaces (drawn by that viewer) and the PDF.
#
# The viewer is bundled from report/web (three.js from npm, installed by
# scripts/bootstrap with `npm ci`) by esbuild at build time and compiled in:
# neither the binary nor the page fetches anything at run time.
set(CRANIO_WEB ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(CRANIO_ESBUILD ${CRANIO_WEB}/node_modules/.bin/esbuild)
if(NOT EXISTS ${CRANIO_ESBUILD} OR NOT EXISTS ${CRANIO_WEB}/node_modules/three/package.json)
  message(FATAL_ERROR "report/web/node_modules is missing (three.js, esbuild): run `npm ci --prefix report/web`, "
                      "or `bash scripts/bootstrap build`, which does")
endif()
set(CRANIO_BUNDLE ${CMAKE_CURRENT_BINARY_DIR}/viewer_bundle.js)
add_custom_command(
  OUTPUT ${CRANIO_BUNDLE}
  COMMAND ${CRANIO_ESBUILD} ${CRANIO_WEB}/src/viewer.js --bundle --minify --format=iife --target=es2020
          --log-level=warning --outfile=${CRANIO_BUNDLE}
  DEPENDS ${CRANIO_WEB}/src/viewer.js ${CRANIO_WEB}/package-lock.json
  COMMENT "Bundling the report's 3D viewer (three.js)")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/viewer_script.cpp
  COMMAND ${CMAKE_COMMAND} -DIN=${CRANIO_BUNDLE} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/viewer_script.cpp
          -DNAME=kViewerScript -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  DEPENDS ${CRANIO_BUNDLE} ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake)

add_library(cranio_report
  src/chromium_pdf.cpp src/dicom_modules.cpp src/dicom_pdf.cpp src/dicom_results.cpp src/dicom_sr.cpp
  src/histogram_png.cpp src/histogram_svg.cpp src/html_report.cpp src/html_text.cpp
  src/line_chart_svg.cpp src/palette.cpp src/photo_image.cpp src/png_file.cpp src/render_views.cpp src/viewer_data.cpp src/chromium.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/viewer_script.cpp)
add_library(cranio::report ALIAS cranio_report)
target_include_directories(cranio_report PUBLIC include PRIVATE src)
target_link_libraries(cranio_report PUBLIC cranio_compare
  PRIVATE cranio_surface nlohmann_json::nlohmann_json VTK::CommonCore VTK::CommonDataModel VTK::IOImage
  DCMTK::dcmsr DCMTK::dcmdata DCMTK::oflog DCMTK::ofstd)
cranio_target(cranio_report)
