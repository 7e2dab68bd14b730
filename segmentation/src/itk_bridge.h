// The ITK side of the segmentation stage, in plain types only: ITK bundles
// its own Eigen 3.3, which must not meet Eigen 3.4 in one translation unit,
// so the files that include ITK headers never include Eigen (or any cranio
// header that does).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace cranio::segmentation_detail {

struct PlainVolume {
  std::array<int, 3> size{0, 0, 0};
  std::array<double, 3> spacing{1, 1, 1};
  std::array<double, 3> origin{0, 0, 0};
  std::array<double, 9> direction{1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major, columns are the axes
  std::vector<float> voxels;
};

// NIfTI / NRRD / MetaImage through ITK. Throws InputError.
PlainVolume itk_read_volume_file(const std::string& path);

struct ComponentStats {
  int components = 0;
  int removed = 0;
  long long removed_voxels = 0;
};

// Face-connected components of `mask` (ITK). Keeps the largest, or with
// largest_only false every component with at least min_fraction of the
// foreground.
ComponentStats keep_components(std::vector<std::uint8_t>& mask, const std::array<int, 3>& size, bool largest_only,
                               double min_fraction);

// Sets to 1 every background region that does not touch the grid border
// (closed cavities). Returns the voxels filled.
long long fill_enclosed_background(std::vector<std::uint8_t>& mask, const std::array<int, 3>& size);

}  // namespace cranio::segmentation_detail
