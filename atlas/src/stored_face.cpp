// Faces are cut from stored surfaces unless the store keeps them (privacy,
// docs/conventions.md, "Privacy"). The policy is fixed when the store is made.
#include "stored_face.h"

#include <cranio/core/config.h>
#include <cranio/core/error.h>
#include <cranio/registration.h>
#include <cranio/surface.h>

#include <optional>

namespace cranio::atlas_detail {
namespace {

// The face cut's method, recorded before its parameters: members cut by
// another method are not alike, so a store made with one refuses adds cut
// by another. Change it whenever the cut itself changes.
constexpr const char* kFaceCutMethod = "# face cut: the bridge over the dip by height\n";

std::string face_cut_text(const AtlasOptions& o) {
  ConfigDocument doc;
  write_tree(doc, "atlas.face_cut", o.face_cut);
  write_tree(doc, "atlas.face_plane", o.face_plane);
  return kFaceCutMethod + to_toml(doc);
}

std::optional<std::string> meta_value(Catalog& c, const char* key) {
  Stmt q = c.stmt("SELECT value FROM meta WHERE key = ?");
  q.bind(1, std::string(key));
  if (q.step()) return q.text(0);
  return std::nullopt;
}

}  // namespace

bool record_face_policy(sqlite3* db, bool keep_face, const AtlasOptions& o) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, "INSERT INTO meta VALUES ('face', ?), ('face_cut', ?)", -1, &s, nullptr) != SQLITE_OK)
    return false;
  const std::string policy = keep_face ? "kept" : "cut", text = face_cut_text(o);
  sqlite3_bind_text(s, 1, policy.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(s, 2, text.c_str(), -1, SQLITE_TRANSIENT);
  const bool ok = sqlite3_step(s) == SQLITE_DONE;
  sqlite3_finalize(s);
  return ok;
}

Mesh surface_to_store(Catalog& c, const Mesh& surface, const AtlasOptions& o, const std::string& source,
                      StoredFace& report) {
  // Stores made before faces were cut have no policy row: they keep faces,
  // so that their members stay alike.
  if (meta_value(c, "face").value_or("kept") == "kept") return surface;
  const std::string recorded = meta_value(c, "face_cut").value_or("");
  if (recorded.rfind(kFaceCutMethod, 0) != 0)
    throw InputError("the store's members were cut by an earlier face cut than this version's",
                     ErrorContext(source, "", "[atlas.face_cut]"),
                     "make a new store (cranio atlas init) and add the scans to it");
  if (recorded != face_cut_text(o))
    throw InputError("the store was made with other [atlas.face_cut] parameters", ErrorContext(source, "", "[atlas]"),
                     "use the preset and config the store was made with");
  report.cut = true;
  FaceCut cut = store_face_cut(surface, o);
  if (cut.status == FaceCutStatus::NoBrow)
    throw FaceCutError("the face could not be cut off: " + cut.reason, ErrorContext(source, "", "[atlas.face_cut]"),
                       "crop the scan to the head (cranio mesh crop) and check its frame (--input-frame), or add it "
                       "to a store made with --keep-face");
  report.found = cut.face_found;
  report.nasion = cut.nasion;
  report.removed_area_mm2 = cut.removed_area_mm2;
  return std::move(cut.mesh);
}

}  // namespace cranio::atlas_detail

namespace cranio {

FaceCut store_face_cut(const Mesh& surface, const AtlasOptions& o) {
  // The profile is taken in the head's own mirror plane, so that a scan
  // posed a little differently loses the same part of the head.
  if (surface.F.rows() == 0) return face_cut(surface, o.face_cut);
  const MirrorPlane mirror = mirror_plane(surface, o.face_plane);
  FaceCut cut = face_cut(surface, o.face_cut, SagittalPlane{mirror.plane_point, mirror.normal});
  if (cut.status != FaceCutStatus::NoFace) return cut;
  // A strongly asymmetric vault pulls the mirror plane off the face (a
  // plagiocephalic shear of 0.15 turned it 13 degrees): the scan's own
  // sagittal plane is tried before the surface is stored with its face.
  FaceCut own = face_cut(surface, o.face_cut);
  return own.status == FaceCutStatus::NoFace ? cut : own;
}

bool store_keeps_face(const std::string& folder) {
  atlas_detail::Catalog c(folder, false, false);
  atlas_detail::Stmt q = c.stmt("SELECT value FROM meta WHERE key = 'face'");
  return !q.step() || q.text(0) == "kept";
}

}  // namespace cranio
