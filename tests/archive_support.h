// Helpers of the archive and PACS ingest tests.
#pragma once

#include <cranio/ingest.h>
#include <cranio/pipeline.h>

#include <filesystem>
#include <map>
#include <string>

#include "test_support.h"

namespace cranio::test {

// The default settings with a small CT grid: 96 x 96 voxels of 2.2 mm
// (211 mm field of view) and `slices` slices `slice_mm` apart.
inline cranio::Run archive_test_run(int slices, double slice_mm) {
  cranio::Run run;
  run.settings = resolve_settings("default", std::nullopt);
  CtPhantomOptions& ct = run.settings.ct_phantom;
  ct.columns = ct.rows = 96;
  ct.slices = slices;
  ct.spacing_mm = {2.2, 2.2, slice_mm};
  return run;
}

// An archive of `studies` studies all in bin F_3-6m, none broken; every
// `no_eligible_every`-th study without an eligible series (0: none).
inline void one_bin_archive(ArchivePhantomOptions& a, int studies, int no_eligible_every) {
  a.studies = studies;
  a.min_age_months = 3.0;
  a.max_age_months = 6.0;
  a.sexes = "F";
  a.broken_studies_every = 0;
  a.no_eligible_every = no_eligible_every;
}

// A small CT phantom series of its own study (seed: noise and UIDs).
inline std::filesystem::path small_ct(const std::filesystem::path& folder, int seed) {
  cranio::Run run;
  run.settings = resolve_settings("default", std::nullopt);
  CtPhantomOptions& ct = run.settings.ct_phantom;
  ct.columns = ct.rows = 128;
  ct.slices = 80;
  ct.spacing_mm = {1.4, 1.4, 2.0};
  ct.seed = seed;
  run_phantom_ct({folder}, run);
  return folder;
}

// Every bin's current revision file (bytes), by bin name.
inline std::map<std::string, std::string> store_revisions(const std::filesystem::path& store) {
  std::map<std::string, std::string> out;
  for (const BinSummary& b : list_store(store.string()))
    out[b.name] = read_file(store / "bins" / b.name / ("rev_" + std::to_string(b.revision) + ".vtp"));
  return out;
}

}  // namespace cranio::test
