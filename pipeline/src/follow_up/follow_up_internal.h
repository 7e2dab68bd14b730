// The follow-up's trend lines and report (private to pipeline/).
#pragma once

#include <cranio/pipeline.h>

namespace cranio::pipeline_detail {

// One line per measure across the visits: "CVAI 9.1 → 6.0 → 3.2 %: CHOA
// level 4 → 3 → 2", "HC 40.1 → 43.5 cm: WHO z -0.1 → +0.1", ...
std::vector<std::string> follow_up_trend(const FollowUpRun& run);

// report.html: the latest visit's findings and the trend, the measures per
// visit on their reference curves, and the change pictures between visits.
void write_follow_up_report(const FollowUpRun& run, const FollowUpRequest& request, const Run& settings_run);

}  // namespace cranio::pipeline_detail
