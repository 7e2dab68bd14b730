// Head-mask pieces against brute force and known shapes.
#include <gtest/gtest.h>

#include <cranio/core/error.h>
#include <cranio/segmentation.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "distance_transform.h"

namespace cranio {
namespace {

VolumeRead make_volume(int n, double spacing, float background) {
  VolumeRead r;
  r.volume.size = {n, n, n};
  r.volume.spacing = Eigen::Vector3d::Constant(spacing);
  r.volume.voxels.assign(r.volume.num_voxels(), background);
  r.values_are_hu = true;
  r.value_min = background;
  r.value_max = 1000;
  return r;
}

// The separable transform equals brute force on an anisotropic grid whose
// sizes are not multiples of the 16-line blocks: sparse sites plus a solid
// box (runs of zeros), unclamped and clamped.
TEST(DistanceTransform, EqualsBruteForceOnAnAnisotropicGrid) {
  const std::array<int, 3> size{21, 18, 35};
  const std::array<double, 3> w{0.49, 1.0, 2.25};
  const auto index = [&](int i, int j, int k) { return static_cast<std::size_t>(i + size[0] * (j + size[1] * k)); };
  std::vector<std::uint8_t> sites(static_cast<std::size_t>(size[0] * size[1] * size[2]), 0);
  std::mt19937 rng(5);
  std::vector<std::array<int, 3>> where;
  for (int i = 0; i < 12; ++i)
    where.push_back({static_cast<int>(rng() % 21), static_cast<int>(rng() % 18), static_cast<int>(rng() % 35)});
  for (int k = 20; k < 30; ++k)
    for (int j = 3; j < 12; ++j)
      for (int i = 5; i < 16; ++i) where.push_back({i, j, k});
  for (const auto& p : where) sites[index(p[0], p[1], p[2])] = 1;
  for (const float max2 : {std::numeric_limits<float>::infinity(), 1.5f}) {
    const std::vector<float> d = segmentation_detail::squared_distance_transform(sites, size, w, max2);
    double worst = 0.0;
    int wrong_clamp = 0;
    for (int k = 0; k < size[2]; ++k)
      for (int j = 0; j < size[1]; ++j)
        for (int i = 0; i < size[0]; ++i) {
          double best = 1e300;
          for (const auto& p : where)
            best = std::min(
                best, w[0] * (i - p[0]) * (i - p[0]) + w[1] * (j - p[1]) * (j - p[1]) + w[2] * (k - p[2]) * (k - p[2]));
          const float got = d[index(i, j, k)];
          if (best > max2 * (1 + 1e-6)) {
            wrong_clamp += std::isinf(got) ? 0 : 1;
          } else if (best < max2 * (1 - 1e-6)) {
            worst = std::max(worst, std::abs(got - best) / std::max(1.0, best));
          }
        }
    EXPECT_LT(worst, 1e-5) << max2;
    EXPECT_EQ(wrong_clamp, 0) << max2;
  }
  // No site: +inf everywhere.
  const std::vector<float> none =
      segmentation_detail::squared_distance_transform(std::vector<std::uint8_t>(sites.size(), 0), size, w);
  EXPECT_TRUE(std::all_of(none.begin(), none.end(), [](float x) { return std::isinf(x); }));
}

// Closing fills a 2 mm slot in a slab (narrower than twice the radius) and
// keeps a 12 mm one; the mask's voxels stay on their grid positions.
TEST(HeadMask, ClosingFillsNarrowGapsOnly) {
  VolumeRead r = make_volume(60, 1.0, -1000.0f);
  Volume& v = r.volume;
  for (int k = 10; k < 50; ++k)
    for (int j = 10; j < 50; ++j)
      for (int i = 10; i < 50; ++i) {
        const bool narrow_slot = i >= 20 && i < 22 && k > 40;
        const bool wide_slot = i >= 30 && i < 42 && k > 40;
        if (!narrow_slot && !wide_slot) v.at(i, j, k) = 40.0f;
      }
  r.value_max = 40;
  HeadMaskOptions o;
  o.closing_radii_mm = {2.5, 2.5, 2.5};
  o.crop_margin_mm = 5.0;
  const HeadMask m = head_mask(r, o);
  auto at = [&](int i, int j, int k) {
    return m.mask[m.volume.index(i - m.crop_offset[0], j - m.crop_offset[1], k - m.crop_offset[2])];
  };
  EXPECT_EQ(at(20, 30, 45), 1);  // narrow slot closed
  EXPECT_EQ(at(36, 30, 47), 0);  // wide slot open
  EXPECT_EQ(at(15, 30, 30), 1);  // solid stays solid
  EXPECT_EQ(at(5, 30, 30), 0);   // outside stays outside
  EXPECT_GT(m.voxels_filled, 0);
}

// The table (a separate slab) is removed; the head (the largest part) kept.
TEST(HeadMask, LargestComponentDropsTheTable) {
  VolumeRead r = make_volume(50, 1.0, -1000.0f);
  Volume& v = r.volume;
  for (int k = 0; k < 50; ++k)
    for (int j = 0; j < 50; ++j)
      for (int i = 0; i < 50; ++i) {
        if ((Eigen::Vector3d(i, j, k) - Eigen::Vector3d(25, 20, 25)).norm() < 15) v.at(i, j, k) = 40.0f;
        if (j >= 42 && j < 46) v.at(i, j, k) = 300.0f;
      }
  const HeadMask m = head_mask(r);
  EXPECT_EQ(m.components_found, 2);
  EXPECT_EQ(m.components_removed, 1);
  EXPECT_EQ(m.voxels_removed, 50 * 50 * 4);
  for (int k = 0; k < m.volume.size[2]; ++k)
    for (int i = 0; i < m.volume.size[0]; ++i) {
      const int j = 43 - m.crop_offset[1];
      if (j >= 0 && j < m.volume.size[1]) {
        EXPECT_EQ(m.mask[m.volume.index(i, j, k)], 0);
      }
    }
}

TEST(HeadMask, FillsClosedCavitiesOnRequest) {
  VolumeRead r = make_volume(40, 1.0, -1000.0f);
  Volume& v = r.volume;
  for (int k = 0; k < 40; ++k)
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i) {
        const double d = (Eigen::Vector3d(i, j, k) - Eigen::Vector3d(20, 20, 20)).norm();
        if (d < 15 && d > 6) v.at(i, j, k) = 40.0f;
      }
  HeadMaskOptions o;
  o.closing_radii_mm = {0, 0, 0};
  const HeadMask open = head_mask(r, o);
  o.fill_cavities = true;
  const HeadMask filled = head_mask(r, o);
  auto centre = [](const HeadMask& m) {
    return m.mask[m.volume.index(20 - m.crop_offset[0], 20 - m.crop_offset[1], 20 - m.crop_offset[2])];
  };
  EXPECT_EQ(centre(open), 0);
  EXPECT_EQ(centre(filled), 1);
}

TEST(HeadMask, StoredUnitsGoThroughTheRescale) {
  VolumeRead r = make_volume(20, 1.0, -1024.0f);
  for (int i = 5; i < 15; ++i) r.volume.at(i, 10, 10) = 40.0f;
  r.rescale_intercept = -1024.0;
  HeadMaskOptions o;
  o.units = ThresholdUnits::Stored;
  o.lower = 1.0;
  o.upper = 2500.0;
  o.closing_radii_mm = {0, 0, 0};
  const HeadMask m = head_mask(r, o);
  EXPECT_DOUBLE_EQ(m.lower, -1023.0);
  EXPECT_DOUBLE_EQ(m.upper, 1476.0);
}

TEST(HeadMask, ThresholdsThatCatchNothingAreInputErrors) {
  VolumeRead r = make_volume(10, 1.0, -1000.0f);
  EXPECT_THROW(head_mask(r), InputError);
  HeadMaskOptions bad;
  bad.lower = 10;
  bad.upper = 5;
  EXPECT_THROW(head_mask(r, bad), InputError);
}

TEST(Otsu, SplitsTwoModes) {
  std::mt19937 rng(3);
  std::normal_distribution<float> air(0.0f, 20.0f), tissue(1000.0f, 40.0f);
  std::vector<float> v;
  for (int i = 0; i < 20000; ++i) v.push_back(i % 3 ? air(rng) : tissue(rng));
  const double t = otsu_threshold(v);
  EXPECT_GT(t, 200.0);
  EXPECT_LT(t, 800.0);
}

TEST(DicomRead, MissingPathIsAnInputError) {
  EXPECT_THROW(read_volume("/nonexistent/cranio/ct"), InputError);
  EXPECT_THROW(discover_series("/nonexistent/cranio/ct"), InputError);
}

// A linear field's block means are its values at the blocks' centres, so
// the working grid's voxels must sit exactly there (oblique grid included).
TEST(WorkingGrid, BlockMeansSitAtTheirBlocksCentres) {
  Volume v;
  v.size = {9, 8, 5};  // 9 = 2 x 4 + 1: the last column is dropped
  v.spacing = Eigen::Vector3d(0.4, 0.4, 0.8);
  v.origin = Eigen::Vector3d(-10.0, 5.0, 30.0);
  v.direction = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1.0, 2.0, 0.5).normalized()).toRotationMatrix();
  const auto field = [](const Eigen::Vector3d& p) { return 3.0 * p.x() - 2.0 * p.y() + 0.5 * p.z() + 7.0; };
  v.voxels.resize(v.num_voxels());
  for (int k = 0; k < v.size[2]; ++k)
    for (int j = 0; j < v.size[1]; ++j)
      for (int i = 0; i < v.size[0]; ++i) v.at(i, j, k) = static_cast<float>(field(v.point(Eigen::Vector3d(i, j, k))));
  const WorkingGrid g = working_grid(v, {.spacing_mm = 0.8});
  EXPECT_EQ(g.factors, (std::array<int, 3>{2, 2, 1}));
  EXPECT_EQ(g.volume.size, (std::array<int, 3>{4, 4, 5}));
  EXPECT_TRUE(g.volume.spacing.isApprox(Eigen::Vector3d(0.8, 0.8, 0.8)));
  EXPECT_TRUE(g.volume.direction.isApprox(v.direction));
  for (int k = 0; k < g.volume.size[2]; ++k)
    for (int j = 0; j < g.volume.size[1]; ++j)
      for (int i = 0; i < g.volume.size[0]; ++i)
        EXPECT_NEAR(g.volume.at(i, j, k), field(g.volume.point(Eigen::Vector3d(i, j, k))), 1e-4) << i << j << k;
  // The series' own grid: nothing copied; a negative step is refused.
  const WorkingGrid same = working_grid(v, {.spacing_mm = 0.0});
  EXPECT_EQ(same.factors, (std::array<int, 3>{1, 1, 1}));
  EXPECT_TRUE(same.volume.voxels.empty());
  EXPECT_EQ(working_grid(v, {.spacing_mm = 0.3}).factors, (std::array<int, 3>{1, 1, 1}));
  EXPECT_THROW(working_grid(v, {.spacing_mm = -1.0}), InputError);
}

}  // namespace
}  // namespace cranio
