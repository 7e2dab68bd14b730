// select_head_ct on hand-made studies: each rule refuses what it should,
// with its reason code, and the ranking prefers the soft kernel, then thin
// slices, then more slices, then the lower series number.
#include <gtest/gtest.h>

#include <cranio/segmentation.h>

namespace cranio::test {
namespace {

// An axial soft-tissue head CT: 120 slices 1 mm apart, 220 mm field of view.
ArchiveSeries axial(int number, const std::string& kernel = "STANDARD", double spacing = 1.0, int slices = 120) {
  ArchiveSeries s;
  s.series.uid = "1.2.3." + std::to_string(number);
  s.series.modality = "CT";
  s.series.slices = slices;
  s.series_number = number;
  s.sop_class_uid = "1.2.840.10008.5.1.4.1.1.2";
  s.image_type = {"ORIGINAL", "PRIMARY", "AXIAL"};
  s.convolution_kernel = kernel;
  s.geometry_complete = true;
  s.slice_normal = Eigen::Vector3d::UnitZ();
  s.slice_spacing_mm = spacing;
  s.extent_mm = spacing * (slices - 1);
  s.field_of_view_mm = 220.0;
  return s;
}

std::string only_reason(const ArchiveSeries& s) {
  ArchiveStudy study;
  study.series = {s};
  const StudySelection sel = select_head_ct(study);
  EXPECT_EQ(sel.chosen, -1);
  return sel.verdicts.front().reason_code;
}

TEST(SeriesSelection, EachRuleRefusesWithItsReason) {
  ArchiveSeries s = axial(1);
  s.is_image = false;
  s.series.modality = "SR";
  EXPECT_EQ(only_reason(s), "dose_report");
  s = axial(1);
  s.series.modality = "MR";
  EXPECT_EQ(only_reason(s), "not_ct");
  s = axial(1);
  s.sop_class_uid = "1.2.840.10008.5.1.4.1.1.7";
  EXPECT_EQ(only_reason(s), "secondary_capture");
  s = axial(1);
  s.image_type = {"ORIGINAL", "PRIMARY", "LOCALIZER"};
  EXPECT_EQ(only_reason(s), "localizer");
  s = axial(1);
  s.image_type = {"DERIVED", "SECONDARY", "MPR"};
  EXPECT_EQ(only_reason(s), "not_original");
  s = axial(1);
  s.geometry_complete = false;
  EXPECT_EQ(only_reason(s), "no_geometry");
  s = axial(1);
  s.slice_normal = Eigen::Vector3d::UnitX();  // sagittal
  EXPECT_EQ(only_reason(s), "not_axial");
  s = axial(1);
  s.slice_normal = Eigen::Vector3d(0.0, std::sin(0.4), std::cos(0.4));  // 23 degrees of gantry tilt
  ArchiveStudy tilted;
  tilted.series = {s};
  EXPECT_EQ(select_head_ct(tilted).chosen, 0);
  s = axial(1, "STANDARD", 1.0, 40);  // 39 mm: not the whole head
  EXPECT_EQ(only_reason(s), "short_coverage");
  s = axial(1);
  s.field_of_view_mm = 60.0;
  EXPECT_EQ(only_reason(s), "small_field_of_view");
  EXPECT_EQ(only_reason(axial(1, "STANDARD", 5.0, 30)), "thick_slices");
}

TEST(SeriesSelection, TheSoftKernelWinsOverThinnerBoneSlices) {
  ArchiveStudy study;
  study.series = {axial(2, "BONE", 0.625, 200), axial(3, "H30S", 1.25, 100), axial(4, "MYSTERY", 0.5, 240)};
  const StudySelection sel = select_head_ct(study);
  ASSERT_EQ(sel.chosen, 1);
  EXPECT_EQ(sel.verdicts[0].kernel_class, "bone");
  EXPECT_EQ(sel.verdicts[0].reason_code, "kernel_not_preferred");
  EXPECT_EQ(sel.verdicts[2].kernel_class, "unknown");
  EXPECT_EQ(sel.verdicts[2].reason_code, "kernel_not_preferred");
  EXPECT_TRUE(sel.verdicts[1].chosen);
  // Without a soft kernel, an unknown one is preferred to bone.
  study.series.erase(study.series.begin() + 1);
  EXPECT_EQ(select_head_ct(study).chosen, 1);
}

TEST(SeriesSelection, WithinAKernelClassTheThinnestThenTheLongestThenTheFirst) {
  ArchiveStudy study;
  study.series = {axial(5, "STANDARD", 2.0, 80), axial(6, "SOFT", 1.0, 120), axial(7, "STANDARD", 1.0, 150),
                  axial(8, "STANDARD", 1.0, 150)};
  const StudySelection sel = select_head_ct(study);
  ASSERT_EQ(sel.chosen, 2);
  EXPECT_EQ(sel.verdicts[0].reason_code, "thicker_slices");
  EXPECT_EQ(sel.verdicts[1].reason_code, "duplicate");
  EXPECT_EQ(sel.verdicts[3].reason_code, "duplicate");
  // Kernel prefixes are configurable: the longest match decides.
  SeriesSelectionOptions o;
  o.soft_kernels = "B3";
  o.bone_kernels = "B30F";
  ArchiveStudy one;
  one.series = {axial(1, "B30F")};
  EXPECT_EQ(select_head_ct(one, o).verdicts[0].kernel_class, "bone");
}

}  // namespace
}  // namespace cranio::test
