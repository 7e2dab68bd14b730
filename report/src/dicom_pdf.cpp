// The report as an Encapsulated PDF (PS3.3 A.45.1): the bytes of
// report.pdf unchanged, in the results series of the patient's study.
#include <cranio/core/atomic_file.h>
#include <cranio/core/error.h>

#include "dicom_modules.h"

namespace cranio::report_detail {

DicomObject write_encapsulated_pdf(const DicomResultsInput& in, const SeriesIds& series, const DicomOutputOptions& o,
                                   const DicomNow& now) {
  const std::string pdf = read_file_bytes(in.pdf);
  if (pdf.size() < 5 || pdf.compare(0, 5, "%PDF-") != 0)
    throw InputError("not a PDF file", ErrorContext(in.pdf.string(), "", "", "report.pdf"),
                     "run the comparison again with --pdf, so that report.pdf is printed");
  const DicomObject out = new_object("pdf", UID_EncapsulatedPDFStorage, in.out_dir / "results_pdf.dcm", series, o);
  DcmFileFormat file;
  DcmDataset& ds = *file.getDataset();
  put_common_modules(ds, in, series, "DOC", out, o, now);
  // SC Equipment: made by a workstation, not scanned.
  put(ds, DCM_ConversionType, "WSD");
  // Encapsulated Document module.
  put(ds, DCM_ContentDate, now.date);
  put(ds, DCM_ContentTime, now.time);
  put(ds, DCM_AcquisitionDateTime, now.date + now.time);
  // The report names no patient (docs/report.md): nothing identifying is burnt in.
  put(ds, DCM_BurnedInAnnotation, "NO");
  put(ds, DCM_DocumentTitle, in.title);
  put_code(ds, DCM_ConceptNameCodeSequence, {"18748-4", "LN", "Diagnostic imaging study"});
  put(ds, DCM_MIMETypeOfEncapsulatedDocument, "application/pdf");
  // OB needs an even length: a PDF reader ignores the pad byte after %%EOF.
  std::string bytes = pdf;
  if (bytes.size() % 2 != 0) bytes.push_back('\0');
  if (ds.putAndInsertUint8Array(DCM_EncapsulatedDocument, reinterpret_cast<const Uint8*>(bytes.data()),
                                static_cast<unsigned long>(bytes.size()))
          .bad())
    throw ComputationError("cannot set a DICOM element", ErrorContext("", "", "EncapsulatedDocument"));
  if (ds.putAndInsertUint32(DCM_EncapsulatedDocumentLength, static_cast<Uint32>(pdf.size())).bad())
    throw ComputationError("cannot set a DICOM element", ErrorContext("", "", "EncapsulatedDocumentLength"));
  save_dicom(file, out.file);
  return out;
}

}  // namespace cranio::report_detail
