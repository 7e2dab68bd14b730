// VTK PolyData through VTK 9: XML .vtp and legacy .vtk. Point-data arrays
// are kept so that results open in ParaView and 3D Slicer. VTK stays private
// to this translation unit.
#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkErrorCode.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataReader.h>
#include <vtkPolyDataWriter.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>

#include "io_common.h"
#include "vtk_legacy_check.h"
#include "vtp_check.h"

namespace cranio::io {
namespace fs = std::filesystem;
namespace {

// Collects VTK error/warning events so that nothing is printed and the
// problem reaches the caller as a typed error.
class EventCatcher : public vtkCommand {
 public:
  static EventCatcher* New() { return new EventCatcher; }
  void Execute(vtkObject*, unsigned long event, void* data) override {
    if (event == vtkCommand::ErrorEvent) {
      failed = true;
      if (data && message.empty()) message = first_line(static_cast<const char*>(data));
    }
  }
  bool failed = false;
  std::string message;

 private:
  static std::string first_line(std::string text) {
    // VTK messages read "ERROR: In file, line N\nvtkClass (0x..): text".
    const auto colon = text.find("): ");
    if (colon != std::string::npos) text = text.substr(colon + 3);
    std::replace(text.begin(), text.end(), '\n', ' ');
    while (!text.empty() && (text.back() == ' ' || text.back() == '.')) text.pop_back();
    return text;
  }
};

bool is_vtp(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".vtp";
}

bool is_color_name(const std::string& name) {
  return name == "RGB" || name == "RGBA" || name == "Colors" || name == "Color" || name == "colors" || name == "rgb";
}

Mesh from_polydata(vtkPolyData* pd, const fs::path& path) {
  Mesh mesh;
  const vtkIdType nv = pd->GetNumberOfPoints();
  mesh.V.resize(nv, 3);
  for (vtkIdType i = 0; i < nv; ++i) {
    double p[3];
    pd->GetPoint(i, p);
    mesh.V.row(i) << p[0], p[1], p[2];
  }
  std::vector<int> faces, poly;
  auto add_cells = [&](vtkCellArray* cells, bool strips) {
    if (!cells) return;
    auto it = vtk::TakeSmartPointer(cells->NewIterator());
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell()) {
      vtkIdType n = 0;
      const vtkIdType* ids = nullptr;
      it->GetCurrentCell(n, ids);
      if (strips) {
        for (vtkIdType k = 2; k < n; ++k) {
          const bool even = (k % 2) == 0;
          faces.push_back(static_cast<int>(ids[even ? k - 2 : k - 1]));
          faces.push_back(static_cast<int>(ids[even ? k - 1 : k - 2]));
          faces.push_back(static_cast<int>(ids[k]));
        }
      } else {
        if (n < 3) fail(path, "cell " + std::to_string(it->GetCurrentCellId()), "polygon has fewer than 3 points");
        poly.assign(ids, ids + n);
        add_polygon(poly, faces);
      }
    }
  };
  add_cells(pd->GetPolys(), false);
  add_cells(pd->GetStrips(), true);
  mesh.F = to_faces(faces);

