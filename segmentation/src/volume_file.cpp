// NIfTI, NRRD and MetaImage volumes through ITK. ITK gives the geometry in
// LPS, as DICOM does, so origin, spacing and direction pass through as they
// are. No Eigen here (see itk_bridge.h).
#include <cranio/core/error.h>
#include <algorithm>
#include <mutex>

#include "itk_bridge.h"
// ITK
#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkMetaImageIOFactory.h>
#include <itkNiftiImageIOFactory.h>
#include <itkNrrdImageIOFactory.h>

namespace cranio::segmentation_detail {

PlainVolume itk_read_volume_file(const std::string& path) {
  static std::once_flag registered;
  std::call_once(registered, [] {
    itk::NiftiImageIOFactory::RegisterOneFactory();
    itk::NrrdImageIOFactory::RegisterOneFactory();
    itk::MetaImageIOFactory::RegisterOneFactory();
  });
  using Image = itk::Image<float, 3>;
  auto reader = itk::ImageFileReader<Image>::New();
  reader->SetFileName(path);
  try {
    reader->Update();
  } catch (const itk::ExceptionObject& e) {
    std::string what = e.GetDescription();
    std::replace(what.begin(), what.end(), '\n', ' ');
    throw InputError("cannot read the volume (" + what + ")", ErrorContext(path),
                     "give a NIfTI, NRRD or MetaImage file, or a DICOM folder");
  }
  const Image* img = reader->GetOutput();
  const auto region = img->GetLargestPossibleRegion();
  PlainVolume v;
  for (unsigned d = 0; d < 3; ++d) {
    v.size[d] = static_cast<int>(region.GetSize()[d]);
    v.spacing[d] = img->GetSpacing()[d];
    v.origin[d] = img->GetOrigin()[d];
    for (unsigned e = 0; e < 3; ++e) v.direction[3 * d + e] = img->GetDirection()(d, e);
  }
  const std::size_t n =
      static_cast<std::size_t>(v.size[0]) * static_cast<std::size_t>(v.size[1]) * static_cast<std::size_t>(v.size[2]);
  const float* src = img->GetBufferPointer();
  v.voxels.assign(src, src + n);
  return v;
}

}  // namespace cranio::segmentation_detail
