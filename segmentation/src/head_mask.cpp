// Head mask: the thesis's DoubleThreshold and Closing (section 4.2.1), plus
// the removal of the table and noise by component selection.
//
// Closing is done with two exact distance transforms in a metric where the
// structuring ellipsoid is the unit ball: dilation keeps voxels within
// distance 1 of the mask, erosion keeps voxels farther than 1 from what the
// dilation left out. On a binary mask this equals greyscale closing with the
// ellipsoid (DeVIDE's module) and costs O(voxels) whatever the radius.
#include <cranio/core/error.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "segmentation_internal.h"

namespace cranio {
namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Volume crop(const Volume& in, const std::array<int, 3>& lo, const std::array<int, 3>& hi) {
  Volume out;
  out.spacing = in.spacing;
  out.direction = in.direction;
  out.size = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
  out.origin = in.point(Eigen::Vector3d(lo[0], lo[1], lo[2]));
  out.voxels.resize(out.num_voxels());
  for (int k = 0; k < out.size[2]; ++k)
    for (int j = 0; j < out.size[1]; ++j) {
      const float* src = &in.voxels[in.index(lo[0], lo[1] + j, lo[2] + k)];
      std::copy(src, src + out.size[0], &out.voxels[out.index(0, j, k)]);
    }
  return out;
}

// The thresholds in the volume's units (stored values mapped through the
// rescale; Otsu for volumes not in HU when allowed), checked.
void resolve_thresholds(const VolumeRead& read, const HeadMaskOptions& o, const ErrorContext& ctx,
                        const std::string& range, HeadMask& out) {
  if (o.units == ThresholdUnits::Stored) {
    out.lower = o.lower * read.rescale_slope + read.rescale_intercept;
    out.upper = o.upper * read.rescale_slope + read.rescale_intercept;
  } else {
    out.lower = o.lower;
    out.upper = o.upper;
  }
  if (!(out.lower < out.upper)) throw InputError("lower threshold must be below the upper one", ctx);
  out.threshold_method = "fixed";
  const bool not_hu = o.units == ThresholdUnits::Hu && !read.values_are_hu && read.value_min > out.lower;
  if (not_hu && o.otsu_when_not_hu) {
    out.lower = otsu_threshold(read.volume.voxels);
    out.upper = std::max(out.upper, static_cast<double>(read.value_max));
    out.threshold_method = "otsu";
  }
  if (o.units == ThresholdUnits::Hu && !read.values_are_hu && read.value_min > out.lower)
    throw InputError(range + ", all above the lower threshold " + std::to_string(out.lower) +
                         " HU: the volume is not in Hounsfield units (air would be about -1000)",
                     ctx, "give thresholds in the volume's own units, e.g. --threshold 250 when air is 0 and skin 500");
}

// The double threshold; refuses thresholds that select nothing or nearly all.
std::vector<std::uint8_t> threshold(const Volume& v, const HeadMaskOptions& o, const ErrorContext& ctx,
                                    const std::string& range, HeadMask& out) {
  std::vector<std::uint8_t> mask(v.num_voxels());
  long long n_in = 0;
#pragma omp parallel for reduction(+ : n_in) schedule(static)
  for (long i = 0; i < static_cast<long>(mask.size()); ++i) {
    const float x = v.voxels[static_cast<std::size_t>(i)];
    const bool in = x >= out.lower && x <= out.upper;
    mask[static_cast<std::size_t>(i)] = in ? 1 : 0;
    n_in += in ? 1 : 0;
  }
  out.voxels_thresholded = n_in;
  if (n_in == 0)
    throw InputError(range + ": no voxel lies within the thresholds [" + std::to_string(out.lower) + ", " +
                         std::to_string(out.upper) + "]",
                     ctx, "check the thresholds and their units ([segmentation] units)");
  if (static_cast<double>(n_in) > o.max_selected_fraction * static_cast<double>(mask.size()))
    throw InputError(
        range + ": the thresholds select " +
            std::to_string(static_cast<int>(100.0 * static_cast<double>(n_in) / static_cast<double>(mask.size()))) +
            "% of the volume, so no head boundary is left",
        ctx, "raise the lower threshold to between air and skin in the volume's units");
  return mask;
}

// Crops volume and mask to the kept voxels plus a margin that holds the
// closing; fills out.volume, out.mask and out.crop_offset.
void crop_to_mask(const Volume& v, const std::vector<std::uint8_t>& mask, const HeadMaskOptions& o, HeadMask& out) {
  std::array<int, 3> lo{v.size[0], v.size[1], v.size[2]}, hi{0, 0, 0};
  for (int k = 0; k < v.size[2]; ++k)
    for (int j = 0; j < v.size[1]; ++j)
      for (int i = 0; i < v.size[0]; ++i)
        if (mask[v.index(i, j, k)]) {
          lo = {std::min(lo[0], i), std::min(lo[1], j), std::min(lo[2], k)};
          hi = {std::max(hi[0], i + 1), std::max(hi[1], j + 1), std::max(hi[2], k + 1)};
        }
  for (int d = 0; d < 3; ++d) {
    const auto u = static_cast<std::size_t>(d);
    const double margin_mm = std::max(o.crop_margin_mm, o.closing_radii_mm[u] * o.crop_margin_closing_radii + 1.0);
    const int m = static_cast<int>(std::ceil(margin_mm / v.spacing[d])) + 1;
    lo[u] = std::max(0, lo[u] - m);
    hi[u] = std::min(v.size[u], hi[u] + m);
  }
  out.crop_offset = lo;
  out.volume = crop(v, lo, hi);
  const Volume& c = out.volume;
  out.mask.resize(c.num_voxels());
  for (int k = 0; k < c.size[2]; ++k)
    for (int j = 0; j < c.size[1]; ++j)
      for (int i = 0; i < c.size[0]; ++i) out.mask[c.index(i, j, k)] = mask[v.index(lo[0] + i, lo[1] + j, lo[2] + k)];
}

// Morphological closing by an ellipsoid of the given semi-axes (mm), as a
// dilation and an erosion through two exact distance transforms.
void close_mask(const Volume& c, const std::vector<double>& radii_mm, std::vector<std::uint8_t>& mask) {
  using segmentation_detail::squared_distance_transform;
  if (*std::min_element(radii_mm.begin(), radii_mm.end()) <= 0.0) return;
  std::array<double, 3> w{};
  for (int d = 0; d < 3; ++d)
    w[static_cast<std::size_t>(d)] = std::pow(c.spacing[d] / radii_mm[static_cast<std::size_t>(d)], 2);
  std::vector<std::uint8_t> outside(mask.size());
  {
    // Scoped: the dilation's distances go before the erosion's are made, so
    // that one volume of floats is held at a time (a fifth of the peak).
    const std::vector<float> to_mask = squared_distance_transform(mask, c.size, w, 1.0f);
    for (std::size_t i = 0; i < outside.size(); ++i) outside[i] = to_mask[i] <= 1.0f ? 0 : 1;  // not dilated
  }
  const std::vector<float> to_outside = squared_distance_transform(outside, c.size, w, 1.0f);
  for (std::size_t i = 0; i < outside.size(); ++i) mask[i] = to_outside[i] > 1.0f ? 1 : 0;
}

}  // namespace

