// write_dicom_results: the results series (an Encapsulated PDF and the
// structured report) for the patient's study.
#include <cranio/core/error.h>

#include "dicom_modules.h"

namespace cranio {

DicomResults write_dicom_results(const DicomResultsInput& in, const DicomOutputOptions& o) {
  if (in.patient.empty())
    throw InputError("the results have no study to join", ErrorContext(in.out_dir.string(), "", "", "--dicom-out"),
                     "compare a DICOM CT series, or name the study with --study ACCESSION or --patient-id ID and "
                     "--pacs HOST:PORT:AE");
  std::error_code ec;
  std::filesystem::create_directories(in.out_dir, ec);
  if (ec) throw EnvironmentError("cannot create the folder (" + ec.message() + ")", ErrorContext(in.out_dir.string()));
  const report_detail::DicomNow now = report_detail::dicom_now();
  DicomResults out;
  if (!in.pdf.empty()) {
    const report_detail::SeriesIds pdf{new_dicom_uid(o.uid_root), o.series_number, o.series_description + " report"};
    out.objects.push_back(report_detail::write_encapsulated_pdf(in, pdf, o, now));
  }
  const report_detail::SeriesIds sr{new_dicom_uid(o.uid_root), o.series_number + 1, o.series_description + " measures"};
  out.objects.push_back(report_detail::write_measurement_report(in, sr, o, now));
  return out;
}

}  // namespace cranio