  vtkPointData* pdata = pd->GetPointData();
  for (int a = 0; a < pdata->GetNumberOfArrays(); ++a) {
    vtkDataArray* arr = pdata->GetArray(a);
    if (!arr || arr->GetNumberOfTuples() != nv) continue;
    const std::string name = arr->GetName() ? arr->GetName() : "array_" + std::to_string(a);
    const int nc = arr->GetNumberOfComponents();
    if (arr->GetDataType() == VTK_UNSIGNED_CHAR && (nc == 3 || nc == 4) && is_color_name(name) &&
        mesh.colors.rows() == 0) {
      mesh.colors.resize(nv, 3);
      for (vtkIdType i = 0; i < nv; ++i)
        for (int c = 0; c < 3; ++c) mesh.colors(i, c) = static_cast<std::uint8_t>(arr->GetComponent(i, c));
      continue;
    }
    Eigen::MatrixXd values(nv, nc);
    for (vtkIdType i = 0; i < nv; ++i)
      for (int c = 0; c < nc; ++c) values(i, c) = arr->GetComponent(i, c);
    if (arr == pdata->GetTCoords() && nc == 2) {
      // Texture coordinates per point (laser scans): the texture's UVs,
      // one per vertex; the image is not part of the file.
      mesh.texture.UV = values;
      mesh.texture.FUV = mesh.F;
      continue;
    }
    mesh.arrays[name] = std::move(values);
  }
  if (auto* fd = pd->GetFieldData())
    if (auto* frame = vtkStringArray::SafeDownCast(fd->GetAbstractArray("cranio_frame")))
      if (frame->GetNumberOfValues() > 0) {
        try {
          mesh.frame = frame_from_name(frame->GetValue(0));
        } catch (const InputError& e) {
          throw with_file(e, path.string());
        }
      }
  return mesh;
}

}  // namespace

namespace {

vtkSmartPointer<vtkPolyData> read_polydata(const fs::path& path) {
  const std::string bytes = read_bytes(path);  // existence, folder and emptiness checks
  vtkNew<EventCatcher> catcher;
  vtkSmartPointer<vtkPolyData> pd;
  if (is_vtp(path)) {
    if (bytes.find("<VTKFile") == std::string::npos) fail(path, "header", "not a VTK XML file");
    if (bytes.find("type=\"PolyData\"") == std::string::npos)
      fail(path, "header", "VTK XML file does not hold PolyData", "convert it to a surface (.vtp) first");
    check_vtp_sizes(bytes, path);
    vtkNew<vtkXMLPolyDataReader> reader;
    reader->AddObserver(vtkCommand::ErrorEvent, catcher);
    reader->AddObserver(vtkCommand::WarningEvent, catcher);
    reader->SetFileName(path.c_str());
    reader->Update();
    pd = reader->GetOutput();
  } else {
    if (bytes.compare(0, 22, "# vtk DataFile Version") != 0) fail(path, "header", "not a legacy VTK file");
    check_legacy_polydata(bytes, path);
    vtkNew<vtkPolyDataReader> reader;
    reader->AddObserver(vtkCommand::ErrorEvent, catcher);
    reader->AddObserver(vtkCommand::WarningEvent, catcher);
    reader->SetFileName(path.c_str());
    if (!reader->IsFilePolyData())
      fail(path, "header", "legacy VTK file does not hold POLYDATA", "convert it to a surface first");
    reader->Update();
    pd = reader->GetOutput();
  }
  if (catcher->failed)
    fail(path, {}, "VTK cannot read the file (" + catcher->message + ")", "the file may be truncated or corrupt");
  if (!pd) fail(path, {}, "VTK produced no surface");
  return pd;
}

}  // namespace

Mesh read_vtk(const fs::path& path) {
  return from_polydata(read_polydata(path), path);
}

MatrixX3d read_vtk_labelled_points(const fs::path& path, std::vector<std::string>& labels) {
  const vtkSmartPointer<vtkPolyData> pd = read_polydata(path);
  const vtkIdType n = pd->GetNumberOfPoints();
  MatrixX3d P(n, 3);
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    pd->GetPoint(i, p);
    P.row(i) << p[0], p[1], p[2];
  }
  // The first string array of the point data with one value per point
  // (3D Slicer and cuMIP call it "LandmarkName").
  labels.clear();
  vtkPointData* pdata = pd->GetPointData();
  for (int a = 0; a < pdata->GetNumberOfArrays() && labels.empty(); ++a)
    if (auto* names = vtkStringArray::SafeDownCast(pdata->GetAbstractArray(a)))
      if (names->GetNumberOfValues() >= n)
        for (vtkIdType i = 0; i < n; ++i) labels.push_back(names->GetValue(i));
  return P;
}

