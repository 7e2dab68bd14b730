// A capture's photograph for the report: decoded, downscaled, re-encoded.
#pragma once

#include <string>

namespace cranio::report_detail {

// "data:image/jpeg;base64,..." of the PNG or JPEG `bytes` (`extension`
// ".png" or ".jpg"), scaled down to at most `max_pixels` on its longer
// side; empty when the image cannot be decoded.
std::string photo_data_uri(const std::string& bytes, const std::string& extension, int max_pixels, int quality);

}  // namespace cranio::report_detail
