// `cranio compare`: two surfaces, or a surface and an atlas bin's mean,
// through thesis chapter 3, and every output a surgeon reads.
#include <cranio/core.h>
#include <cranio/pipeline.h>

#include "compare_outputs.h"
#include "outputs.h"

namespace cranio {
namespace {

std::string resolve_bin(const CompareRequest& rq, const AtlasOptions& options) {
  if (!rq.bin.empty()) return parse_bin(rq.bin, options).name();
  if (std::isnan(rq.age_months) || rq.sex.empty())
    throw InputError("which atlas bin?", {rq.atlas_store, "", "--bin"},
                     "pass --bin B, or --age-months N with --sex F|M");
  return bin_for(rq.age_months, rq.sex, options).name();
}

// Reads the inputs in their declared frame and moves them into LPS; with
// --input-frame auto the reference head is made or read once.
class Placer {
 public:
  Placer(const CompareRequest& rq, const Run& run, CompareRun& out) : rq_(rq), run_(run), out_(out) {}
  std::string a_dicom_file;  // scan a's DICOM CT: a file of the series read (--dicom-out's study)

  Mesh operator()(const std::string& file, const std::string& role) {
    PlacedSurface p = read_in_lps(file, rq_.frame, run_, &reference_, role);
    out_.frames[role] = p.frame;
    out_.units[role] = p.units;
    if (role == "a") a_dicom_file = p.dicom_file;
    if (role == "a" && p.mesh.has_texture()) {
      // The photograph rides along as per-vertex uv through decimation and
      // the head frame; the report offers it as a colouring.
      out_.a_texture = p.mesh.texture;
      p.mesh.arrays[kTextureUvArray] = vertex_uv(p.mesh);
    }
    return std::move(p.mesh);
  }

