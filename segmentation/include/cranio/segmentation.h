// The segmentation stage: DICOM series or volume file -> HU volume -> head
// mask (thesis section 4.2, DeVIDE's DoubleThreshold and Closing modules).
//
// Volumes are in DICOM patient coordinates (LPS, mm) with the exact geometry
// of the input. DICOM is read through DCMTK, volume files (NIfTI, NRRD,
// MetaImage) through ITK; both stay private to this stage.
//
// Patient-identifying DICOM fields (names, IDs, birth dates) are never put
// into any result here: `Demographics` carries only sex and age in months.
#pragma once

#include <cranio/core/patient_study.h>
#include <cranio/core/volume.h>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace cranio {

// ---------------------------------------------------------------------------
// Reading

// Age and sex for atlas bins; nothing that identifies the patient.
struct Demographics {
  std::string sex;                                               // "F", "M", "O" or empty
  double age_months = std::numeric_limits<double>::quiet_NaN();  // PatientAge, else StudyDate - BirthDate
};

// One DICOM series found in a folder.
struct DicomSeries {
  std::string uid;                                                       // SeriesInstanceUID
  std::string modality;                                                  // e.g. "CT", "MR"
  std::string description;                                               // SeriesDescription
  int slices = 0;                                                        // image files in the series
  double slice_thickness_mm = std::numeric_limits<double>::quiet_NaN();  // as recorded, informative only
  std::vector<std::string> files;                                        // in discovery order (not sorted)
};

struct SeriesDiscovery {
  std::vector<DicomSeries> series;  // image series, sorted by UID
  int files_scanned = 0;
  int non_dicom_files = 0;    // skipped: not DICOM at all
  int non_image_objects = 0;  // skipped: DICOM without an image (SR, presentation states, ...)
};

// Searches `folder` recursively. Files that are not DICOM are skipped;
// files that claim to be DICOM but cannot be parsed throw InputError.
SeriesDiscovery discover_series(const std::string& folder);

struct ReadOptions {
  std::string series_uid;                 // a UID or its series_key; empty: the single qualifying series
  std::string allowed_modalities = "CT";  // comma-separated; the CLI's --allow-modality adds to it
  // Largest allowed deviation of a slice from the uniform grid through the
  // first and last slice, as a fraction of the slice spacing: beyond it the
  // series has a missing or unevenly spaced slice.
  double slice_position_tolerance = 0.1;
  double orientation_tolerance = 1e-3;       // max |difference| of direction cosines within a series
  double pixel_spacing_tolerance_mm = 1e-4;  // max difference of PixelSpacing within a series
  // A series whose spacing changes part-way (sequential head protocols: thin
  // slices through the skull base, thicker to the vertex) is resampled along
  // the stack onto a regular grid of this step in mm; 0: the smallest
  // spacing found (docs/segmentation.md, "Slice spacing"). Set from
  // [segmentation] resample_spacing_mm by the pipeline.
  double resample_spacing_mm = 0.0;
  // Read a series with missing slices (a single gap inside an evenly spaced
  // run) by interpolating across the gap (--allow-gaps); off: refused.
  bool allow_gaps = false;

  // series_uid is an input selection (the --series flag), not a setting: it
  // is not part of the config and not recorded (a UID identifies a study).
  template <class V>
  void visit(V& v) {
    v("allowed_modalities", allowed_modalities);
    v("slice_position_tolerance", slice_position_tolerance);
    v("orientation_tolerance", orientation_tolerance);
    v("pixel_spacing_tolerance_mm", pixel_spacing_tolerance_mm);
    v("allow_gaps", allow_gaps);
  }
};

