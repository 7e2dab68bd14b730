// Texture colour for OBJ meshes (3dMD exports: OBJ + MTL + a JPEG or BMP):
// the `map_Kd` image of each face's material, sampled bilinearly at the
// face corners' uv coordinates and averaged per vertex, so the scan can be
// shown as photographed. VTK's image readers stay in this file.
#include <vtkCommand.h>
#include <vtkImageData.h>
#include <vtkImageReader2.h>
#include <vtkImageReader2Factory.h>
#include <vtkJPEGReader.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <optional>

#include "io_common.h"
#include "obj_texture.h"

namespace cranio::io {
namespace fs = std::filesystem;
namespace {

class Silence : public vtkCommand {
 public:
  static Silence* New() { return new Silence; }
  void Execute(vtkObject*, unsigned long, void*) override { failed = true; }
  bool failed = false;
};

// material name -> texture file, from the `newmtl` / `map_Kd` lines.
std::map<std::string, fs::path> read_mtl(const fs::path& mtl) {
  std::map<std::string, fs::path> out;
  const std::string bytes = read_bytes(mtl);
  LineReader lines(bytes);
  std::string_view line, word;
  std::string current;
  while (lines.next(line)) {
    Tokens t(line);
    if (!t.next(word)) continue;
    if (word == "newmtl") {
      current = std::string(t.rest());
      while (!current.empty() && (current.front() == ' ' || current.front() == '\t')) current.erase(0, 1);
    } else if (word == "map_Kd") {
      // Options (-s, -o ...) precede the file name, which is the last token.
      std::string_view tok, last;
      while (t.next(tok)) last = tok;
      if (!last.empty()) out[current] = mtl.parent_path() / std::string(last);
    }
  }
  return out;
}

struct Image {
  int w = 0, h = 0, channels = 0;
  vtkSmartPointer<vtkImageData> data;
  // Bilinear sample at (u, v), v up (OBJ convention), wrapped into [0, 1].
  [[nodiscard]] Eigen::Vector3d at(double u, double v) const {
    if (u < 0.0 || u > 1.0) u -= std::floor(u);  // repeat outside [0, 1]; 1 itself is the last texel
    if (v < 0.0 || v > 1.0) v -= std::floor(v);
    const double x = u * (w - 1), y = v * (h - 1);  // VTK images start at the bottom row, as uv does
    const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
    const int x1 = std::min(x0 + 1, w - 1), y1 = std::min(y0 + 1, h - 1);
    const double fx = x - x0, fy = y - y0;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const int ch = std::min(k, channels - 1);
      auto p = [&](int xx, int yy) { return data->GetScalarComponentAsDouble(xx, yy, 0, ch); };
      c[k] =
          (1 - fx) * (1 - fy) * p(x0, y0) + fx * (1 - fy) * p(x1, y0) + (1 - fx) * fy * p(x0, y1) + fx * fy * p(x1, y1);
    }
    return c;
  }
};

std::optional<Image> decode(vtkImageReader2* reader) {
  vtkNew<Silence> silence;
  reader->AddObserver(vtkCommand::ErrorEvent, silence);
  reader->AddObserver(vtkCommand::WarningEvent, silence);
  reader->Update();
  vtkImageData* img = reader->GetOutput();
  if (silence->failed || img == nullptr || img->GetNumberOfPoints() == 0) return std::nullopt;
  Image out;
  int dims[3];
  img->GetDimensions(dims);
  out.w = dims[0];
  out.h = dims[1];
  out.channels = img->GetNumberOfScalarComponents();
  if (out.w < 1 || out.h < 1 || out.channels < 1) return std::nullopt;
  out.data = img;
  return out;
}

std::optional<Image> read_image(const fs::path& file) {
  vtkNew<vtkImageReader2Factory> factory;
  vtkSmartPointer<vtkImageReader2> reader =
      vtkSmartPointer<vtkImageReader2>::Take(factory->CreateImageReader2(file.c_str()));
  if (!reader) return std::nullopt;
  reader->SetFileName(file.c_str());
  return decode(reader);
}

// A PNG or JPEG held in memory (Texture::image).
std::optional<Image> image_from_bytes(const std::string& bytes, const std::string& extension) {
  vtkSmartPointer<vtkImageReader2> reader;
  if (extension == ".png") reader = vtkSmartPointer<vtkPNGReader>::New();
  if (extension == ".jpg") reader = vtkSmartPointer<vtkJPEGReader>::New();
  if (!reader || bytes.empty()) return std::nullopt;
  reader->SetMemoryBuffer(bytes.data());
  reader->SetMemoryBufferLength(static_cast<vtkIdType>(bytes.size()));
  return decode(reader);
}

// One material with an image on every face, every corner with a uv: the
// texture as it is, image bytes and all.
void keep_single_texture(const ObjTexture& t, const std::map<std::string, fs::path>& textures, Texture& out) {
  if (t.face_material.empty()) return;
  const int material = t.face_material.front();
  for (std::size_t f = 0; f < t.face_material.size(); ++f)
    if (t.face_material[f] != material) return;
  for (int uv : t.face_uv)
    if (uv < 0) return;
  const auto it = textures.find(t.materials[static_cast<std::size_t>(material)]);
  if (it == textures.end()) return;
  std::string ext = it->second.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".jpeg") ext = ".jpg";
  if (ext != ".png" && ext != ".jpg") return;  // BMP and others: colours only
  out.image = read_bytes(it->second);
  out.image_extension = ext;
  out.UV.resize(static_cast<Eigen::Index>(t.uv.size()), 2);
  for (std::size_t i = 0; i < t.uv.size(); ++i) out.UV.row(static_cast<Eigen::Index>(i)) << t.uv[i][0], t.uv[i][1];
  out.FUV.resize(static_cast<Eigen::Index>(t.face_uv.size() / 3), 3);
  std::copy(t.face_uv.begin(), t.face_uv.end(), out.FUV.data());
}

}  // namespace

