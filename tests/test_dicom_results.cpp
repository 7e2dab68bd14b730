// The results as DICOM objects (docs/dicom.md): every concept of the
// structured report is coded and every private code is documented; the
// flags that name the study are checked before any work; UIDs keep their
// form. The round trip through a PACS is Pacs.TheResults* (test_pacs.cpp).
#include <gtest/gtest.h>

#include <cranio/pipeline.h>

#include <regex>
#include <set>

#include "test_support.h"
// DCMTK: osconfig.h first.
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>
#include <dcmtk/dcmsr/dsrdoc.h>

namespace cranio::test {
namespace {
namespace fs = std::filesystem;

PatientStudy a_patient() {
  PatientStudy p;
  p.patient_name = "DOE^JANE";
  p.patient_id = "ID-42";
  p.patient_birth_date = "20260101";
  p.patient_sex = "F";
  p.study_uid = "2.25.1234";
  p.study_date = "20260601";
  p.accession_number = "ACC-42";
  return p;
}

// Every finding comparison_findings makes, with and without an atlas.
std::vector<Finding> every_finding() {
  CompareRun plain;
  std::vector<Finding> out = comparison_findings(plain);
  CompareRun with_atlas;
  with_atlas.atlas.emplace();
  for (Finding& f : comparison_findings(with_atlas))
    if (std::none_of(out.begin(), out.end(), [&](const Finding& g) { return g.measure == f.measure; }))
      out.push_back(f);
  out[0].value = 7.4;  // one measured value with its range
  out[0].normal_low = 0.0;
  out[0].normal_high = 3.5;
  out[0].outside_normal = true;
  out[0].severity = "CHOA level 3: moderate";
  return out;
}

struct Concepts {
  std::vector<DSRCodedEntryValue> codes;  // concept names, coded values and units
  int nums = 0;
};

Concepts read_concepts(const fs::path& sr) {
  DcmFileFormat file;
  EXPECT_TRUE(file.loadFile(OFFilename(sr.c_str())).good());
  DSRDocument doc;
  EXPECT_TRUE(doc.read(*file.getDataset()).good());
  Concepts out;
  DSRDocumentTree& tree = doc.getTree();
  if (tree.gotoRoot() == 0) return out;
  do {
    DSRContentItem& item = tree.getCurrentContentItem();
    out.codes.push_back(item.getConceptName());
    if (item.getValueType() == DSRTypes::VT_Code) out.codes.push_back(item.getCodeValue());
    if (item.getValueType() == DSRTypes::VT_Num) {
      ++out.nums;
      const DSRNumericMeasurementValue& v = item.getNumericValue();
      out.codes.push_back(v.getNumericValue().empty() ? v.getNumericValueQualifier() : v.getMeasurementUnit());
    }
  } while (tree.iterate() > 0);
  return out;
}

// The private codes docs/dicom.md lists: "| CRANIO-M01 | ...".
std::set<std::string> documented_private_codes() {
  const std::string doc = read_file(fs::path(CRANIO_SOURCE_DIR) / "docs" / "dicom.md");
  std::set<std::string> out;
  const std::regex row(R"(\|\s*(CRANIO-[A-Z][0-9]+)\s*\|)");
  for (auto it = std::sregex_iterator(doc.begin(), doc.end(), row); it != std::sregex_iterator(); ++it)
    out.insert((*it)[1]);
  return out;
}

TEST(DicomResults, EveryConceptOfTheReportIsCodedAndEveryPrivateCodeDocumented) {
  ScratchDir dir;
  write_file(dir / "report.pdf", "%PDF-1.4\n% a stand-in\n%%EOF\n");
  DicomResultsInput in;
  in.patient = a_patient();
  in.pdf = dir / "report.pdf";
  const std::vector<Finding> findings = every_finding();
  in.measures = sr_measures(findings);
  in.procedure = {"CRANIO-P01", kCranioCodingScheme, "Head surface shape analysis"};
  in.out_dir = dir / "dicom";
  const DicomResults r = write_dicom_results(in);
  ASSERT_EQ(r.objects.size(), 2u);
  EXPECT_NE(r.objects[0].series_uid, r.objects[1].series_uid) << "a series holds one modality";

  const Concepts c = read_concepts(r.objects[1].file);
  EXPECT_EQ(c.nums, static_cast<int>(findings.size()) + 2) << "one NUM per finding, and the range limits of one";
  const std::set<std::string> schemes{"DCM", "SCT", "LN", "UCUM", "RFC5646", kCranioCodingScheme};
  const std::set<std::string> documented = documented_private_codes();
  EXPECT_GE(documented.size(), 10u);
  std::set<std::string> used;
  for (const DSRCodedEntryValue& code : c.codes) {
    EXPECT_FALSE(code.getCodeValue().empty()) << code.getCodeMeaning();
    EXPECT_FALSE(code.getCodeMeaning().empty()) << code.getCodeValue();
    EXPECT_EQ(schemes.count(code.getCodingSchemeDesignator().c_str()), 1u) << code.getCodingSchemeDesignator();
    if (code.getCodingSchemeDesignator() == kCranioCodingScheme) {
      used.insert(code.getCodeValue().c_str());
      EXPECT_EQ(documented.count(code.getCodeValue().c_str()), 1u) << code.getCodeValue() << " is not in docs/dicom.md";
    }
  }
  for (const Finding& f : findings)
    EXPECT_EQ(used.count(finding_code(f.measure).value) + (f.measure == "head circumference"), 1u) << f.measure;
  EXPECT_THROW(finding_code("an unknown measure"), ComputationError);

  // The PDF's bytes are kept exactly, and the patient's study is joined.
  DcmFileFormat pdf;
  ASSERT_TRUE(pdf.loadFile(OFFilename(r.objects[0].file.c_str())).good());
  const Uint8* bytes = nullptr;
  unsigned long n = 0;
  Uint32 length = 0;
  ASSERT_TRUE(pdf.getDataset()->findAndGetUint8Array(DCM_EncapsulatedDocument, bytes, &n).good());
  ASSERT_TRUE(pdf.getDataset()->findAndGetUint32(DCM_EncapsulatedDocumentLength, length).good());
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(bytes), length), read_file(dir / "report.pdf"));
  OFString study, id;
  pdf.getDataset()->findAndGetOFString(DCM_StudyInstanceUID, study);
  pdf.getDataset()->findAndGetOFString(DCM_PatientID, id);
  EXPECT_EQ(study, "2.25.1234");
  EXPECT_EQ(id, "ID-42");
}

