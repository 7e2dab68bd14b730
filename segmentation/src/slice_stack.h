// The stack of a DICOM series' slices along their step direction: sorted,
// checked, and planned onto a regular grid (docs/segmentation.md, "Slice
// spacing").
#pragma once

#include <cranio/segmentation.h>

#include <string>
#include <vector>

#include "dicom_header.h"

namespace cranio::segmentation_detail {

struct SliceStack {
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // unit, first slice -> last (LPS)
  std::vector<double> offsets;                           // per sorted slice: mm along `direction` from the first
  double step_mm = 0.0;                                  // the grid's k step
  int grid_slices = 0;                                   // planes of the grid (equals the slices when not resampled)
  SliceSpacing spacing;
  std::vector<std::string> warnings;  // one line each, no paths or UIDs
};

// Sorts `hs` along the slice normal (never by InstanceNumber or file name)
// and plans the grid. An evenly spaced series keeps its slices as they are.
// A series made of runs of evenly spaced slices (each of 3 or more slices)
// with different spacings is planned for resampling onto a grid of
// options.resample_spacing_mm (0: the smallest spacing), shortened so that
// it ends exactly on the last slice. Throws InputError for duplicated
// slices, slices off one line, a missing slice (a single gap inside an
// evenly spaced run, unless options.allow_gaps), and spacings that form no
// runs.
SliceStack plan_slice_stack(std::vector<SliceHeader>& hs, const std::string& uid, const ReadOptions& options);

// The grid's planes from the sorted slices (`source`: slice after slice,
// `per_slice` values each), linearly interpolated along the stack.
std::vector<float> resample_stack(const std::vector<float>& source, std::size_t per_slice, const SliceStack& stack);

}  // namespace cranio::segmentation_detail
