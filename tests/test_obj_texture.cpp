// 3dMD-style OBJ exports: pods as groups merged into one
// surface, and the texture image sampled to per-vertex colour.
#include <gtest/gtest.h>

#include <cranio/core.h>
#include <cranio/io.h>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>

#include <cmath>

#include "test_support.h"

namespace cranio::test {
namespace {

// A 65 x 33 PNG whose red is 255 u and green 255 v (v up, as OBJ's).
void write_gradient_png(const std::filesystem::path& file) {
  vtkNew<vtkImageData> img;
  img->SetDimensions(65, 33, 1);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  for (int y = 0; y < 33; ++y)
    for (int x = 0; x < 65; ++x) {
      auto* p = static_cast<unsigned char*>(img->GetScalarPointer(x, y, 0));
      p[0] = static_cast<unsigned char>(std::lround(255.0 * x / 64.0));
      p[1] = static_cast<unsigned char>(std::lround(255.0 * y / 32.0));
      p[2] = 40;
    }
  vtkNew<vtkPNGWriter> w;
  w->SetFileName(file.c_str());
  w->SetInputData(img);
  w->Write();
}

TEST(ObjTexture, PodsMergeAndTheTextureBecomesVertexColour) {
  ScratchDir dir;
  write_gradient_png(dir / "scan.png");
  write_file(dir / "scan.mtl", "newmtl skin\nKd 1 1 1\nmap_Kd scan.png\n");
  // Two pods (groups), each a quad of two triangles; uv indices differ
  // from vertex indices, as in 3dMD exports.
  write_file(dir / "scan.obj",
             "mtllib scan.mtl\n"
             "g pod1\nv 0 0 0\nv 10 0 0\nv 10 10 0\nv 0 10 0\n"
             "vt 0.25 0.5\nvt 0.75 0.5\nvt 0.5 1.0\nvt 0.0 0.0\nvt 1.0 1.0\n"
             "usemtl skin\nf 1/4 2/2 3/5\nf 1/4 3/5 4/3\n"
             "g pod2\nv 20 0 0\nv 30 0 0\nv 30 10 0\n"
             "usemtl skin\nf 5/1 6/2 7/3\n");
  const Mesh m = read_mesh(dir / "scan.obj");
  EXPECT_EQ(m.V.rows(), 7);
  EXPECT_EQ(m.F.rows(), 3);
  ASSERT_TRUE(m.has_colors());
  // Vertex 1 (index 0) is textured at uv (0, 0) in both its faces.
  EXPECT_NEAR(m.colors(0, 0), 0, 1);
  EXPECT_NEAR(m.colors(0, 1), 0, 1);
  EXPECT_NEAR(m.colors(0, 2), 40, 1);
  // Vertex 3 (index 2) at (1, 1); vertex 4 (index 3) at (0.5, 1).
  EXPECT_NEAR(m.colors(2, 0), 255, 1);
  EXPECT_NEAR(m.colors(2, 1), 255, 1);
  EXPECT_NEAR(m.colors(3, 0), 128, 1);
  EXPECT_NEAR(m.colors(3, 1), 255, 1);
  // Vertex 5 (index 4) at (0.25, 0.5).
  EXPECT_NEAR(m.colors(4, 0), 64, 1);
  EXPECT_NEAR(m.colors(4, 1), 128, 1);
  // Colours survive conversion to PLY.
  write_mesh(m, dir / "scan.ply");
  EXPECT_EQ(read_mesh(dir / "scan.ply").colors, m.colors);

  // Without its material file the geometry still loads, without colour.
  std::filesystem::remove(dir / "scan.mtl");
  const Mesh bare = read_mesh(dir / "scan.obj");
  EXPECT_EQ(bare.V.rows(), 7);
  EXPECT_FALSE(bare.has_colors());
  // A uv index out of range is an error naming the line.
  write_file(dir / "bad.obj", "mtllib scan.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/9 3/1\n");
  EXPECT_THROW((void)read_mesh(dir / "bad.obj"), InputError);
}

}  // namespace
}  // namespace cranio::test
