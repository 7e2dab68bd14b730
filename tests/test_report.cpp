// Pictures: non-blank, with the expected colours where the data says.
#include <gtest/gtest.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <cranio/report.h>
#include <cranio/synth.h>

#include <cstdlib>

#include "test_support.h"

namespace cranio::test {
namespace {

TEST(Report, HistogramHeatmapColoursFollowTheWeights) {
  ScratchDir dir;
  NormalHistogram h;
  h.weight = Eigen::MatrixXd::Zero(12, 12);
  h.weight(3, 7) = 10.0;  // peak: red
  h.weight(9, 1) = 5.0;   // half: green
  HeatmapOptions o;
  const auto [w, ht] = write_histogram_png(h, dir / "h.png", o);
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName((dir / "h.png").c_str());
  reader->Update();
  vtkImageData* img = reader->GetOutput();
  int dims[3];
  img->GetDimensions(dims);
  ASSERT_EQ(dims[0], w);
  ASSERT_EQ(dims[1], ht);
  const int step = o.cell_px + o.grid_px;
  auto pixel = [&](int e, int a) {
    const int x = o.grid_px + a * step + o.cell_px / 2, y = o.grid_px + e * step + o.cell_px / 2;
    auto* p = static_cast<unsigned char*>(img->GetScalarPointer(x, y, 0));
    return Eigen::Vector3i(p[0], p[1], p[2]);
  };
  EXPECT_EQ(pixel(3, 7), Eigen::Vector3i(255, 0, 0));
  EXPECT_EQ(pixel(9, 1), Eigen::Vector3i(0, 255, 0));
  EXPECT_EQ(pixel(0, 0), Eigen::Vector3i(0, 0, 255));
}

namespace fs = std::filesystem;

RenderJob job(const std::string& name, const Mesh& m, const Eigen::VectorXd& values) {
  return {name, m, values, ColourMap::ThesisFalseColour, 0.0, 1.0, "value"};
}

// Without Chromium the pictures are skipped with the reason; the numbers
// are unaffected (the caller goes on).
TEST(Report, AMissingChromiumSkipsThePicturesWithTheReason) {
  ScratchDir dir;
  const Mesh m = icosphere(50, 3).mesh;
  ChromiumOptions browser;
  browser.executable = (dir / "no-chromium-here").string();
  const RenderResult r = render_views({job("x", m, Eigen::VectorXd::Zero(m.V.rows()))}, dir.path(), {}, browser);
  EXPECT_FALSE(r.rendered);
  EXPECT_TRUE(r.files.empty());
  EXPECT_FALSE(fs::exists(dir / "x_front.png"));
  EXPECT_NE(r.skipped_reason.find("cannot start"), std::string::npos) << r.skipped_reason;
  EXPECT_THROW(render_views({job("x", m, Eigen::VectorXd::Zero(3))}, dir.path()), InputError);
  RenderOptions bad;
  bad.views = {"below"};
  EXPECT_THROW(render_views({job("x", m, Eigen::VectorXd::Zero(m.V.rows()))}, dir.path(), bad), InputError);
}

// A sphere coloured by x (head frame: +x patient left): seen from the front
// the patient's left is on the image's right, so red there, blue on the
// left. Drawn with DISPLAY unset: no X display is needed.
TEST(Report, RendersFiveViewsWithTheDataColoursWithoutAnXDisplay) {
  if (!tool_on_path("chromium")) GTEST_SKIP() << "SKIPPED: chromium not installed (bash scripts/bootstrap)";
  ScratchDir dir;
  const Mesh m = icosphere(50.0, 16).mesh;
  RenderOptions o;
  o.width = o.height = 400;
  const char* old = std::getenv("DISPLAY");
  const std::string saved = old ? old : "";
  unsetenv("DISPLAY");
  const RenderResult r = render_views(
      {{"sphere", m, m.V.col(0) / 50.0, ColourMap::Diverging, -1.0, 1.0, "x"},
       {"flat", m, Eigen::VectorXd::Constant(m.V.rows(), 0.5), ColourMap::ThesisFalseColour, 0.0, 1.0, "c(H)"}},
      dir.path(), o);
  if (old) setenv("DISPLAY", saved.c_str(), 1);
  ASSERT_TRUE(r.rendered) << r.skipped_reason;
  ASSERT_EQ(r.files.size(), 10u);
  EXPECT_EQ(r.files[0].filename(), "sphere_front.png");
  EXPECT_EQ(r.files[5].filename(), "flat_front.png");
  for (const auto& f : r.files) {
    vtkNew<vtkPNGReader> reader;
    reader->SetFileName(f.c_str());
    reader->Update();
    vtkImageData* img = reader->GetOutput();
    int dims[3];
    img->GetDimensions(dims);
    ASSERT_EQ(dims[0], 400);
    ASSERT_EQ(dims[1], 400);
    // PNG rows run top to bottom; VTK's y runs bottom to top: both halves are read alike here.
    auto px = [&](int x, int y) { return static_cast<unsigned char*>(img->GetScalarPointer(x, y, 0)); };
    long long coloured = 0, red = 0, blue = 0, bar = 0;
    for (int yy = 0; yy < dims[1]; ++yy) {
      for (int xx = 0; xx < dims[0] * 8 / 10; ++xx) {  // the colour bar sits in the right fifth
        const unsigned char* p = px(xx, yy);
        if (p[0] < 250 || p[1] < 250 || p[2] < 250) ++coloured;
        if (p[0] > 150 && p[1] < 90 && p[2] < 90) ++red;
        if (p[2] > 150 && p[0] < 90 && p[1] < 90) ++blue;
      }
      for (int xx = dims[0] * 8 / 10; xx < dims[0]; ++xx)
        if (px(xx, yy)[0] < 250 || px(xx, yy)[2] < 250) ++bar;
    }
    EXPECT_GT(coloured, 400 * 400 / 10) << f << ": blank";
    EXPECT_GT(bar, 400) << f << ": no colour bar";
    if (f.filename() == "sphere_front.png") {
      EXPECT_GT(red, 500) << "front view: the patient's left (+x) should be red";
      EXPECT_GT(blue, 500) << "front view: the patient's right should be blue";
      const unsigned char* left = px(dims[0] * 2 / 10, dims[1] / 2);
      const unsigned char* right = px(dims[0] * 6 / 10, dims[1] / 2);
      EXPECT_GT(left[2], left[0]) << "the image's left (the patient's right) should be blue";
      EXPECT_GT(right[0], right[2]) << "the image's right (the patient's left) should be red";
    }
    if (f.filename() == "flat_front.png") {
      EXPECT_LT(red + blue, 200) << "a constant 0.5 is one colour, not the ends";
    }
  }
}

}  // namespace
}  // namespace cranio::test