// How the slices of a DICOM series were spaced along the stack (mm), and
// whether they were resampled onto a regular grid.
struct SliceSpacing {
  double min_mm = 0.0, max_mm = 0.0;  // smallest and largest step between neighbouring slices
  bool resampled = false;             // the volume's k axis is a regular grid made from the slices
  double grid_mm = 0.0;               // the k step of the volume read
  int source_slices = 0;              // slices in the series
  int runs = 1;                       // runs of evenly spaced slices
  int gaps_interpolated = 0;          // missing slices filled by interpolation (allow_gaps)
};

struct VolumeRead {
  Volume volume;               // HU for CT (RescaleSlope/Intercept applied); file values otherwise
  std::string source;          // "dicom" or "file"
  DicomSeries series;          // DICOM only: the series read, files sorted along the slice normal
  std::string modality;        // DICOM modality, empty for files
  bool values_are_hu = false;  // CT DICOM after rescale
  double rescale_slope = 1.0;  // of the first slice; thresholds in stored units use it
  double rescale_intercept = 0.0;
  double gantry_tilt_deg = 0.0;  // angle between the slice step and the slice normal
  SliceSpacing slice_spacing;    // DICOM only; files: the volume's k step, not resampled
  double value_min = 0.0, value_max = 0.0;
  Demographics demographics;
  // What a reader of the result should know (a resampled series): one line
  // each, without paths or UIDs. The CLI prints them.
  std::vector<std::string> warnings;
  double seconds = 0.0;
};

// The patient and study attributes of one DICOM file, for the results'
// DICOM objects only (identifying: cranio/core/patient_study.h). Throws
// InputError when the file is not DICOM or has no StudyInstanceUID.
PatientStudy read_patient_study(const std::string& dicom_file);

// ---------------------------------------------------------------------------
// Archives (`cranio ingest`): every study and series under some roots

// The header facts of one series that choose between the series of a study.
// The UIDs are held in memory to group files and to recognise a series
// again; callers never write them out (hash them instead).
struct ArchiveSeries {
  DicomSeries series;                          // uid, modality, description, slices, files (sorted by path)
  std::string study_uid;                       // StudyInstanceUID
  std::vector<std::string> sop_instance_uids;  // sorted
  std::string sop_class_uid;
  std::vector<std::string> image_type;  // ImageType values, upper case ("ORIGINAL", "PRIMARY", "AXIAL")
  std::string convolution_kernel;       // ConvolutionKernel, upper case (free text: matched, never printed)
  int series_number = 0;
  bool is_image = true;  // false: a structured report (dose report), presentation state, ...
  // Geometry, LPS mm; valid only when geometry_complete.
  bool geometry_complete = false;  // every slice has IPP, IOP and PixelSpacing, one frame each
  Eigen::Vector3d slice_normal = Eigen::Vector3d::Zero();
  double slice_spacing_mm = std::numeric_limits<double>::quiet_NaN();  // median step between positions
  double extent_mm = 0.0;                                              // first to last slice along the normal
  double field_of_view_mm = 0.0;                                       // the smaller in-plane side
  Demographics demographics;                                           // of the first file
  std::string study_date;                                              // YYYYMMDD; for ordering only
};

struct ArchiveStudy {
  std::string study_uid;
  std::vector<ArchiveSeries> series;  // sorted by SeriesNumber, then UID
};

struct UnreadableFile {
  std::string path;
  std::string reason;  // one line, without the path
};

struct ArchiveIndex {
  std::vector<ArchiveStudy> studies;  // sorted by StudyInstanceUID
  std::vector<UnreadableFile> unreadable;
  int files_scanned = 0;
  int non_dicom_files = 0;
  int dicomdirs = 0;  // DICOMDIR files read (their referenced files are indexed)
};

// Indexes every DICOM file under `roots`: folders are searched recursively
// (any file names; a DICOMDIR met there is counted, not followed), and a root
// that is a DICOMDIR file stands for the files it references.
// Never throws for a file: unreadable ones are listed with the reason, files
// that are not DICOM are counted. Throws InputError for a root that does not
// exist.
ArchiveIndex index_archive(const std::vector<std::string>& roots);

