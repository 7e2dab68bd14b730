// Storage Commitment (Push Model) after a C-STORE: cranio asks by N-ACTION
// and listens on its own port for the PACS's N-EVENT-REPORT, which PACSs
// (Orthanc among them) send asynchronously on an association of their own.
#pragma once

#include <cranio/pacs.h>

#include <string>
#include <utility>
#include <vector>

namespace cranio::segmentation_detail {

// `instances`: (SOP class UID, SOP instance UID). Sets out.commitment and
// out.committed; throws InputError only when the port cannot be opened.
void request_commitment(const PacsNode& node, const std::vector<std::pair<std::string, std::string>>& instances,
                        int port, double wait_s, const PacsOptions& options, PacsStoreResult& out);

}  // namespace cranio::segmentation_detail
