// --dicom-out and --store-to-pacs: the study the results join, the objects,
// and the C-STORE (docs/dicom.md).
#include <cranio/core.h>
#include <cranio/pipeline.h>
#include <cranio/pipeline/results_dicom.h>

#include <algorithm>

namespace cranio {
namespace {

const char* kNoStudyHint =
    "compare a DICOM CT series (its header names the study), or name the study with --study ACCESSION or "
    "--patient-id ID and --pacs HOST:PORT:AE";

bool has_lookup(const StudyLookup& s) {
  return !s.accession_number.empty() || !s.patient_id.empty();
}

PatientStudy results_study(const ResultsDicomRequest& rq, const PatientStudy& ct_patient, const Run& run) {
  if (!ct_patient.empty() && !has_lookup(rq.study)) return ct_patient;
  PatientStudy p = pacs_find_patient_study(*rq.pacs, rq.study, run.settings.pacs);
  if (!ct_patient.empty() && p.study_uid != ct_patient.study_uid)
    throw InputError(
        "the study found on the PACS is not the one of the CT compared",
        ErrorContext("", "", has_lookup(rq.study) && !rq.study.accession_number.empty() ? "--study" : "--patient-id"),
        "leave --study and --patient-id out: the CT's header names its study");
  return p;
}

}  // namespace

PatientStudy ct_series_patient(const std::string& folder, const Run& run) {
  const std::string allowed = "," + run.settings.dicom.allowed_modalities + ",";
  const SeriesDiscovery found = discover_series(folder);
  std::vector<const DicomSeries*> taken;
  for (const DicomSeries& s : found.series)
    if (!s.files.empty() && allowed.find("," + s.modality + ",") != std::string::npos) taken.push_back(&s);
  if (taken.size() != 1)
    throw InputError(std::to_string(taken.size()) + " series of an allowed modality: which study do the results join?",
                     ErrorContext(folder, "", "", "--dicom-out"), "name the study with --study or --patient-id");
  return read_patient_study(taken.front()->files.front());
}

PacsNode parse_pacs_node(const std::string& text) {
  const auto first = text.find(':');
  const auto last = text.rfind(':');
  PacsNode n;
  bool ok = first != std::string::npos && last != first && first > 0 && last + 1 < text.size();
  if (ok) {
    n.host = text.substr(0, first);
    n.called_ae = text.substr(last + 1);
    const std::string port = text.substr(first + 1, last - first - 1);
    ok = !port.empty() && port.size() <= 5 && std::all_of(port.begin(), port.end(), ::isdigit);
    if (ok) n.port = std::stoi(port);
    ok = ok && n.port > 0 && n.port <= 65535 && n.called_ae.size() <= 16;
  }
  if (!ok)
    throw InputError("not a PACS address: \"" + text + "\"", ErrorContext("", "", "--pacs"),
                     "give HOST:PORT:AE, e.g. pacs.hospital.org:104:PACS");
  return n;
}

void check_results_dicom_request(const ResultsDicomRequest& rq, bool ct_input) {
  if (!rq.wanted()) {
    if (rq.store || has_lookup(rq.study))
      throw InputError("--store-to-pacs, --study and --patient-id need --dicom-out DIR",
                       ErrorContext("", "", "--dicom-out"), "add --dicom-out DIR");
    return;
  }
  if (!rq.study.accession_number.empty() && !rq.study.patient_id.empty())
    throw InputError("name the study by one of --study and --patient-id", ErrorContext("", "", "--study"));
  if (!ct_input && !has_lookup(rq.study))
    throw InputError("the results have no study to join: scan a is not a DICOM CT series",
                     ErrorContext("", "", "--dicom-out"), kNoStudyHint);
  if ((has_lookup(rq.study) || rq.store) && !rq.pacs)
    throw InputError(rq.store ? "--store-to-pacs needs the PACS" : "finding the study needs the PACS",
                     ErrorContext("", "", "--pacs"), "add --pacs HOST:PORT:AE");
}

ResultsDicomRun write_results_dicom(const ResultsDicomRequest& rq, const PatientStudy& ct_patient,
                                    const std::vector<Finding>& findings, const std::filesystem::path& pdf,
                                    const std::string& title, const Run& run) {
  ResultsDicomRun out;
  DicomResultsInput in;
  in.patient = results_study(rq, ct_patient, run);
  out.study_source = in.patient.source;
  in.pdf = pdf;
  in.title = title;
  in.measures = sr_measures(findings);
  in.procedure = {"CRANIO-P01", kCranioCodingScheme, "Head surface shape analysis"};
  in.software_version = version();
  in.out_dir = rq.out_dir;
  out.objects = write_dicom_results(in, run.settings.dicom_output);
  run.info("DICOM results: " + std::to_string(out.objects.objects.size()) + " objects for the study from the " +
           out.study_source);
  if (rq.store) {
    PacsStoreRequest store;
    for (const DicomObject& o : out.objects.objects) store.files.push_back(o.file.string());
    store.commit_port = rq.commit_port;
    out.stored = pacs_store(*rq.pacs, store, run.settings.pacs);
  }
  return out;
}

void to_json(nlohmann::json& j, const ResultsDicomRun& r) {
  nlohmann::json objects = nlohmann::json::array();
  for (const DicomObject& o : r.objects.objects)
    objects.push_back({{"file", o.file.filename().string()}, {"kind", o.kind}});
  j = {{"objects", objects}, {"study_from", r.study_source}};
  if (r.stored) j["pacs_store"] = *r.stored;
}

void to_json(nlohmann::json& j, const PacsStoreResult& r) {
  j = {{"instances", r.instances},         {"sent", r.sent},
       {"already_there", r.already_there}, {"verified", r.verified},
       {"commitment", r.commitment},       {"committed", r.committed}};
}

void to_json(nlohmann::json& j, const PacsStoreRun& r) {
  j = {{"pacs_store", r.result}, {"files", r.files}};
}

std::string pacs_store_text(const PacsStoreResult& r) {
  return std::to_string(r.instances) + " instances: " + std::to_string(r.sent) + " sent, " +
         std::to_string(r.already_there) + " already on the PACS, " + std::to_string(r.verified) +
         " found there by C-FIND; storage commitment: " + r.commitment;
}

std::string results_dicom_text(const ResultsDicomRun& r) {
  std::string names;
  for (const DicomObject& o : r.objects.objects) names += (names.empty() ? "" : ", ") + o.file.filename().string();
  std::string s = "DICOM: " + names + " (a new series in the study from the " + r.study_source + ")";
  if (r.stored) s += "\n  PACS: " + pacs_store_text(*r.stored);
  return s;
}

PacsStoreRun run_pacs_store(const PacsStoreCommand& c, const Run& run) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(c.dir, ec))
    throw InputError("not a folder", ErrorContext(c.dir.string(), "", "", "DIR"), "give the folder --dicom-out wrote");
  PacsStoreRequest rq;
  PacsStoreRun out;
  for (const auto& e : fs::directory_iterator(c.dir, ec))
    if (e.is_regular_file() && e.path().extension() == ".dcm") rq.files.push_back(e.path().string());
  std::sort(rq.files.begin(), rq.files.end());
  if (rq.files.empty())
    throw InputError("the folder holds no .dcm files", ErrorContext(c.dir.string(), "", "", "DIR"),
                     "give the folder --dicom-out wrote");
  for (const std::string& f : rq.files) out.files.push_back(fs::path(f).filename().string());
  rq.commit_port = c.commit_port;
  out.result = pacs_store(c.node, rq, run.settings.pacs);
  return out;
}

}  // namespace cranio
