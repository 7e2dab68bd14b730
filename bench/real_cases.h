// Benchmark cases on real people's surfaces (../shared/data/real-scans), not
// the generator's: the whole-head T1 MRI's skin as `cranio surface` makes it,
// decimated, subdivided and posed as the held-out cases of issue 44 are.
#pragma once

#include <cranio/core/mesh.h>
#include <cranio/io/mesh_io.h>
#include <cranio/surface.h>

#include "../tests/registration_cases.h"

#include <Eigen/Geometry>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

namespace cranio::bench {

namespace fs = std::filesystem;

inline fs::path real_scans() {
  return fs::path(CRANIO_SHARED_DATA) / "real-scans";
}

// The skin of the whole-head MRI (face, ears, neck), `cranio surface` at
// the threshold the validation tests use, closed where the field of view
// cut it (as the held-out bust was closed below the shoulders), decimated
// to `vertices`. Cached in the temporary folder: the filling takes 20 s.
inline Mesh mri_skin(int vertices) {
  const fs::path dir = fs::temp_directory_path() / "cranio_bench_real";
  fs::create_directories(dir);
  const fs::path skin = dir / "mri_skin.ply", closed = dir / "mri_skin_closed.ply";
  if (!fs::exists(closed)) {
    const std::string cmd = std::string(CRANIO_BINARY) + " surface '" +
                            (real_scans() / "mri_t1_mprage_trio_dicom").string() + "' -o '" + skin.string() +
                            "' --allow-modality MR --threshold 80 > /dev/null";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("cranio surface of the real MRI failed");
    HoleFillingOptions h;
    h.max_perimeter_mm = 5000.0;
    h.fair = false;
    write_mesh(fill_holes(read_mesh(skin), h), closed);
  }
  DecimationOptions d;
  d.target_vertices = vertices;
  d.max_error = 1.0;  // reach the count
  return decimate_mesh(read_mesh(closed), d);
}

// The held-out pose: a 40 degree rotation about a tilted axis, scale 1.1,
// a 25 mm shift about the scan's centroid.
inline Similarity held_out_pose(const MatrixX3d& V) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, 1.0, 0.5).normalized();
  Similarity s;
  s.R = Eigen::AngleAxisd(40.0 * std::numbers::pi / 180.0, axis).toRotationMatrix();
  s.scale = 1.1;
  const Eigen::Vector3d c = V.colwise().mean().transpose();
  s.t = c + Eigen::Vector3d(25.0, -10.0, 5.0) - s.scale * (s.R * c);
  return s;
}

// Gaussian noise of sigma_mm on every coordinate (seeded).
inline void add_noise(MatrixX3d& V, double sigma_mm, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, sigma_mm);
  for (Eigen::Index i = 0; i < V.size(); ++i) V.data()[i] += g(rng);
}

}  // namespace cranio::bench
