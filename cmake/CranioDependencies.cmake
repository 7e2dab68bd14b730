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
find_package(ZLIB REQUIRED)  # string arrays of .vtp files are inflated before VTK reads them

# VTK 9.1: polydata and image I/O and mesh filters; nothing renders through
# VTK (the pictures come from the report's viewer in headless Chromium).
# FiltersSources must be named explicitly or the link misses a DSO.
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel
  IOXML IOLegacy IOGeometry IOImage FiltersCore FiltersGeneral FiltersSources FiltersModeling)

# DCMTK 3.6.7: DICOM parsing and the JPEG, JPEG-LS and RLE codecs.
find_package(DCMTK REQUIRED CONFIG)

# ITK 5.2: found once with every module used. ITK_USE_FILE is not included:
# it would put ITK's bundled Eigen ahead of Eigen 3.4 for every target. The
# include folders go to the one target that uses ITK, which registers its
# image IO factories (NIfTI, NRRD, MetaImage) itself.
find_package(ITK 5.2 REQUIRED COMPONENTS
  ITKCommon ITKIOImageBase ITKIONIFTI ITKIONRRD ITKIOMeta ITKConnectedComponents ITKImageGrid)
set(CRANIO_ITK_INCLUDE_DIRS ${ITK_INCLUDE_DIRS})
list(FILTER CRANIO_ITK_INCLUDE_DIRS EXCLUDE REGEX "itkeigen")

# Surface stage: mesh repair (CGAL, header-only), decimation (meshoptimizer),
# ray casting for the outer shell (Embree 3).
find_package(CGAL 5.5 REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(embree 3.13 REQUIRED)

# Atlas store catalog.
find_package(SQLite3 REQUIRED)

if(CRANIO_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(CRANIO_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
