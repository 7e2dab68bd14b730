// The length unit of a surface file: millimetres, centimetres or metres,
// declared or recognised from the size of a head (docs/conventions.md,
// "Units"). Every stage works in mm; this is where other units end.
#pragma once

#include <cranio/core/mesh.h>

#include <string>

namespace cranio {

// [input]: how surface files are read.
struct InputOptions {
  // "mm", "cm", "m" or "auto": a head-sized surface (head_min_across_mm to
  // head_max_across_mm across its bounding box's diagonal, in one of the
  // three units) is read in the unit it fits.
  std::string units = "auto";
  double head_min_across_mm = 80.0;   // a newborn's face capture is about 120 mm across
  double head_max_across_mm = 450.0;  // an adult bust with shoulders is about 400 mm across

  template <class V>
  void visit(V& v) {
    v("units", units);
    v("head_min_across_mm", head_min_across_mm);
    v("head_max_across_mm", head_max_across_mm);
  }
};

struct UnitsResult {
  std::string units;        // "mm", "cm" or "m": what the file was read in
  double scale = 1.0;       // applied to the coordinates: 1, 10 or 1000
  double across = 0.0;      // the bounding box's diagonal in the file's own numbers
  bool recognised = false;  // auto chose the unit (not declared)
};

// Scales `mesh` to millimetres. Throws InputError (field "--units") for an
// unknown unit and, with auto, for a surface that is head-sized in none of
// the three units; `file` names the input in the message, `role` the input
// of a computation ("a", "moving", "member", ...).
UnitsResult scale_to_millimetres(Mesh& mesh, const InputOptions& options, const std::string& file,
                                 const std::string& role = {});

// "fran.vtk: read in metres (0.21 across), scaled by 1000 to mm".
std::string units_text(const UnitsResult& result);

}  // namespace cranio
