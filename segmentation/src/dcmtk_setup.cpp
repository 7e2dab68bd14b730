#include "dcmtk_setup.h"

#include <cranio/segmentation.h>

#include <dcmtk/config/osconfig.h>
// osconfig.h first
#include <dcmtk/dcmdata/dcrledrg.h>
#include <dcmtk/dcmdata/dcrleerg.h>
#include <dcmtk/dcmjpeg/djdecode.h>
#include <dcmtk/dcmjpeg/djencode.h>
#include <dcmtk/dcmjpls/djdecode.h>
#include <dcmtk/dcmjpls/djencode.h>
#include <dcmtk/oflog/oflog.h>
#include <mutex>

namespace cranio::segmentation_detail {

void ensure_dcmtk_ready() {
  static std::once_flag once;
  std::call_once(once, [] {
    DJDecoderRegistration::registerCodecs();
    DJLSDecoderRegistration::registerCodecs();
    DcmRLEDecoderRegistration::registerCodecs();
    DJEncoderRegistration::registerCodecs();
    DJLSEncoderRegistration::registerCodecs();
    DcmRLEEncoderRegistration::registerCodecs();
  });
}

}  // namespace cranio::segmentation_detail

namespace cranio {

void set_dcmtk_logging(bool enabled) {
  OFLog::configure(enabled ? OFLogger::WARN_LOG_LEVEL : OFLogger::OFF_LOG_LEVEL);
}

}  // namespace cranio
