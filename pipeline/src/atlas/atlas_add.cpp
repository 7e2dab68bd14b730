// `cranio atlas add`: one normal head (a surface, or a CT turned into one)
// merged into its age/sex bin.
#include <cranio/core.h>
#include <cranio/pipeline.h>

namespace cranio {

std::string scan_content_hash(const std::string& input, const VolumeRead* read) {
  // A DICOM series is identified by its files' contents in slice order, so
  // that the same slices under other names or folders are known again.
  if (read != nullptr && read->source == "dicom") {
    std::string digest;
    for (const std::string& f : read->series.files) digest += sha256_hex(read_file_bytes(f));
    return sha256_hex(digest);
  }
  return sha256_hex(read_file_bytes(input));
}

AtlasAddRun run_atlas_add(const AtlasAddRequest& rq, const Run& run) {
  if (rq.subject.find('^') != std::string::npos)
    throw InputError("subject keys must be pseudonyms, not DICOM person names", {"", "", "--subject"});
  AddRequest req;
  req.source = rq.input;
  req.subject = rq.subject;
  req.keep_identifiers = rq.keep_identifiers;
  req.software_version = version();
  Mesh surface;
  InputFrame frame;
  frame.method = "code";
  frame.code = "LPS";
  require_input_path(rq.input, "input");
  require_input_path(rq.store, "store");
  // The key is read only to link a subject: without it a store is still
  // added to (docs/conventions.md, "Pseudonyms").
  if (!rq.subject.empty() && !rq.keep_identifiers) req.key = store_key(rq.store, run.settings.privacy);
  if (!is_ct_input(rq.input)) {
    PlacedSurface placed = read_in_lps(rq.input, rq.frame, run, nullptr, "member");
    surface = std::move(placed.mesh);
    frame = placed.frame;
    req.content_hash = scan_content_hash(rq.input, nullptr);
  } else {
    require_lps_for_ct(rq.frame, rq.input);
    CtSurface cs = ct_to_surface(rq.input, rq.series_uid, run);
    surface = std::move(cs.surface.mesh);
    req.content_hash = scan_content_hash(rq.input, &cs.read);
    req.age_months = cs.read.demographics.age_months;
    req.sex = cs.read.demographics.sex;
  }
  if (!std::isnan(rq.age_months)) req.age_months = rq.age_months;
  if (!rq.sex.empty()) req.sex = rq.sex;
  AtlasAddRun out;
  out.vertices = surface.V.rows();
  out.frame = frame;
  try {
    out.result = add_to_store(rq.store, surface, req, run.settings.atlas);
  } catch (const InputError& e) {
    if (e.context().role == "member" && e.context().file.empty()) throw with_file(e, rq.input);
    throw;
  }
  // The new member's indices and scores, kept for placing patients among
  // the bin's members (and any earlier member's the store lacks).
  out.members_measured = bin_member_measures(rq.store, out.result.bin, run).measured_now;
  return out;
}

}  // namespace cranio
