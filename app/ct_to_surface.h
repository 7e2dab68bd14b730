// CT (DICOM folder or volume file) -> outer skin surface: the segmentation
// and surface stages chained with the run's settings. Shared by `cranio
// surface`, `cranio atlas add` and `cranio demo`.
#pragma once

#include <cranio/segmentation.h>
#include <cranio/surface.h>

#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "settings.h"

namespace cranio::app {

struct CtSurface {
  HeadSurface surface;
  VolumeRead read;         // the volume is released after masking; geometry and stats stay
  nlohmann::json summary;  // the `cranio surface` JSON (series, thresholds, stages, memory)
};

// `progress` receives one line per stage.
CtSurface ct_to_surface(const std::string& input, const Settings& settings,
                        const std::function<void(const std::string&)>& progress);

// Peak resident memory of this process so far, in MiB.
double peak_rss_mib();

}  // namespace cranio::app
