// `cranio atlas init|list|check|show|export|rebuild`, and the summaries and
// texts of `atlas add` and `atlas report`: the store's commands as typed
// results (docs/atlas.md).
#include <cranio/core/text_format.h>
#include <cranio/io.h>
#include <cranio/pipeline.h>

namespace cranio {
namespace {

// The store by its folder's name only: where it lives is nobody's business
// in a summary.
std::string store_name(const std::string& store) {
  return std::filesystem::path(store).filename().string();
}

nlohmann::json convergence_json(const BinSummary& b) {
  nlohmann::json conv = nlohmann::json::array();
  for (const MergeMeasures& m : b.convergence) conv.push_back(merge_measures_json(m));
  return conv;
}

}  // namespace

AtlasInitRun run_atlas_init(const std::string& store, bool keep_face, const Run& run) {
  init_store(store, run.settings.atlas, keep_face, run.settings.privacy);
  return {store, keep_face, key_file_path(store, run.settings.privacy)};
}
void to_json(nlohmann::json& j, const AtlasInitRun& r) {
  j = {{"store", store_name(r.store)}, {"keep_face", r.keep_face}};
}
std::string atlas_init_text(const AtlasInitRun& r) {
  return "created atlas store " + r.store + " (" + (r.keep_face ? "faces kept" : "faces cut below the brow") +
         ")\npseudonym key: " + r.key_file + " (keep it private, and back it up apart from the store)\n";
}

void to_json(nlohmann::json& j, const AtlasAddRun& run) {
  const AddResult& r = run.result;
  j = {{"bin", r.bin},
       {"members", r.members},
       {"frame", input_frame_json(run.frame)},
       {"measures", merge_measures_json(r.measures)},
       {"face", {{"cut", r.face.cut}, {"found", r.face.found}, {"removed_area_mm2", r.face.removed_area_mm2}}},
       {"members_measured", run.members_measured}};
}
std::string atlas_add_text(const AtlasAddRun& run) {
  const AddResult& r = run.result;
  std::string out;
  if (run.frame.method != "code") out += "frame: " + input_frame_text(run.frame) + "\n";
  if (r.face.cut)
    out += strf(r.face.found ? "face: cut below the brow (%.0f mm^2 removed)\n"
                             : "face: none found, stored whole (%.0f mm^2 removed)\n",
                r.face.removed_area_mm2);
  if (r.members == 1)
    return out + strf("bin %s: started with this surface as its template (%lld vertices)\n", r.bin.c_str(),
                      static_cast<long long>(run.vertices));
  return out + strf(
                   "bin %s: member %d merged in %.2f s (registration rms %.3f mm, %s); change: coordinate %.4f mm, "
                   "normal %.4f rad\n",
                   r.bin.c_str(), r.members, r.measures.seconds, r.measures.registration_rms,
                   r.measures.registration_converged ? "converged" : "NOT converged", r.measures.d_coordinate,
                   r.measures.d_normal);
}

AtlasListRun run_atlas_list(const std::string& store, const Run&) {
  return {list_store(store)};
}
void to_json(nlohmann::json& j, const AtlasListRun& r) {
  j = {{"bins", nlohmann::json::array()}};
  for (const BinSummary& b : r.bins)
    j["bins"].push_back({{"bin", b.name},
                         {"members", b.members},
                         {"revision", b.revision},
                         {"updated", b.updated},
                         {"statistic", b.statistic},
                         {"convergence", convergence_json(b)}});
}
std::string atlas_list_text(const AtlasListRun& r) {
  std::string out = strf("%-10s %8s %9s %-21s %14s\n", "bin", "members", "revision", "updated", "last_change_mm");
  for (const BinSummary& b : r.bins) {
    const double last = b.convergence.empty() ? 0.0 : b.convergence.back().d_coordinate;
    out += strf("%-10s %8d %9d %-21s %14.5f\n", b.name.c_str(), b.members, b.revision, b.updated.c_str(), last);
  }
  return out;
}

AtlasCheckRun run_atlas_check(const std::string& store, const Run& run) {
  return {store, check_store(store, run.settings.privacy)};
}
void to_json(nlohmann::json& j, const AtlasCheckRun& r) {
  j = {{"consistent", r.report.consistent},
       {"problems", r.report.problems},
       {"orphan_files", r.report.orphan_files},
       {"open_to_others", r.report.open_to_others.size()},
       {"key_file", r.report.key_file}};
}
std::string atlas_check_text(const AtlasCheckRun& r) {
  std::string out;
  for (const std::string& p : r.report.problems) out += "problem: " + p + "\n";
  if (r.report.key_file == "missing")
    out += "note: the store's key file is missing: subjects and studies cannot be linked until it is restored\n";
  if (r.report.consistent)
    out += strf("store %s is consistent (%d orphan files from interrupted updates, ignored)\n", r.store.c_str(),
                r.report.orphan_files);
  return out;
}
void require_consistent(const AtlasCheckRun& r) {
  if (r.report.consistent) return;
  const std::size_t n = r.report.problems.size();
  throw InputError("the store is inconsistent: " + (n > 0 ? r.report.problems.front() : std::string("no details")) +
                       (n > 1 ? " (and " + std::to_string(n - 1) + " more)" : ""),
                   ErrorContext(r.store),
                   "each problem line says its fix; a damaged file: restore from a backup, or rebuild the bins named");
}

AtlasShowRun run_atlas_show(const std::string& store, const std::string& bin, const Run& run) {
  (void)parse_bin(bin, run.settings.atlas);  // a bad name is an error before the store is opened
  return {show_bin(store, bin)};
}
void to_json(nlohmann::json& j, const AtlasShowRun& r) {
  j = {{"bin", r.bin.name}, {"members", r.bin.members}, {"convergence", convergence_json(r.bin)}};
}
std::string atlas_show_text(const AtlasShowRun& r) {
  const BinSummary& b = r.bin;
  std::string out = strf("bin %s: %d members, revision %d, updated %s, spread %s\n", b.name.c_str(), b.members,
                         b.revision, b.updated.c_str(), b.statistic.c_str());
  out += strf("%6s %12s %12s %14s %14s %8s %5s\n", "member", "coordinate", "normal", "mean_curv", "gauss_curv",
              "rms_mm", "conv");
  for (const MergeMeasures& m : b.convergence) {
    if (m.members == 1) {
      out += strf("%6d %12s %12s %14s %14s %8s %5s\n", 1, "template", "-", "-", "-", "-", "-");
      continue;
    }
    out += strf("%6d %12.5f %12.5f %14.4e %14.4e %8.3f %5s\n", m.members, m.d_coordinate, m.d_normal, m.d_mean,
                m.d_gaussian, m.registration_rms, m.registration_converged ? "yes" : "no");
  }
  return out;
}

AtlasExportRun run_atlas_export(const AtlasExportRequest& rq, const Run& run) {
  (void)parse_bin(rq.bin, run.settings.atlas);
  require_mesh_output(rq.output, "--output");
  const Atlas at = load_atlas(rq.store, rq.bin);
  write_mesh(atlas_to_mesh(at), rq.output);
  return {rq.bin, at.members, at.mesh.V.rows(), rq.output};
}
void to_json(nlohmann::json& j, const AtlasExportRun& r) {
  j = {{"bin", r.bin}, {"members", r.members}, {"vertices", r.vertices}, {"output", r.output.filename().string()}};
}
std::string atlas_export_text(const AtlasExportRun& r) {
  return strf("bin %s: %d members, %lld vertices -> %s\n", r.bin.c_str(), r.members, static_cast<long long>(r.vertices),
              r.output.string().c_str());
}

AtlasRebuildRun run_atlas_rebuild(const std::string& store, const std::string& bin, const Run& run) {
  (void)parse_bin(bin, run.settings.atlas);
  AtlasRebuildRun out{bin, rebuild_bin(store, bin, run.settings.atlas)};
  out.members_measured = bin_member_measures(store, bin, run, true).measured_now;
  return out;
}
void to_json(nlohmann::json& j, const AtlasRebuildRun& r) {
  j = {{"bin", r.bin}, {"max_difference_mm", r.max_difference_mm}, {"members_measured", r.members_measured}};
}
std::string atlas_rebuild_text(const AtlasRebuildRun& r) {
  return strf(
      "bin %s rebuilt; largest vertex difference to the previous revision %.3g mm; %d members' indices and scores "
      "measured\n",
      r.bin.c_str(), r.max_difference_mm, r.members_measured);
}

void to_json(nlohmann::json& j, const AtlasReportRun& r) {
  nlohmann::json pages = nlohmann::json::array();
  for (const auto& p : r.pages) pages.push_back(p.filename().string());
  j = {{"bins", r.bins}, {"pages", pages}};
}

}  // namespace cranio
