// Slices along the stack: sorting, the checks of one line of parallel
// planes, runs of even spacing, and the regular grid they are resampled
// onto. Geometry comes from ImagePositionPatient only (SliceThickness and
// SpacingBetweenSlices are often wrong). A gantry-tilted stack steps along
// a direction that is not the slice normal; the grid steps along the same
// direction, so the tilt stays an exact shear of the grid.
#include <cranio/core/error.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "slice_stack.h"

namespace cranio::segmentation_detail {
namespace {

std::string short_name(const std::string& p) {
  return std::filesystem::path(p).filename().string();
}

// Consecutive gaps [first, last] that agree with their mean within `tol`
// (a fraction of it).
struct Run {
  std::size_t first = 0, last = 0;
  double spacing = 0.0;
  [[nodiscard]] std::size_t gaps() const { return last - first + 1; }
};

std::vector<Run> runs_of(const std::vector<double>& gaps, double tol) {
  std::vector<Run> runs;
  for (std::size_t i = 0; i < gaps.size();) {
    std::size_t j = i;
    double sum = gaps[i];
    while (j + 1 < gaps.size()) {
      const double mean = sum / static_cast<double>(j - i + 1);
      if (std::abs(gaps[j + 1] - mean) > tol * mean) break;
      sum += gaps[++j];
    }
    runs.push_back({i, j, sum / static_cast<double>(j - i + 1)});
    i = j + 1;
  }
  return runs;
}

void refuse_duplicates(const std::vector<SliceHeader>& hs, const std::vector<double>& gaps, const std::string& uid) {
  std::vector<double> sorted = gaps;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
  const double median_gap = sorted[sorted.size() / 2];
  for (std::size_t k = 0; k < gaps.size(); ++k)
    if (gaps[k] < 1e-3 * std::max(median_gap, 1e-3) || (hs[k + 1].position - hs[k].position).norm() < 1e-4)
      throw InputError(
          "two slices at the same position (" + short_name(hs[k].path) + " and " + short_name(hs[k + 1].path) + ")",
          ErrorContext(hs[k + 1].path, uid, "ImagePositionPatient"),
          "the series holds a duplicated slice; remove one copy");
}

// True when every slice lies on the uniform grid through the first and last.
bool evenly_spaced(const std::vector<SliceHeader>& hs, double tolerance) {
  const std::size_t n = hs.size();
  const Eigen::Vector3d step = (hs.back().position - hs.front().position) / static_cast<double>(n - 1);
  for (std::size_t k = 0; k < n; ++k)
    if ((hs[k].position - (hs.front().position + static_cast<double>(k) * step)).norm() > tolerance * step.norm())
      return false;
  return true;
}

[[noreturn]] void refuse_gap(const std::vector<SliceHeader>& hs, std::size_t g, double gap, double spacing,
                             const std::string& uid) {
  std::ostringstream o;
  o << "a slice is missing: gap of " << gap << " mm between " << short_name(hs[g].path) << " and "
    << short_name(hs[g + 1].path) << " where the series steps " << spacing << " mm";
  throw InputError(o.str(), ErrorContext(hs[g + 1].path, uid, "ImagePositionPatient"),
                   "re-export the complete series, or pass --allow-gaps to read it by interpolating across the gap");
}

// Classifies the gaps that stand alone between runs: a missing slice (the
// runs on both sides step alike and the gap is wider), a transition between
// runs of different spacing, or no run structure at all.
int check_lone_gaps(const std::vector<SliceHeader>& hs, const std::vector<double>& gaps, const std::vector<Run>& runs,
                    const ReadOptions& options, const std::string& uid) {
  const double tol = options.slice_position_tolerance;
  int missing = 0;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    if (runs[r].gaps() > 1) continue;
    const Run* prev = r > 0 ? &runs[r - 1] : nullptr;
    const Run* next = r + 1 < runs.size() ? &runs[r + 1] : nullptr;
    if ((prev != nullptr && prev->gaps() == 1) || (next != nullptr && next->gaps() == 1) ||
        (prev == nullptr && next == nullptr)) {
      std::ostringstream o;
      o << "slices are not evenly spaced and form no runs of even spacing: gap of " << gaps[runs[r].first]
        << " mm between " << short_name(hs[runs[r].first].path) << " and " << short_name(hs[runs[r].first + 1].path);
      throw InputError(o.str(), ErrorContext(hs[runs[r].first + 1].path, uid, "ImagePositionPatient"),
                       "each run of one spacing needs 3 or more slices; resample the series first");
    }
    const double gap = runs[r].spacing;
    const double wider = std::max(prev ? prev->spacing : 0.0, next ? next->spacing : 0.0);
    const bool same_sides = prev && next && std::abs(prev->spacing - next->spacing) <= tol * prev->spacing;
    if ((same_sides && gap > (1.0 + tol) * prev->spacing) || gap > (1.0 + tol) * wider) {
      if (!options.allow_gaps) refuse_gap(hs, runs[r].first, gap, prev ? prev->spacing : next->spacing, uid);
      missing += std::max(1, static_cast<int>(std::lround(gap / (prev ? prev->spacing : next->spacing))) - 1);
    }
  }
  return missing;
}

}  // namespace

