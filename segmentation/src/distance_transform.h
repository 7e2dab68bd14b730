// Private: the exact squared Euclidean distance transform of the head mask's
// closing (head_mask.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

namespace cranio::segmentation_detail {

// Squared Euclidean distance transform (Felzenszwalb & Huttenlocher 2012),
// exact, linear time, separable. `sites[i]` != 0 marks the points distances
// are measured to; `weights` are the squared lengths of one voxel step along
// i, j, k (use (spacing / radius)^2 to make an ellipsoid a unit ball).
// Voxels outside the grid are not sites. Returns +inf where no site lies
// within squared distance max2 (the closing needs only d <= 1; larger values
// are dropped after each axis, which is exact since later axes only add).
std::vector<float> squared_distance_transform(const std::vector<std::uint8_t>& sites, const std::array<int, 3>& size,
                                              const std::array<double, 3>& weights,
                                              float max2 = std::numeric_limits<float>::infinity());

}  // namespace cranio::segmentation_detail
