// Offscreen VTK renderings of a scalar field on a head surface, one PNG per
// standard view, with a colour bar. The camera looks at the head centre
// along the head frame's axes (+x left, +y superior, +z anterior).
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkLookupTable.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSmartPointer.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include <cranio/core/error.h>
#include <cranio/report.h>
#include <cstdlib>

#include "png_file.h"
#include "x_display.h"

namespace cranio {
namespace {

// Connecting to an Xvfb under load fails now and then (measured: about one
// process in 15 at the suite's pace); a few retries with growing waits make
// that vanish, and a display that stays away only skips the pictures.
constexpr int kDisplayAttempts = 6;
constexpr int kDisplayWaitMs = 50;

template <class T>
using Ptr = vtkSmartPointer<T>;

Ptr<vtkLookupTable> lookup_table(const RenderOptions& o, double lo, double hi) {
  auto lut = Ptr<vtkLookupTable>::New();
  constexpr int kColours = 256;
  lut->SetNumberOfTableValues(kColours);
  lut->SetRange(lo, hi);
  for (int i = 0; i < kColours; ++i) {
    const double t = i / (kColours - 1.0);
    const Eigen::Vector3d rgb = palette_colour(
        o.palette, o.colours == ColourMap::ThesisFalseColour ? MapKind::Sequential : MapKind::Diverging, t);
    lut->SetTableValue(i, rgb.x(), rgb.y(), rgb.z(), 1.0);
  }
  lut->SetNanColor(0.63, 0.63, 0.63, 1.0);  // values not measured (NaN): neutral grey
  lut->Build();
  return lut;
}

// The mesh with its per-vertex values, smooth-shaded.
Ptr<vtkPolyDataNormals> shaded_surface(const Mesh& mesh, const Eigen::VectorXd& values) {
  auto points = Ptr<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(mesh.V.rows());
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) points->SetPoint(v, mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2));
  auto polys = Ptr<vtkCellArray>::New();
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const vtkIdType ids[3] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
    polys->InsertNextCell(3, ids);
  }
  auto scalars = Ptr<vtkDoubleArray>::New();
  scalars->SetNumberOfTuples(mesh.V.rows());
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) scalars->SetValue(v, values(v));
  auto pd = Ptr<vtkPolyData>::New();
  pd->SetPoints(points);
  pd->SetPolys(polys);
  pd->GetPointData()->SetScalars(scalars);
  auto normals = Ptr<vtkPolyDataNormals>::New();
  normals->SetInputData(pd);
  normals->SplittingOff();
  normals->ConsistencyOff();
  return normals;
}

// The coloured surface and its colour bar on a white offscreen window.
Ptr<vtkRenderWindow> scene(const Mesh& mesh, const Eigen::VectorXd& values, const RenderOptions& o,
                           Ptr<vtkRenderer>& renderer) {
  double lo = o.range_min, hi = o.range_max;
  if (o.colours == ColourMap::Diverging) {
    const double m = std::max({std::abs(lo), std::abs(hi), 1e-9});
    lo = -m;
    hi = m;
  }
  const Ptr<vtkLookupTable> lut = lookup_table(o, lo, hi);
  auto mapper = Ptr<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(shaded_surface(mesh, values)->GetOutputPort());
  mapper->SetLookupTable(lut);
  mapper->SetScalarRange(lo, hi);
  mapper->SetScalarModeToUsePointData();
  mapper->ScalarVisibilityOn();
  auto actor = Ptr<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetAmbient(0.25);
  actor->GetProperty()->SetDiffuse(0.75);
  auto bar = Ptr<vtkScalarBarActor>::New();
  bar->SetLookupTable(lut);
  bar->SetTitle(o.title.c_str());
  bar->SetNumberOfLabels(5);
  bar->SetWidth(0.12);
  bar->SetHeight(0.6);
  bar->SetPosition(0.86, 0.2);
  bar->GetTitleTextProperty()->SetColor(0, 0, 0);
  bar->GetLabelTextProperty()->SetColor(0, 0, 0);
  renderer = Ptr<vtkRenderer>::New();
  renderer->AddActor(actor);
  renderer->AddActor2D(bar);
  renderer->SetBackground(1, 1, 1);
  auto window = Ptr<vtkRenderWindow>::New();
  window->SetOffScreenRendering(1);
  window->SetSize(o.width, o.height);
  window->AddRenderer(renderer);
  return window;
}

// Camera direction (from the centre towards the eye) and up vector of a
// named view, head frame (+x left, +y superior, +z anterior).
std::pair<Eigen::Vector3d, Eigen::Vector3d> view_direction(const std::string& view,
                                                           const std::filesystem::path& prefix) {
  if (view == "front") return {{0, 0, 1}, {0, 1, 0}};
  if (view == "back") return {{0, 0, -1}, {0, 1, 0}};
  if (view == "left") return {{1, 0, 0}, {0, 1, 0}};
  if (view == "right") return {{-1, 0, 0}, {0, 1, 0}};
  if (view == "top") return {{0, 1, 0}, {0, 0, 1}};
  throw InputError("unknown view '" + view + "'", {prefix.string(), "", "views"}, "use front, back, left, right, top");
}

}  // namespace

RenderResult render_views(const Mesh& mesh, const Eigen::VectorXd& values, const std::filesystem::path& prefix,
                          const RenderOptions& o) {
  RenderResult result;
  if (values.size() != mesh.V.rows())
    throw InputError("one value per vertex is needed to render", {prefix.string(), "", "values"});
  // Declared first, so that it outlives the window that draws through it.
  const report_detail::XDisplay display(kDisplayAttempts, kDisplayWaitMs);
  if (display.get() == nullptr) {
    result.skipped_reason = display.error();
    return result;
  }
  Ptr<vtkRenderer> renderer;
  const Ptr<vtkRenderWindow> window = scene(mesh, values, o, renderer);
  window->SetDisplayId(display.get());
  const Eigen::RowVector3d c = (mesh.V.colwise().maxCoeff() + mesh.V.colwise().minCoeff()) / 2.0;
  const double extent = (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).maxCoeff();
  for (const std::string& view : o.views) {
    const auto [dir, up] = view_direction(view, prefix);
    vtkCamera* cam = renderer->GetActiveCamera();
    cam->SetFocalPoint(c.x(), c.y(), c.z());
    const Eigen::Vector3d eye = c.transpose() + 3.0 * extent * dir;
    cam->SetPosition(eye.x(), eye.y(), eye.z());
    cam->SetViewUp(up.x(), up.y(), up.z());
    cam->SetViewAngle(30.0);
    renderer->ResetCameraClippingRange();
    window->Render();
    auto grab = Ptr<vtkWindowToImageFilter>::New();
    grab->SetInput(window);
    grab->SetInputBufferTypeToRGB();
    grab->ReadFrontBufferOff();
    grab->Update();
    const std::filesystem::path file = prefix.string() + "_" + view + ".png";
    report_detail::write_png(grab->GetOutputPort(), file);
    result.files.push_back(file);
  }
  result.rendered = true;
  return result;
}

}  // namespace cranio
