// DCMTK's process-wide set-up: codecs registered and its logger silenced
// (libraries never print). Idempotent and thread-safe.
#pragma once

namespace cranio::segmentation_detail {

void ensure_dcmtk_ready();

}  // namespace cranio::segmentation_detail