// Reads one series given as its files (ArchiveSeries::series.files);
// `label` names it in messages. Same checks and result as read_volume.
VolumeRead read_dicom_series(const std::vector<std::string>& files, const std::string& label,
                             const ReadOptions& options = {});

// The series of a study that ingest takes (docs/ingest.md, "Which series").
// A series is eligible when it is a CT image series, ORIGINAL\\PRIMARY, not
// a localizer or secondary capture, axial, with complete geometry, covering
// the head, and within the slice-spacing limit. Among the eligible ones the
// soft-tissue kernel wins over an unknown kernel over a bone kernel, then
// the thinnest slices, then the most slices, then the lowest SeriesNumber.
struct SeriesSelectionOptions {
  std::string modalities = "CT";      // comma-separated
  double max_slice_spacing_mm = 3.0;  // thicker series are not taken
  double min_extent_mm = 80.0;        // head coverage along the slice normal
  double min_field_of_view_mm = 100.0;
  double max_tilt_deg = 30.0;  // slice normal to the patient's foot-head axis (gantry tilt)
  // ConvolutionKernel prefixes, comma-separated, upper case; the longest
  // match decides (GE, Siemens, Philips, Canon names).
  std::string soft_kernels =
      "STANDARD,SOFT,STND,BRAIN,H10,H20,H30,H31,H40,HR38,HR40,B10,B20,B30,B31,B40,BR36,BR38,BR40,J30,J40,I30,I40,"
      "Q30,Q40,FC2,FC6,UA,UB,UC";
  std::string bone_kernels =
      "BONE,SHARP,LUNG,DETAIL,EDGE,CHEST,H60,H70,HR60,HR64,B60,B70,B75,BR60,BR64,J70,I70,Q70,FC3,FC8,YA,YB,YC";

  template <class V>
  void visit(V& v) {
    v("modalities", modalities);
    v("max_slice_spacing_mm", max_slice_spacing_mm);
    v("min_extent_mm", min_extent_mm);
    v("min_field_of_view_mm", min_field_of_view_mm);
    v("max_tilt_deg", max_tilt_deg);
    v("soft_kernels", soft_kernels);
    v("bone_kernels", bone_kernels);
  }
};

struct SeriesVerdict {
  bool eligible = false;
  bool chosen = false;
  std::string reason_code;   // why not taken: "localizer", "dose_report", "thick_slices", ... (docs/ingest.md)
  std::string reason;        // one line, without UIDs or free text
  std::string kernel_class;  // "soft", "bone" or "unknown"
};

struct StudySelection {
  int chosen = -1;                      // index into study.series, -1: none eligible
  std::vector<SeriesVerdict> verdicts;  // one per study.series
};

StudySelection select_head_ct(const ArchiveStudy& study, const SeriesSelectionOptions& options = {});

// `path` is a folder (DICOM, searched recursively), a single DICOM file, or
// a NIfTI / NRRD / MetaImage file. Throws InputError with the file and series
// for: no DICOM, several qualifying series without series_uid (the message
// lists them), a refused modality, missing or duplicated slices, mixed
// orientations or sizes, truncated pixel data, non-image objects.
VolumeRead read_volume(const std::string& path, const ReadOptions& options = {});

// ---------------------------------------------------------------------------
// Writing (phantoms, tests, exports)

enum class PixelEncoding {
  Uncompressed,  // explicit VR little endian
  JpegLossless,  // JPEG process 14, selection value 1
  JpegLsLossless,
  Rle,
};

