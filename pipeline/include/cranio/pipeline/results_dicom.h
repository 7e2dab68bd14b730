// A comparison's results into the patient's record (docs/dicom.md): the
// report and the findings as DICOM objects in a new series of the child's
// study, and `cranio pacs store`. Part of the pipeline stage.
#pragma once

#include <cranio/dicom_results.h>
#include <cranio/pacs.h>
#include <cranio/pipeline/settings.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace cranio {

struct Finding;

// Where a comparison's results go besides its folder.
struct ResultsDicomRequest {
  std::filesystem::path out_dir;  // --dicom-out; empty: no DICOM objects
  StudyLookup study;              // --study / --patient-id: the study by C-FIND when no input is a DICOM CT
  std::optional<PacsNode> pacs;   // --pacs HOST:PORT:AE
  bool store = false;             // --store-to-pacs
  int commit_port = 0;            // --commit-port: ask for storage commitment, answered here
  [[nodiscard]] bool wanted() const { return !out_dir.empty(); }
};

struct ResultsDicomRun {
  DicomResults objects;
  std::string study_source;  // "CT header" or "C-FIND"
  std::optional<PacsStoreResult> stored;
};
// File names, kinds and the store's counts: no UIDs and no identifiers.
void to_json(nlohmann::json& j, const ResultsDicomRun& r);
std::string results_dicom_text(const ResultsDicomRun& r);

// "HOST:PORT:AE". Throws InputError naming --pacs.
PacsNode parse_pacs_node(const std::string& text);

// The code of a finding's measure and of a unit (docs/dicom.md, "Codes").
// Throws ComputationError for a measure or unit without one.
SrCode finding_code(const std::string& measure);
SrCode ucum_unit(const std::string& unit);
// The findings as the structured report holds them.
std::vector<SrMeasure> sr_measures(const std::vector<Finding>& findings);

// Checks the flags before any work is done (exit 3 with what is missing).
// `ct_input`: scan a is a DICOM CT series, whose header names the study.
void check_results_dicom_request(const ResultsDicomRequest& request, bool ct_input);

// The patient and study of the DICOM series in `folder` that the CT reader
// takes (the one of an allowed modality, [dicom] allowed_modalities).
// Throws InputError when there is not exactly one.
PatientStudy ct_series_patient(const std::string& folder, const Run& run);

// Writes the objects for `findings` and `pdf`, into the study of
// `ct_patient` (scan a's CT header) or, when that is empty, of the C-FIND;
// sends them with request.store.
ResultsDicomRun write_results_dicom(const ResultsDicomRequest& request, const PatientStudy& ct_patient,
                                    const std::vector<Finding>& findings, const std::filesystem::path& pdf,
                                    const std::string& title, const Run& run);

// `cranio pacs store DIR --pacs HOST:PORT:AE`.
struct PacsStoreCommand {
  std::filesystem::path dir;
  PacsNode node;
  int commit_port = 0;
};
struct PacsStoreRun {
  PacsStoreResult result;
  std::vector<std::string> files;  // names inside dir
};
PacsStoreRun run_pacs_store(const PacsStoreCommand& command, const Run& run);
// The counts and the file names: the `pacs store --json` summary.
void to_json(nlohmann::json& j, const PacsStoreResult& r);
void to_json(nlohmann::json& j, const PacsStoreRun& r);
std::string pacs_store_text(const PacsStoreResult& r);

}  // namespace cranio