void write_vtk(const Mesh& mesh, const fs::path& tmp, const fs::path& target, bool float_arrays) {
  vtkNew<vtkPolyData> pd;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(mesh.V.rows());
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) points->SetPoint(i, mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2));
  pd->SetPoints(points);
  vtkNew<vtkCellArray> polys;
  if (mesh.V.rows() < std::numeric_limits<std::int32_t>::max()) polys->Use32BitStorage();  // half the bytes
  polys->AllocateExact(mesh.F.rows(), 3 * mesh.F.rows());
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const vtkIdType ids[3] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
    polys->InsertNextCell(3, ids);
  }
  pd->SetPolys(polys);
  for (const auto& [name, values] : mesh.arrays) {
    vtkSmartPointer<vtkDataArray> arr = float_arrays
                                            ? vtkSmartPointer<vtkDataArray>(vtkSmartPointer<vtkFloatArray>::New())
                                            : vtkSmartPointer<vtkDataArray>(vtkSmartPointer<vtkDoubleArray>::New());
    arr->SetName(name.c_str());
    arr->SetNumberOfComponents(static_cast<int>(values.cols()));
    arr->SetNumberOfTuples(values.rows());
    for (Eigen::Index i = 0; i < values.rows(); ++i)
      for (Eigen::Index c = 0; c < values.cols(); ++c) arr->SetComponent(i, static_cast<int>(c), values(i, c));
    pd->GetPointData()->AddArray(arr);
  }
  if (mesh.has_uv() && mesh.texture.FUV == mesh.F) {
    // One UV per vertex (no seams) is what VTK's TCoords hold.
    vtkNew<vtkDoubleArray> tc;
    tc->SetName("TextureCoordinates");
    tc->SetNumberOfComponents(2);
    tc->SetNumberOfTuples(mesh.V.rows());
    const Eigen::MatrixXd uv = vertex_uv(mesh);
    for (Eigen::Index i = 0; i < mesh.V.rows(); ++i)
      for (int c = 0; c < 2; ++c) tc->SetComponent(i, c, std::isnan(uv(i, c)) ? 0.0 : uv(i, c));
    pd->GetPointData()->SetTCoords(tc);
  }
  if (mesh.has_colors()) {
    vtkNew<vtkUnsignedCharArray> rgb;
    rgb->SetName("RGB");
    rgb->SetNumberOfComponents(3);
    rgb->SetNumberOfTuples(mesh.V.rows());
    for (Eigen::Index i = 0; i < mesh.V.rows(); ++i)
      for (int c = 0; c < 3; ++c) rgb->SetComponent(i, c, mesh.colors(i, c));
    pd->GetPointData()->SetScalars(rgb);
  }
  vtkNew<vtkStringArray> frame;
  frame->SetName("cranio_frame");
  frame->InsertNextValue(frame_name(mesh.frame));
  pd->GetFieldData()->AddArray(frame);

  vtkNew<EventCatcher> catcher;
  int ok = 0;
  unsigned long error_code = vtkErrorCode::NoError;
  errno = 0;
  if (is_vtp(target)) {
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->AddObserver(vtkCommand::ErrorEvent, catcher);
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(pd);
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    ok = writer->Write();
    error_code = writer->GetErrorCode();
  } else {
    vtkNew<vtkPolyDataWriter> writer;
    writer->AddObserver(vtkCommand::ErrorEvent, catcher);
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(pd);
    writer->SetFileTypeToBinary();
    ok = writer->Write();
    error_code = writer->GetErrorCode();
  }
  // VTK's writers can return success on a full disk; their error code tells.
  if (error_code == vtkErrorCode::OutOfDiskSpaceError)
    throw_io_failure("cannot write the file", target.string(), ENOSPC);
  if (!ok || catcher->failed || error_code != vtkErrorCode::NoError)
    throw_io_failure(
        catcher->message.empty() ? "cannot write the file" : "cannot write the file (" + catcher->message + ")",
        target.string(), errno ? errno : EIO);
}

}  // namespace cranio::io

namespace cranio {

void set_vtk_warnings(bool enabled) {
  vtkObject::SetGlobalWarningDisplay(enabled ? 1 : 0);
}

}  // namespace cranio
