// CT -> outer skin surface: phantom accuracy against the analytic
// skin, geometry invariance, compressed input, real CT, the MR series, and
// bad input through the CLI.
#include <gtest/gtest.h>

#include <numbers>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <numeric>

#include "ct_cases.h"
#include "test_support.h"

namespace cranio::test {
namespace {

namespace fs = std::filesystem;

// The issue's phantom: 256x256x160 at 0.7x0.7x1.0 mm, PSF 0.5 mm, noise 15 HU.
CtPhantom issue_phantom(double tilt_deg = 0.0) {
  CtPhantomOptions o;
  o.tilt_deg = tilt_deg;
  return ct_phantom(o);
}

// A small, fast phantom for the error paths.
CtPhantomOptions small_phantom_options() {
  CtPhantomOptions o;
  o.columns = 64;
  o.rows = 64;
  o.slices = 30;
  o.spacing_mm = {2.8, 2.8, 5.0};
  return o;
}

TEST(CtSurface, PhantomMatchesAnalyticSkin) {
  ScratchDir dir;
  const CtPhantom p = issue_phantom();
  write_dicom_series(p.hu, (dir / "ct").string());
  const CtRun r = run_ct_pipeline((dir / "ct").string());
  const Mesh& m = r.surface.mesh;
  const MeshInfo info = mesh_info(m);
  EXPECT_EQ(info.components, 1);
  EXPECT_EQ(info.non_manifold_edges, 0);
  EXPECT_EQ(info.inconsistent_edges, 0);
  EXPECT_EQ(non_manifold_vertices(m), 0);
  EXPECT_EQ(info.degenerate_faces, 0);
  // The non-integer iso-value: flying edges itself produced no degenerate triangle.
  EXPECT_EQ(r.surface.cleanup.degenerate_faces_removed, 0);

  const Eigen::VectorXd area = face_areas(m);
  std::vector<double> d(static_cast<std::size_t>(m.V.rows()));
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) d[static_cast<std::size_t>(v)] = p.truth.skin_distance(m.V.row(v));
  const double mean = std::accumulate(d.begin(), d.end(), 0.0) / static_cast<double>(d.size());
  std::vector<double> sorted = d;
  std::sort(sorted.begin(), sorted.end());
  const double p99 = sorted[static_cast<std::size_t>(0.99 * static_cast<double>(sorted.size()))];
  double inside_area = 0.0, table_faces = 0.0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d c = (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))).transpose() / 3.0;
    if (p.truth.skin_signed_distance(c) < -2.0) inside_area += area(f);
    if (p.truth.in_table(c)) table_faces += 1;
  }
  const double inside_fraction = inside_area / area.sum();
  std::printf("phantom surface: %lld vertices, mean |d| %.4f mm, p99 %.4f mm, area > 2 mm inside %.4f %%\n",
              static_cast<long long>(m.V.rows()), mean, p99, 100.0 * inside_fraction);
  EXPECT_LE(mean, 0.25);
  EXPECT_LE(p99, 0.8);
  EXPECT_LE(inside_fraction, 0.005);
  EXPECT_EQ(table_faces, 0);
  EXPECT_EQ(m.frame, Frame::Lps);
}

// Ingest's working grid: a series of integer HU at 0.4 x 0.4 x 0.8 mm
// averaged to 0.8 mm. The block means (quarter units) can land on the
// half-unit iso-value; the surface must still come out clean without the
// repair, and on the skin.
TEST(CtSurface, OnTheWorkingGridThePhantomSkinHoldsWithoutRepair) {
  ScratchDir dir;
  CtPhantomOptions o;
  o.columns = 400;
  o.rows = 400;
  o.slices = 170;
  o.spacing_mm = {0.4, 0.4, 0.8};
  const CtPhantom p = ct_phantom(o);
  write_dicom_series(p.hu, (dir / "ct").string());
  VolumeRead read = read_volume((dir / "ct").string());
  WorkingGrid grid = working_grid(read.volume, {.spacing_mm = 0.8});
  ASSERT_EQ(grid.factors, (std::array<int, 3>{2, 2, 1}));
  read.volume = std::move(grid.volume);
  const HeadMask mask = head_mask(read);
  const HeadSurface s = extract_head_surface(mask.volume, mask.mask, mask.lower, {});
  EXPECT_FALSE(s.cleanup.repaired);
  EXPECT_EQ(s.cleanup.degenerate_faces_removed, 0);
  EXPECT_EQ(s.cleanup.non_manifold_vertices_split, 0);
  const Mesh& m = s.mesh;
  EXPECT_EQ(mesh_info(m).components, 1);
  EXPECT_EQ(non_manifold_vertices(m), 0);
  std::vector<double> d(static_cast<std::size_t>(m.V.rows()));
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) d[static_cast<std::size_t>(v)] = p.truth.skin_distance(m.V.row(v));
  const double mean = std::accumulate(d.begin(), d.end(), 0.0) / static_cast<double>(d.size());
  std::sort(d.begin(), d.end());
  const double p99 = d[static_cast<std::size_t>(0.99 * static_cast<double>(d.size()))];
  std::printf("working-grid surface: %lld vertices, mean |d| %.4f mm, p99 %.4f mm\n",
              static_cast<long long>(m.V.rows()), mean, p99);
  EXPECT_LE(mean, 0.15);
  EXPECT_LE(p99, 0.3);
}