struct DicomWriteOptions {
  std::string modality = "CT";
  std::string series_description = "cranio phantom";
  // Identifying fields are written because real archives have them: tests
  // check that they never reach outputs.
  std::string patient_name = "PHANTOM^CRANIO";
  std::string patient_id = "CRANIO-PHANTOM-0001";
  std::string patient_birth_date = "20260101";
  std::string patient_sex = "F";
  std::string patient_age = "003M";  // DICOM AS
  std::string study_date = "20260401";
  std::string accession_number = "ACC-PHANTOM-0001";
  double rescale_intercept = -1024.0;  // stored = (HU - intercept) / slope, clamped to the stored range
  double rescale_slope = 1.0;
  PixelEncoding encoding = PixelEncoding::Uncompressed;
  bool random_file_names = true;          // names carry no order
  std::string file_prefix = "IM";         // names: prefix + hex (random) or slice_NNNN.dcm (ordered)
  bool iso_names = false;                 // random names as 8 upper-case characters without extension (DICOMDIR)
  bool reverse_instance_numbers = false;  // InstanceNumber runs against the slice order
  int seed = 1;                           // UIDs and file names derive from it
  // Archives: several series of one study share the study seed (its
  // StudyInstanceUID); 0 derives the study from `seed`.
  int study_seed = 0;
  int series_number = 1;
  // The k planes written, ascending (a sequential protocol's runs of
  // different spacing, or a series with a slice missing); empty: every one.
  std::vector<int> slice_indices;
  std::string image_type = "ORIGINAL\\PRIMARY\\AXIAL";
  std::string convolution_kernel = "STANDARD";
};

struct DicomWriteResult {
  std::vector<std::string> files;  // in slice order
  std::string series_uid;
  std::string study_uid;
};

// Writes one file per slice into `folder` (created if needed). Slices are
// planes of constant k: ImagePositionPatient = origin + k * spacing_k *
// direction.col(2).
DicomWriteResult write_dicom_series(const Volume& volume, const std::string& folder,
                                    const DicomWriteOptions& options = {});

// Writes a CT radiation dose report (an X-Ray Radiation Dose SR without
// content items: what an archive holds beside the images) as `file`, in the
// study and with the patient fields of `options`.
DicomWriteResult write_dicom_dose_report(const std::string& file, const DicomWriteOptions& options = {});

// Writes `root`/DICOMDIR (General Purpose profile) referencing `files`,
// which lie under `root` with ISO 9660 names (at most 8 upper-case
// characters per component). Returns how many files it references; files
// DCMTK refuses for the profile are left out.
int write_dicomdir(const std::string& root, const std::vector<std::string>& files);

// ---------------------------------------------------------------------------
// Head mask

enum class ThresholdUnits {
  Hu,      // thresholds are Hounsfield units (default)
  Stored,  // thresholds are stored pixel values, mapped through the rescale: as DeVIDE read them
};

struct HeadMaskOptions {
  // The double threshold. Default: from half-way between air (-1000 HU) and
  // soft tissue (about 0 HU) up to dense bone, so skin, fat and bone are in.
  // The thesis preset keeps its 1.0 and 2500 in stored units (docs/segmentation.md).
  double lower = -500.0;
  double upper = 3071.0;
  ThresholdUnits units = ThresholdUnits::Hu;
  // Closing by an ellipsoid with these semi-axes in mm along the volume's i,
  // j, k axes (an ellipsoid in voxel units when voxels are anisotropic).
  // All zero: no closing.
  std::vector<double> closing_radii_mm{2.0, 2.0, 2.0};
  bool keep_largest_component = true;   // drops the CT table, head holders and noise
  double min_component_fraction = 0.0;  // with keep_largest_component off: drop components below this share
  bool fill_cavities = false;           // fill closed internal air (sinuses) in the mask
  double crop_margin_mm = 10.0;         // the result is cropped to the head's box plus this margin
  // Volumes not in HU (MR, raw CT files such as headsq) whose values all lie
  // above an HU lower threshold: use Otsu's threshold instead of failing.
  bool otsu_when_not_hu = true;
  // Sanity limits that tell a threshold below the volume's air: the
  // thresholds may select at most this share of the volume, and the kept
  // head at most this share of the field of view.
  double max_selected_fraction = 0.98;
  double max_head_fraction = 0.9;
  // The crop margin also holds the closing: at least this many closing
  // radii plus 1 mm on each side.
  double crop_margin_closing_radii = 1.5;
  // The regular grid step (mm) that a DICOM series of varying slice spacing
  // is resampled onto; 0: its smallest spacing. The pipeline hands it to the
  // reader (ReadOptions::resample_spacing_mm).
  double resample_spacing_mm = 0.0;

