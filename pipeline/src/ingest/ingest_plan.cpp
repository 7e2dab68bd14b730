// plan_ingest: the archive indexed, each study's series chosen, its bin
// found from the headers, and the ledger's earlier verdicts looked up.
// Writes nothing.
#include <cranio/core.h>
#include <cranio/ingest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cranio {
namespace {

namespace fs = std::filesystem;

bool store_exists(const std::string& store) {
  std::error_code ec;
  return !store.empty() && fs::exists(fs::path(store) / "catalog.sqlite", ec);
}

PlannedSeries plan_series(const ArchiveSeries& s, const SeriesVerdict& v, const PseudonymKey& key) {
  PlannedSeries p;
  p.key = series_ledger_key(key, s.sop_instance_uids);
  p.series_number = s.series_number;
  p.modality = s.series.modality;
  p.slices = s.series.slices;
  p.slice_spacing_mm = s.slice_spacing_mm;
  p.verdict = v;
  p.files = s.series.files;
  return p;
}

// Why no series of the study is taken: the distinct reasons of its series.
std::string no_series_reason(const StudySelection& sel) {
  std::vector<std::string> codes;
  for (const SeriesVerdict& v : sel.verdicts)
    if (std::find(codes.begin(), codes.end(), v.reason_code) == codes.end()) codes.push_back(v.reason_code);
  std::string list;
  for (const std::string& c : codes) list += (list.empty() ? "" : ", ") + c;
  return "no eligible series (" + (list.empty() ? std::string("none with images") : list) + ")";
}

// The bin of the chosen series' demographics, or the reason there is none.
void place_in_bin(PlannedStudy& p, const ArchiveSeries& chosen, const AtlasOptions& atlas) {
  p.age_months = chosen.demographics.age_months;
  p.sex = chosen.demographics.sex;
  if (std::isnan(p.age_months)) {
    p.reason_code = "no_age";
    p.reason = "no PatientAge, and no birth and study dates to compute it";
    return;
  }
  if (p.sex != "F" && p.sex != "M") {
    p.reason_code = "no_sex";
    p.reason = "PatientSex is not F or M; atlas bins are by sex";
    return;
  }
  try {
    p.bin = bin_for(p.age_months, p.sex, atlas).name();
  } catch (const InputError& e) {
    p.reason_code = "age_out_of_range";
    p.reason = e.problem();
  }
}

PlannedStudy plan_study(const ArchiveStudy& study, const PseudonymKey& key, const Settings& s) {
  PlannedStudy p;
  p.key = study_ledger_key(key, study.study_uid);
  p.order_key = sha256_hex(study.study_uid);
  const StudySelection sel = select_head_ct(study, s.selection);
  for (std::size_t i = 0; i < study.series.size(); ++i)
    p.series.push_back(plan_series(study.series[i], sel.verdicts[i], key));
  p.chosen = sel.chosen;
  if (!study.series.empty()) p.study_date = study.series.front().study_date;
  if (p.chosen < 0) {
    p.reason_code = "no_eligible_series";
    p.reason = no_series_reason(sel);
    return p;
  }
  place_in_bin(p, study.series[static_cast<std::size_t>(p.chosen)], s.atlas);
  return p;
}

}  // namespace

std::string study_ledger_key(const PseudonymKey& key, const std::string& study_uid) {
  return ledger_key(key, "study\n" + study_uid);
}

std::string series_ledger_key(const PseudonymKey& key, const std::vector<std::string>& uids) {
  std::string text = "series\n";
  for (std::size_t i = 0; i < uids.size(); ++i) text += (i == 0 ? "" : "\n") + uids[i];
  return ledger_key(key, text);
}

IngestPlan plan_ingest(const IngestRequest& rq, const Run& run) {
  if (rq.roots.empty()) throw InputError("no archive folder given", {}, "give folders or DICOMDIR files to ingest");
  IngestPlan plan;
  const bool exists = store_exists(rq.store);
  // A dry run without a store keys the plan with a fixed key: there are no
  // ledger rows to match.
  plan.key = exists ? store_key(rq.store, run.settings.privacy) : plan_only_key();
  run.info("indexing the archive");
  ArchiveIndex index = index_archive(rq.roots);
  plan.unreadable = std::move(index.unreadable);
  plan.files_scanned = index.files_scanned;
  plan.non_dicom_files = index.non_dicom_files;
  plan.dicomdirs = index.dicomdirs;
  std::map<std::string, LedgerEntry> ledger;
  if (exists)
    for (LedgerEntry& e : read_ledger(rq.store)) ledger[e.series_key] = std::move(e);
  for (const ArchiveStudy& study : index.studies) {
    PlannedStudy p = plan_study(study, plan.key, run.settings);
    if (p.chosen >= 0) {
      const auto it = ledger.find(p.series[static_cast<std::size_t>(p.chosen)].key);
      if (it != ledger.end()) {
        p.in_ledger = true;
        p.previous = it->second.state;
        if (it->second.state != LedgerState::Pending) {
          p.reason_code = it->second.reason_code;
          p.reason = it->second.reason;
        }
      }
    }
    plan.studies.push_back(std::move(p));
  }
  // Merge order: study date, then an unkeyed hash of the study UID. It is
  // independent of paths and of the store's key, so every store built from
  // the same archive, and a dry run's plan, merge in the same order.
  std::stable_sort(plan.studies.begin(), plan.studies.end(), [](const PlannedStudy& a, const PlannedStudy& b) {
    return a.study_date != b.study_date ? a.study_date < b.study_date : a.order_key < b.order_key;
  });
  for (std::size_t i = 0; i < plan.studies.size(); ++i) {
    std::ostringstream label;
    label << "study " << i + 1 << " of " << plan.studies.size() << " (" << plan.studies[i].key.substr(0, 8) << ")";
    plan.studies[i].label = label.str();
  }
  return plan;
}

}  // namespace cranio
