// `cranio phantom archive`: a PACS-like export of infant CT studies with the
// choices ingest must make in truth.json. Each study folder P####/ST01 holds
// a scout (SE01), a bone-kernel series with thinner slices (SE02), a
// soft-tissue series (SE03, the one to take) and a dose report (SE04). Some
// studies hold only the scout and the dose report, some have a truncated
// soft-tissue slice, and stray non-DICOM and broken files lie around. Names
// are ISO 9660 style (DICOMDIR-ready); identifying fields are filled in, as
// real archives have them, so that tests can check they never leak.
#include <cranio/core.h>
#include <cranio/core/civil_date.h>
#include <cranio/core/hash.h>
#include <cranio/core/privacy.h>
#include <cranio/ingest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

namespace cranio {
namespace {

namespace fs = std::filesystem;

struct Kernels {
  const char* soft;
  const char* bone;
};
constexpr Kernels kVendors[] = {{"STANDARD", "BONE"}, {"H30s", "H70h"}, {"UB", "YC"}, {"FC21", "FC30"}};

// Head circumference growth (about 35 cm at birth, 49 cm at 3 years): the
// phantom's head is scaled by HC(age) / HC(3 months).
double head_scale(double age_months) {
  auto hc = [](double a) { return 35.0 + 14.0 * (1.0 - std::exp(-a / 10.0)); };
  return hc(age_months) / hc(3.0);
}

struct StudySpec {
  int index = 0;  // 1-based
  std::string folder;
  double age_months = 0.0;
  std::string sex, study_date, patient_age, birth_date;
  bool no_eligible = false, truncated = false;
};

StudySpec draw_study(int i, const ArchivePhantomOptions& o, std::mt19937_64& rng) {
  StudySpec s;
  s.index = i;
  char folder[32];
  std::snprintf(folder, sizeof folder, "P%04d/ST01", i);
  s.folder = folder;
  const long study_day = days_from_civil(2025, 1, 6) + 9L * i;
  s.study_date = civil_from_days(study_day);
  std::uniform_real_distribution<double> age(o.min_age_months, o.max_age_months);
  const std::string sexes = o.sexes.empty() ? std::string("FM") : o.sexes;
  s.sex = std::string(1, sexes[rng() % sexes.size()]);
  // Odd studies record PatientAge in months; even ones only the birth
  // date, from which the reader computes the age.
  if (i % 2 == 1) {
    const int months = static_cast<int>(std::floor(age(rng)));
    char as[8];
    std::snprintf(as, sizeof as, "%03dM", months);
    s.patient_age = as;
    s.age_months = months;
    s.birth_date = civil_from_days(study_day - static_cast<long>(std::lround(months * kDaysPerMonth)) - 3);
  } else {
    const long days = static_cast<long>(std::floor(age(rng) * kDaysPerMonth));
    s.birth_date = civil_from_days(study_day - days);
    s.age_months = static_cast<double>(days) / kDaysPerMonth;
  }
  s.no_eligible = o.no_eligible_every > 0 && i % o.no_eligible_every == 0;
  s.truncated = !s.no_eligible && o.broken_studies_every > 0 && i % o.broken_studies_every == 0;
  return s;
}

DicomWriteOptions writer_options(const StudySpec& s, int seed) {
  DicomWriteOptions w;
  char name[64], id[32];
  std::snprintf(name, sizeof name, "PHANTOM^INFANT%04d", s.index);
  std::snprintf(id, sizeof id, "CRANIO-%06d", s.index);
  w.patient_name = name;
  w.patient_id = id;
  w.accession_number = std::string("ACC") + id;
  w.patient_sex = s.sex;
  w.patient_age = s.patient_age;
  w.patient_birth_date = s.birth_date;
  w.study_date = s.study_date;
  w.study_seed = seed * 100003 + s.index;
  w.iso_names = true;
  return w;
}

// A single coronal localizer image through the head.
Volume scout_of(const Volume& axial) {
  Volume v;
  v.size = {axial.size[0], axial.size[2], 1};
  v.spacing = Eigen::Vector3d(axial.spacing[0], axial.spacing[2], 1.0);
  v.direction.col(0) = Eigen::Vector3d::UnitX();
  v.direction.col(1) = -Eigen::Vector3d::UnitZ();
  v.direction.col(2) = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d top = axial.origin + axial.direction.col(2) * axial.spacing[2] * (axial.size[2] - 1);
  v.origin = Eigen::Vector3d(axial.origin.x(), 0.0, top.z());
  v.voxels.assign(v.num_voxels(), -1000.0f);
  const int j0 = axial.size[1] / 2;
  for (int k = 0; k < axial.size[2]; ++k)
    for (int i = 0; i < axial.size[0]; ++i)
      v.voxels[static_cast<std::size_t>((axial.size[2] - 1 - k) * axial.size[0] + i)] =
          axial.voxels[axial.index(i, j0, k)];
  return v;
}

void write_bytes(const fs::path& file, const std::string& bytes) {
  fs::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary);
  out << bytes;
}

// The stray files of an export: not DICOM, or DICOM cut after its preamble.
void write_strays(const fs::path& root, nlohmann::json& truth) {
  write_bytes(root / "INDEX.HTM", "<html><body>Exported studies</body></html>\n");
  write_bytes(root / "P0001" / "THUMBS.DB", std::string(512, '\x07'));
  std::string broken(128, '\0');
  broken += "DICM";
  broken += std::string("\x02\x00\x00\x00UL\x04\x00", 8);  // a meta element cut short
  write_bytes(root / "P0001" / "BROKEN01", broken);
  truth["non_dicom_files"] = 4;  // with truth.json and config.toml
  truth["unreadable_files"].push_back("P0001/BROKEN01");
}

// Writes one study; returns its files and its truth entry.
nlohmann::json write_study(const fs::path& root, const StudySpec& spec, const Run& run, std::vector<std::string>& files,
                           std::vector<std::string>& unreadable) {
  const ArchivePhantomOptions& o = run.settings.archive;
  CtPhantomOptions ct = run.settings.ct_phantom;
  const double scale = head_scale(spec.age_months);
  ct.head_length_mm *= scale;
  ct.head_width_mm *= scale;
  ct.head_height_mm *= scale;
  ct.neck_radius_mm *= scale;
  ct.seed = o.seed * 1000 + spec.index;
  const CtPhantom soft = ct_phantom(ct);
  const fs::path dir = root / spec.folder;
  const Kernels k = kVendors[static_cast<std::size_t>(spec.index) % std::size(kVendors)];
  DicomWriteOptions w = writer_options(spec, o.seed);
  auto add = [&](const DicomWriteResult& r) { files.insert(files.end(), r.files.begin(), r.files.end()); };

  w.seed = w.study_seed * 10 + 1;
  w.series_number = 1;
  w.series_description = "Topogram 0.6 T20f";
  w.image_type = "ORIGINAL\\PRIMARY\\LOCALIZER";
  add(write_dicom_series(scout_of(soft.hu), (dir / "SE01").string(), w));
  nlohmann::json series = {{"SE01", "localizer"}, {"SE04", "dose_report"}};
  if (!spec.no_eligible) {
    CtPhantomOptions thin = ct;
    thin.slices = static_cast<int>(std::lround(ct.slices / o.bone_kernel_spacing_factor));
    thin.spacing_mm[2] = ct.spacing_mm[2] * o.bone_kernel_spacing_factor;
    w.image_type = "ORIGINAL\\PRIMARY\\AXIAL";
    w.seed = w.study_seed * 10 + 2;
    w.series_number = 2;
    w.series_description = "Head bone";
    w.convolution_kernel = k.bone;
    // The same grid (factor 1) needs no second phantom.
    add(write_dicom_series(thin.slices == ct.slices ? soft.hu : ct_phantom(thin).hu, (dir / "SE02").string(), w));
    w.seed = w.study_seed * 10 + 3;
    w.series_number = 3;
    w.series_description = "Head soft tissue";
    w.convolution_kernel = k.soft;
    const DicomWriteResult r = write_dicom_series(soft.hu, (dir / "SE03").string(), w);
    add(r);
    if (spec.truncated) {
      // A slice in the middle cut short: the series cannot be read whole.
      const fs::path victim = r.files[r.files.size() / 2];
      fs::resize_file(victim, fs::file_size(victim) / 2);
      unreadable.push_back(fs::relative(victim, root).generic_string());
    }
    series["SE02"] = "kernel_not_preferred";
    series["SE03"] = "chosen";
  }
  w.seed = w.study_seed * 10 + 4;
  w.series_number = 4;
  w.series_description = "Dose Report";
  add(write_dicom_dose_report((dir / "SE04" / "I0000001").string(), w));

  nlohmann::json t = {{"folder", spec.folder}, {"age_months", spec.age_months},
                      {"sex", spec.sex},       {"study_date", spec.study_date},
                      {"series", series},      {"head_scale", scale}};
  // The bin of the age as cranio keeps it (completed tenths of a month).
  t["bin"] = bin_for(completed_tenth_months(spec.age_months), spec.sex, run.settings.atlas).name();
  t["age_source"] = spec.patient_age.empty() ? "birth_date" : "patient_age";
  t["birth_date"] = spec.birth_date;  // identifying in a real archive: tests check it never leaks
  if (spec.no_eligible) {
    t["expected"] = nullptr;
    t["outcome"] = "skipped";
    t["reason_code"] = "no_eligible_series";
  } else {
    t["expected"] = "SE03";
    t["outcome"] = spec.truncated ? "failed" : "added";
    if (spec.truncated) t["reason_code"] = "extraction_failed";
  }
  return t;
}

}  // namespace

