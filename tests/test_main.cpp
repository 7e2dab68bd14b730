// The main of every test binary. Binaries that read DICOM (CRANIO_TEST_DICOM)
// start as the app does: DCMTK's own log off (the archive tests probe
// non-DICOM and broken files on purpose); cranio reports through errors.
#include <gtest/gtest.h>

#ifdef CRANIO_TEST_DICOM
#include <cranio/segmentation.h>
#endif

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
#ifdef CRANIO_TEST_DICOM
  cranio::set_dcmtk_logging(false);
#endif
  return RUN_ALL_TESTS();
}
