// Anatomical landmarks as users bring them: 3D Slicer markups (.mrk.json),
// Slicer's older .fcsv, plain CSV (name,x,y,z) and labelled VTK point sets
// (.vtp/.vtk with a string array of names, as the bundled infant template's
// landmark files are).
#pragma once

#include <cranio/core/landmarks.h>

#include <filesystem>

namespace cranio {

// The format follows the extension (.mrk.json, .json, .fcsv, .csv, .vtp,
// .vtk). Throws InputError naming the file and the line or field for
// unreadable files, missing or non-finite coordinates, and empty sets.
LandmarkSet read_landmarks(const std::filesystem::path& path);

}  // namespace cranio
