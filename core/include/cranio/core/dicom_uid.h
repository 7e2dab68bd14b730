// New DICOM UIDs for the objects cranio makes (results series, SOP
// instances, storage-commitment transactions).
#pragma once

#include <string>

namespace cranio {

// A new UID under `root` (digits and dots, at most 40 characters), or, with
// an empty root, 2.25 followed by the decimal value of a random UUID (ITU-T
// X.667, PS3.5 B.2). At most 64 characters. Throws InputError for a root
// that is not a UID prefix.
std::string new_dicom_uid(const std::string& root = {});

}  // namespace cranio
