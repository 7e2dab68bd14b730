// `cranio phantom ct`: the infant CT phantom written as a DICOM series,
// with its analytic skin in truth.json (with a face: skin.ply and its
// landmarks).
#include <cranio/core.h>
#include <cranio/io.h>
#include <cranio/pipeline.h>

namespace cranio {

DicomWriteResult run_phantom_ct(const PhantomRequest& rq, const Run& run) {
  namespace fs = std::filesystem;
  const CtPhantomOptions& o = run.settings.ct_phantom;
  std::error_code ec;
  if (fs::exists(rq.output, ec))
    throw InputError("the output folder exists already", ErrorContext(rq.output.string()), "give a new folder name");
  require_output_folder(rq.output, "--output");
  run.info("generating a " + std::to_string(o.columns) + "x" + std::to_string(o.rows) + "x" + std::to_string(o.slices) +
           " phantom");
  const CtPhantom p = ct_phantom(o);
  DicomWriteOptions w;
  w.seed = o.seed;
  w.reverse_instance_numbers = rq.reverse_instance_numbers;
  w.random_file_names = rq.random_file_names;
  w.encoding = rq.encoding;
  w.slice_indices = phantom_slice_indices(o);
  // Written into a temporary folder and renamed: the output holds a complete series or nothing.
  const fs::path tmp = rq.output.string() + ".partial";
  fs::remove_all(tmp, ec);
  const DicomWriteResult r = write_dicom_series(p.hu, tmp.string(), w);
  const CtPhantomTruth& t = p.truth;
  ConfigDocument options;
  write_section(options, "options", o);
  nlohmann::json truth = {
      {"frame", "LPS mm; the head centre is the origin"},
      {"outer_skin", t.skin ? "skin.ply (the generated head with a face; the vault's ellipsoid below is nominal)"
                            : "boundary of (ellipsoid U neck cylinder about z for z <= 0)"},
      {"ellipsoid_semi_axes_mm", {t.semi_axes_mm.x(), t.semi_axes_mm.y(), t.semi_axes_mm.z()}},
      {"neck_radius_mm", t.neck_radius_mm},
      {"table", t.table},
      {"table_y_range_mm", {t.table_front_y_mm, t.table_back_y_mm}},
      {"series_uid", r.series_uid},
      {"options", config_json(options)["options"]}};
  if (t.skin) {
    write_mesh(*t.skin, tmp / "skin.ply");
    for (const auto* set : {&t.landmarks, &t.openings})
      for (const Landmark& l : *set) truth["landmarks"][l.name] = {l.position.x(), l.position.y(), l.position.z()};
  }
  write_text_atomically((tmp / "truth.json").string(), truth.dump(2) + "\n");
  record_config(run, tmp);
  fs::rename(tmp, rq.output, ec);
  if (ec) throw InputError("cannot create the output folder (" + ec.message() + ")", ErrorContext(rq.output.string()));
  return r;
}

}  // namespace cranio
