// smooth_mesh: VTK's windowed-sinc filter (Taubin, Zhang & Golub 1996), the
// thesis's WsMeshSmooth, or the umbrella Laplacian and Taubin lambda/mu
// (laplacian_smoothing.cpp).
#include <cranio/core/error.h>
#include <cranio/surface.h>
#include <vtkCellArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkWindowedSincPolyDataFilter.h>

#include "surface_internal.h"

namespace cranio {

Mesh smooth_mesh(const Mesh& mesh, const SmoothingOptions& options) {
  if (options.iterations < 0)
    throw InputError("iterations must be >= 0", ErrorContext("", "", "[smoothing] iterations"));
  if (options.method == SmoothingMethod::None || options.iterations == 0 || mesh.F.rows() == 0) return mesh;
  if (options.method == SmoothingMethod::Laplacian || options.method == SmoothingMethod::Taubin)
    return surface_detail::laplacian_smoothing(mesh, options);
  if (!(options.pass_band > 0.0 && options.pass_band < 2.0))
    throw InputError("pass_band must lie in (0, 2)", ErrorContext("", "", "[smoothing] pass_band"));
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(mesh.V.rows());
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) points->SetPoint(v, mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2));
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const vtkIdType ids[3] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
    polys->InsertNextCell(3, ids);
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(points);
  pd->SetPolys(polys);
  auto ws = vtkSmartPointer<vtkWindowedSincPolyDataFilter>::New();
  ws->SetInputData(pd);
  ws->SetNumberOfIterations(options.iterations);
  ws->SetPassBand(options.pass_band);
  ws->NormalizeCoordinatesOn();  // makes the pass band independent of the mesh size
  ws->BoundarySmoothingOff();    // keep open rims (neck, canal cuts) where they are
  ws->FeatureEdgeSmoothingOff();
  ws->NonManifoldSmoothingOn();
  ws->Update();
  Mesh out = mesh;
  vtkPoints* moved = ws->GetOutput()->GetPoints();
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    double p[3];
    moved->GetPoint(v, p);
    out.V.row(v) = Eigen::RowVector3d(p[0], p[1], p[2]);
  }
  return out;
}

}  // namespace cranio
