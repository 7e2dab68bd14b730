// The viewer's data block: surfaces decimated for display, their maps
// quantised, and the palettes, as the JSON the bundled viewer reads.
#pragma once

#include <cranio/report.h>
#include <nlohmann/json.hpp>

namespace cranio::report_detail {

// Throws InputError for a map whose length is not the surface's vertex
// count or for a display decimation target below 1000 vertices.
nlohmann::json viewer_data(const std::vector<ViewerSurface>& surfaces, const HtmlOptions& options);

// The data block and the bundled viewer as two <script> elements (no "<"
// inside the data: nothing in it can end the element).
std::string viewer_scripts(const std::vector<ViewerSurface>& surfaces, const HtmlOptions& options);

}  // namespace cranio::report_detail