ArchivePhantomRun run_phantom_archive(const fs::path& output, const Run& run) {
  require_output_folder(output, "--output");
  const ArchivePhantomOptions& o = run.settings.archive;
  std::error_code ec;
  if (fs::exists(output, ec))
    throw InputError("the output folder exists already", ErrorContext(output.string()), "give a new folder name");
  if (o.studies < 1 || o.studies > 9999)
    throw InputError("the number of studies must be 1 to 9999", ErrorContext("", "", "studies"));
  // Written into a temporary folder and renamed: the output is complete or absent.
  const fs::path tmp = output.string() + ".partial";
  fs::remove_all(tmp, ec);
  ArchivePhantomRun out;
  out.truth = {{"frame", "LPS mm"}, {"studies", nlohmann::json::array()}};
  std::vector<std::string> files, unreadable;
  std::mt19937_64 rng(splitmix64(static_cast<std::uint64_t>(o.seed)));
  for (int i = 1; i <= o.studies; ++i) {
    run.info("writing study " + std::to_string(i) + " of " + std::to_string(o.studies));
    const StudySpec spec = draw_study(i, o, rng);
    out.truth["studies"].push_back(write_study(tmp, spec, run, files, unreadable));
  }
  out.truth["unreadable_files"] = unreadable;
  write_strays(tmp, out.truth);
  if (o.dicomdir) out.truth["dicomdir_files"] = write_dicomdir(tmp.string(), files);
  out.studies = o.studies;
  out.files = static_cast<int>(files.size());
  write_text_atomically((tmp / "truth.json").string(), out.truth.dump(2) + "\n");
  record_config(run, tmp);
  fs::rename(tmp, output, ec);
  if (ec) throw InputError("cannot create the output folder (" + ec.message() + ")", ErrorContext(output.string()));
  return out;
}

}  // namespace cranio