SliceStack plan_slice_stack(std::vector<SliceHeader>& hs, const std::string& uid, const ReadOptions& options) {
  const Eigen::Vector3d normal = hs.front().row_dir.cross(hs.front().col_dir).normalized();
  std::sort(hs.begin(), hs.end(), [&](const SliceHeader& a, const SliceHeader& b) {
    return normal.dot(a.position) < normal.dot(b.position);
  });
  std::vector<double> normal_gaps;
  for (std::size_t k = 0; k + 1 < hs.size(); ++k)
    normal_gaps.push_back(normal.dot(hs[k + 1].position - hs[k].position));
  refuse_duplicates(hs, normal_gaps, uid);

  SliceStack s;
  const std::size_t n = hs.size();
  const Eigen::Vector3d span = hs.back().position - hs.front().position;
  s.direction = span.normalized();
  for (const SliceHeader& h : hs) s.offsets.push_back(s.direction.dot(h.position - hs.front().position));
  std::vector<double> gaps;
  for (std::size_t k = 0; k + 1 < n; ++k) gaps.push_back(s.offsets[k + 1] - s.offsets[k]);
  s.spacing.source_slices = static_cast<int>(n);
  s.spacing.min_mm = *std::min_element(gaps.begin(), gaps.end());
  s.spacing.max_mm = *std::max_element(gaps.begin(), gaps.end());
  if (evenly_spaced(hs, options.slice_position_tolerance)) {
    s.step_mm = span.norm() / static_cast<double>(n - 1);
    s.grid_slices = static_cast<int>(n);
    s.spacing.grid_mm = s.step_mm;
    return s;
  }
  // One line of parallel planes: every position on the line through the
  // first and the last slice.
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d off = hs[k].position - hs.front().position;
    if ((off - s.offsets[k] * s.direction).norm() > options.slice_position_tolerance * s.spacing.min_mm)
      throw InputError("slice " + short_name(hs[k].path) + " lies off the line of the other slices' positions",
                       ErrorContext(hs[k].path, uid, "ImagePositionPatient"),
                       "the series mixes stacks (a second acquisition?); pick another series");
  }
  const std::vector<Run> runs = runs_of(gaps, options.slice_position_tolerance);
  s.spacing.gaps_interpolated = check_lone_gaps(hs, gaps, runs, options, uid);
  double smallest_run = s.spacing.max_mm;
  s.spacing.runs = 0;
  for (const Run& r : runs)
    if (r.gaps() > 1) {
      smallest_run = std::min(smallest_run, r.spacing);
      ++s.spacing.runs;
    }
  const double wanted = options.resample_spacing_mm > 0.0 ? options.resample_spacing_mm : smallest_run;
  const int steps = std::max(1, static_cast<int>(std::ceil(span.norm() / wanted - 1e-6)));
  s.step_mm = span.norm() / steps;
  s.grid_slices = steps + 1;
  s.spacing.resampled = true;
  s.spacing.grid_mm = s.step_mm;
  std::ostringstream w;
  w.precision(3);
  w << "slice spacing varies from " << s.spacing.min_mm << " to " << s.spacing.max_mm << " mm (" << s.spacing.runs
    << " runs): resampled along the stack onto a " << s.step_mm << " mm grid, " << n << " slices -> " << s.grid_slices;
  if (s.spacing.gaps_interpolated > 0)
    w << "; " << s.spacing.gaps_interpolated << " missing slice(s) interpolated (--allow-gaps)";
  s.warnings.push_back(w.str());
  return s;
}

std::vector<float> resample_stack(const std::vector<float>& source, std::size_t per_slice, const SliceStack& stack) {
  std::vector<float> out(per_slice * static_cast<std::size_t>(stack.grid_slices));
  std::size_t below = 0;
  const std::size_t last = stack.offsets.size() - 1;
  for (int k = 0; k < stack.grid_slices; ++k) {
    const double t = std::min(k * stack.step_mm, stack.offsets.back());
    while (below + 1 < last && stack.offsets[below + 1] <= t) ++below;
    const double t0 = stack.offsets[below], t1 = stack.offsets[below + 1];
    const float w = static_cast<float>(std::clamp((t - t0) / (t1 - t0), 0.0, 1.0));
    const float* a = source.data() + below * per_slice;
    const float* b = a + per_slice;
    float* dst = out.data() + static_cast<std::size_t>(k) * per_slice;
    for (std::size_t i = 0; i < per_slice; ++i) dst[i] = (1.0f - w) * a[i] + w * b[i];
  }
  return out;
}

}  // namespace cranio::segmentation_detail
