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
#include <cmath>

namespace cranio {
namespace {

constexpr std::size_t kColumns = 64;  // adjacent lines of a strided axis handled together

// Max filter of radius r (voxels) along one axis of a binary mask, in place.
// Along x each line is filtered on its own; along y and z, kColumns lines
// adjacent in memory are gathered into rows, so that every load is a whole
// cache line and the OR runs across the row. Parallel over lines.
void dilate_axis(std::vector<std::uint8_t>& m, const std::array<int, 3>& size, int axis, int r) {
  const std::size_t nx = static_cast<std::size_t>(size[0]), ny = static_cast<std::size_t>(size[1]);
  const std::size_t n = static_cast<std::size_t>(size[static_cast<std::size_t>(axis)]);
  const auto ur = static_cast<std::size_t>(r);
  if (axis == 0) {
#pragma omp parallel
    {
      std::vector<std::uint8_t> line(n);
#pragma omp for schedule(static)
      for (long l = 0; l < static_cast<long>(m.size() / n); ++l) {
        std::uint8_t* row = m.data() + static_cast<std::size_t>(l) * n;
        std::copy(row, row + n, line.begin());
        for (std::size_t q = 0; q < n; ++q) {
          std::uint8_t v = 0;
          for (std::size_t p = q > ur ? q - ur : 0; p <= std::min(n - 1, q + ur); ++p) v |= line[p];
          row[q] = v;
        }
      }
    }
    return;
  }
  // Axis 1: per z plane, nx line starts; axis 2: nx * ny line starts.
  const std::size_t stride = axis == 1 ? nx : nx * ny;
  const std::size_t outer = m.size() / (stride * n);
  const std::size_t chunks = (stride + kColumns - 1) / kColumns;
#pragma omp parallel
  {
    std::vector<std::uint8_t> in(n * kColumns);
#pragma omp for schedule(static)
    for (long t = 0; t < static_cast<long>(outer * chunks); ++t) {
      const std::size_t o = static_cast<std::size_t>(t) / chunks,
                        first = static_cast<std::size_t>(t) % chunks * kColumns;
      const std::size_t count = std::min(kColumns, stride - first);
      std::uint8_t* base = m.data() + o * stride * n + first;
      for (std::size_t q = 0; q < n; ++q) std::copy(base + q * stride, base + q * stride + count, &in[q * kColumns]);
      for (std::size_t q = 0; q < n; ++q) {
        std::uint8_t* dst = base + q * stride;
        std::fill(dst, dst + count, std::uint8_t{0});
        for (std::size_t p = q > ur ? q - ur : 0; p <= std::min(n - 1, q + ur); ++p)
          for (std::size_t c = 0; c < count; ++c) dst[c] |= in[p * kColumns + c];
      }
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
    float floor_value = static_cast<float>(iso_value - 1.0);
#pragma omp parallel for reduction(min : floor_value) schedule(static)
    for (long i = 0; i < static_cast<long>(n); ++i)
      floor_value = std::min(floor_value, volume.voxels[static_cast<std::size_t>(i)]);
#pragma omp parallel for schedule(static)
    for (long i = 0; i < static_cast<long>(n); ++i) {
      const auto u = static_cast<std::size_t>(i);
      dst[u] = gate[u] ? volume.voxels[u] : floor_value;
    }
  }
  if (options.source != IsoSource::Mask) {
    // A value exactly at the iso-value puts a vertex on the grid point,
    // shared by every edge through it: zero-area triangles, which send the
    // mesh to the slow repair. Block means (a working grid's quarter units)
    // can land on the half-unit iso-value; such values move just above it,
    // 1e-4 of a unit per unit of |iso| (0.04 HU at the skin's iso-value,
    // against a step of hundreds of HU per voxel across the skin): the
    // vertex then sits about 1e-4 voxels off the grid point.
    const auto at = static_cast<float>(iso);
    const float above = at + 1e-4f * std::max(1.0f, std::abs(at));
#pragma omp parallel for schedule(static)
    for (long i = 0; i < static_cast<long>(n); ++i)
      if (dst[static_cast<std::size_t>(i)] == at) dst[static_cast<std::size_t>(i)] = above;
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
