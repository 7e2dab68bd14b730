// The parts of a comparison's report.html besides its tables (private to
// pipeline/): the plots and the 3D viewer's surfaces.
#pragma once

#include <cranio/pipeline.h>

namespace cranio::pipeline_detail {

// The findings block's rows as printed (value with its unit, z to 2
// decimals, percentile as "P52").
std::vector<HtmlFinding> findings_rows(const std::vector<Finding>& findings);

// The measures on their reference curves: the cephalic index on the CI curve.
std::vector<HtmlPlot> measure_plots(const CompareRun& run, const Settings& settings);
// For "Methods and measures": the weighted normal histograms with their
// bands (thesis 3.13) and the DS chart (3.16).
std::vector<HtmlPlot> method_plots(const CompareRun& run, const Settings& settings);

// Scan a with c(H), DC of k1, k2, H, K and its texture; b (or the atlas
// mean placed on a) with c(H), and against an atlas the signed distance and
// the z-score. Labels name no file.
std::vector<ViewerSurface> comparison_surfaces(const CompareRun& run, const Settings& settings);

}  // namespace cranio::pipeline_detail