TEST(CtSurface, ObliqueReversedShuffledSeriesGivesTheSameSurface) {
  ScratchDir dir;
  write_dicom_series(issue_phantom(0.0).hu, (dir / "straight").string());
  DicomWriteOptions w;
  w.reverse_instance_numbers = true;
  w.random_file_names = true;
  w.seed = 99;
  write_dicom_series(issue_phantom(15.0).hu, (dir / "oblique").string(), w);
  const CtRun a = run_ct_pipeline((dir / "straight").string());
  const CtRun b = run_ct_pipeline((dir / "oblique").string());
  EXPECT_NEAR(b.read.volume.direction.col(2).dot(Eigen::Vector3d::UnitZ()), std::cos(15.0 * std::numbers::pi / 180.0),
              1e-6);
  const SurfaceDistance to_a(a.surface.mesh), to_b(b.surface.mesh);
  double sum = 0.0;
  for (Eigen::Index v = 0; v < b.surface.mesh.V.rows(); ++v) sum += to_a(b.surface.mesh.V.row(v));
  for (Eigen::Index v = 0; v < a.surface.mesh.V.rows(); ++v) sum += to_b(a.surface.mesh.V.row(v));
  const double mean = sum / static_cast<double>(a.surface.mesh.V.rows() + b.surface.mesh.V.rows());
  std::printf("oblique vs straight: mean surface difference %.4f mm\n", mean);
  EXPECT_LE(mean, 0.1);
}

TEST(CtSurface, CompressedSeriesGiveTheSameSurface) {
  ScratchDir dir;
  const CtPhantomOptions o = small_phantom_options();
  const CtPhantom p = ct_phantom(o);
  const DicomWriteResult plain = write_dicom_series(p.hu, (dir / "plain").string());
  // JPEG lossless through DCMTK's own dcmcjpeg, as the issue asks.
  fs::create_directories(dir / "jpeg");
  for (const std::string& f : plain.files) {
    const std::string cmd = "dcmcjpeg +e1 '" + f + "' '" + (dir / "jpeg" / fs::path(f).filename()).string() + "'";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << "dcmcjpeg (Debian package dcmtk) is needed: " << cmd;
  }
  DicomWriteOptions ls;
  ls.encoding = PixelEncoding::JpegLsLossless;
  write_dicom_series(p.hu, (dir / "jpegls").string(), ls);
  DicomWriteOptions rle;
  rle.encoding = PixelEncoding::Rle;
  write_dicom_series(p.hu, (dir / "rle").string(), rle);
  const VolumeRead ref = read_volume((dir / "plain").string());
  for (const char* name : {"jpeg", "jpegls", "rle"}) {
    const VolumeRead v = read_volume((dir / name).string());
    ASSERT_EQ(v.volume.voxels.size(), ref.volume.voxels.size()) << name;
    EXPECT_TRUE(v.volume.voxels == ref.volume.voxels) << name;
  }
  const CtRun a = run_ct_pipeline((dir / "plain").string());
  const CtRun b = run_ct_pipeline((dir / "jpeg").string());
  ASSERT_EQ(a.surface.mesh.V.rows(), b.surface.mesh.V.rows());
  EXPECT_EQ((a.surface.mesh.V - b.surface.mesh.V).cwiseAbs().maxCoeff(), 0.0);
}

