// Writes a Volume as a DICOM CT series through DCMTK: one file per slice,
// with the patient geometry, rescale and (optionally) compressed pixels.
// UIDs use the 2.25 (UUID-derived) root with values hashed from the seed,
// so a phantom written twice is identical.
#include <cranio/core/error.h>
#include <cranio/core/hash.h>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <numeric>
#include <random>
#include <sstream>

#include "dcmtk_setup.h"
#include "segmentation_internal.h"
// DCMTK: osconfig.h first.
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>
#include <dcmtk/dcmjpeg/djrplol.h>
#include <dcmtk/dcmjpls/djrparam.h>

namespace cranio {
namespace {

std::string make_uid(int seed, std::uint64_t what) {
  return "2.25." + std::to_string(splitmix64(splitmix64(static_cast<std::uint64_t>(seed)) ^ what)) +
         std::to_string(splitmix64(what * 31 + static_cast<std::uint64_t>(seed)) % 1000000ULL);
}

std::string ds_list(std::initializer_list<double> values) {
  std::ostringstream o;
  o.precision(10);
  bool first = true;
  for (double v : values) {
    if (!first) o << '\\';
    // DS values are at most 16 characters.
    std::ostringstream one;
    one.precision(std::abs(v) >= 1000 ? 10 : 9);
    one << (std::abs(v) < 1e-12 ? 0.0 : v);
    o << one.str().substr(0, 16);
    first = false;
  }
  return o.str();
}

void put(DcmDataset& ds, const DcmTagKey& tag, const std::string& value, const std::string& path) {
  if (ds.putAndInsertString(tag, value.c_str()).bad())
    throw ComputationError("cannot set a DICOM element", ErrorContext(path, "", DcmTag(tag).getTagName()));
}

std::string study_uid(const DicomWriteOptions& o) {
  return make_uid(o.study_seed != 0 ? o.study_seed : o.seed, 1);
}

// The patient and study module, shared by images and reports.
void put_patient_and_study(DcmDataset& ds, const DicomWriteOptions& o, const std::string& study,
                           const std::string& path) {
  put(ds, DCM_StudyInstanceUID, study, path);
  put(ds, DCM_PatientName, o.patient_name, path);
  put(ds, DCM_PatientID, o.patient_id, path);
  put(ds, DCM_PatientBirthDate, o.patient_birth_date, path);
  put(ds, DCM_PatientSex, o.patient_sex, path);
  put(ds, DCM_PatientAge, o.patient_age, path);
  put(ds, DCM_StudyDate, o.study_date, path);
  put(ds, DCM_StudyTime, "093000", path);
  put(ds, DCM_StudyID, "1", path);
  put(ds, DCM_AccessionNumber, o.accession_number, path);
  put(ds, DCM_ReferringPhysicianName, "", path);
  put(ds, DCM_SeriesNumber, std::to_string(o.series_number), path);
}

}  // namespace

DicomWriteResult write_dicom_dose_report(const std::string& file, const DicomWriteOptions& o) {
  segmentation_detail::ensure_dcmtk_ready();
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(fs::path(file).parent_path(), ec);
  DicomWriteResult out;
  out.study_uid = study_uid(o);
  out.series_uid = make_uid(o.seed, 2);
  DcmFileFormat ff;
  DcmDataset& ds = *ff.getDataset();
  put(ds, DCM_SOPClassUID, UID_XRayRadiationDoseSRStorage, file);
  put(ds, DCM_SOPInstanceUID, make_uid(o.seed, 1000), file);
  put(ds, DCM_SeriesInstanceUID, out.series_uid, file);
  put(ds, DCM_Modality, "SR", file);
  put(ds, DCM_SeriesDescription, o.series_description, file);
  put_patient_and_study(ds, o, out.study_uid, file);
  put(ds, DCM_InstanceNumber, "1", file);
  put(ds, DCM_ContentDate, o.study_date, file);
  put(ds, DCM_ContentTime, "093500", file);
  put(ds, DCM_ValueType, "CONTAINER", file);
  DcmItem* title = nullptr;
  if (ds.findOrCreateSequenceItem(DCM_ConceptNameCodeSequence, title).bad() || title == nullptr)
    throw ComputationError("cannot set a DICOM element", ErrorContext(file, "", "ConceptNameCodeSequence"));
  title->putAndInsertString(DCM_CodeValue, "113701");
  title->putAndInsertString(DCM_CodingSchemeDesignator, "DCM");
  title->putAndInsertString(DCM_CodeMeaning, "X-Ray Radiation Dose Report");
  put(ds, DCM_CompletionFlag, "COMPLETE", file);
  put(ds, DCM_VerificationFlag, "UNVERIFIED", file);
  const OFCondition st = ff.saveFile(OFFilename(file.c_str()), EXS_LittleEndianExplicit);
  if (st.bad()) throw InputError(std::string("cannot write (") + st.text() + ")", ErrorContext(file));
  out.files.push_back(file);
  return out;
}

DicomWriteResult write_dicom_series(const Volume& volume, const std::string& folder, const DicomWriteOptions& o) {
  segmentation_detail::ensure_dcmtk_ready();
  namespace fs = std::filesystem;
  if (volume.num_voxels() == 0 || volume.voxels.size() != volume.num_voxels())
    throw InputError("empty volume", ErrorContext(folder));
  if (volume.size[0] > 65535 || volume.size[1] > 65535)
    throw InputError("slice too large for DICOM", ErrorContext(folder));
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw InputError("cannot create the folder (" + ec.message() + ")", ErrorContext(folder));

  DicomWriteResult out;
  out.study_uid = study_uid(o);
  out.series_uid = make_uid(o.seed, 2);
  const std::string frame_uid = make_uid(o.seed, 3);
  const int nk = volume.size[2];
  const std::size_t per_slice = static_cast<std::size_t>(volume.size[0]) * static_cast<std::size_t>(volume.size[1]);
  const Eigen::Vector3d r = volume.direction.col(0), c = volume.direction.col(1), kdir = volume.direction.col(2);
  const Eigen::Vector3d n = r.cross(c);

  std::mt19937_64 rng(splitmix64(static_cast<std::uint64_t>(o.seed) + 77));
  std::vector<Uint16> pixels(per_slice);
  const E_TransferSyntax xfer = o.encoding == PixelEncoding::JpegLossless     ? EXS_JPEGProcess14SV1
                                : o.encoding == PixelEncoding::JpegLsLossless ? EXS_JPEGLSLossless
                                : o.encoding == PixelEncoding::Rle            ? EXS_RLELossless
                                                                              : EXS_LittleEndianExplicit;
  std::vector<int> ks = o.slice_indices;
  if (ks.empty())
    for (int k = 0; k < nk; ++k) ks.push_back(k);
  for (std::size_t i = 0; i < ks.size(); ++i)
    if (ks[i] < 0 || ks[i] >= nk || (i > 0 && ks[i] <= ks[i - 1]))
      throw InputError("slice_indices must be ascending k planes of the volume", ErrorContext(folder));
  const int written = static_cast<int>(ks.size());
  for (int ordinal = 0; ordinal < written; ++ordinal) {
    const int k = ks[static_cast<std::size_t>(ordinal)];
    std::string name;
    if (o.random_file_names) {
      std::ostringstream h;
      h << std::hex << (rng() & 0xFFFFFFFFFFFFULL);
      name = o.file_prefix + h.str() + ".dcm";
      if (o.iso_names) {
        std::ostringstream iso;
        iso << std::uppercase << std::hex << std::setw(7) << std::setfill('0') << (rng() & 0xFFFFFFFULL);
        name = "I" + iso.str();
      }
    } else {
      std::ostringstream s;
      s << "slice_" << std::setw(4) << std::setfill('0') << k << ".dcm";
      name = s.str();
    }
    const std::string path = (fs::path(folder) / name).string();
    DcmFileFormat ff;
    DcmDataset& ds = *ff.getDataset();
    const std::string sop_class = o.modality == "MR" ? UID_MRImageStorage : UID_CTImageStorage;
    put(ds, DCM_SOPClassUID, sop_class, path);
    put(ds, DCM_SOPInstanceUID, make_uid(o.seed, 1000 + static_cast<std::uint64_t>(k)), path);
    put_patient_and_study(ds, o, out.study_uid, path);
    put(ds, DCM_SeriesInstanceUID, out.series_uid, path);
    put(ds, DCM_FrameOfReferenceUID, frame_uid, path);
    put(ds, DCM_Modality, o.modality, path);
    put(ds, DCM_SeriesDescription, o.series_description, path);
    put(ds, DCM_ImageType, o.image_type, path);
    if (!o.convolution_kernel.empty()) put(ds, DCM_ConvolutionKernel, o.convolution_kernel, path);
    const int instance = o.reverse_instance_numbers ? written - ordinal : ordinal + 1;
    put(ds, DCM_InstanceNumber, std::to_string(instance), path);
    const Eigen::Vector3d pos = volume.origin + volume.spacing[2] * static_cast<double>(k) * kdir;
    put(ds, DCM_ImagePositionPatient, ds_list({pos.x(), pos.y(), pos.z()}), path);
    put(ds, DCM_ImageOrientationPatient, ds_list({r.x(), r.y(), r.z(), c.x(), c.y(), c.z()}), path);
    put(ds, DCM_PixelSpacing, ds_list({volume.spacing[1], volume.spacing[0]}), path);
    put(ds, DCM_SliceThickness, ds_list({volume.spacing[2]}), path);
    put(ds, DCM_SliceLocation, ds_list({n.dot(pos)}), path);
    put(ds, DCM_RescaleIntercept, ds_list({o.rescale_intercept}), path);
    put(ds, DCM_RescaleSlope, ds_list({o.rescale_slope}), path);
    put(ds, DCM_RescaleType, "HU", path);
    put(ds, DCM_PhotometricInterpretation, "MONOCHROME2", path);
    ds.putAndInsertUint16(DCM_SamplesPerPixel, 1);
    ds.putAndInsertUint16(DCM_Rows, static_cast<Uint16>(volume.size[1]));
    ds.putAndInsertUint16(DCM_Columns, static_cast<Uint16>(volume.size[0]));
    ds.putAndInsertUint16(DCM_BitsAllocated, 16);
    ds.putAndInsertUint16(DCM_BitsStored, 12);
    ds.putAndInsertUint16(DCM_HighBit, 11);
    ds.putAndInsertUint16(DCM_PixelRepresentation, 0);
    const float* src = volume.voxels.data() + static_cast<std::size_t>(k) * per_slice;
    for (std::size_t i = 0; i < per_slice; ++i) {
      const double stored = std::round((static_cast<double>(src[i]) - o.rescale_intercept) / o.rescale_slope);
      pixels[i] = static_cast<Uint16>(std::clamp(stored, 0.0, 4095.0));
    }
    if (ds.putAndInsertUint16Array(DCM_PixelData, pixels.data(), static_cast<unsigned long>(per_slice)).bad())
      throw ComputationError("cannot store pixel data", ErrorContext(path));
    if (xfer != EXS_LittleEndianExplicit) {
      const DJ_RPLossless jpeg_params;
      const DJLSRepresentationParameter ls_params(2, OFTrue);
      const DcmRepresentationParameter* params = nullptr;
      if (o.encoding == PixelEncoding::JpegLossless) params = &jpeg_params;
      if (o.encoding == PixelEncoding::JpegLsLossless) params = &ls_params;
      if (ds.chooseRepresentation(xfer, params).bad() || !ds.canWriteXfer(xfer))
        throw ComputationError("cannot compress the slice", ErrorContext(path));
    }
    const OFCondition st = ff.saveFile(OFFilename(path.c_str()), xfer);
    if (st.bad()) throw InputError(std::string("cannot write (") + st.text() + ")", ErrorContext(path));
    out.files.push_back(path);
  }
  return out;
}

}  // namespace cranio
