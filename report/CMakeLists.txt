# cranio_report: pictures of comparison results (VTK private): histogram heat
# maps without a display, surface renderings offscreen through X (xvfb-run).
add_library(cranio_report src/histogram_png.cpp src/html_report.cpp src/render_views.cpp src/x_display.cpp)
add_library(cranio::report ALIAS cranio_report)
target_include_directories(cranio_report PUBLIC include PRIVATE src)
target_link_libraries(cranio_report PUBLIC cranio_compare
  PRIVATE X11::X11 VTK::CommonCore VTK::CommonDataModel VTK::IOImage VTK::FiltersCore VTK::RenderingCore
          VTK::RenderingOpenGL2 VTK::RenderingAnnotation VTK::RenderingFreeType VTK::InteractionStyle)
vtk_module_autoinit(TARGETS cranio_report MODULES VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::InteractionStyle)
cranio_target(cranio_report)