TEST(CtSurface, DicomGeometryIsExact) {
  ScratchDir dir;
  CtPhantomOptions o = small_phantom_options();
  o.tilt_deg = 20.0;
  const CtPhantom p = ct_phantom(o);
  write_dicom_series(p.hu, (dir / "ct").string());
  const VolumeRead r = read_volume((dir / "ct").string());
  EXPECT_EQ(r.volume.size, p.hu.size);
  EXPECT_LE((r.volume.origin - p.hu.origin).norm(), 1e-4);
  EXPECT_LE((r.volume.spacing - p.hu.spacing).norm(), 1e-5);
  EXPECT_LE((r.volume.direction - p.hu.direction).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_TRUE(r.values_are_hu);
  EXPECT_EQ(r.modality, "CT");
  EXPECT_NEAR(r.demographics.age_months, 3.0, 1e-9);
  EXPECT_EQ(r.demographics.sex, "F");
  // Stored as 12-bit integers: HU within half a unit.
  double worst = 0.0;
  for (std::size_t i = 0; i < r.volume.voxels.size(); ++i)
    worst = std::max(worst, std::abs(static_cast<double>(r.volume.voxels[i]) -
                                     std::clamp(static_cast<double>(p.hu.voxels[i]), -1024.0, 3071.0)));
  EXPECT_LE(worst, 0.5 + 1e-3);
}

TEST(CtSurface, RealHeadCtGivesOneOuterSurface) {
  if (!has_shared_data()) GTEST_SKIP() << "../shared/data is missing";
  const CtRun r = run_ct_pipeline((shared_data() / "headsq" / "headsq.nhdr").string());
  const Mesh& m = r.surface.mesh;
  const MeshInfo info = mesh_info(m);
  EXPECT_EQ(info.components, 1);
  EXPECT_EQ(info.non_manifold_edges, 0);
  EXPECT_GT(m.F.rows(), 10000);
  // No inner layers: rays from the head's centre outward cross the surface
  // once. headsq is cut by its field of view at the top and the bottom (the
  // surface is open there), so only near-horizontal rays are cast; ears and
  // nose may add crossings for a few.
  const Eigen::Vector3d centre = m.V.colwise().mean().transpose();
  const Eigen::Vector3d lo = m.V.colwise().minCoeff().transpose(), hi = m.V.colwise().maxCoeff().transpose();
  int once = 0, total = 0;
  int histogram[6] = {0, 0, 0, 0, 0, 0};
  for (int i = 0; i < 400; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / 400.0;
    const double rr = std::sqrt(1 - z * z), phi = i * std::numbers::pi * (3.0 - std::sqrt(5.0));
    const Eigen::Vector3d d(rr * std::cos(phi), rr * std::sin(phi), z);
    if (std::abs(d.z()) > 0.35) continue;
    int hits = 0;
    for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
      const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
      const Eigen::Vector3d e1 = b - a, e2 = c - a, pv = d.cross(e2);
      const double det = e1.dot(pv);
      if (std::abs(det) < 1e-12) continue;
      const Eigen::Vector3d tv = centre - a;
      const double u = tv.dot(pv) / det;
      if (u < 0 || u > 1) continue;
      const Eigen::Vector3d qv = tv.cross(e1);
      const double w = d.dot(qv) / det;
      if (w < 0 || u + w > 1) continue;
      if (e2.dot(qv) / det > 0) ++hits;
    }
    ++total;
    once += hits == 1 ? 1 : 0;
    ++histogram[std::min(hits, 5)];
  }
  (void)lo;
  (void)hi;
  std::printf(
      "headsq: %lld faces; %d of %d horizontal rays cross the surface exactly once (0..5+: %d %d %d %d %d %d)\n",
      static_cast<long long>(m.F.rows()), once, total, histogram[0], histogram[1], histogram[2], histogram[3],
      histogram[4], histogram[5]);
  std::printf("headsq extent: %.1f %.1f %.1f .. %.1f %.1f %.1f\n", lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z());
  EXPECT_GE(once, 0.95 * total);
}

TEST(CtSurface, MrSeriesIsFoundSortedAndRefusedByDefault) {
  if (!has_shared_data()) GTEST_SKIP() << "../shared/data is missing";
  const std::string mr = (shared_data() / "mr-dicom-series").string();
  const SeriesDiscovery d = discover_series(mr);
  ASSERT_EQ(d.series.size(), 1u);
  EXPECT_EQ(d.series[0].slices, 20);
  EXPECT_EQ(d.series[0].modality, "MR");
  ReadOptions allow;
  allow.allowed_modalities = "CT,MR";
  const VolumeRead r = read_volume(mr, allow);
  ASSERT_EQ(r.series.files.size(), 20u);
  for (int i = 0; i < 20; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "brain_%03d.dcm", i + 1);
    EXPECT_EQ(fs::path(r.series.files[static_cast<std::size_t>(i)]).filename().string(), name);
  }
  // Slices are 7 mm apart by their positions (SliceThickness says 5, SpacingBetweenSlices 2).
  EXPECT_NEAR(r.volume.spacing[2], 7.0, 0.01);
  EXPECT_FALSE(r.values_are_hu);
  EXPECT_EQ(r.volume.size[0], 256);
  EXPECT_EQ(r.volume.size[2], 20);

  ScratchDir dir;
  const RunResult refused = run_cranio("surface '" + mr + "' -o '" + (dir / "mr.ply").string() + "'");
  EXPECT_EQ(refused.exit_code, 3);
  EXPECT_NE(refused.err.find("MR"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("--allow-modality MR"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(dir / "mr.ply"));
  const RunResult ok = run_cranio("surface '" + mr + "' -o '" + (dir / "mr.ply").string() + "' --allow-modality MR");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_TRUE(fs::exists(dir / "mr.ply"));
}

// Each broken input: exit 3, one stderr line with the expected words, no output.
void expect_refused(const fs::path& input, const std::string& words, const std::string& extra = {}) {
  ScratchDir out;
  const RunResult r = run_cranio("surface '" + input.string() + "' -o '" + (out / "head.ply").string() + "'" + extra);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "head.ply"));
}

