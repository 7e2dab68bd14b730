// The landmark readers (3D Slicer .mrk.json, .fcsv, CSV name,x,y,z, labelled
// VTP point sets): the first byte picks the format, the rest is the file.
#include <cranio/core/error.h>
#include <cranio/io/landmark_io.h>
#include <cranio/io/mesh_io.h>

#include <array>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cranio::set_vtk_warnings(false);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static constexpr std::array<const char*, 4> kExtensions{".mrk.json", ".fcsv", ".csv", ".vtp"};
  if (size < 1) return 0;
  const auto in = cranio::fuzz::write_scratch(
      cranio::fuzz::scratch_dir() / (std::string("in") + kExtensions[data[0] % kExtensions.size()]), data + 1,
      size - 1);
  try {
    const cranio::LandmarkSet set = cranio::read_landmarks(in);
    for (const auto& p : set.points) (void)cranio::normalised_landmark_name(p.name);
  } catch (const cranio::Error&) {
  }
  return 0;
}