 private:
  const CompareRequest& rq_;
  const Run& run_;
  CompareRun& out_;
  std::vector<Mesh> reference_;
};

// Scan a's measures among the bin's members': measured as they are, without
// the face when the store cuts faces (the comparison's own otherwise).
void place_among_bin(const std::string& store, const Mesh& a_lps, const Run& run, AtlasComparison& out,
                     const Comparison& c) {
  const Settings& s = run.settings;
  out.member_measures = bin_member_measures(store, out.bin, run);
  HeadMeasures a;
  if (store_keeps_face(store)) {
    a.indices = c.a_indices;
    a.scores = c.a_scores;
  } else {
    a = measure_head(store_face_cut(a_lps, s.atlas).mesh, s.compare);
  }
  out.ranges = place_among_members(head_measure_values(a), out.member_measures, s.atlas.member_measures);
}

}  // namespace

GrowthCurve pipeline_detail::ci_curve(const GrowthReferenceOptions& o) {
  if (o.ci_curve.empty()) return builtin_ci_curve();
  return parse_growth_curve(read_file_bytes(o.ci_curve), o.ci_curve);
}

AtlasComparison compare_with_atlas(const Atlas& atlas, const std::string& bin, const Comparison& c,
                                   const AtlasOptions& options) {
  AtlasComparison out;
  out.bin = bin;
  out.members = atlas.members;
  out.revision = atlas.revision;
  out.revision_sha256 = atlas.revision_sha256;
  // The atlas mean moved onto the scan (b_head keeps the atlas's vertex
  // order); deviations are signed distances along its normals.
  out.moved = place_atlas(atlas, c.a_head, options, &c.b_head.V);
  out.moved.mesh.frame = c.b_head.frame;
  out.deviation = atlas_deviation(out.moved, c.a_head, options);
  return out;
}

CompareRun run_compare(const CompareRequest& rq, const Run& run) {
  const Settings& s = run.settings;
  if (rq.atlas_store.empty() == rq.b.empty())
    throw InputError("give either a second surface b or --atlas STORE", {"", "", "compare"},
                     "cranio compare a.ply b.ply -o OUT, or cranio compare a.ply --atlas STORE --bin B -o OUT");
  std::optional<Atlas> atlas;
  std::string bin;
  if (!rq.atlas_store.empty()) {
    bin = resolve_bin(rq, s.atlas);
    atlas = load_atlas(rq.atlas_store, bin);
    atlas->mesh.frame = Frame::Lps;
  }
  require_input_path(rq.a, "a");
  if (!rq.b.empty()) require_input_path(rq.b, "b");
  if (!rq.atlas_store.empty()) require_input_path(rq.atlas_store, "--atlas");
  require_output_folder(rq.out_dir, "--out");
  check_html_options(s.report.html);
  std::error_code ec;
  check_results_dicom_request(rq.dicom, std::filesystem::is_directory(rq.a, ec));
  CompareRun out;
  Stopwatch lap;
  Placer place(rq, run, out);
  const Mesh a = place(rq.a, "a");
  const Mesh b = atlas ? atlas->mesh : place(rq.b, "b");
  out.seconds.read = lap();
  run.info("comparing " + (atlas ? "the atlas bin " + bin : rq.b) + " with " + rq.a);
  try {
    out.comparison = compare_surfaces(a, b, s.compare);
  } catch (const InputError& e) {
    const std::string& role = e.context().role;
    if (role == "a") throw with_file(e, rq.a);
    if (role == "b") throw with_file(e, atlas ? rq.atlas_store : rq.b);
    throw;
  }
  const RegistrationQuality& quality = out.comparison.quality;
  if (s.compare.quality.enabled && !quality.passed && !rq.accept_poor_registration)
    throw InputError("b did not land on a: " + quality.failures,
                     ErrorContext(atlas ? rq.atlas_store : rq.b, "", "[compare.quality]", "b"),
                     "check both surfaces' frames (--input-frame) and that they are the same kind of scan; "
                     "--accept-poor-registration goes on, and the report says so");
  const HeadIndices& ix = out.comparison.a_indices;
  out.ci_reference =
      place_cephalic_index(ix.width_mm, ix.length_mm, rq.age_months, rq.sex,
                           pipeline_detail::ci_curve(s.compare.indices.reference), s.compare.indices.reference);
  out.standards = standard_measures(ix, rq.age_months, rq.sex);
  out.seconds.compare = lap();
  pipeline_detail::make_output_folder(rq.out_dir);
  if (atlas) {
    out.atlas = compare_with_atlas(*atlas, bin, out.comparison, s.atlas);
    place_among_bin(rq.atlas_store, a, run, *out.atlas, out.comparison);
  }
  out.findings = comparison_findings(out);
  out.seconds.atlas = lap();
  pipeline_detail::write_comparison_maps(out, rq.out_dir, s);
  out.seconds.maps = lap();
  pipeline_detail::draw_comparison_pictures(out, rq.out_dir, s);
  out.seconds.pictures = lap();
  out.record = pipeline_detail::compare_record(rq, out, s);
  write_text_atomically(rq.out_dir / "metrics.json", nlohmann::json(out).dump(2) + "\n");
  pipeline_detail::write_comparison_report(out, rq, run);
  record_config(run, rq.out_dir);
  out.seconds.report = lap();
  // Last: every other output is written when Chromium is missing or fails.
  if (rq.pdf || rq.dicom.wanted()) print_pdf(rq.out_dir / "report.html", rq.out_dir / "report.pdf", s.report.chromium);
  out.seconds.pdf = lap();
  if (rq.dicom.wanted())
    out.dicom = write_results_dicom(
        rq.dicom, place.a_dicom_file.empty() ? PatientStudy{} : read_patient_study(place.a_dicom_file), out.findings,
        rq.out_dir / "report.pdf", atlas ? "Head shape against the atlas" : "Head shape comparison", run);
  out.seconds.dicom = lap();
  out.seconds.total = lap.total();
  return out;
}

}  // namespace cranio
