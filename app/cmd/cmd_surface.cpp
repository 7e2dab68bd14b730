// `cranio surface <input> -o head.ply [--series UID] [--allow-modality M]
// [--threshold V]`: CT -> outer skin surface in patient LPS mm.
#include <cstdio>
#include <memory>

#include "commands.h"

namespace cranio::app {

// --allow-modality and --threshold, shared with `atlas add`: they change
// [dicom] allowed_modalities and [segmentation] lower/units.
void apply_ct_flags(Context& context, const std::vector<std::string>& modalities, double threshold) {
  Settings& s = context.settings();
  for (const std::string& m : modalities) s.dicom.allowed_modalities += "," + m;
  if (!modalities.empty()) context.flagged("--allow-modality");
  if (!std::isnan(threshold)) {
    s.segmentation.lower = threshold;
    s.segmentation.units = ThresholdUnits::Hu;  // the volume's own units: no rescale applied
    context.flagged("--threshold");
  }
}

void add_surface_command(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand("surface", "Extract the outer skin surface from a CT series or volume");
  struct Args {
    SurfaceRequest rq;
    std::string output;
    std::vector<std::string> modalities;
    double threshold = std::numeric_limits<double>::quiet_NaN();
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("input", a->rq.input, "DICOM folder (searched recursively), DICOM file, or .nii/.nrrd/.nhdr/.mha")
      ->required();
  cmd->add_option("-o,--output", a->output, "Surface mesh (.ply, .vtp, .stl, .obj, .off)")->required();
  cmd->add_option("--series", a->rq.series_uid,
                  "The series to read when the folder holds several: its key (as the error lists it) or its UID");
  cmd->add_flag("--keep-identifiers", a->rq.keep_identifiers,
                "Name the input path, series UID and output path in the --json summary");
  cmd->add_option("--allow-modality", a->modalities, "Also read this modality (e.g. MR); repeatable");
  cmd->add_option("--threshold", a->threshold,
                  "Lower threshold in the volume's units (default -500 HU); for volumes not in HU");
  cmd->callback([&context, a] {
    apply_ct_flags(context, a->modalities, a->threshold);
    a->rq.output = a->output;
    const CtSurface r = run_surface(a->rq, context.run(true));
    std::printf("%s: %lld vertices, %lld faces in %.1f s (peak %.0f MiB) -> %s\n", a->rq.input.c_str(),
                static_cast<long long>(r.surface.mesh.V.rows()), static_cast<long long>(r.surface.mesh.F.rows()),
                r.summary["seconds"].get<double>(), r.summary["peak_rss_mib"].get<double>(), a->output.c_str());
    context.write_summary(r.summary);
  });
}

}  // namespace cranio::app
