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
    const AtlasInitRun r = run_atlas_init(*store, *keep_face, context.run());
    std::printf("%s", atlas_init_text(r).c_str());
    context.write_summary(r);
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
  add_frame_options(add, a->rq.frame);
  add->callback([&context, a] {
    const AtlasAddRun r = run_atlas_add(a->rq, context.run());
    std::printf("%s", atlas_add_text(r).c_str());
    context.write_summary(r);
  });

  auto bin = std::make_shared<std::string>();
  auto* rebuild = atlas->add_subcommand("rebuild", "Re-merge a bin from its recorded members, in order");
  rebuild->add_option("store", *store, "Atlas store")->required();
  rebuild->add_option("--bin", *bin, "Bin name")->required();
  rebuild->callback([&context, store, bin] {
    const AtlasRebuildRun r = run_atlas_rebuild(*store, *bin, context.run());
    std::printf("%s", atlas_rebuild_text(r).c_str());
    context.write_summary(r);
  });

  auto rotate = std::make_shared<bool>(false);
  auto* rekey = atlas->add_subcommand("rekey", "Put the store's pseudonyms under its key file ([privacy] key_file)");
  rekey->add_option("store", *store, "Atlas store")->required();
  rekey->add_flag("--rotate", *rotate, "Hash a keyed store's pseudonyms under one more, new key");
  rekey->callback([&context, store, rotate] {
    const AtlasRekeyRun r = run_atlas_rekey(*store, *rotate, context.run());
    std::printf("%s", atlas_rekey_text(r).c_str());
    context.write_summary(r);
  });

  add_atlas_inspect_commands(*atlas, context);
}

}  // namespace cranio::app
