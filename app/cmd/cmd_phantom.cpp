// `cranio phantom ct -o DIR`: a CT head phantom written as a real DICOM
// series (DCMTK), with its analytic outer skin in DIR/truth.json.
#include <cstdio>
#include <memory>

#include "commands.h"

namespace cranio::app {

void add_phantom_command(CLI::App& app, Context& context) {
  auto* phantom = app.add_subcommand("phantom", "Generate synthetic test data");
  phantom->require_subcommand(1);
  add_phantom_archive_command(*phantom, context);
  auto* cmd = phantom->add_subcommand("ct", "Write an infant CT head phantom as a DICOM series");
  struct Args {
    std::string output;
    bool reverse = false, ordered_names = false;
    std::string encoding = "none";
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("-o,--output", a->output, "Folder to create (must not exist)")->required();
  // The phantom's own settings are [synth.ct]; the flags set them.
  add_setting<std::vector<int>>(cmd, context, "--size", "Columns rows slices",
                                [](Settings& s, const std::vector<int>& n) {
                                  s.ct_phantom.columns = n[0];
                                  s.ct_phantom.rows = n[1];
                                  s.ct_phantom.slices = n[2];
                                })
      ->expected(3)
      ->check(CLI::PositiveNumber);
  add_setting<std::vector<double>>(cmd, context, "--spacing", "Voxel spacing in mm (i j k)",
                                   [](Settings& s, const std::vector<double>& mm) { s.ct_phantom.spacing_mm = mm; })
      ->expected(3)
      ->check(CLI::PositiveNumber);
  add_setting<double>(cmd, context, "--tilt",
                      "Slice orientation tilt about the left-right axis, degrees (oblique slices)",
                      [](Settings& s, const double& deg) { s.ct_phantom.tilt_deg = deg; });
  add_setting<double>(cmd, context, "--noise", "Noise standard deviation, HU",
                      [](Settings& s, const double& hu) { s.ct_phantom.noise_hu = hu; });
  add_setting<int>(cmd, context, "--seed", "Seed of the noise, UIDs and file names", [](Settings& s, const int& seed) {
    s.ct_phantom.seed = seed;
  })->check(CLI::NonNegativeNumber);
  cmd->add_flag("--reverse-instance-numbers", a->reverse, "InstanceNumber runs against the slice order");
  cmd->add_flag("--ordered-names", a->ordered_names, "slice_0000.dcm ... instead of random names");
  add_setting_flag(cmd, context, "--no-table", "Leave out the CT table",
                   [](Settings& s) { s.ct_phantom.table = false; });
  add_setting_flag(cmd, context, "--face", "A head with a face, ears and a long neck (the skin is written as skin.ply)",
                   [](Settings& s) { s.ct_phantom.face = true; });
  cmd->add_option("--compress", a->encoding, "Pixel encoding: none, jpeg-lossless, jpeg-ls, rle")
      ->check(CLI::IsMember({"none", "jpeg-lossless", "jpeg-ls", "rle"}));
  cmd->callback([&context, a] {
    const CtPhantomOptions& o = context.settings().ct_phantom;
    PhantomRequest rq;
    rq.output = a->output;
    rq.reverse_instance_numbers = a->reverse;
    rq.random_file_names = !a->ordered_names;
    rq.encoding = a->encoding == "jpeg-lossless" ? PixelEncoding::JpegLossless
                  : a->encoding == "jpeg-ls"     ? PixelEncoding::JpegLsLossless
                  : a->encoding == "rle"         ? PixelEncoding::Rle
                                                 : PixelEncoding::Uncompressed;
    const DicomWriteResult r = run_phantom_ct(rq, context.run());
    std::printf("phantom: %d slices of %dx%d at %.2fx%.2fx%.2f mm, series %s -> %s\n", o.slices, o.columns, o.rows,
                o.spacing_mm[0], o.spacing_mm[1], o.spacing_mm[2], r.series_uid.c_str(), a->output.c_str());
    context.write_summary({{"series_uid", r.series_uid}, {"files", r.files.size()}, {"output", a->output}});
  });
}

}  // namespace cranio::app
