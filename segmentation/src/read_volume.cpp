// read_volume: dispatches a path to the DICOM or the volume-file reader.
#include <cranio/core/error.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "segmentation_internal.h"

namespace cranio {
namespace {

VolumeRead from_file(const std::string& path) {
  const auto t0 = std::chrono::steady_clock::now();
  segmentation_detail::PlainVolume p = segmentation_detail::itk_read_volume_file(path);
  VolumeRead out;
  out.source = "file";
  Volume& v = out.volume;
  v.size = p.size;
  for (int d = 0; d < 3; ++d) {
    v.spacing[d] = p.spacing[static_cast<std::size_t>(d)];
    v.origin[d] = p.origin[static_cast<std::size_t>(d)];
    for (int e = 0; e < 3; ++e) v.direction(d, e) = p.direction[static_cast<std::size_t>(3 * d + e)];
  }
  v.voxels = std::move(p.voxels);
  if (v.num_voxels() == 0) throw InputError("the volume is empty", ErrorContext(path));
  if (v.spacing.minCoeff() <= 0.0) throw InputError("non-positive voxel spacing", ErrorContext(path, "", "spacing"));
  for (float x : v.voxels)
    if (!std::isfinite(x)) throw InputError("the volume holds NaN or infinite values", ErrorContext(path));
  const auto [lo, hi] = std::minmax_element(v.voxels.begin(), v.voxels.end());
  out.value_min = *lo;
  out.value_max = *hi;
  out.slice_spacing.min_mm = out.slice_spacing.max_mm = out.slice_spacing.grid_mm = v.spacing[2];
  out.slice_spacing.source_slices = v.size[2];
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace

VolumeRead read_volume(const std::string& path, const ReadOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError("no such file or folder", ErrorContext(path));
  if (fs::is_directory(path, ec)) return segmentation_detail::read_dicom(path, true, options);
  std::string name = fs::path(path).filename().string();
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* ext : {".nii", ".nii.gz", ".nrrd", ".nhdr", ".mha", ".mhd"})
    if (name.ends_with(ext)) return from_file(path);
  return segmentation_detail::read_dicom(path, false, options);
}

}  // namespace cranio