TextureResult sample_obj_texture(const fs::path& obj, const ObjTexture& t, Eigen::Index vertices) {
  TextureResult r;
  std::map<std::string, fs::path> textures;
  for (const std::string& lib : t.mtllibs) {
    const fs::path mtl = obj.parent_path() / lib;
    std::error_code ec;
    if (!fs::is_regular_file(mtl, ec)) return r;  // moved without its material file: geometry only
    for (auto& [name, file] : read_mtl(mtl)) textures[name] = file;
  }
  std::map<std::string, std::optional<Image>> images;
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(vertices, 3);
  Eigen::VectorXd count = Eigen::VectorXd::Zero(vertices);
  for (const ObjTexture::Corner& c : t.corners) {
    const std::string& material = t.materials[static_cast<std::size_t>(c.material)];
    auto it = textures.find(material);
    if (it == textures.end() || c.uv < 0) continue;
    auto [slot, first] = images.try_emplace(material);
    if (first) slot->second = read_image(it->second);
    const std::optional<Image>& img = slot->second;
    if (!img) return r;  // a missing or unreadable image: no texture colour
    const auto& uv = t.uv[static_cast<std::size_t>(c.uv)];
    sum.row(c.vertex) += img->at(uv[0], uv[1]).transpose();
    count(c.vertex) += 1.0;
  }
  if (count.maxCoeff() <= 0.0) return r;
  keep_single_texture(t, textures, r.texture);
  r.colors.resize(vertices, 3);
  for (Eigen::Index v = 0; v < vertices; ++v) {
    const Eigen::Vector3d c =
        count(v) > 0 ? Eigen::Vector3d(sum.row(v).transpose() / count(v)) : Eigen::Vector3d(0, 0, 0);
    for (int k = 0; k < 3; ++k) r.colors(v, k) = static_cast<std::uint8_t>(std::clamp(std::lround(c[k]), 0L, 255L));
  }
  r.textured_vertices = static_cast<long long>((count.array() > 0).count());
  return r;
}

}  // namespace cranio::io

namespace cranio {

MatrixX3u8 texture_colors(const Mesh& mesh) {
  MatrixX3u8 out;
  if (!mesh.has_texture()) return out;
  const std::optional<io::Image> img = io::image_from_bytes(mesh.texture.image, mesh.texture.image_extension);
  if (!img) return out;
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(mesh.V.rows(), 3);
  Eigen::VectorXd count = Eigen::VectorXd::Zero(mesh.V.rows());
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const auto uv = mesh.texture.UV.row(mesh.texture.FUV(f, c));
      sum.row(mesh.F(f, c)) += img->at(uv[0], uv[1]).transpose();
      count(mesh.F(f, c)) += 1.0;
    }
  out.resize(mesh.V.rows(), 3);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
    for (int k = 0; k < 3; ++k)
      out(v, k) =
          static_cast<std::uint8_t>(count(v) > 0 ? std::clamp(std::lround(sum(v, k) / count(v)), 0L, 255L) : 0L);
  return out;
}

}  // namespace cranio
