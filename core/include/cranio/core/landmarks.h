// Anatomical landmarks as users bring them: 3D Slicer markups (.mrk.json),
// Slicer's older .fcsv, plain CSV (name,x,y,z) and labelled VTK point sets
// (.vtp/.vtk with a string array of names, as the bundled infant template's
// landmark files are).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

namespace cranio {

struct Landmark {
  std::string name;          // as written in the file
  Eigen::Vector3d position;  // mm, in the file's coordinates
};

struct LandmarkSet {
  std::vector<Landmark> points;
  // What the file declares its coordinates to be: "LPS", "RAS", or empty
  // when it does not say (CSV, VTK). The positions are as written: they
  // are taken to share the coordinates of the mesh they were placed on,
  // which is how 3D Slicer saves a model and its markups together.
  std::string coordinate_system;
};

// The format follows the extension (.mrk.json, .json, .fcsv, .csv, .vtp,
// .vtk). Throws InputError naming the file and the line or field for
// unreadable files, missing or non-finite coordinates, and empty sets.
LandmarkSet read_landmarks(const std::filesystem::path& path);

// Names compared the way people write them: case, spaces, '-', '_' and '.'
// ignored ("Tragion_Left" == "tragion left" == "TRAGIONLEFT").
std::string normalised_landmark_name(const std::string& name);

}  // namespace cranio
