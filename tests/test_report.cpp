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

// A sphere coloured by x (head frame: +x patient left): seen from the front
// the patient's left is on the image's right, so red there, blue on the left.
TEST(Report, AnUnreachableDisplaySkipsThePicturesInsteadOfAborting) {
  // VTK aborts the process when it cannot open the display; cranio opens it
  // first and reports the pictures as skipped. (A display that refuses a
  // connection now and then is retried: the suite's compares under Xvfb
  // aborted about one process in 40 before.)
  ScratchDir dir;
  const char* old = std::getenv("DISPLAY");
  const std::string saved = old ? old : "";
  setenv("DISPLAY", ":54321", 1);  // no server there
  const Mesh m = icosphere(50, 3).mesh;
  const RenderResult r = render_views(m, Eigen::VectorXd::Zero(m.V.rows()), dir / "x");
  if (old)
    setenv("DISPLAY", saved.c_str(), 1);
  else
    unsetenv("DISPLAY");
  EXPECT_FALSE(r.rendered);
  EXPECT_TRUE(r.files.empty());
  EXPECT_NE(r.skipped_reason.find("cannot connect to the X display :54321"), std::string::npos) << r.skipped_reason;
}

TEST(Report, RendersFiveViewsWithTheDataColours) {
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0') {
    // .ci/run runs the suite under xvfb-run, so this runs there.
    RenderResult r = render_views(icosphere(50.0, 4).mesh, Eigen::VectorXd::Zero(icosphere(50.0, 4).mesh.V.rows()),
                                  "/nonexistent/x");
    EXPECT_FALSE(r.rendered);
    EXPECT_NE(r.skipped_reason.find("xvfb-run"), std::string::npos);
    GTEST_SKIP() << "no X display: run under xvfb-run";
  }
  ScratchDir dir;
  const Mesh m = icosphere(50.0, 16).mesh;
  const Eigen::VectorXd x = m.V.col(0) / 50.0;
  RenderOptions o;
  o.colours = ColourMap::Diverging;
  o.range_min = -1.0;
  o.range_max = 1.0;
  o.title = "x";
  o.width = o.height = 400;
  const RenderResult r = render_views(m, x, dir / "sphere", o);
  ASSERT_TRUE(r.rendered);
  ASSERT_EQ(r.files.size(), 5u);
  for (const auto& f : r.files) {
    vtkNew<vtkPNGReader> reader;
    reader->SetFileName(f.c_str());
    reader->Update();
    vtkImageData* img = reader->GetOutput();
    int dims[3];
    img->GetDimensions(dims);
    ASSERT_EQ(dims[0], 400);
    long long coloured = 0, red = 0, blue = 0;
    for (int yy = 0; yy < dims[1]; ++yy)
      for (int xx = 0; xx < dims[0] * 8 / 10; ++xx) {  // the colour bar sits in the right fifth
        auto* p = static_cast<unsigned char*>(img->GetScalarPointer(xx, yy, 0));
        if (p[0] < 250 || p[1] < 250 || p[2] < 250) ++coloured;
        if (p[0] > 150 && p[1] < 60 && p[2] < 60) ++red;
        if (p[2] > 150 && p[0] < 60 && p[1] < 60) ++blue;
      }
    EXPECT_GT(coloured, 400 * 400 / 10) << f << ": blank";
    if (f.filename() == "sphere_front.png") {
      EXPECT_GT(red, 500) << "front view: the patient's left (+x) should be red";
      EXPECT_GT(blue, 500) << "front view: the patient's right should be blue";
      // Red on the image's right half, blue on the left.
      auto* left = static_cast<unsigned char*>(img->GetScalarPointer(dims[0] * 2 / 10, dims[1] / 2, 0));
      auto* right = static_cast<unsigned char*>(img->GetScalarPointer(dims[0] * 6 / 10, dims[1] / 2, 0));
      EXPECT_GT(left[2], left[0]);
      EXPECT_GT(right[0], right[2]);
    }
  }
}

}  // namespace
}  // namespace cranio::test
