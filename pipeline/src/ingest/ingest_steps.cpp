// The workflow's steps: a dry run's plan as JSON, and one study of it
// extracted or merged by a process of its own. Each step plans its study
// again from the study's files, so it chooses the same series and computes
// the ledger keys with the store's own key; the extraction and the merge
// are ingest's own (ingest_study.cpp).
#include <cranio/core.h>
#include <cranio/ingest.h>
#include <cranio/io.h>

#include <cmath>

#include "ingest_internal.h"

namespace cranio {
namespace {

namespace fs = std::filesystem;
using namespace ingest_detail;

const char* todo_name(Todo t) {
  switch (t) {
    case Todo::Process:
      return "process";
    case Todo::AlreadyDone:
      return "already_done";
    case Todo::Skipped:
      return "skipped";
    case Todo::Failed:
      return "failed";
  }
  return "process";
}

nlohmann::json read_json(const std::string& file, const std::string& role) {
  try {
    return nlohmann::json::parse(read_file_bytes(file));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("not valid JSON (") + e.what() + ")", {file, "", "", role});
  }
}

// The files of every series of the plan's study `ordinal`, and its label.
struct StudyFiles {
  std::vector<std::string> files;
  int total = 0;
};

StudyFiles study_files(const IngestStepRequest& rq) {
  const nlohmann::json j = read_json(rq.plan, "plan");
  const auto not_a_plan = [&](const std::string& why) {
    return InputError("not the JSON of an ingest dry run (" + why + ")", {rq.plan, "", "plan", "plan"},
                      "make it with: cranio --json PLAN ingest ARCHIVE --store STORE --dry-run --show-paths");
  };
  if (!j.is_object() || !j.contains("plan") || !j["plan"].is_object() || !j["plan"].contains("studies") ||
      !j["plan"]["studies"].is_array())
    throw not_a_plan("no plan.studies");
  const nlohmann::json& studies = j["plan"]["studies"];
  if (rq.study < 1 || rq.study > static_cast<int>(studies.size()))
    throw InputError("the plan has no study " + std::to_string(rq.study), {rq.plan, "", "--study", "plan"},
                     "give an ordinal from 1 to " + std::to_string(studies.size()));
  StudyFiles out;
  out.total = static_cast<int>(studies.size());
  try {
    for (const nlohmann::json& s : studies[static_cast<std::size_t>(rq.study - 1)].at("series"))
      for (const nlohmann::json& f : s.value("files", nlohmann::json::array()))
        out.files.push_back(f.get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw not_a_plan(std::string("study ") + std::to_string(rq.study) + ": " + e.what());
  }
  if (out.files.empty())
    throw InputError("the plan lists no files for study " + std::to_string(rq.study), {rq.plan, "", "files", "plan"},
                     "make the plan with --show-paths: the steps need each series' files");
  return out;
}

// The study planned again from its files (one study: its files are all one
// study's); with a store, keyed by its key and looked up in its ledger.
IngestPlan replan(const IngestStepRequest& rq, const StudyFiles& sf, const std::string& store, const Run& run) {
  Run quiet = run;
  quiet.output = {};
  IngestPlan plan = plan_ingest({sf.files, store, store.empty()}, quiet);
  if (plan.studies.size() != 1)
    throw InputError("the files of study " + std::to_string(rq.study) + " are not one study now (" +
                         std::to_string(plan.studies.size()) + " found)",
                     {rq.plan, "", "files", "plan"}, "the archive changed since the plan: make the plan again");
  PlannedStudy& p = plan.studies.front();
  p.label = "study " + std::to_string(rq.study) + " of " + std::to_string(sf.total) + " (" + p.key.substr(0, 8) + ")";
  return plan;
}

fs::path sidecar(const std::string& surface) {
  return surface + ".json";
}

// What `ingest extract` wrote beside the surface.
Extracted read_extraction(const std::string& file) {
  const nlohmann::json j = read_json(file, "surface");
  Extracted x;
  try {
    x.content_hash = j.at("content_hash").get<std::string>();
    x.error_code = j.at("error_code").get<std::string>();
    x.error = j.at("error").get<std::string>();
    const nlohmann::json& sec = j.at("seconds");
    x.seconds.read = sec.at("read").get<double>();
    x.seconds.mask = sec.at("mask").get<double>();
    x.seconds.surface = sec.at("surface").get<double>();
    x.seconds.cleanup = sec.at("cleanup").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("not what ingest extract writes (") + e.what() + ")", {file, "", "", "surface"},
                     "extract the study again with cranio ingest extract");
  }
  if (x.error_code.empty() && x.content_hash.size() != 64)
    throw InputError("no content hash for the surface", {file, "", "content_hash", "surface"},
                     "extract the study again with cranio ingest extract");
  return x;
}

}  // namespace

