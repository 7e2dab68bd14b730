// Iso-surface by VTK's flying edges, run in index space (spacing 1, origin
// 0) and mapped to LPS afterwards: VTK 9.1's filter ignores image direction
// matrices, and the index-space route is exact for any grid, oblique or
// sheared (gantry tilt).
#include <cranio/core/error.h>
#include <cranio/surface.h>
#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <algorithm>

namespace cranio {
namespace {

// Max filter of radius r along one axis (in place, via a copy of each line).
void dilate_axis(std::vector<std::uint8_t>& m, const std::array<int, 3>& size, int axis, int r) {
  const std::size_t nx = static_cast<std::size_t>(size[0]), ny = static_cast<std::size_t>(size[1]);
  const std::size_t stride = axis == 0 ? 1 : axis == 1 ? nx : nx * ny;
  const int n = size[static_cast<std::size_t>(axis)];
  const std::size_t lines = m.size() / static_cast<std::size_t>(n);
#pragma omp parallel
  {
    std::vector<std::uint8_t> line(static_cast<std::size_t>(n));
#pragma omp for schedule(static)
    for (long l = 0; l < static_cast<long>(lines); ++l) {
      const auto li = static_cast<std::size_t>(l);
      const std::size_t start = axis == 0 ? li * nx : axis == 1 ? (li / nx) * nx * ny + (li % nx) : li;
      for (int q = 0; q < n; ++q) line[static_cast<std::size_t>(q)] = m[start + static_cast<std::size_t>(q) * stride];
      int last = -1000000;  // last set sample seen
      std::vector<std::uint8_t> out(static_cast<std::size_t>(n), 0);
      for (int q = 0; q < n; ++q) {
        if (line[static_cast<std::size_t>(q)]) last = q;
        if (q - last <= r) out[static_cast<std::size_t>(q)] = 1;
      }
      last = 1000000;
      for (int q = n - 1; q >= 0; --q) {
        if (line[static_cast<std::size_t>(q)]) last = q;
        if (last - q <= r) out[static_cast<std::size_t>(q)] = 1;
      }
      for (int q = 0; q < n; ++q) m[start + static_cast<std::size_t>(q) * stride] = out[static_cast<std::size_t>(q)];
    }
  }
}

}  // namespace

Mesh iso_surface(const Volume& volume, const std::vector<std::uint8_t>& mask, double iso_value,
                 const IsoSurfaceOptions& options) {
  const std::size_t n = volume.num_voxels();
  if (n == 0 || volume.voxels.size() != n) throw InputError("empty volume");
  if (!mask.empty() && mask.size() != n) throw InputError("mask and volume sizes differ");
  auto scalars = vtkSmartPointer<vtkFloatArray>::New();
  scalars->SetNumberOfTuples(static_cast<vtkIdType>(n));
  float* dst = scalars->GetPointer(0);
  double iso = iso_value;
  if (options.source == IsoSource::Mask) {
    if (mask.empty()) throw InputError("the mask iso-surface needs a mask");
    for (std::size_t i = 0; i < n; ++i) dst[i] = mask[i] ? 1.0f : 0.0f;
    iso = 0.5;
  } else if (mask.empty()) {
    std::copy(volume.voxels.begin(), volume.voxels.end(), dst);
  } else {
    // Keep the partial-volume values around the boundary: two voxels cover
    // the blurred skin step (about 2 sigma each side at CT resolution).
    std::vector<std::uint8_t> gate = mask;
    for (int axis = 0; axis < 3; ++axis) dilate_axis(gate, volume.size, axis, 2);
    const float floor_value =
        std::min(*std::min_element(volume.voxels.begin(), volume.voxels.end()), static_cast<float>(iso_value - 1.0));
    for (std::size_t i = 0; i < n; ++i) dst[i] = gate[i] ? volume.voxels[i] : floor_value;
  }
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(volume.size[0], volume.size[1], volume.size[2]);
  image->SetSpacing(1.0, 1.0, 1.0);
  image->SetOrigin(0.0, 0.0, 0.0);
  image->GetPointData()->SetScalars(scalars);
  auto fe = vtkSmartPointer<vtkFlyingEdges3D>::New();
  fe->SetInputData(image);
  fe->SetValue(0, iso);
  fe->ComputeNormalsOff();
  fe->ComputeGradientsOff();
  fe->ComputeScalarsOff();
  fe->Update();
  vtkPolyData* pd = fe->GetOutput();

  Mesh out;
  out.frame = Frame::Lps;
  const vtkIdType nv = pd->GetNumberOfPoints();
  out.V.resize(nv, 3);
  const Eigen::Matrix3d A = volume.direction * volume.spacing.asDiagonal();
  for (vtkIdType i = 0; i < nv; ++i) {
    double p[3];
    pd->GetPoint(i, p);
    out.V.row(i) = (volume.origin + A * Eigen::Vector3d(p[0], p[1], p[2])).transpose();
  }
  vtkCellArray* polys = pd->GetPolys();
  out.F.resize(polys->GetNumberOfCells(), 3);
  // A left-handed grid (det < 0) mirrors the winding: undo it so that the
  // orientation relative to the scalar gradient is the same for every input.
  const bool mirrored = A.determinant() < 0.0;
  auto ids = vtkSmartPointer<vtkIdList>::New();
  vtkIdType f = 0;
  for (polys->InitTraversal(); polys->GetNextCell(ids);) {
    if (ids->GetNumberOfIds() != 3) continue;
    const int a = static_cast<int>(ids->GetId(0)), b = static_cast<int>(ids->GetId(1)),
              c = static_cast<int>(ids->GetId(2));
    out.F.row(f++) = mirrored ? Eigen::RowVector3i(a, c, b) : Eigen::RowVector3i(a, b, c);
  }
  out.F.conservativeResize(f, 3);
  return out;
}

}  // namespace cranio
