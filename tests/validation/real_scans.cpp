#include "real_scans.h"

#include <gtest/gtest.h>

#include <cranio/core/mesh_units.h>
#include <cranio/io/mesh_io.h>
#include <cranio/surface.h>

#include <Eigen/Geometry>
#include <numbers>
#include <random>

#include "../test_support.h"

namespace cranio::test {

namespace {
// `cranio surface` of an MR volume at a fixed threshold, as a user runs it.
Mesh mr_surface(const std::filesystem::path& volume, int threshold, int max_vertices) {
  ScratchDir dir;
  const RunResult r = run_cranio("surface '" + volume.string() + "' -o '" + (dir / "skin.ply").string() +
                                 "' --allow-modality MR --threshold " + std::to_string(threshold));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  DecimationOptions d;
  d.target_vertices = max_vertices;
  return decimate_mesh(read_mesh(dir / "skin.ply"), d);
}
}  // namespace

const Mesh& mri_skin() {
  static const Mesh skin = mr_surface(shared_data() / "real-scans" / "mri_t1_mprage_trio_dicom", 80, 100000);
  return skin;
}

const Mesh& headsq_skin() {
  static const Mesh skin = [] {
    ScratchDir dir;
    const std::string in = (shared_data() / "headsq" / "headsq.nhdr").string();
    const RunResult r = run_cranio("surface '" + in + "' -o '" + (dir / "skin.ply").string() + "'");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return read_mesh(dir / "skin.ply");
  }();
  return skin;
}

// Colin27 is uint8: at 40 the surface is one component, 180 x 210 x 173 mm,
// open only where the MNI box clips it; at 100 it cuts into the head.
const Mesh& colin27_skin() {
  static const Mesh skin = mr_surface(shared_data() / "real-scans" / "mri_colin27" / "ch2.nii.gz", 40, 100000);
  return skin;
}

const Mesh& headmr_skin() {
  static const Mesh skin = mr_surface(shared_data() / "real-scans" / "mri_vtk_headmr" / "HeadMRVolume.mhd", 40, 100000);
  return skin;
}

Mesh composite_face() {
  return read_mesh(shared_data() / "real-scans" / "di3d_composite_face" / "m18_composite.ply");
}

Mesh laser_face_mm() {
  const std::string file = (shared_data() / "real-scans" / "fran_laser_face_m" / "fran_cut.vtk").string();
  Mesh m = read_mesh(file);
  scale_to_millimetres(m, InputOptions{}, file);
  return m;
}

Similarity random_pose(std::uint32_t seed, double max_deg, double shift_mm, const Eigen::Vector3d& centre) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d axis(n(rng), n(rng), n(rng));
  Similarity T;
  T.R = Eigen::AngleAxisd(max_deg * std::numbers::pi / 180.0 * u(rng), axis.normalized()).toRotationMatrix();
  T.t = centre - T.R * centre + Eigen::Vector3d(n(rng), n(rng), n(rng)) * shift_mm;
  return T;
}

}  // namespace cranio::test
