// Units of surface files. Scanners and their exports disagree: 3dMD and
// most CT tools write mm, some laser and photogrammetry software metres,
// some viewers cm. A head's size tells them apart: its bounding box is
// 80-450 mm across, so the three units' ranges do not overlap.
#include <cranio/core/error.h>
#include <cranio/core/mesh_units.h>

#include <cmath>
#include <sstream>

namespace cranio {
namespace {

double scale_of(const std::string& units) {
  if (units == "mm") return 1.0;
  if (units == "cm") return 10.0;
  if (units == "m") return 1000.0;
  return 0.0;
}

}  // namespace

UnitsResult scale_to_millimetres(Mesh& mesh, const InputOptions& options, const std::string& file,
                                 const std::string& role) {
  UnitsResult r;
  if (mesh.V.rows() > 0) r.across = (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).norm();
  if (options.units == "auto") {
    r.recognised = true;
    for (const char* u : {"mm", "cm", "m"}) {
      const double mm = r.across * scale_of(u);
      if (mm >= options.head_min_across_mm && mm <= options.head_max_across_mm) {
        r.units = u;
        break;
      }
    }
    if (r.units.empty()) {
      std::ostringstream o;
      o << "the surface is " << r.across << " across its bounding box: not head-sized in mm, cm or m ("
        << options.head_min_across_mm << "-" << options.head_max_across_mm << " mm)";
      throw InputError(o.str(), {file, {}, "--units", role},
                       "pass --units mm, cm or m to say what the file's coordinates are in");
    }
  } else {
    r.units = options.units;
    if (scale_of(r.units) == 0.0)
      throw InputError("unknown units '" + options.units + "'", {file, {}, "--units", role}, "use mm, cm, m or auto");
  }
  r.scale = scale_of(r.units);
  if (r.scale != 1.0) mesh.V *= r.scale;
  return r;
}

std::string units_text(const UnitsResult& r) {
  std::ostringstream o;
  o.precision(3);
  const char* name = r.units == "m" ? "metres" : r.units == "cm" ? "centimetres" : "millimetres";
  o << "read in " << name << " (" << r.across << " across" << (r.recognised ? ", recognised" : ", as declared") << ")";
  if (r.scale != 1.0) o << ", scaled by " << static_cast<int>(r.scale) << " to mm";
  return o.str();
}

}  // namespace cranio
