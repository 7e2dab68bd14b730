# All third-party dependencies are found here, once. Stage folders link the
# imported targets PRIVATE so that no heavy library reaches a public header.
# Every package is a Debian 12 package; scripts/bootstrap installs them.

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nanoflann 1.4 REQUIRED)

# VTK 9.1: polydata I/O now; flying edges and offscreen rendering later.
# FiltersSources must be named explicitly or the link misses a DSO.
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel
  IOXML IOLegacy IOGeometry IOImage FiltersCore FiltersGeneral FiltersSources)

if(CRANIO_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(CRANIO_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
