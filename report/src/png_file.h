// PNG output for the report's pictures (private: VTK stays in src/).
#pragma once

#include <vtkAlgorithmOutput.h>
#include <vtkImageData.h>

#include <filesystem>

namespace cranio::report_detail {

// Written atomically; a full disk or a denied folder is an EnvironmentError
// (exit 6), as for every output (throw_io_failure).
void write_png(vtkImageData* image, const std::filesystem::path& path);
void write_png(vtkAlgorithmOutput* image, const std::filesystem::path& path);

}  // namespace cranio::report_detail
