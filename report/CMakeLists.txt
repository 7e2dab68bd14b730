# cranio_report: pictures of comparison results (VTK private).
add_library(cranio_report src/histogram_png.cpp)
add_library(cranio::report ALIAS cranio_report)
target_include_directories(cranio_report PUBLIC include PRIVATE src)
target_link_libraries(cranio_report PUBLIC cranio_compare PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOImage)
cranio_target(cranio_report)
