#include "png_file.h"

#include <vtkErrorCode.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>

#include <cranio/core/atomic_file.h>
#include <cranio/core/error.h>
#include <cerrno>

namespace cranio::report_detail {
namespace {

template <class Connect>
void write_with(const Connect& connect, const std::filesystem::path& path) {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    vtkNew<vtkPNGWriter> writer;
    writer->SetFileName(tmp.c_str());
    connect(writer.Get());
    errno = 0;
    writer->Write();
    const unsigned long code = writer->GetErrorCode();
    if (code == vtkErrorCode::OutOfDiskSpaceError) throw_io_failure("cannot write the picture", path.string(), ENOSPC);
    if (code != vtkErrorCode::NoError) throw_io_failure("cannot write the picture", path.string(), errno ? errno : EIO);
  });
}

}  // namespace

void write_png(vtkImageData* image, const std::filesystem::path& path) {
  write_with([image](vtkPNGWriter* w) { w->SetInputData(image); }, path);
}

void write_png(vtkAlgorithmOutput* image, const std::filesystem::path& path) {
  write_with([image](vtkPNGWriter* w) { w->SetInputConnection(image); }, path);
}

}  // namespace cranio::report_detail
