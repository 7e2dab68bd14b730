// Internal entry points of the segmentation stage.
#pragma once

#include <cranio/segmentation.h>

#include "itk_bridge.h"

#include <string>
#include <vector>

namespace cranio::segmentation_detail {

// DICOM: one file or a folder (recursive). Fills every VolumeRead field.
VolumeRead read_dicom(const std::string& path, bool path_is_folder, const ReadOptions& options);

// The same, for an explicit list of files (one series chosen from an
// archive); `label` names the input in messages.
VolumeRead read_dicom_list(const std::vector<std::string>& files, const std::string& label, const ReadOptions& options);

// Every regular file under `folder`, sorted by path.
std::vector<std::string> list_files_recursively(const std::string& folder);

// "a, b,C" -> {"A", "B", "C"}: modality and kernel lists of the settings.
std::vector<std::string> split_upper_list(const std::string& list);

// True when the file starts like DICOM: "DICM" at byte 128.
bool has_dicom_preamble(const std::string& path);

}  // namespace cranio::segmentation_detail

#include "distance_transform.h"
