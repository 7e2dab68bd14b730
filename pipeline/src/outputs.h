// Helpers the pipeline's output writers share (private to pipeline/).
#pragma once

#include <cranio/core/text_format.h>
#include <cranio/pipeline.h>

#include <cmath>

namespace cranio::pipeline_detail {

// Per-vertex colours from values c in [0, 1] through the thesis's false
// colour (3.10); #V x 3 RGB bytes.
void colour_by(Mesh& mesh, const Eigen::VectorXd& c);

// c(k) of formula 3.11 per vertex, with the comparison's handling of
// negative curvature; `alpha` mm (principal, H) or mm^2 (K).
Eigen::VectorXd curvature_colour(const Eigen::VectorXd& k, double alpha, const CurvatureOptions& options);

// How outputs name an input: by default "sha256:<16 hex>" of its content
// (a folder: of its files' names and contents), since a path may name the
// patient; the path itself with keep_identifiers.
std::string input_name(const std::string& path, bool keep_identifiers);

// A number for metrics.json: null where it is NaN or infinite (an index
// the surface does not give).
inline nlohmann::json finite_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

// Creates an output folder; throws InputError naming it when it cannot.
void make_output_folder(const std::filesystem::path& dir);

}  // namespace cranio::pipeline_detail
