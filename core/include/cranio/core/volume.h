// A scalar image volume in DICOM patient coordinates (LPS, mm).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

namespace cranio {

// Voxel (i, j, k) sits at  origin + direction * diag(spacing) * (i, j, k)^T,
// in LPS mm. `direction` columns are the unit directions of the i, j and k
// axes. Voxels are stored with i fastest: index = i + size[0] * (j + size[1] * k).
// For CT the values are Hounsfield units.
struct Volume {
  std::array<int, 3> size{0, 0, 0};
  Eigen::Vector3d spacing = Eigen::Vector3d::Ones();  // mm
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();   // mm, LPS
  Eigen::Matrix3d direction = Eigen::Matrix3d::Identity();
  std::vector<float> voxels;

  [[nodiscard]] std::size_t num_voxels() const {
    return static_cast<std::size_t>(size[0]) * static_cast<std::size_t>(size[1]) * static_cast<std::size_t>(size[2]);
  }
  [[nodiscard]] std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(size[0]) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(size[1]) * static_cast<std::size_t>(k));
  }
  // Continuous index -> LPS position in mm.
  [[nodiscard]] Eigen::Vector3d point(const Eigen::Vector3d& ijk) const {
    return origin + direction * spacing.cwiseProduct(ijk);
  }
  [[nodiscard]] float at(int i, int j, int k) const { return voxels[index(i, j, k)]; }
  [[nodiscard]] float& at(int i, int j, int k) { return voxels[index(i, j, k)]; }
};

}  // namespace cranio
