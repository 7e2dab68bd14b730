// select_head_ct: which series of a study ingest takes. Every series gets
// a verdict with a reason, so that a dry run can say why each other series
// is not taken. Reasons never quote free text (descriptions, kernels) or
// UIDs: those identify studies.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <tuple>

#include <cranio/segmentation.h>

#include "segmentation_internal.h"

namespace cranio {
namespace {

// Secondary capture image storage classes: 1.2.840.10008.5.1.4.1.1.7[.n].
bool is_secondary_capture(const std::string& sop_class) {
  const std::string sc = "1.2.840.10008.5.1.4.1.1.7";
  return sop_class == sc || sop_class.rfind(sc + ".", 0) == 0;
}

bool has_type(const ArchiveSeries& s, const std::string& value) {
  return std::find(s.image_type.begin(), s.image_type.end(), value) != s.image_type.end();
}

std::size_t longest_prefix(const std::string& kernel, const std::string& prefixes) {
  std::size_t best = 0;
  for (const std::string& p : segmentation_detail::split_upper_list(prefixes))
    if (kernel.rfind(p, 0) == 0) best = std::max(best, p.size());
  return best;
}

std::string kernel_class(const std::string& kernel, const SeriesSelectionOptions& o) {
  const std::size_t soft = longest_prefix(kernel, o.soft_kernels), bone = longest_prefix(kernel, o.bone_kernels);
  if (soft == 0 && bone == 0) return "unknown";
  return soft >= bone ? "soft" : "bone";
}

bool modality_allowed(const std::string& modality, const std::string& list) {
  const std::vector<std::string> allowed = segmentation_detail::split_upper_list(list);
  return std::find(allowed.begin(), allowed.end(), modality) != allowed.end();
}

std::string mm(double v) {
  std::ostringstream o;
  o.precision(3);
  o << v << " mm";
  return o.str();
}

// The first rule a series fails, or an empty verdict (eligible).
SeriesVerdict judge(const ArchiveSeries& s, const SeriesSelectionOptions& o) {
  SeriesVerdict v;
  v.kernel_class = kernel_class(s.convolution_kernel, o);
  auto no = [&](const char* code, const std::string& why) {
    v.reason_code = code;
    v.reason = why;
    return v;
  };
  if (!s.is_image)
    return s.series.modality == "SR" ? no("dose_report", "a structured report (dose report), not images")
                                     : no("not_image", "not an image series (" + s.series.modality + ")");
  if (!modality_allowed(s.series.modality, o.modalities))
    return no("not_ct", "modality " + s.series.modality + ", not " + o.modalities);
  if (is_secondary_capture(s.sop_class_uid)) return no("secondary_capture", "a secondary capture");
  if (has_type(s, "LOCALIZER") || has_type(s, "SCOUT") || has_type(s, "TOPOGRAM"))
    return no("localizer", "a localizer (scout)");
  if (s.image_type.size() < 2 || s.image_type[0] != "ORIGINAL" || s.image_type[1] != "PRIMARY")
    return no("not_original", "not ORIGINAL\\PRIMARY (a reformat or derived series)");
  if (!s.geometry_complete) return no("no_geometry", "slices without complete patient geometry, or multi-frame");
  const double tilt = std::acos(std::min(1.0, std::abs(s.slice_normal.z()))) * 180.0 / std::numbers::pi;
  if (tilt > o.max_tilt_deg)
    return no("not_axial", "not axial (slices " + std::to_string(std::lround(tilt)) + "° off)");
  if (s.extent_mm < o.min_extent_mm)
    return no("short_coverage", "covers " + mm(s.extent_mm) + " along the head, under " + mm(o.min_extent_mm));
  if (s.field_of_view_mm < o.min_field_of_view_mm)
    return no("small_field_of_view",
              "field of view " + mm(s.field_of_view_mm) + ", under " + mm(o.min_field_of_view_mm));
  if (!(s.slice_spacing_mm <= o.max_slice_spacing_mm))
    return no("thick_slices", "slices " + mm(s.slice_spacing_mm) + " apart, over " + mm(o.max_slice_spacing_mm));
  v.eligible = true;
  return v;
}

// Smaller is better: kernel class, slice spacing (to 0.01 mm), more slices, SeriesNumber.
auto rank(const ArchiveSeries& s, const SeriesVerdict& v) {
  const int k = v.kernel_class == "soft" ? 0 : v.kernel_class == "unknown" ? 1 : 2;
  return std::make_tuple(k, std::lround(s.slice_spacing_mm * 100.0), -s.series.slices, s.series_number);
}

}  // namespace

StudySelection select_head_ct(const ArchiveStudy& study, const SeriesSelectionOptions& o) {
  StudySelection out;
  for (const ArchiveSeries& s : study.series) out.verdicts.push_back(judge(s, o));
  for (std::size_t i = 0; i < study.series.size(); ++i) {
    if (!out.verdicts[i].eligible) continue;
    if (out.chosen < 0 ||
        rank(study.series[i], out.verdicts[i]) < rank(study.series[static_cast<std::size_t>(out.chosen)],
                                                      out.verdicts[static_cast<std::size_t>(out.chosen)]))
      out.chosen = static_cast<int>(i);
  }
  if (out.chosen < 0) return out;
  const ArchiveSeries& best = study.series[static_cast<std::size_t>(out.chosen)];
  const SeriesVerdict& bv = out.verdicts[static_cast<std::size_t>(out.chosen)];
  out.verdicts[static_cast<std::size_t>(out.chosen)].chosen = true;
  for (std::size_t i = 0; i < study.series.size(); ++i) {
    SeriesVerdict& v = out.verdicts[i];
    if (!v.eligible || v.chosen) continue;
    const ArchiveSeries& s = study.series[i];
    if (v.kernel_class != bv.kernel_class) {
      v.reason_code = "kernel_not_preferred";
      v.reason = "a " + v.kernel_class + " kernel; a " + bv.kernel_class + "-kernel series is taken";
    } else if (std::lround(s.slice_spacing_mm * 100.0) != std::lround(best.slice_spacing_mm * 100.0)) {
      v.reason_code = "thicker_slices";
      v.reason = "slices " + mm(s.slice_spacing_mm) + " apart; a series at " + mm(best.slice_spacing_mm) + " is taken";
    } else {
      v.reason_code = "duplicate";
      v.reason = "an equivalent series with more slices or a lower series number is taken";
    }
  }
  return out;
}

}  // namespace cranio