nlohmann::json ingest_plan_json(const IngestRun& r, const IngestRequest& rq, bool show_paths) {
  nlohmann::json studies = nlohmann::json::array();
  int ordinal = 0;
  for (const PlannedStudy& p : r.plan.studies) {
    nlohmann::json series = nlohmann::json::array();
    for (std::size_t i = 0; i < p.series.size(); ++i) {
      const PlannedSeries& s = p.series[i];
      nlohmann::json js = {{"series_number", s.series_number},
                           {"modality", s.modality},
                           {"slices", s.slices},
                           {"taken", static_cast<int>(i) == p.chosen},
                           {"reason_code", s.verdict.reason_code}};
      if (!std::isnan(s.slice_spacing_mm)) js["slice_spacing_mm"] = s.slice_spacing_mm;
      if (show_paths) js["files"] = s.files;
      series.push_back(js);
    }
    studies.push_back({{"ordinal", ++ordinal},
                       {"label", p.label},
                       {"bin", p.bin},
                       {"todo", todo_name(classify(p, false))},
                       {"reason_code", p.reason_code},
                       {"series", series}});
  }
  nlohmann::json out = {{"studies", studies}};
  if (show_paths) out["roots"] = rq.roots;
  return out;
}

IngestStepRun run_ingest_extract(const IngestStepRequest& rq, const Run& run) {
  require_mesh_output(rq.surface, "--output");
  const IngestPlan plan = replan(rq, study_files(rq), "", run);
  const PlannedStudy& p = plan.studies.front();
  IngestStepRun out;
  out.label = p.label;
  if (p.chosen < 0 || p.bin.empty())
    throw InputError(p.label + " is not to be processed (" + p.reason_code + ")", {rq.plan, "", "--study", "plan"},
                     "the workflow extracts only the studies whose todo is process");
  Extracted x = extract(p.series[static_cast<std::size_t>(p.chosen)], p.label, run);
  if (x.error_code.empty()) write_mesh(x.surface, rq.surface);
  const nlohmann::json j = {{"content_hash", x.content_hash},
                            {"seconds", stage_seconds_json(x.seconds)},
                            {"error_code", x.error_code},
                            {"error", x.error}};
  // Written last: its presence means the step is complete.
  write_text_atomically(sidecar(rq.surface), j.dump(2) + "\n");
  out.outcome = x.error_code.empty() ? "extracted" : "failed";
  out.line = p.label + (x.error_code.empty() ? ": extracted" : ": failed: " + x.error);
  return out;
}

IngestStepRun run_ingest_merge(const IngestStepRequest& rq, const Run& run) {
  std::error_code ec;
  if (!fs::exists(fs::path(rq.store) / "catalog.sqlite", ec))
    throw InputError("not a cranio atlas store (no catalog.sqlite)", {rq.store, "", "--store", "store"},
                     "create it once before the merges: cranio atlas init " + rq.store);
  // Both inputs are checked before the store is opened for writing.
  Extracted x = read_extraction(sidecar(rq.surface).string());
  const StudyFiles sf = study_files(rq);
  const IngestPlan plan = replan(rq, sf, rq.store, run);
  const PlannedStudy& p = plan.studies.front();
  IngestStepRun out;
  out.label = p.label;
  ++out.counts.studies;
  const bool retry = run.settings.ingest.retry_failed;
  const Todo t = classify(p, retry);
  if (t != Todo::Process) {
    tally(p, t, out.counts);
    out.outcome = todo_name(t);
    out.line = p.label + ": " + (t == Todo::AlreadyDone ? "done in an earlier run" : p.reason);
    return out;
  }
  if (x.error_code.empty()) {
    x.surface = read_mesh(rq.surface);
    x.surface.frame = Frame::Lps;  // as extracted; PLY does not state it
  }
  record_ledger(rq.store, plan_rows(plan, retry));
  out.line = merge_one(rq.store, p, x, run, out.counts);
  out.outcome = out.counts.added > 0 ? "added" : out.counts.failed > 0 ? "failed" : "skipped";
  return out;
}

}  // namespace cranio