TEST(CtSurfaceBadInput, FolderWithoutDicom) {
  ScratchDir dir;
  write_file(dir / "notes.txt", "not a DICOM file\n");
  expect_refused(dir.path(), "no DICOM files found");
}

TEST(CtSurfaceBadInput, MissingMiddleSlice) {
  ScratchDir dir;
  const DicomWriteResult w = write_dicom_series(ct_phantom(small_phantom_options()).hu, (dir / "ct").string());
  fs::remove(w.files[w.files.size() / 2]);
  expect_refused(dir / "ct", "a slice is missing");
}

TEST(CtSurfaceBadInput, DuplicatedSlice) {
  ScratchDir dir;
  const DicomWriteResult w = write_dicom_series(ct_phantom(small_phantom_options()).hu, (dir / "ct").string());
  fs::copy_file(w.files[5], dir / "ct" / "copy_of_slice.dcm");
  expect_refused(dir / "ct", "two slices at the same position");
}

TEST(CtSurfaceBadInput, TwoSeriesWithoutSeriesFlag) {
  ScratchDir dir;
  const CtPhantom p = ct_phantom(small_phantom_options());
  DicomWriteOptions a, b;
  a.seed = 1;
  b.seed = 2;
  const DicomWriteResult wa = write_dicom_series(p.hu, (dir / "study" / "a").string(), a);
  write_dicom_series(p.hu, (dir / "study" / "b").string(), b);
  expect_refused(dir / "study", "2 series qualify");
  // With --series it reads the one named.
  const RunResult r = run_cranio("surface '" + (dir / "study").string() + "' -o '" + (dir / "a.ply").string() +
                                 "' --series " + wa.series_uid);
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(CtSurfaceBadInput, TruncatedSlice) {
  ScratchDir dir;
  const DicomWriteResult w = write_dicom_series(ct_phantom(small_phantom_options()).hu, (dir / "ct").string());
  const std::string bytes = read_file(w.files[7]);
  write_file(w.files[7], bytes.substr(0, bytes.size() * 6 / 10));
  expect_refused(dir / "ct", fs::path(w.files[7]).filename().string());
}

TEST(CtSurfaceBadInput, NonImageObject) {
  ScratchDir dir;
  const DicomWriteResult w = write_dicom_series(ct_phantom(small_phantom_options()).hu, (dir / "ct").string());
  fs::create_directories(dir / "sr");
  const fs::path obj = dir / "sr" / "object.dcm";
  fs::copy_file(w.files[0], obj);
  ASSERT_EQ(std::system(("dcmodify -nb -q -ea '(7fe0,0010)' '" + obj.string() + "'").c_str()), 0)
      << "dcmodify (Debian package dcmtk) is needed";
  expect_refused(dir / "sr", "no image series");
  expect_refused(obj, "no image series");
}

// The thesis's 1.0 is a stored value for scanners that store air as 0; on a
// series that stores air at 1024 - 1000 = 24 it selects the air: explained.
TEST(CtSurfaceBadInput, ThesisThresholdOnAirAboveOneIsExplained) {
  ScratchDir dir;
  write_dicom_series(ct_phantom(small_phantom_options()).hu, (dir / "ct").string());
  expect_refused(dir / "ct", "fills", " --preset thesis");
}

TEST(CtSurfaceBadInput, RawVolumeWithoutOtsuNeedsAThreshold) {
  if (!has_shared_data()) GTEST_SKIP() << "../shared/data is missing";
  ScratchDir dir;
  write_file(dir / "no_otsu.toml", "[segmentation]\notsu_when_not_hu = false\n");
  expect_refused(shared_data() / "headsq" / "headsq.nhdr", "not in Hounsfield units",
                 " --config '" + (dir / "no_otsu.toml").string() + "'");
}

}  // namespace
}  // namespace cranio::test
