// The real scans of ../shared/data as the validation suite uses them, and
// the poses it puts them in.
#pragma once

#include <cranio/core/mesh.h>

#include <cstdint>

namespace cranio::test {

// The real T1 MRI head's skin through `cranio surface`, as a user makes it,
// decimated to 100,000 vertices; the header's LPS (face -y, crown +z).
const Mesh& mri_skin();
// The real adult CT head and neck (headsq) through `cranio surface`, in its
// own axes: RPI (face -y, crown -z), as VTK's example shows it.
const Mesh& headsq_skin();
// Colin27 (the average of 27 T1 MRIs of one man, MNI space, RAS on disk)
// through `cranio surface`, decimated to 100,000 vertices: LPS, its scalp
// all round, the nose tip and chin clipped by the MNI box.
const Mesh& colin27_skin();
// VTK's coarse head MRI (4 mm voxels) through `cranio surface`; its header
// states no orientation, so its axes are not known.
const Mesh& headmr_skin();
// The DI3D composite face: LSA axes (x the subject's left, y up, face +z).
Mesh composite_face();
// The laser face scan, scaled from metres to mm; its axes are not stated.
Mesh laser_face_mm();

// A rotation by a uniform angle of up to max_deg about a uniform random axis
// through `centre`, then a shift of shift_mm times a normal draw per axis.
Similarity random_pose(std::uint32_t seed, double max_deg, double shift_mm, const Eigen::Vector3d& centre);

}  // namespace cranio::test

#define REQUIRE_SHARED_DATA() \
  if (!has_shared_data()) GTEST_SKIP() << "SKIPPED: ../shared/data missing, the real scans are not tested"
