// The photograph of a textured capture, sized for a page: VTK decodes it,
// it is scaled down by area averaging until it fits, and VTK writes a JPEG
// into memory.
#include <vtkCommand.h>
#include <vtkImageData.h>
#include <vtkImageReader2.h>
#include <vtkJPEGReader.h>
#include <vtkJPEGWriter.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cstdint>

#include "html_text.h"
#include "photo_image.h"

namespace cranio::report_detail {
namespace {

class Failed : public vtkCommand {
 public:
  static Failed* New() { return new Failed; }
  void Execute(vtkObject*, unsigned long, void*) override { failed = true; }
  bool failed = false;
};

// RGB at `w` x `h`: each output pixel the mean of the input pixels it covers.
vtkSmartPointer<vtkImageData> area_scaled(vtkImageData* img, int w, int h) {
  int dims[3];
  img->GetDimensions(dims);
  const int channels = img->GetNumberOfScalarComponents();
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->SetDimensions(w, h, 1);
  out->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* dst = static_cast<std::uint8_t*>(out->GetScalarPointer());
  for (int y = 0; y < h; ++y) {
    const int y0 = y * dims[1] / h, y1 = std::max(y0 + 1, (y + 1) * dims[1] / h);
    for (int x = 0; x < w; ++x) {
      const int x0 = x * dims[0] / w, x1 = std::max(x0 + 1, (x + 1) * dims[0] / w);
      double sum[3] = {0, 0, 0};
      for (int yy = y0; yy < y1; ++yy)
        for (int xx = x0; xx < x1; ++xx)
          for (int k = 0; k < 3; ++k) sum[k] += img->GetScalarComponentAsDouble(xx, yy, 0, std::min(k, channels - 1));
      const double n = static_cast<double>((y1 - y0) * (x1 - x0));
      for (int k = 0; k < 3; ++k)
        dst[3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)) + k] =
            static_cast<std::uint8_t>(std::clamp(sum[k] / n + 0.5, 0.0, 255.0));
    }
  }
  return out;
}

}  // namespace

std::string photo_data_uri(const std::string& bytes, const std::string& extension, int max_pixels, int quality) {
  vtkSmartPointer<vtkImageReader2> reader;
  if (extension == ".png") reader = vtkSmartPointer<vtkPNGReader>::New();
  if (extension == ".jpg") reader = vtkSmartPointer<vtkJPEGReader>::New();
  if (!reader || bytes.empty()) return {};
  vtkNew<Failed> failed;
  reader->AddObserver(vtkCommand::ErrorEvent, failed);
  reader->AddObserver(vtkCommand::WarningEvent, failed);
  reader->SetMemoryBuffer(bytes.data());
  reader->SetMemoryBufferLength(static_cast<vtkIdType>(bytes.size()));
  reader->Update();
  vtkImageData* img = reader->GetOutput();
  if (failed->failed || img == nullptr || img->GetNumberOfPoints() == 0) return {};
  int dims[3];
  img->GetDimensions(dims);
  const int longer = std::max(dims[0], dims[1]);
  const double f = longer > max_pixels ? static_cast<double>(max_pixels) / longer : 1.0;
  const vtkSmartPointer<vtkImageData> scaled =
      area_scaled(img, std::max(1, static_cast<int>(dims[0] * f)), std::max(1, static_cast<int>(dims[1] * f)));
  vtkNew<vtkJPEGWriter> writer;
  writer->SetInputData(scaled);
  writer->WriteToMemoryOn();
  writer->SetQuality(std::clamp(quality, 10, 100));
  writer->AddObserver(vtkCommand::ErrorEvent, failed);
  writer->Write();
  vtkUnsignedCharArray* out = writer->GetResult();
  if (failed->failed || out == nullptr || out->GetNumberOfTuples() == 0) return {};
  return "data:image/jpeg;base64," +
         base64(out->GetPointer(0), static_cast<std::size_t>(out->GetNumberOfTuples() * out->GetNumberOfComponents()));
}

}  // namespace cranio::report_detail
