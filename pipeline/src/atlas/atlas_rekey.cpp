// `cranio atlas rekey`: a store's pseudonyms put under its key file.
#include <cranio/core.h>
#include <cranio/core/text_format.h>
#include <cranio/pipeline.h>

namespace cranio {

AtlasRekeyRun run_atlas_rekey(const std::string& store, bool rotate, const Run& run) {
  require_input_path(store, "store");
  return {store, rekey_store(store, run.settings.privacy, rotate, run.settings.atlas.store)};
}

void to_json(nlohmann::json& j, const AtlasRekeyRun& r) {
  const RekeyResult& k = r.result;
  j = {{"created_key_file", k.created_key_file},
       {"migrated", k.migrated},
       {"layers", k.layers},
       {"subjects", k.subjects},
       {"scans", k.scans},
       {"ledger_rows", k.ledger_rows}};
}

std::string atlas_rekey_text(const AtlasRekeyRun& r) {
  const RekeyResult& k = r.result;
  std::string out = strf("%s %s: %d subject keys (%d scans) and %d ledger rows now keyed by %s (%d key%s)\n",
                         k.migrated ? "re-keyed" : "rotated", r.store.c_str(), k.subjects, k.scans, k.ledger_rows,
                         k.key_file.c_str(), k.layers, k.layers == 1 ? "" : "s");
  if (k.created_key_file) out += "made the key file " + k.key_file + ": back it up, apart from the store\n";
  return out;
}

}  // namespace cranio
