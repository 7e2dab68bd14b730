// `cranio surface <input> -o head.ply [--series UID] [--allow-modality M]
// [--threshold V]`: CT -> outer skin surface in patient LPS mm.
#include <cstdio>
#include <memory>

#include "commands.h"

namespace cranio::app {

// --allow-modality, --threshold and --allow-gaps, shared with `atlas add`
// and `compare`: they change [dicom] allowed_modalities and allow_gaps, and
// [segmentation] lower/units.
void add_ct_options(CLI::App* cmd, Context& context) {
  cmd->add_option_function<std::vector<std::string>>(
      "--allow-modality",
      [&context](const std::vector<std::string>& modalities) {
        context.bind("--allow-modality", [modalities](Settings& s) {
          for (const std::string& m : modalities) s.dicom.allowed_modalities += "," + m;
        });
      },
      "Also read this modality (e.g. MR); repeatable");
  cmd->add_option_function<double>(
      "--threshold",
      [&context](double threshold) {
        context.bind("--threshold", [threshold](Settings& s) {
          s.segmentation.lower = threshold;
          s.segmentation.units = ThresholdUnits::Hu;  // the volume's own units: no rescale applied
        });
      },
      "Lower threshold in the volume's units (default -500 HU); for volumes not in HU");
  cmd->add_flag_callback(
      "--allow-gaps", [&context] { context.bind("--allow-gaps", [](Settings& s) { s.dicom.allow_gaps = true; }); },
      "Read a series with missing slices by interpolating across the gaps (default: refused)");
}

void add_surface_command(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand("surface", "Extract the outer skin surface from a CT series or volume");
  struct Args {
    SurfaceRequest rq;
    std::string output;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("input", a->rq.input, "DICOM folder (searched recursively), DICOM file, or .nii/.nrrd/.nhdr/.mha")
      ->required();
  cmd->add_option("-o,--output", a->output, "Surface mesh (.ply, .vtp, .stl, .obj, .off)")->required();
  cmd->add_option("--series", a->rq.series_uid,
                  "The series to read when the folder holds several: its key (as the error lists it) or its UID");
  cmd->add_flag("--keep-identifiers", a->rq.keep_identifiers,
                "Name the input path, series UID and output path in the --json summary");
  add_ct_options(cmd, context);
  cmd->callback([&context, a] {
    a->rq.output = a->output;
    const CtSurface r = run_surface(a->rq, context.run(true));
    std::printf("%s", surface_text(r, a->rq).c_str());
    context.write_summary(r);
  });
}

}  // namespace cranio::app
