// What cranio keeps of a person (docs/conventions.md, "Privacy"): ages leave the DICOM
// reader and enter the store in completed tenths of a month (3 days), so
// that no exact birth date can be worked back from them.
#pragma once

namespace cranio {

// Completed tenths of a month, as ages are counted in completed units;
// NaN (unknown) stays NaN.
double completed_tenth_months(double age_months);

}  // namespace cranio
