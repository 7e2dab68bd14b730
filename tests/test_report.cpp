// Pictures: non-blank, with the expected colours where the data says.
#include <gtest/gtest.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <cranio/report.h>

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

}  // namespace
}  // namespace cranio::test
