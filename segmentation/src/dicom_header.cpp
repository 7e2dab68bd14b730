// DICOM header parsing: the fields cranio uses from one file, and the
// files a DICOMDIR references.
#include "dicom_header.h"

#include <cranio/core/civil_date.h>
#include <cranio/core/error.h>
#include <cranio/core/privacy.h>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "segmentation_internal.h"
// DCMTK: osconfig.h first.
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>

namespace cranio::segmentation_detail {
namespace {

namespace fs = std::filesystem;

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

bool get_doubles(DcmItem& ds, const DcmTagKey& tag, double* out, int n) {
  for (int i = 0; i < n; ++i) {
    Float64 v = 0.0;
    if (ds.findAndGetFloat64(tag, v, static_cast<unsigned long>(i)).bad()) return false;
    out[i] = v;
  }
  return true;
}

}  // namespace

std::string get_string(DcmItem& ds, const DcmTagKey& tag) {
  OFString s;
  if (ds.findAndGetOFStringArray(tag, s).good()) {
    std::string out = s.c_str();
    while (!out.empty() && (out.back() == ' ' || out.back() == '\0')) out.pop_back();
    return out;
  }
  return {};
}

Demographics read_demographics(DcmItem& ds) {
  Demographics d;
  const std::string sex = get_string(ds, DCM_PatientSex);
  if (sex == "F" || sex == "M" || sex == "O") d.sex = sex;
  const std::string age = get_string(ds, DCM_PatientAge);  // nnnD|W|M|Y
  if (age.size() == 4 && std::isdigit(static_cast<unsigned char>(age[0]))) {
    const double n = std::atof(age.substr(0, 3).c_str());
    switch (age[3]) {
      case 'D':
        d.age_months = n / kDaysPerMonth;
        break;
      case 'W':
        d.age_months = n * 7.0 / kDaysPerMonth;
        break;
      case 'M':
        d.age_months = n;
        break;
      case 'Y':
        d.age_months = n * 12.0;
        break;
      default:
        break;
    }
  }
  if (std::isnan(d.age_months)) {
    // The birth date is used here and dropped: only the age leaves this function.
    const std::optional<long> birth = dicom_date_days(get_string(ds, DCM_PatientBirthDate));
    const std::optional<long> study = dicom_date_days(get_string(ds, DCM_StudyDate));
    if (birth && study && *study >= *birth) d.age_months = static_cast<double>(*study - *birth) / kDaysPerMonth;
  }
  d.age_months = completed_tenth_months(d.age_months);
  return d;
}

namespace {

SliceHeader parse_header(DcmDataset& ds, const std::string& path) {
  SliceHeader h;
  h.path = path;
  h.series_uid = get_string(ds, DCM_SeriesInstanceUID);
  h.modality = get_string(ds, DCM_Modality);
  h.description = get_string(ds, DCM_SeriesDescription);
  h.sop_class = get_string(ds, DCM_SOPClassUID);
  h.study_uid = get_string(ds, DCM_StudyInstanceUID);
  h.sop_instance_uid = get_string(ds, DCM_SOPInstanceUID);
  h.study_date = get_string(ds, DCM_StudyDate);
  h.kernel = upper(get_string(ds, DCM_ConvolutionKernel));
  for (std::string v = upper(get_string(ds, DCM_ImageType)); !v.empty();) {
    const std::size_t cut = v.find('\\');
    h.image_type.push_back(v.substr(0, cut));
    v = cut == std::string::npos ? std::string() : v.substr(cut + 1);
  }
  Sint32 number = 0;
  if (ds.findAndGetSint32(DCM_SeriesNumber, number).good()) h.series_number = number;
  h.is_image = ds.tagExists(DCM_PixelData) && ds.tagExists(DCM_Rows) && ds.tagExists(DCM_Columns);
  Uint16 r = 0, c = 0;
  ds.findAndGetUint16(DCM_Rows, r);
  ds.findAndGetUint16(DCM_Columns, c);
  h.rows = r;
  h.columns = c;
  Sint32 frames = 1;
  if (ds.findAndGetSint32(DCM_NumberOfFrames, frames).good()) h.frames = std::max<Sint32>(frames, 1);
  double iop[6], ipp[3], ps[2];
  h.has_geometry = get_doubles(ds, DCM_ImageOrientationPatient, iop, 6) &&
                   get_doubles(ds, DCM_ImagePositionPatient, ipp, 3) && get_doubles(ds, DCM_PixelSpacing, ps, 2);
  if (h.has_geometry) {
    h.row_dir = Eigen::Vector3d(iop[0], iop[1], iop[2]);
    h.col_dir = Eigen::Vector3d(iop[3], iop[4], iop[5]);
    h.position = Eigen::Vector3d(ipp[0], ipp[1], ipp[2]);
    h.row_spacing = ps[0];
    h.column_spacing = ps[1];
  }
  double v = 0.0;
  if (get_doubles(ds, DCM_SliceThickness, &v, 1)) h.thickness = v;
  if (get_doubles(ds, DCM_RescaleSlope, &v, 1) && v != 0.0) h.slope = v;
  if (get_doubles(ds, DCM_RescaleIntercept, &v, 1)) h.intercept = v;
  h.demographics = read_demographics(ds);
  return h;
}

}  // namespace

Probe probe_file(const std::string& path, SliceHeader& out) {
  DcmFileFormat ff;
  const bool preamble = has_dicom_preamble(path);
  const OFCondition st =
      ff.loadFile(OFFilename(path.c_str()), EXS_Unknown, EGL_noChange, 4096, preamble ? ERM_fileOnly : ERM_dataset);
  if (st.bad()) {
    if (!preamble) return Probe::NotDicom;
    throw InputError(std::string("damaged or truncated DICOM file (") + st.text() + ")", ErrorContext(path),
                     "re-export or remove the file");
  }
  DcmDataset& ds = *ff.getDataset();
  if (!preamble && !ds.tagExists(DCM_SOPClassUID) && !ds.tagExists(DCM_SeriesInstanceUID)) return Probe::NotDicom;
  out = parse_header(ds, path);
  if (!out.is_image || out.series_uid.empty()) return Probe::NonImage;
  return Probe::Image;
}

bool is_dicomdir(const std::string& path) {
  if (!has_dicom_preamble(path)) return false;
  DcmFileFormat ff;
  if (ff.loadFile(OFFilename(path.c_str()), EXS_Unknown, EGL_noChange, 256, ERM_fileOnly).bad()) return false;
  OFString sop;
  ff.getMetaInfo()->findAndGetOFString(DCM_MediaStorageSOPClassUID, sop);
  return sop == UID_MediaStorageDirectoryStorage;
}

namespace {

// `dir / components`, each component matched case-insensitively when the
// exact name does not exist (media written as upper case, copied lower).
std::string resolve_component_path(const fs::path& dir, const std::vector<std::string>& components) {
  fs::path p = dir;
  std::error_code ec;
  for (const std::string& c : components) {
    if (fs::exists(p / c, ec)) {
      p /= c;
      continue;
    }
    fs::path found;
    for (fs::directory_iterator it(p, ec), end; !ec && it != end; it.increment(ec))
      if (upper(it->path().filename().string()) == upper(c)) found = it->path();
    if (found.empty()) return {};
    p = found;
  }
  return p.string();
}

}  // namespace

std::vector<std::string> dicomdir_files(const std::string& dicomdir) {
  DcmFileFormat ff;
  const OFCondition st = ff.loadFile(OFFilename(dicomdir.c_str()));
  OFString sop;
  if (st.good()) ff.getMetaInfo()->findAndGetOFString(DCM_MediaStorageSOPClassUID, sop);
  if (st.bad() || sop != UID_MediaStorageDirectoryStorage)
    throw InputError(std::string("not a readable DICOMDIR") + (st.bad() ? std::string(" (") + st.text() + ")" : ""),
                     ErrorContext(dicomdir), "give the folder instead; cranio searches it file by file");
  const fs::path root = fs::path(dicomdir).parent_path();
  std::vector<std::string> files;
  DcmItem* record = nullptr;
  for (unsigned long i = 0;
       ff.getDataset()->findAndGetSequenceItem(DCM_DirectoryRecordSequence, record, static_cast<signed long>(i)).good();
       ++i) {
    OFString id;
    if (record->findAndGetOFStringArray(DCM_ReferencedFileID, id).bad() || id.empty()) continue;
    std::vector<std::string> parts;
    for (std::string v = id.c_str(); !v.empty();) {
      const std::size_t cut = v.find('\\');
      std::string part = v.substr(0, cut);
      while (!part.empty() && part.back() == ' ') part.pop_back();
      if (!part.empty()) parts.push_back(part);
      v = cut == std::string::npos ? std::string() : v.substr(cut + 1);
    }
    const std::string resolved = resolve_component_path(root, parts);
    files.push_back(resolved.empty() ? (root / id.c_str()).string() : resolved);
  }
  return files;
}

}  // namespace cranio::segmentation_detail
