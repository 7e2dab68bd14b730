// `cranio surface <input> -o head.ply [--series UID] [--allow-modality M]
// [--threshold HU]`: CT -> outer skin surface in patient LPS mm.
#include <unistd.h>

#include <cranio/core.h>

#include <cstdio>
#include <memory>

#include "../ct_to_surface.h"
#include "commands.h"

namespace cranio::app {

void add_surface_command(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand("surface", "Extract the outer skin surface from a CT series or volume");
  struct Args {
    std::string input, output, series;
    std::vector<std::string> modalities;
    double threshold = std::numeric_limits<double>::quiet_NaN();
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("input", a->input, "DICOM folder (searched recursively), DICOM file, or .nii/.nrrd/.nhdr/.mha")
      ->required();
  cmd->add_option("-o,--output", a->output, "Surface mesh (.ply, .vtp, .stl, .obj, .off)")->required();
  cmd->add_option("--series", a->series, "SeriesInstanceUID to read when the folder holds several");
  cmd->add_option("--allow-modality", a->modalities, "Also read this modality (e.g. MR); repeatable");
  cmd->add_option("--threshold", a->threshold,
                  "Lower threshold in the volume's units (default -500 HU); for volumes not in HU");
  cmd->callback([&context, a] {
    Settings s = context.settings();
    s.dicom.series_uid = a->series;
    for (const std::string& m : a->modalities) s.dicom.allowed_modalities += "," + m;
    if (!std::isnan(a->threshold)) {
      s.segmentation.lower = a->threshold;
      s.segmentation.units = ThresholdUnits::Hu;  // the volume's own units: no rescale applied
    }
    // Progress on stderr for people at a terminal, or with -v.
    const bool show = context.options().verbosity > 0 || isatty(STDERR_FILENO) == 1;
    CtSurface r = ct_to_surface(a->input, s, [&](const std::string& line) {
      if (show) std::fprintf(stderr, "cranio surface: %s\n", line.c_str());
    });
    write_mesh(r.surface.mesh, a->output);
    context.record_config(a->output);
    r.summary["output"] = a->output;
    std::printf("%s: %lld vertices, %lld faces in %.1f s (peak %.0f MiB) -> %s\n", a->input.c_str(),
                static_cast<long long>(r.surface.mesh.V.rows()), static_cast<long long>(r.surface.mesh.F.rows()),
                r.summary["seconds"].get<double>(), r.summary["peak_rss_mib"].get<double>(), a->output.c_str());
    context.write_summary(r.summary);
  });
}

}  // namespace cranio::app
