// What cranio keeps of a person (docs/conventions.md, "Privacy"): ages leave the DICOM
// reader and enter the store in completed tenths of a month (3 days), so
// that no exact birth date can be worked back from them; series are named
// by a key, not by their UID.
#pragma once

#include <string>

namespace cranio {

// A series' pseudonymous name: the first 16 hex digits of the SHA-256 of
// its SeriesInstanceUID. Messages, summaries and `--series` use it in place
// of the UID, which can be looked up in the hospital's systems.
std::string series_key(const std::string& series_uid);

// Completed tenths of a month, as ages are counted in completed units;
// NaN (unknown) stays NaN.
double completed_tenth_months(double age_months);

}  // namespace cranio