  template <class V>
  void visit(V& v) {
    v("lower", lower);
    v("upper", upper);
    v.choice("units", units, {{"hu", ThresholdUnits::Hu}, {"stored", ThresholdUnits::Stored}});
    v("closing_radii_mm", closing_radii_mm);
    v("keep_largest_component", keep_largest_component);
    v("min_component_fraction", min_component_fraction);
    v("fill_cavities", fill_cavities);
    v("crop_margin_mm", crop_margin_mm);
    v("otsu_when_not_hu", otsu_when_not_hu);
    v("max_selected_fraction", max_selected_fraction);
    v("max_head_fraction", max_head_fraction);
    v("crop_margin_closing_radii", crop_margin_closing_radii);
    v("resample_spacing_mm", resample_spacing_mm);
  }
};

// mask: 1 = head, on `volume`'s grid cropped to `crop` (same spacing and
// direction; origin moved). volume: the input cropped to the same box.
struct HeadMask {
  Volume volume;                            // cropped input values
  std::vector<std::uint8_t> mask;           // volume.num_voxels(), 0 or 1
  std::array<int, 3> crop_offset{0, 0, 0};  // first voxel of the crop in the input grid
  double lower = 0.0, upper = 0.0;          // thresholds applied, in the volume's units
  std::string threshold_method;             // "fixed" or "otsu"
  long long voxels_thresholded = 0;
  long long voxels_in_mask = 0;
  int components_found = 0;
  int components_removed = 0;
  long long voxels_removed = 0;              // by component selection
  long long voxels_filled = 0;               // by closing and cavity filling
  std::vector<double> closing_radii_voxels;  // the structuring element in voxel units (i, j, k)
  double seconds_threshold = 0.0, seconds_components = 0.0, seconds_closing = 0.0, seconds_fill = 0.0;
};

// [ingest.working_grid]: the grid a CT is extracted on when a coarser
// surface serves (atlas members are decimated to 10k vertices before they
// are registered). Each axis is averaged over blocks of whole voxels, the
// most that keep its step at or below spacing_mm; 0: the series' own grid.
struct WorkingGridOptions {
  double spacing_mm = 0.0;

  template <class V>
  void visit(V& v) {
    v("spacing_mm", spacing_mm);
  }
};

struct WorkingGrid {
  Volume volume;                        // block means, in the input's frame (LPS, mm); empty when
                                        // every factor is 1 (the input is its own working grid)
  std::array<int, 3> factors{1, 1, 1};  // voxels averaged along i, j, k
};

// A block mean is the partial-volume value of the block, so the iso-surface
// keeps its place to within the new step. Voxels past the last whole block
// of an axis are dropped (less than one new step at the grid's edge).
// Throws InputError for a negative spacing.
WorkingGrid working_grid(const Volume& volume, const WorkingGridOptions& options = {});

// Otsu's threshold of the values (256-bin histogram between min and max).
double otsu_threshold(const std::vector<float>& values);

// `read` supplies the rescale for ThresholdUnits::Stored. Throws InputError
// when the thresholds are inconsistent or catch nothing, with a hint for
// volumes that are not in HU.
HeadMask head_mask(const VolumeRead& read, const HeadMaskOptions& options = {});

// Process-wide: DCMTK's own log (parser warnings such as the GE quirks of
// mr-dicom-series) on stderr, or off. The app sets it once at start; cranio
// reports problems through its errors.
void set_dcmtk_logging(bool enabled);

}  // namespace cranio
