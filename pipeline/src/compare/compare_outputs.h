// The files of one comparison (private to pipeline/): maps, pictures,
// metrics and the report, each written by its own function.
#pragma once

#include <cranio/pipeline.h>

namespace cranio::pipeline_detail {

// a_features.vtp, b_features.vtp, a_/b_/dc_{k1,k2,H,K}.ply, per_vertex.csv,
// and with an atlas atlas_deviation.vtp and atlas_z.ply.
void write_comparison_maps(const CompareRun& run, const std::filesystem::path& dir, const Settings& settings);

// Histogram heat maps and five-view renderings; fills run.pictures and
// run.pictures_skipped.
void draw_comparison_pictures(CompareRun& run, const std::filesystem::path& dir, const Settings& settings);

// How metrics.json and the report name the inputs, and what ran.
CompareRecord compare_record(const CompareRequest& request, const CompareRun& run, const Settings& settings);

// The cephalic index's reference curve: [compare.indices.reference] ci_curve or the built-in one.
GrowthCurve ci_curve(const GrowthReferenceOptions& options);

// report.html: the same numbers, the plots, the pictures and the 3D view.
void write_comparison_report(const CompareRun& run, const CompareRequest& request, const Run& settings_run);

}  // namespace cranio::pipeline_detail