TEST(DicomResults, TheStudyAndThePacsAreCheckedBeforeAnyWork) {
  ResultsDicomRequest rq;
  EXPECT_NO_THROW(check_results_dicom_request(rq, false)) << "no --dicom-out: nothing to check";
  rq.store = true;
  EXPECT_THROW(check_results_dicom_request(rq, true), InputError) << "--store-to-pacs without --dicom-out";
  rq.out_dir = "out";
  rq.store = false;
  EXPECT_NO_THROW(check_results_dicom_request(rq, true)) << "a CT's header names the study";
  try {
    check_results_dicom_request(rq, false);
    ADD_FAILURE() << "a surface names no study";
  } catch (const InputError& e) {
    EXPECT_NE(e.hint().find("--study"), std::string::npos) << e.hint();
  }
  rq.study.accession_number = "ACC-1";
  EXPECT_THROW(check_results_dicom_request(rq, false), InputError) << "the lookup needs --pacs";
  rq.pacs = parse_pacs_node("pacs.example.org:11112:ORTHANC");
  EXPECT_EQ(rq.pacs->host, "pacs.example.org");
  EXPECT_EQ(rq.pacs->port, 11112);
  EXPECT_EQ(rq.pacs->called_ae, "ORTHANC");
  EXPECT_NO_THROW(check_results_dicom_request(rq, false));
  rq.study.patient_id = "ID-1";
  EXPECT_THROW(check_results_dicom_request(rq, false), InputError) << "one of --study and --patient-id";
  for (const char* bad : {"host", "host:104", ":104:AE", "host:port:AE", "host:70000:AE", "host:104:"})
    EXPECT_THROW(parse_pacs_node(bad), InputError) << bad;
  DicomResultsInput in;
  in.out_dir = ScratchDir().path();
  EXPECT_THROW(write_dicom_results(in), InputError) << "no study";
}

TEST(DicomResults, UidsAreUuidDerivedOrUnderTheConfiguredRoot) {
  const std::regex uid(R"(^(0|[1-9][0-9]*)(\.(0|[1-9][0-9]*))*$)");
  std::set<std::string> seen;
  for (int i = 0; i < 50; ++i) {
    const std::string a = new_dicom_uid(), b = new_dicom_uid("1.2.826.0.1.3680043.10.999");
    for (const std::string& u : {a, b}) {
      EXPECT_LE(u.size(), 64u) << u;
      EXPECT_TRUE(std::regex_match(u, uid)) << u;
      EXPECT_TRUE(seen.insert(u).second) << "repeated " << u;
    }
    EXPECT_EQ(a.rfind("2.25.", 0), 0u);
    EXPECT_EQ(b.rfind("1.2.826.0.1.3680043.10.999.", 0), 0u);
  }
  for (const char* bad : {"1..2", "01.2", "1.2.", "abc", "1.2.03"}) EXPECT_THROW(new_dicom_uid(bad), InputError) << bad;
}

}  // namespace
}  // namespace cranio::test
