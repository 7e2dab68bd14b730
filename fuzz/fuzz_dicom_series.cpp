// DICOM header parsing and series assembly: the input is split into files
// (fuzz_support.h's marker), written as one folder, and read the way
// `cranio surface` and `cranio ingest` read folders: discovery, series
// choice, slice geometry, pixel decoding (uncompressed, JPEG lossless,
// JPEG-LS, RLE), and the archive index with the head-CT selection.
#include <cranio/core/error.h>
#include <cranio/segmentation.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cranio::set_dcmtk_logging(false);  // the app does the same at start
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  const fs::path dir = cranio::fuzz::scratch_dir() / "series";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto parts = cranio::fuzz::split_parts(data, size);
  if (parts.size() > 16) return 0;  // a series of a few slices is enough
  for (std::size_t i = 0; i < parts.size(); ++i)
    cranio::fuzz::write_scratch(dir / ("slice" + std::to_string(i) + ".dcm"),
                                reinterpret_cast<const std::uint8_t*>(parts[i].data()), parts[i].size());
  try {
    const cranio::ArchiveIndex index = cranio::index_archive({dir.string()});
    for (const auto& study : index.studies) (void)cranio::select_head_ct(study);
  } catch (const cranio::Error&) {
  }
  try {
    (void)cranio::read_volume(dir.string());
  } catch (const cranio::Error&) {
  }
  return 0;
}
