// Plain mesh and transform types shared by every stage.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <string>

namespace cranio {

// Row-major so that one vertex (x, y, z) is contiguous, which matches every
// file format and makes binary I/O a straight copy.
using MatrixX3d = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using MatrixX3i = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
using MatrixX3u8 = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 3, Eigen::RowMajor>;
using MatrixX2d = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

// The coordinate frame a mesh's V is expressed in. See docs/conventions.md.
enum class Frame {
  Unknown,  // as delivered by a scanner or file with no frame information
  Lps,      // DICOM patient coordinates: +x left, +y posterior, +z superior
  Head,     // the canonical head frame of docs/conventions.md
};

// A photograph mapped onto the faces: a textured capture (3dMD, DI3D,
// laser scans) as its OBJ + MTL + image carry it.
//   UV     #UV x 2  texture coordinates (u, v), v up as in OBJ
//   FUV    #F x 3   the UV row of each face corner (seams: one vertex, several UVs)
//   image           the image file's bytes as read (PNG or JPEG); empty when
//                   only the coordinates are known (a VTK file's TCoords)
//   image_extension ".png" or ".jpg": the format of `image`
struct Texture {
  MatrixX2d UV;
  MatrixX3i FUV;
  std::string image;
  std::string image_extension;
};

// A triangle mesh.
//   V       #V x 3  vertex positions in mm, in `frame`
//   F       #F x 3  vertex indices (0-based), counter-clockwise seen from
//                   outside, so face normals point outwards
//   colors  #V x 3  optional per-vertex RGB (empty when absent)
//   arrays  name -> #V x k per-vertex values (k >= 1), e.g. "H" or "Normals"
//   texture optional; colors then hold the texture sampled per vertex
struct Mesh {
  MatrixX3d V;
  MatrixX3i F;
  MatrixX3u8 colors;
  std::map<std::string, Eigen::MatrixXd> arrays;
  Texture texture;
  Frame frame = Frame::Unknown;

  [[nodiscard]] Eigen::Index num_vertices() const { return V.rows(); }
  [[nodiscard]] Eigen::Index num_faces() const { return F.rows(); }
  [[nodiscard]] bool has_colors() const { return colors.rows() == V.rows() && V.rows() > 0; }
  [[nodiscard]] bool has_uv() const { return F.rows() > 0 && texture.FUV.rows() == F.rows() && texture.UV.rows() > 0; }
  [[nodiscard]] bool has_texture() const { return has_uv() && !texture.image.empty(); }
};

// Reverses every face's orientation (F and the texture's FUV alike).
void flip_faces(Mesh& mesh);

// Gives `to` the texture of `from` when every face of `to` is a face of
// `from` (the same three corner positions, in any order): what cleanup,
// crops and the outer shell leave. Returns false, and leaves `to` without a
// texture, when a face is new (decimation, filled holes).
bool carry_face_texture(const Mesh& from, Mesh& to);

// One (u, v) per vertex (#V x 2), from the first face corner that uses it;
// NaN for vertices no face uses. Seams, where one vertex has several UVs,
// keep one of them.
Eigen::MatrixXd vertex_uv(const Mesh& mesh);

// x' = scale * R * x + t. Maps points of one frame into another (units: mm).
struct Similarity {
  double scale = 1.0;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();

  [[nodiscard]] Eigen::Matrix4d matrix() const;
  [[nodiscard]] Similarity inverse() const;
  [[nodiscard]] Eigen::Vector3d apply(const Eigen::Vector3d& x) const { return scale * (R * x) + t; }
  // Applies to every row of V (#V x 3).
  [[nodiscard]] MatrixX3d apply(const MatrixX3d& V) const;
};

// Composition: (a * b)(x) = a(b(x)).
Similarity operator*(const Similarity& a, const Similarity& b);

// The least-squares similarity taking the rows of `from` onto the rows of
// `to` (corresponding points, both #points x 3; Umeyama 1991).
Similarity fit_similarity(const MatrixX3d& from, const MatrixX3d& to);

// Applies T to the vertices of a mesh. Per-vertex arrays are left as they are
// (callers that carry normals must rotate them themselves).
Mesh transformed(const Mesh& mesh, const Similarity& T);

// Short lowercase name of a frame ("unknown", "lps", "head") and its inverse.
std::string frame_name(Frame frame);
Frame frame_from_name(const std::string& name);  // throws InputError

}  // namespace cranio
