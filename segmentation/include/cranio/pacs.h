// A PACS as an input: C-FIND at study, series and image level, and
// retrieval by C-GET or by C-MOVE to cranio's own storage SCP, through
// DCMTK's network classes (DcmSCU, DcmStorageSCP; private to this stage).
// Failed associations are retried with back-off.
//
// UIDs come back in the results because retrieval needs them; callers
// keep them in memory and never write them out (docs/ingest.md).
#pragma once

#include <cranio/core/patient_study.h>
#include <cranio/segmentation.h>

#include <string>
#include <vector>

namespace cranio {

// [pacs]: the network side of `cranio pacs ...`.
struct PacsOptions {
  std::string calling_ae = "CRANIO";  // cranio's AE title (--calling-ae)
  int timeout_s = 30;                 // connection, ACSE and DIMSE timeouts
  int retries = 3;                    // further attempts after a failed association or transfer
  double retry_backoff_s = 1.0;       // first wait; doubled after each failure
  int max_pdu = 65536;                // bytes
  // C-MOVE's storage SCP takes associations only from the PACS it sent the
  // C-MOVE to (calling AE = the PACS's AE title), and, when set, only from
  // this peer address (an IP, as the SCP sees it; "": any).
  std::string accept_from;
  // DICOM TLS (PS3.15) on every association and listener: C-FIND, C-GET,
  // C-MOVE and its storage SCP, C-STORE and Storage Commitment. PEM files;
  // the key unencrypted, readable by cranio's user only.
  bool tls = false;
  std::string tls_certificate;  // cranio's certificate, presented to the PACS
  std::string tls_private_key;  // its private key
  std::string tls_ca_file;      // the CA certificates the PACS's certificate must chain to
  bool tls_verify_peer = true;  // off: any peer certificate (testing only)
  // DICOM TLS security profile: "bcp195-nd" (TLS 1.2 and later, no fallback),
  // "bcp195" (may fall back to TLS 1.0 and the AES and Basic suites, for old
  // PACS) or "bcp195-extended" (TLS 1.2 only, also ECDSA suites).
  std::string tls_profile = "bcp195-nd";

  template <class V>
  void visit(V& v) {
    v("calling_ae", calling_ae);
    v("timeout_s", timeout_s);
    v("retries", retries);
    v("retry_backoff_s", retry_backoff_s);
    v("max_pdu", max_pdu);
    v("accept_from", accept_from);
    v("tls", tls);
    v("tls_certificate", tls_certificate);
    v("tls_private_key", tls_private_key);
    v("tls_ca_file", tls_ca_file);
    v("tls_verify_peer", tls_verify_peer);
    v("tls_profile", tls_profile);
  }
};

struct PacsNode {
  std::string host;
  int port = 104;
  std::string called_ae;
};

struct PacsQuery {
  std::string modality = "CT";  // matched against ModalitiesInStudy; empty: any
  std::string study_date;       // DICOM date or range: "20250101-20251231", "-20240630", ""
  double age_from_months = std::numeric_limits<double>::quiet_NaN();  // filtered here (AS has no range matching)
  double age_to_months = std::numeric_limits<double>::quiet_NaN();
};

struct PacsSeries {
  std::string series_uid;
  std::string modality;
  int series_number = 0;
  int instances = 0;  // NumberOfSeriesRelatedInstances (0: not reported)
};

struct PacsStudy {
  std::string study_uid;
  std::string study_date;  // for ordering only
  Demographics demographics;
  std::vector<PacsSeries> series;  // by SeriesNumber
};

// C-FIND at study level (filtered by age), then at series level for each
// study. Throws InputError when the PACS cannot be reached or refuses the
// association after the retries, or answers the query with an error.
std::vector<PacsStudy> pacs_find(const PacsNode& node, const PacsQuery& query, const PacsOptions& options = {});

// C-FIND at image level: the SOPInstanceUIDs of a series, sorted.
std::vector<std::string> pacs_find_instances(const PacsNode& node, const std::string& study_uid,
                                             const std::string& series_uid, const PacsOptions& options = {});

enum class RetrieveMethod { Get, Move };

struct RetrieveRequest {
  std::string study_uid, series_uid;
  std::string sop_instance_uid;  // non-empty: that instance only
  // The series' SOP Instance UIDs, sorted: only these are stored (empty:
  // any instance of the study and series). Every other instance that
  // arrives is refused with status 0124 (not authorised) and counted.
  std::vector<std::string> sop_instance_uids;
  std::string folder;  // created; files get names without UIDs
  RetrieveMethod method = RetrieveMethod::Get;
  int move_port = 0;    // C-MOVE: the port cranio's storage SCP listens on
  std::string move_ae;  // C-MOVE destination AE title; empty: options.calling_ae
};

struct RetrieveResult {
  int files = 0;      // received and written
  int completed = 0;  // sub-operations the PACS reports completed
  int failed = 0;     // and failed
  int attempts = 0;
  int refused_instances = 0;     // of another study, series or instance than asked for
  int refused_associations = 0;  // C-MOVE: from another AE title or peer than the PACS
};

// The study the results of a comparison join, found by C-FIND at study
// level: by accession number, or by patient ID (then the patient must have
// exactly one study). Throws InputError unless exactly one study matches.
struct StudyLookup {
  std::string accession_number;  // --study
  std::string patient_id;        // --patient-id
};
PatientStudy pacs_find_patient_study(const PacsNode& node, const StudyLookup& lookup, const PacsOptions& options = {});

struct PacsStoreResult {
  int instances = 0;      // DICOM files given
  int sent = 0;           // stored by C-STORE in this call
  int already_there = 0;  // found on the PACS before sending: not sent again
  int verified = 0;       // found by C-FIND after sending
  int attempts = 0;       // associations opened for C-STORE
  // Storage Commitment (Push Model): requested when the PACS accepts the
  // SOP class and a port for its answer is given.
  std::string commitment = "not offered";  // "committed", "not offered", "no answer", "refused: ..."
  int committed = 0;                       // instances the PACS took responsibility for
};

struct PacsStoreRequest {
  std::vector<std::string> files;  // DICOM files (Part 10)
  int commit_port = 0;             // cranio's port for the commitment's N-EVENT-REPORT; 0: none asked
  double commit_wait_s = 30.0;     // how long to wait for it
};

// Sends the files by C-STORE (retried with back-off), skipping instances
// the PACS already holds, then checks by C-FIND at image level that every
// instance arrived, and asks for Storage Commitment where offered. Throws
// InputError when an instance cannot be stored or is missing afterwards.
PacsStoreResult pacs_store(const PacsNode& node, const PacsStoreRequest& request, const PacsOptions& options = {});

// Retrieves a series (or one instance) into request.folder. Throws
// InputError when, after the retries, the association fails, the PACS
// reports failed sub-operations, or fewer files arrive than it completed.
RetrieveResult pacs_retrieve(const PacsNode& node, const RetrieveRequest& request, const PacsOptions& options = {});

}  // namespace cranio
