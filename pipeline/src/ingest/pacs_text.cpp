// `cranio pacs find` and the text and JSON forms of the PACS commands, and
// the sum of an ingest's batches. Studies are named by ordinal and a hash
// prefix; UIDs and dates only when show_identifiers asks for them.
#include <cranio/ingest.h>

#include <cmath>
#include <sstream>

namespace cranio {

PacsFindRun run_pacs_find(const PacsRequest& rq, const Run& run) {
  PacsFindRun out;
  out.studies = pacs_find(rq.node, rq.query, run.settings.pacs);
  return out;
}

namespace {

std::string handle(const std::string& uid) {
  return sha256_hex(uid).substr(0, 8);
}

std::string age_text(double months) {
  if (std::isnan(months)) return "age unknown";
  std::ostringstream o;
  o.precision(3);
  o << months << " months";
  return o.str();
}

}  // namespace

std::string pacs_find_text(const PacsFindRun& r, bool show_identifiers) {
  std::ostringstream o;
  o << r.studies.size() << " studies\n";
  for (std::size_t i = 0; i < r.studies.size(); ++i) {
    const PacsStudy& s = r.studies[i];
    o << "study " << i + 1 << " (" << handle(s.study_uid) << "): " << age_text(s.demographics.age_months) << ", "
      << (s.demographics.sex.empty() ? "sex unknown" : s.demographics.sex) << ", " << s.series.size() << " series";
    if (show_identifiers) o << ", " << s.study_date << ", " << s.study_uid;
    o << "\n";
    for (const PacsSeries& se : s.series) {
      o << "  series " << se.series_number << ": " << se.modality << ", " << se.instances
        << (se.instances == 1 ? " instance" : " instances");
      if (show_identifiers) o << ", " << se.series_uid;
      o << "\n";
    }
  }
  return o.str();
}

nlohmann::json pacs_find_json(const PacsFindRun& r, bool show_identifiers) {
  nlohmann::json studies = nlohmann::json::array();
  for (const PacsStudy& s : r.studies) {
    nlohmann::json series = nlohmann::json::array();
    for (const PacsSeries& se : s.series) {
      nlohmann::json j = {{"number", se.series_number}, {"modality", se.modality}, {"instances", se.instances}};
      if (show_identifiers) j["series_uid"] = se.series_uid;
      series.push_back(j);
    }
    nlohmann::json j = {
        {"handle", handle(s.study_uid)},
        {"age_months",
         std::isnan(s.demographics.age_months) ? nlohmann::json(nullptr) : nlohmann::json(s.demographics.age_months)},
        {"sex", s.demographics.sex},
        {"series", series}};
    if (show_identifiers) {
      j["study_uid"] = s.study_uid;
      j["study_date"] = s.study_date;
    }
    studies.push_back(j);
  }
  return {{"studies", studies}};
}

void accumulate(IngestRun& t, const IngestRun& p) {
  t.studies += p.studies;
  t.added += p.added;
  t.skipped += p.skipped;
  t.failed += p.failed;
  t.already_done += p.already_done;
  t.pending += p.pending;
  for (const auto& [k, n] : p.added_by_bin) t.added_by_bin[k] += n;
  for (const auto& [k, n] : p.skipped_by_reason) t.skipped_by_reason[k] += n;
  for (const auto& [k, n] : p.failed_by_reason) t.failed_by_reason[k] += n;
  t.stage_seconds += p.stage_seconds;
  t.created_store = t.created_store || p.created_store;
}

std::string pacs_ingest_text(const PacsIngestRun& r) {
  std::ostringstream o;
  o << "retrieved " << r.retrieved_series << " series (" << std::lround(r.retrieve_seconds) << " s), judged "
    << r.sampled_series << " from one instance each\n";
  if (r.refused_instances + r.refused_associations > 0)
    o << "refused " << r.refused_instances << " instances not asked for and " << r.refused_associations
      << " associations from other nodes\n";
  o << ingest_summary_text(r.ingest, false);
  return o.str();
}

nlohmann::json pacs_ingest_json(const PacsIngestRun& r) {
  nlohmann::json j = ingest_run_json(r.ingest);
  j["retrieved_series"] = r.retrieved_series;
  j["sampled_series"] = r.sampled_series;
  j["retrieve_seconds"] = r.retrieve_seconds;
  j["refused_instances"] = r.refused_instances;
  j["refused_associations"] = r.refused_associations;
  return j;
}

}  // namespace cranio
