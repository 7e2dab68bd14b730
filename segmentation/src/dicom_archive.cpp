// index_archive: every DICOM file under some roots, grouped by study and
// series, with the header facts that choose a study's series. Files are
// probed in parallel (headers only); a file that fails is listed, never
// thrown, so that one bad file does not stop an archive.
#include <cranio/core/error.h>
#include <Eigen/Geometry>
#include <algorithm>
#include <exception>
#include <filesystem>
#include <map>

#include "dcmtk_setup.h"
#include "dicom_header.h"
#include "segmentation_internal.h"

namespace cranio {
namespace {

namespace fs = std::filesystem;
using segmentation_detail::Probe;
using segmentation_detail::SliceHeader;

struct Probed {
  Probe kind = Probe::NotDicom;
  SliceHeader header;
  std::string error;  // non-empty: unreadable
};

std::vector<Probed> probe_all(const std::vector<std::string>& files) {
  std::vector<Probed> out(files.size());
#pragma omp parallel for schedule(dynamic, 16)
  for (long i = 0; i < static_cast<long>(files.size()); ++i) {
    Probed& p = out[static_cast<std::size_t>(i)];
    try {
      p.kind = segmentation_detail::probe_file(files[static_cast<std::size_t>(i)], p.header);
    } catch (const Error& e) {
      p.error = e.problem();
    } catch (const std::exception& e) {
      p.error = e.what();
    }
  }
  return out;
}

// Geometry of a series from its slice headers (any order).
void fill_geometry(ArchiveSeries& s, const std::vector<const SliceHeader*>& hs) {
  s.geometry_complete =
      std::all_of(hs.begin(), hs.end(), [](const SliceHeader* h) { return h->has_geometry && h->frames == 1; });
  if (!s.geometry_complete) return;
  const SliceHeader& first = *hs.front();
  s.slice_normal = first.row_dir.cross(first.col_dir);
  if (s.slice_normal.norm() < 1e-6) {
    s.geometry_complete = false;
    return;
  }
  s.slice_normal.normalize();
  std::vector<double> along;
  for (const SliceHeader* h : hs) along.push_back(s.slice_normal.dot(h->position));
  std::sort(along.begin(), along.end());
  s.extent_mm = along.back() - along.front();
  std::vector<double> gaps;
  for (std::size_t k = 0; k + 1 < along.size(); ++k) gaps.push_back(along[k + 1] - along[k]);
  if (!gaps.empty()) {
    std::nth_element(gaps.begin(), gaps.begin() + static_cast<long>(gaps.size() / 2), gaps.end());
    s.slice_spacing_mm = gaps[gaps.size() / 2];
  }
  s.field_of_view_mm = std::min(first.rows * first.row_spacing, first.columns * first.column_spacing);
}

ArchiveSeries make_series(const std::string& uid, std::vector<const SliceHeader*>& hs) {
  std::sort(hs.begin(), hs.end(), [](const SliceHeader* a, const SliceHeader* b) { return a->path < b->path; });
  const SliceHeader& first = *hs.front();
  ArchiveSeries s;
  s.series.uid = uid;
  s.series.modality = first.modality;
  s.series.description = first.description;
  s.series.slice_thickness_mm = first.thickness;
  s.study_uid = first.study_uid;
  s.sop_class_uid = first.sop_class;
  s.image_type = first.image_type;
  s.convolution_kernel = first.kernel;
  s.series_number = first.series_number;
  s.is_image = first.is_image;
  s.demographics = first.demographics;
  s.study_date = first.study_date;
  for (const SliceHeader* h : hs) {
    s.series.files.push_back(h->path);
    s.sop_instance_uids.push_back(h->sop_instance_uid.empty() ? h->path : h->sop_instance_uid);
  }
  s.series.slices = s.is_image ? static_cast<int>(hs.size()) : 0;
  std::sort(s.sop_instance_uids.begin(), s.sop_instance_uids.end());
  if (s.is_image) fill_geometry(s, hs);
  return s;
}

std::vector<std::string> files_of_roots(const std::vector<std::string>& roots, ArchiveIndex& index) {
  std::vector<std::string> files;
  for (const std::string& root : roots) {
    std::error_code ec;
    if (fs::is_directory(root, ec)) {
      for (std::string& f : segmentation_detail::list_files_recursively(root)) files.push_back(std::move(f));
    } else if (fs::is_regular_file(root, ec)) {
      if (!segmentation_detail::is_dicomdir(root)) {
        files.push_back(root);
        continue;
      }
      ++index.dicomdirs;
      for (std::string& f : segmentation_detail::dicomdir_files(root)) files.push_back(std::move(f));
    } else {
      throw InputError("no such file or folder", ErrorContext(root), "give archive folders or DICOMDIR files");
    }
  }
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  return files;
}

}  // namespace

ArchiveIndex index_archive(const std::vector<std::string>& roots) {
  segmentation_detail::ensure_dcmtk_ready();
  ArchiveIndex index;
  const std::vector<std::string> files = files_of_roots(roots, index);
  const std::vector<Probed> probed = probe_all(files);
  // Image and non-image objects alike are grouped by series; non-image
  // objects without a series UID (a DICOMDIR) are only counted.
  std::map<std::string, std::vector<const SliceHeader*>> by_series;
  for (std::size_t i = 0; i < files.size(); ++i) {
    ++index.files_scanned;
    const Probed& p = probed[i];
    if (!p.error.empty()) {
      index.unreadable.push_back({files[i], p.error});
    } else if (p.kind == Probe::NotDicom) {
      ++index.non_dicom_files;
    } else if (p.header.series_uid.empty() || p.header.study_uid.empty()) {
      if (segmentation_detail::is_dicomdir(files[i])) ++index.dicomdirs;
    } else {
      // A series UID may hold image and non-image objects; keep them apart.
      by_series[p.header.series_uid + (p.kind == Probe::Image ? "" : "\n")].push_back(&p.header);
    }
  }
  std::map<std::string, ArchiveStudy> studies;
  for (auto& [key, hs] : by_series) {
    ArchiveSeries s = make_series(hs.front()->series_uid, hs);
    ArchiveStudy& study = studies[s.study_uid];
    study.study_uid = s.study_uid;
    study.series.push_back(std::move(s));
  }
  for (auto& [uid, study] : studies) {
    std::sort(study.series.begin(), study.series.end(), [](const ArchiveSeries& a, const ArchiveSeries& b) {
      return a.series_number != b.series_number ? a.series_number < b.series_number : a.series.uid < b.series.uid;
    });
    index.studies.push_back(std::move(study));
  }
  return index;
}

VolumeRead read_dicom_series(const std::vector<std::string>& files, const std::string& label,
                             const ReadOptions& options) {
  if (files.empty()) throw InputError("the series has no files", ErrorContext(label));
  return segmentation_detail::read_dicom_list(files, label, options);
}

}  // namespace cranio
