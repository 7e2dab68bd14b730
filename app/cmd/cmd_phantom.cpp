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
    std::vector<int> size;
    std::vector<double> spacing;
    double tilt = std::numeric_limits<double>::quiet_NaN(), noise = std::numeric_limits<double>::quiet_NaN();
    int seed = -1;
    bool reverse = false, ordered_names = false, no_table = false, face = false;
    std::string encoding = "none";
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("-o,--output", a->output, "Folder to create (must not exist)")->required();
  cmd->add_option("--size", a->size, "Columns rows slices")->expected(3);
  cmd->add_option("--spacing", a->spacing, "Voxel spacing in mm (i j k)")->expected(3);
  cmd->add_option("--tilt", a->tilt, "Slice orientation tilt about the left-right axis, degrees (oblique slices)");
  cmd->add_option("--noise", a->noise, "Noise standard deviation, HU");
  cmd->add_option("--seed", a->seed, "Seed of the noise, UIDs and file names");
  cmd->add_flag("--reverse-instance-numbers", a->reverse, "InstanceNumber runs against the slice order");
  cmd->add_flag("--ordered-names", a->ordered_names, "slice_0000.dcm ... instead of random names");
  cmd->add_flag("--no-table", a->no_table, "Leave out the CT table");
  cmd->add_flag("--face", a->face, "A head with a face, ears and a long neck (the skin is written as skin.ply)");
  cmd->add_option("--compress", a->encoding, "Pixel encoding: none, jpeg-lossless, jpeg-ls, rle")
      ->check(CLI::IsMember({"none", "jpeg-lossless", "jpeg-ls", "rle"}));
  cmd->callback([&context, a] {
    CtPhantomOptions& o = context.settings().ct_phantom;
    if (!a->size.empty()) {
      o.columns = a->size[0];
      o.rows = a->size[1];
      o.slices = a->size[2];
    }
    if (!a->spacing.empty()) o.spacing_mm = a->spacing;
    if (!std::isnan(a->tilt)) o.tilt_deg = a->tilt;
    if (!std::isnan(a->noise)) o.noise_hu = a->noise;
    if (a->seed >= 0) o.seed = a->seed;
    if (a->no_table) o.table = false;
    if (a->face) o.face = true;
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
