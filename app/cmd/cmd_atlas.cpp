// `cranio atlas init|add|rebuild`: building the normative atlas store
// (thesis chapter 4; docs/atlas.md). Inspection: cmd_atlas_inspect.cpp.
#include <cstdio>
#include <memory>

#include "commands.h"

namespace cranio::app {

void add_atlas_commands(CLI::App& app, Context& context) {
  auto* atlas = app.add_subcommand("atlas", "Normative atlases per age/sex bin: build, inspect, export");
  atlas->require_subcommand(1);
  auto store = std::make_shared<std::string>();

  auto* init = atlas->add_subcommand("init", "Create an empty atlas store");
  init->add_option("store", *store, "Folder to create")->required();
  auto keep_face = std::make_shared<bool>(false);
  init->add_flag("--keep-face", *keep_face,
                 "Store and merge surfaces with their faces (default: cut below the brow; docs/conventions.md)");
  init->callback([&context, store, keep_face] {
    init_store(*store, context.settings().atlas, *keep_face);
    std::printf("created atlas store %s (%s)\n", store->c_str(),
                *keep_face ? "faces kept" : "faces cut below the brow");
    context.write_summary({{"store", std::filesystem::path(*store).filename().string()}, {"keep_face", *keep_face}});
  });

  struct AddArgs {
    AtlasAddRequest rq;
  };
  auto a = std::make_shared<AddArgs>();
  auto* add = atlas->add_subcommand("add", "Merge one normal head (surface or CT) into its bin");
  add->add_option("store", a->rq.store, "Atlas store")->required();
  add->add_option("input", a->rq.input, "Surface mesh, or a CT (DICOM folder or volume file)")->required();
  add->add_option("--age-months", a->rq.age_months, "Age at the scan in months (default: from DICOM)");
  add->add_option("--sex", a->rq.sex, "F or M (default: from DICOM)")->check(CLI::IsMember({"F", "M"}));
  add->add_option("--subject", a->rq.subject, "Pseudonymous subject key (never a name or patient ID)");
  add->add_flag("--keep-identifiers", a->rq.keep_identifiers,
                "Store --subject as given (default: as a hash keyed with the store's secret)");
  add->add_option("--series", a->rq.series_uid, "SeriesInstanceUID, when the folder holds several");
  add_ct_options(add, context);
  add_units_option(add, context);
  add->add_option("--input-frame", a->rq.frame.frame,
                  "Frame of a surface input: an orientation code (lps, ras, ...), landmarks:FILE or auto")
      ->capture_default_str();
  add->add_option("--reference", a->rq.frame.reference,
                  "Reference head in LPS for --input-frame auto (default: generated heads with and without a face, and "
                  "the bundled template vault)");
  add->add_flag("--accept-low-confidence", a->rq.frame.accept_low_confidence,
                "Go on when the automatic frame's confidence is low (otherwise exit 3)");
  add->callback([&context, a] {
    const AtlasAddRun run = run_atlas_add(a->rq, context.run());
    const AddResult& r = run.result;
    if (run.frame.method != "code") std::printf("frame: %s\n", input_frame_text(run.frame).c_str());
    if (r.face.cut)
      std::printf(r.face.found ? "face: cut below the brow (%.0f mm^2 removed)\n"
                               : "face: none found, stored whole (%.0f mm^2 removed)\n",
                  r.face.removed_area_mm2);
    if (r.members == 1) {
      std::printf("bin %s: started with this surface as its template (%lld vertices)\n", r.bin.c_str(),
                  static_cast<long long>(run.vertices));
    } else {
      std::printf(
          "bin %s: member %d merged in %.2f s (registration rms %.3f mm, %s); change: coordinate %.4f mm, normal "
          "%.4f rad\n",
          r.bin.c_str(), r.members, r.measures.seconds, r.measures.registration_rms,
          r.measures.registration_converged ? "converged" : "NOT converged", r.measures.d_coordinate,
          r.measures.d_normal);
    }
    context.write_summary(
        {{"bin", r.bin},
         {"members", r.members},
         {"frame", input_frame_json(run.frame)},
         {"measures", merge_measures_json(r.measures)},
         {"face", {{"cut", r.face.cut}, {"found", r.face.found}, {"removed_area_mm2", r.face.removed_area_mm2}}}});
  });

  auto bin = std::make_shared<std::string>();
  auto* rebuild = atlas->add_subcommand("rebuild", "Re-merge a bin from its recorded members, in order");
  rebuild->add_option("store", *store, "Atlas store")->required();
  rebuild->add_option("--bin", *bin, "Bin name")->required();
  rebuild->callback([&context, store, bin] {
    const Settings& s = context.settings();
    (void)parse_bin(*bin, s.atlas);
    const double diff = rebuild_bin(*store, *bin, s.atlas);
    std::printf("bin %s rebuilt; largest vertex difference to the previous revision %.3g mm\n", bin->c_str(), diff);
    context.write_summary({{"bin", *bin}, {"max_difference_mm", diff}});
  });

  add_atlas_inspect_commands(*atlas, context);
}

}  // namespace cranio::app
