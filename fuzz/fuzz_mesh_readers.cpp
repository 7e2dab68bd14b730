// Every mesh reader (PLY ascii and binary, OBJ, STL, OFF, legacy VTK, VTP):
// the first byte picks the format, the rest is the file. A reader may only
// return a mesh or throw cranio's typed errors; what it returns must then
// survive mesh_info and writing.
#include <cranio/core/error.h>
#include <cranio/core/mesh_info.h>
#include <cranio/io/mesh_io.h>

#include <array>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cranio::set_vtk_warnings(false);  // the app does the same at start
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static constexpr std::array<const char*, 6> kExtensions{".ply", ".obj", ".stl", ".off", ".vtk", ".vtp"};
  if (size < 1) return 0;
  const auto dir = cranio::fuzz::scratch_dir();
  const auto in = cranio::fuzz::write_scratch(dir / (std::string("in") + kExtensions[data[0] % kExtensions.size()]),
                                              data + 1, size - 1);
  try {
    const cranio::Mesh m = cranio::read_mesh(in);
    (void)cranio::mesh_info(m);
    cranio::write_mesh(m, dir / "out.ply");
  } catch (const cranio::Error&) {
    // a typed error is the expected outcome for bad input
  }
  return 0;
}
