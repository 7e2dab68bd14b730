// Private: the binning shared by the normal histogram (3.13) and the
// sector volumes, exactly mirror symmetric (normal_histogram.cpp).
#pragma once

#include <cranio/compare.h>

namespace cranio {

// Adds weight w at the direction dir_thesis (thesis frame, any length > 0).
void add_to_histogram(NormalHistogram& h, const Eigen::Vector3d& dir_thesis, double w);

// Throws InputError unless azimuth_bins is even and elevation_bins positive.
void check_bins(const NormalHistogramOptions& options);

}  // namespace cranio