HeadMask head_mask(const VolumeRead& read, const HeadMaskOptions& o) {
  const Volume& v = read.volume;
  const ErrorContext ctx("", read.series.uid, "[segmentation]");
  if (v.num_voxels() == 0) throw InputError("empty volume", ctx);
  if (o.closing_radii_mm.size() != 3 || *std::min_element(o.closing_radii_mm.begin(), o.closing_radii_mm.end()) < 0.0)
    throw InputError("closing_radii_mm must be three numbers >= 0",
                     ErrorContext("", "", "[segmentation] closing_radii_mm"));
  HeadMask out;
  std::ostringstream range_text;
  range_text << "values range " << read.value_min << " .. " << read.value_max;
  const std::string range = range_text.str();
  resolve_thresholds(read, o, ctx, range, out);

  auto t0 = std::chrono::steady_clock::now();
  std::vector<std::uint8_t> mask = threshold(v, o, ctx, range, out);
  out.seconds_threshold = since(t0);

  t0 = std::chrono::steady_clock::now();
  const auto cs =
      segmentation_detail::keep_components(mask, v.size, o.keep_largest_component, o.min_component_fraction);
  out.components_found = cs.components;
  out.components_removed = cs.removed;
  out.voxels_removed = cs.removed_voxels;
  out.seconds_components = since(t0);
  const double kept_share =
      static_cast<double>(out.voxels_thresholded - cs.removed_voxels) / static_cast<double>(mask.size());
  if (kept_share > o.max_head_fraction)
    throw InputError(range + ": the head mask fills " + std::to_string(static_cast<int>(100.0 * kept_share)) +
                         "% of the field of view, so the lower threshold " + std::to_string(out.lower) +
                         " is at or below this volume's air",
                     ctx,
                     "raise the lower threshold between air and skin (the thesis preset's 1.0 is a stored value for "
                     "scanners that store air as 0)");
  crop_to_mask(v, mask, o, out);
  mask.clear();
  mask.shrink_to_fit();

  t0 = std::chrono::steady_clock::now();
  const Volume& c = out.volume;
  out.closing_radii_voxels.resize(3);
  for (int d = 0; d < 3; ++d)
    out.closing_radii_voxels[static_cast<std::size_t>(d)] =
        o.closing_radii_mm[static_cast<std::size_t>(d)] / c.spacing[d];
  long long before = 0;
  for (auto b : out.mask) before += b;
  close_mask(c, o.closing_radii_mm, out.mask);
  out.seconds_closing = since(t0);
  t0 = std::chrono::steady_clock::now();
  if (o.fill_cavities) segmentation_detail::fill_enclosed_background(out.mask, c.size);
  out.seconds_fill = since(t0);
  long long after = 0;
  for (auto b : out.mask) after += b;
  out.voxels_in_mask = after;
  out.voxels_filled = after - before;
  return out;
}

}  // namespace cranio
