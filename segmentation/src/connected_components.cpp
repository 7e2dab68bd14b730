// Connected components through ITK: the only ITK image-filter templates of
// the stage live in this file (builds run on 2 cores).
#include <itkConnectedComponentImageFilter.h>
#include <itkImportImageFilter.h>
#include <itkRelabelComponentImageFilter.h>

#include "itk_bridge.h"

namespace cranio::segmentation_detail {
namespace {

using MaskImage = itk::Image<std::uint8_t, 3>;
using LabelImage = itk::Image<std::uint32_t, 3>;

// Labels sorted by size (1 = largest); the buffer is ITK-owned.
LabelImage::Pointer label(std::vector<std::uint8_t>& mask, const std::array<int, 3>& size,
                          std::vector<itk::SizeValueType>& sizes) {
  auto import = itk::ImportImageFilter<std::uint8_t, 3>::New();
  itk::ImportImageFilter<std::uint8_t, 3>::SizeType sz;
  for (unsigned d = 0; d < 3; ++d) sz[d] = static_cast<itk::SizeValueType>(size[d]);
  itk::ImportImageFilter<std::uint8_t, 3>::RegionType region;
  region.SetSize(sz);
  import->SetRegion(region);
  import->SetImportPointer(mask.data(), mask.size(), false);
  auto cc = itk::ConnectedComponentImageFilter<MaskImage, LabelImage>::New();
  cc->SetInput(import->GetOutput());
  cc->FullyConnectedOff();
  auto relabel = itk::RelabelComponentImageFilter<LabelImage, LabelImage>::New();
  relabel->SetInput(cc->GetOutput());
  relabel->InPlaceOn();  // relabels the labeller's buffer: one label volume held, not two
  relabel->Update();
  sizes.assign(relabel->GetSizeOfObjectsInPixels().begin(), relabel->GetSizeOfObjectsInPixels().end());
  LabelImage::Pointer out = relabel->GetOutput();
  out->DisconnectPipeline();
  return out;
}

}  // namespace

ComponentStats keep_components(std::vector<std::uint8_t>& mask, const std::array<int, 3>& size, bool largest_only,
                               double min_fraction) {
  std::vector<itk::SizeValueType> sizes;
  LabelImage::Pointer labels = label(mask, size, sizes);
  ComponentStats stats;
  stats.components = static_cast<int>(sizes.size());
  long long total = 0;
  for (auto s : sizes) total += static_cast<long long>(s);
  std::uint32_t keep_up_to = 0;  // labels 1..keep_up_to survive
  if (largest_only) {
    keep_up_to = sizes.empty() ? 0 : 1;
  } else {
    for (std::size_t i = 0; i < sizes.size(); ++i)
      if (static_cast<double>(sizes[i]) >= min_fraction * static_cast<double>(total))
        keep_up_to = static_cast<std::uint32_t>(i + 1);
  }
  const std::uint32_t* lab = labels->GetBufferPointer();
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (mask[i] && lab[i] > keep_up_to) {
      mask[i] = 0;
      ++stats.removed_voxels;
    }
  }
  stats.removed = stats.components - static_cast<int>(keep_up_to);
  return stats;
}

long long fill_enclosed_background(std::vector<std::uint8_t>& mask, const std::array<int, 3>& size) {
  std::vector<std::uint8_t> background(mask.size());
  for (std::size_t i = 0; i < mask.size(); ++i) background[i] = mask[i] ? 0 : 1;
  std::vector<itk::SizeValueType> sizes;
  LabelImage::Pointer labels = label(background, size, sizes);
  const std::uint32_t* lab = labels->GetBufferPointer();
  std::vector<char> touches(sizes.size() + 1, 0);
  const int nx = size[0], ny = size[1], nz = size[2];
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (i != 0 && j != 0 && k != 0 && i != nx - 1 && j != ny - 1 && k != nz - 1) continue;
        const std::size_t idx =
            static_cast<std::size_t>(i) +
            static_cast<std::size_t>(nx) *
                (static_cast<std::size_t>(j) + static_cast<std::size_t>(ny) * static_cast<std::size_t>(k));
        touches[lab[idx]] = 1;
      }
  long long filled = 0;
  for (std::size_t i = 0; i < mask.size(); ++i)
    if (!mask[i] && lab[i] != 0 && !touches[lab[i]]) {
      mask[i] = 1;
      ++filled;
    }
  return filled;
}

}  // namespace cranio::segmentation_detail
