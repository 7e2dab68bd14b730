// write_dicomdir: a DICOMDIR for a folder of DICOM files, through DCMTK's
// DicomDirInterface (as dcmmkdir writes it).
#include <cranio/core/error.h>
#include <filesystem>

#include "dcmtk_setup.h"
#include "segmentation_internal.h"
// DCMTK: osconfig.h first.
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcddirif.h>

namespace cranio {

int write_dicomdir(const std::string& root, const std::vector<std::string>& files) {
  namespace fs = std::filesystem;
  segmentation_detail::ensure_dcmtk_ready();
  const std::string dicomdir = (fs::path(root) / "DICOMDIR").string();
  DicomDirInterface dir;
  dir.disableBackupMode();
  if (dir.createNewDicomDir(DicomDirInterface::AP_GeneralPurpose, OFFilename(dicomdir.c_str()), "CRANIO").bad())
    throw InputError("cannot create the DICOMDIR", ErrorContext(dicomdir));
  int added = 0;
  for (const std::string& f : files) {
    const std::string rel = fs::relative(f, root).generic_string();
    if (dir.addDicomFile(OFFilename(rel.c_str()), OFFilename(root.c_str())).good()) ++added;
  }
  if (dir.writeDicomDir().bad()) throw InputError("cannot write the DICOMDIR", ErrorContext(dicomdir));
  return added;
}

}  // namespace cranio
