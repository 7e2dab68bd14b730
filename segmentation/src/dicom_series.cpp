// DICOM series discovery and reading through DCMTK.
//
// Geometry comes from ImageOrientationPatient and ImagePositionPatient only:
// slices are sorted by their position along the slice normal (never by file
// name or InstanceNumber) and the slice step is taken from the positions,
// not from SliceThickness or SpacingBetweenSlices (which mr-dicom-series
// records as 5 and 2 mm while its slices are 7 mm apart). The k axis of the
// volume is the actual step direction, so a gantry-tilted series is
// represented exactly as a sheared grid. A series whose spacing changes
// part-way is resampled along the stack (slice_stack.cpp).
#include <cranio/core/error.h>
#include <cranio/core/parallel_for.h>
#include <cranio/core/privacy.h>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "dcmtk_setup.h"
#include "dicom_header.h"
#include "segmentation_internal.h"
#include "slice_stack.h"
// DCMTK: osconfig.h first.
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>

namespace cranio::segmentation_detail {
namespace {

namespace fs = std::filesystem;

struct Discovered {
  SeriesDiscovery summary;
  std::map<std::string, std::vector<SliceHeader>> headers;  // by series UID
};

Discovered discover_files(const std::vector<std::string>& files) {
  ensure_dcmtk_ready();
  Discovered d;
  // The headers are parsed in parallel (a 300-slice series: a tenth of a
  // second per core) and gathered in the files' order.
  std::vector<Probe> kinds(files.size(), Probe::NotDicom);
  std::vector<SliceHeader> headers(files.size());
  parallel_for(
      files.size(), [&](std::size_t i) { kinds[i] = probe_file(files[i], headers[i]); }, 8);
  for (std::size_t i = 0; i < files.size(); ++i) {
    ++d.summary.files_scanned;
    switch (kinds[i]) {
      case Probe::NotDicom:
        ++d.summary.non_dicom_files;
        break;
      case Probe::NonImage:
        ++d.summary.non_image_objects;
        break;
      case Probe::Image:
        d.headers[headers[i].series_uid].push_back(std::move(headers[i]));
        break;
    }
  }
  for (auto& [uid, hs] : d.headers) {
    DicomSeries s;
    s.uid = uid;
    s.modality = hs.front().modality;
    s.description = hs.front().description;
    s.slices = static_cast<int>(hs.size());
    s.slice_thickness_mm = hs.front().thickness;
    for (const SliceHeader& h : hs) s.files.push_back(h.path);
    d.summary.series.push_back(std::move(s));
  }
  return d;
}

Discovered discover(const std::string& path, bool is_folder) {
  if (is_dicomdir(path)) return discover_files(dicomdir_files(path));
  if (!is_folder) return discover_files({path});
  return discover_files(list_files_recursively(path));
}

// A series as messages list it: its key (no UID) and what tells series
// apart without free text (SeriesDescription can name the patient).
std::string describe(const DicomSeries& s) {
  std::ostringstream o;
  o << series_key(s.uid) << " (" << s.modality << ", " << s.slices << " slices";
  if (!std::isnan(s.slice_thickness_mm)) o << ", " << s.slice_thickness_mm << " mm";
  o << ")";
  return o.str();
}

std::string short_name(const std::string& p) {
  return fs::path(p).filename().string();
}

// Reads and rescales one slice into `dst` (#rows*#columns floats).
void read_pixels(const SliceHeader& h, const std::string& series, float* dst) {
  DcmFileFormat ff;
  const OFCondition st = ff.loadFile(OFFilename(h.path.c_str()));
  const ErrorContext ctx(h.path, series, "PixelData");
  if (st.bad()) throw InputError(std::string("cannot read the slice (") + st.text() + ")", ctx);
  DcmDataset& ds = *ff.getDataset();
  if (DcmXfer(ds.getOriginalXfer()).isEncapsulated()) {
    if (ds.chooseRepresentation(EXS_LittleEndianExplicit, nullptr).bad() || !ds.canWriteXfer(EXS_LittleEndianExplicit))
      throw InputError(std::string("cannot decompress transfer syntax ") + DcmXfer(ds.getOriginalXfer()).getXferName(),
                       ctx, "convert the series with dcmdjpeg or dcmdrle, or use an uncompressed export");
  }
  Uint16 bits_allocated = 16, bits_stored = 16, representation = 0, samples = 1;
  ds.findAndGetUint16(DCM_BitsAllocated, bits_allocated);
  ds.findAndGetUint16(DCM_BitsStored, bits_stored);
  ds.findAndGetUint16(DCM_PixelRepresentation, representation);
  ds.findAndGetUint16(DCM_SamplesPerPixel, samples);
  if (samples != 1) throw InputError("colour images are not CT slices", ctx);
  const std::size_t n = static_cast<std::size_t>(h.rows) * static_cast<std::size_t>(h.columns);
  const bool is_signed = representation == 1;
  if (bits_allocated == 16) {
    const Uint16* px = nullptr;
    unsigned long count = 0;
    if (ds.findAndGetUint16Array(DCM_PixelData, px, &count).bad() || px == nullptr || count < n)
      throw InputError("pixel data is truncated: " + std::to_string(count) + " of " + std::to_string(n) + " values",
                       ctx, "the file was cut short; re-export the series");
    const int shift = 16 - std::clamp<int>(bits_stored, 1, 16);
    for (std::size_t i = 0; i < n; ++i) {
      const Uint16 raw = static_cast<Uint16>(px[i] << shift);
      const double stored =
          is_signed ? static_cast<double>(static_cast<Sint16>(raw) >> shift) : static_cast<double>(raw >> shift);
      dst[i] = static_cast<float>(stored * h.slope + h.intercept);
    }
  } else if (bits_allocated == 8) {
    const Uint8* px = nullptr;
    unsigned long count = 0;
    if (ds.findAndGetUint8Array(DCM_PixelData, px, &count).bad() || px == nullptr || count < n)
      throw InputError("pixel data is truncated", ctx, "the file was cut short; re-export the series");
    for (std::size_t i = 0; i < n; ++i) {
      const double stored = is_signed ? static_cast<double>(static_cast<Sint8>(px[i])) : static_cast<double>(px[i]);
      dst[i] = static_cast<float>(stored * h.slope + h.intercept);
    }
  } else {
    throw InputError("BitsAllocated " + std::to_string(bits_allocated) + " is not supported", ctx);
  }
}

}  // namespace

std::vector<std::string> list_files_recursively(const std::string& folder) {
  std::vector<std::string> files;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(folder, fs::directory_options::skip_permission_denied, ec), end; it != end;
       it.increment(ec)) {
    if (ec) break;
    if (it->is_regular_file(ec)) files.push_back(it->path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::string> split_upper_list(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item.erase(0, item.find_first_not_of(' '));
    item.erase(item.find_last_not_of(' ') + 1);
    for (char& ch : item) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

bool has_dicom_preamble(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char buf[132];
  if (!in.read(buf, 132)) return false;
  return buf[128] == 'D' && buf[129] == 'I' && buf[130] == 'C' && buf[131] == 'M';
}

namespace {

// The series to read: the one named by options.series_uid, else the single
// series of an allowed modality.
const DicomSeries& choose_series(const Discovered& d, const std::string& path, const ReadOptions& options) {
  const ErrorContext where(path);
  const std::vector<std::string> allowed = split_upper_list(options.allowed_modalities);
  auto is_allowed = [&](const std::string& m) { return std::find(allowed.begin(), allowed.end(), m) != allowed.end(); };
  auto refuse_modality = [&](const DicomSeries& s) {
    throw InputError("modality " + s.modality + " is not read by default (allowed: " + options.allowed_modalities + ")",
                     ErrorContext(path, s.uid, "Modality"),
                     "pass --allow-modality " + s.modality + " to read it anyway");
  };
  const DicomSeries* chosen = nullptr;
  if (!options.series_uid.empty()) {
    for (const DicomSeries& s : d.summary.series)
      if (s.uid == options.series_uid || series_key(s.uid) == options.series_uid) chosen = &s;
    if (chosen == nullptr) {
      std::string list;
      for (const DicomSeries& s : d.summary.series) list += (list.empty() ? "" : "; ") + describe(s);
      throw InputError("the series given to --series is not in the folder, which holds: " + list, where,
                       "pass one of the listed series keys (or a series UID) to --series");
    }
  } else {
    std::vector<const DicomSeries*> qualifying;
    for (const DicomSeries& s : d.summary.series)
      if (is_allowed(s.modality)) qualifying.push_back(&s);
    if (qualifying.empty()) refuse_modality(d.summary.series.front());
    if (qualifying.size() > 1) {
      std::string list;
      for (const DicomSeries* s : qualifying) list += (list.empty() ? "" : "; ") + describe(*s);
      throw InputError(std::to_string(qualifying.size()) + " series qualify: " + list, where,
                       "pick one with --series KEY (a key listed here, or the series' UID)");
    }
    chosen = qualifying.front();
  }
  if (!is_allowed(chosen->modality)) refuse_modality(*chosen);
  return *chosen;
}

// Every slice has geometry, one frame, and the first slice's size,
// orientation and pixel spacing.
void check_slices(const std::vector<SliceHeader>& hs, const std::string& uid, const ReadOptions& options) {
  const SliceHeader& first = hs.front();
  for (const SliceHeader& h : hs) {
    if (!h.has_geometry)
      throw InputError("slice has no ImagePositionPatient, ImageOrientationPatient or PixelSpacing",
                       ErrorContext(h.path, uid, "ImagePositionPatient"),
                       "cranio needs the patient geometry; re-export the series with it");
    if (h.frames > 1)
      throw InputError("multi-frame images are not supported", ErrorContext(h.path, uid, "NumberOfFrames"),
                       "export the series as single-frame slices");
    if (h.rows != first.rows || h.columns != first.columns)
      throw InputError("slice size " + std::to_string(h.columns) + "x" + std::to_string(h.rows) + " differs from " +
                           std::to_string(first.columns) + "x" + std::to_string(first.rows) + " in " +
                           short_name(first.path),
                       ErrorContext(h.path, uid, "Rows/Columns"), "the series mixes image sizes; pick another series");
    if ((h.row_dir - first.row_dir).cwiseAbs().maxCoeff() > options.orientation_tolerance ||
        (h.col_dir - first.col_dir).cwiseAbs().maxCoeff() > options.orientation_tolerance)
      throw InputError("slice orientation differs from " + short_name(first.path),
                       ErrorContext(h.path, uid, "ImageOrientationPatient"),
                       "the series mixes orientations (a scout or reformat?); pick another series");
    if (std::abs(h.row_spacing - first.row_spacing) > options.pixel_spacing_tolerance_mm ||
        std::abs(h.column_spacing - first.column_spacing) > options.pixel_spacing_tolerance_mm)
      throw InputError("pixel spacing differs from " + short_name(first.path),
                       ErrorContext(h.path, uid, "PixelSpacing"));
  }
  if (hs.size() < 2)
    throw InputError("the series has a single slice", ErrorContext(first.path, uid), "a volume needs slices");
}

// Decodes every slice into v.voxels in parallel; an InputError gains the
// slice's file as context.
std::vector<float> read_slices(const std::vector<SliceHeader>& hs, const std::string& uid) {
  const std::size_t per_slice =
      static_cast<std::size_t>(hs.front().rows) * static_cast<std::size_t>(hs.front().columns);
  std::vector<float> voxels(per_slice * hs.size(), 0.0f);
  parallel_for(
      hs.size(),
      [&](std::size_t k) {
        try {
          read_pixels(hs[k], uid, voxels.data() + k * per_slice);
        } catch (const InputError& e) {
          throw InputError(e.problem(), ErrorContext(hs[k].path, uid, "PixelData"), e.hint());
        }
      },
      4);
  return voxels;
}

}  // namespace

namespace {

VolumeRead read_discovered(const Discovered& d, const std::string& path, const ReadOptions& options,
                           std::chrono::steady_clock::time_point t0) {
  if (d.headers.empty()) {
    if (d.summary.non_image_objects > 0)
      throw InputError("no image series: " + std::to_string(d.summary.non_image_objects) +
                           " DICOM object(s) without pixel data (structured reports, presentation states, ...)",
                       ErrorContext(path), "point cranio at the folder of the CT series");
    throw InputError("no DICOM files found (" + std::to_string(d.summary.files_scanned) + " files searched)",
                     ErrorContext(path), "give the folder holding the CT series, or a .nii/.nrrd/.nhdr/.mha volume");
  }
  const DicomSeries& chosen = choose_series(d, path, options);
  const std::string& uid = chosen.uid;
  std::vector<SliceHeader> hs = d.headers.at(uid);
  check_slices(hs, uid, options);
  const SliceStack stack = plan_slice_stack(hs, uid, options);
  const SliceHeader& first = hs.front();
  const Eigen::Vector3d normal = first.row_dir.cross(first.col_dir).normalized();

  VolumeRead out;
  out.source = "dicom";
  out.modality = chosen.modality;
  out.values_are_hu = chosen.modality == "CT";
  out.rescale_slope = first.slope;
  out.rescale_intercept = first.intercept;
  out.demographics = first.demographics;
  out.series = chosen;
  out.series.files.clear();
  for (const SliceHeader& h : hs) out.series.files.push_back(h.path);
  out.gantry_tilt_deg =
      std::acos(std::clamp(std::abs(normal.dot(stack.direction)), 0.0, 1.0)) * 180.0 / std::numbers::pi;
  out.slice_spacing = stack.spacing;
  out.warnings = stack.warnings;

  Volume& v = out.volume;
  v.size = {first.columns, first.rows, stack.grid_slices};
  v.spacing = Eigen::Vector3d(first.column_spacing, first.row_spacing, stack.step_mm);
  v.origin = first.position;
  v.direction.col(0) = first.row_dir.normalized();
  v.direction.col(1) = first.col_dir.normalized();
  v.direction.col(2) = stack.direction;
  v.voxels = read_slices(hs, uid);
  if (stack.spacing.resampled)
    v.voxels =
        resample_stack(v.voxels, static_cast<std::size_t>(first.rows) * static_cast<std::size_t>(first.columns), stack);
  const auto [lo, hi] = std::minmax_element(v.voxels.begin(), v.voxels.end());
  out.value_min = *lo;
  out.value_max = *hi;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace

VolumeRead read_dicom(const std::string& path, bool path_is_folder, const ReadOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  return read_discovered(discover(path, path_is_folder), path, options, t0);
}

VolumeRead read_dicom_list(const std::vector<std::string>& files, const std::string& label,
                           const ReadOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  return read_discovered(discover_files(files), label, options, t0);
}

}  // namespace cranio::segmentation_detail

namespace cranio {

SeriesDiscovery discover_series(const std::string& folder) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec))
    throw InputError("not a folder", ErrorContext(folder), "give the folder that holds the DICOM files");
  return segmentation_detail::discover(folder, true).summary;
}

}  // namespace cranio
