// Anatomical landmarks: named points placed on a mesh. The readers are in
// the io stage (cranio/io/landmark_io.h).
#pragma once

#include <Eigen/Core>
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

// Names compared the way people write them: case, spaces, '-', '_' and '.'
// ignored ("Tragion_Left" == "tragion left" == "TRAGIONLEFT").
std::string normalised_landmark_name(const std::string& name);

}  // namespace cranio
