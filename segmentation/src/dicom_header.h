// One DICOM file's header as cranio reads it (DCMTK private to this stage).
// UIDs are held to group files into series and studies and to recognise a
// series again; they never leave the segmentation stage except as the
// in-memory fields of ArchiveSeries, and are never written out.
#pragma once

#include <cranio/segmentation.h>

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

class DcmItem;
class DcmTagKey;

namespace cranio::segmentation_detail {

// A string element with trailing blanks and NULs removed; "" when absent.
std::string get_string(DcmItem& ds, const DcmTagKey& tag);

// Sex and age in months from a dataset (PatientAge, else StudyDate minus
// PatientBirthDate; the birth date does not leave this function).
Demographics read_demographics(DcmItem& ds);

struct SliceHeader {
  std::string path;
  std::string series_uid, study_uid, sop_instance_uid;
  std::string modality, description, sop_class;
  std::vector<std::string> image_type;  // ImageType values, upper case
  std::string kernel;                   // ConvolutionKernel, upper case
  std::string study_date;               // YYYYMMDD as recorded
  int series_number = 0;
  bool is_image = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d row_dir = Eigen::Vector3d::Zero(), col_dir = Eigen::Vector3d::Zero();
  bool has_geometry = false;
  int rows = 0, columns = 0, frames = 1;
  double row_spacing = 0.0, column_spacing = 0.0;  // PixelSpacing[0] (between rows), [1] (between columns)
  double thickness = std::numeric_limits<double>::quiet_NaN();
  double slope = 1.0, intercept = 0.0;
  Demographics demographics;
};

enum class Probe { NotDicom, NonImage, Image };

// Reads the header only: values longer than 4 kB (pixel data) stay on disk.
// Throws InputError for a file that starts like DICOM but cannot be parsed.
Probe probe_file(const std::string& path, SliceHeader& out);

// The referenced files of a DICOMDIR (absolute paths, in record order);
// names are matched case-insensitively, as media are often copied.
// Throws InputError when the file is not a readable DICOMDIR.
std::vector<std::string> dicomdir_files(const std::string& dicomdir);

// True for a file holding a Media Storage Directory (DICOMDIR).
bool is_dicomdir(const std::string& path);

}  // namespace cranio::segmentation_detail

namespace cranio::segmentation_detail {

// The patient and study attributes of a dataset, in UTF-8 (converted from
// its SpecificCharacterSet). Throws InputError when they cannot be converted.
PatientStudy read_patient_study(DcmItem& ds, const std::string& where);

}  // namespace cranio::segmentation_detail
