// `cranio compare <a> <b> -o OUTDIR` or `cranio compare <a> --atlas STORE`:
// thesis chapter 3 between two surfaces (a: pre-surgery or subject; b:
// post-surgery or reference), or against an atlas bin's mean.
#include <cstdio>
#include <memory>

#include "commands.h"

namespace cranio::app {
namespace {

void print_side(const char* name, const FlatnessScores& f, const HeadIndices& ix) {
  std::printf("  %-4s LAFS %8.3f RAFS %8.3f AS %+.4f  LPFS %8.3f RPFS %8.3f PAS %+.4f  CI %.1f CVAI %.2f HC %.1f mm\n",
              name, f.LAFS, f.RAFS, f.AS, f.LPFS, f.RPFS, f.PAS, ix.cephalic_index, ix.cvai, ix.head_circumference_mm);
  for (const auto& [index, why] : ix.unavailable)
    std::printf("  %-4s %s unavailable: %s\n", name, index.c_str(), why.c_str());
  if (ix.holes_filled > 0)
    std::printf("  %-4s %d small holes filled before measuring (%.0f mm^2)\n", name, ix.holes_filled,
                ix.filled_area_mm2);
}

}  // namespace

void print_findings_and_report(const std::vector<Finding>& findings, const std::string& out, bool pdf) {
  for (const Finding& f : findings)
    std::printf("  %s %s\n", f.outside_normal ? "finding:" : "measure:", f.sentence.c_str());
  std::printf("  report: %s%s\n", (std::filesystem::path(out) / "report.html").string().c_str(),
              pdf ? (", " + (std::filesystem::path(out) / "report.pdf").string()).c_str() : "");
}

void add_outputs_option(CLI::App* cmd, Context& context) {
  add_setting<std::string>(cmd, context, "--outputs",
                           "default: a_features.vtp (every map and feature) besides metrics.json and the report; "
                           "all: also b_features.vtp, the per-map PLYs for MeshLab and per_vertex.csv "
                           "([compare.outputs] all)",
                           [](Settings& s, const std::string& v) { s.compare_outputs.all = v == "all"; })
      ->check(CLI::IsMember({"default", "all"}));
}

void add_compare_command(CLI::App& app, Context& context) {
  auto* cmd =
      app.add_subcommand("compare", "Compare two head surfaces: curvature maps, flatness, changed area, indices");
  auto rq = std::make_shared<CompareRequest>();
  auto out = std::make_shared<std::string>();
  auto pacs = std::make_shared<std::string>();
  cmd->add_option("a", rq->a, "Pre-surgery (or subject) surface")->required();
  cmd->add_option("b", rq->b, "Post-surgery (or reference) surface; omit with --atlas");
  cmd->add_option("--atlas", rq->atlas_store, "Compare against the mean of this atlas store's bin instead of b");
  cmd->add_option("--bin", rq->bin, "Atlas bin, e.g. F_3-6m");
  cmd->add_option(
      "--age-months", rq->age_months,
      "Subject age in months: places the indices on the reference curves and picks the atlas bin (with --sex)");
  cmd->add_option("--sex", rq->sex, "Subject sex F or M (with --age-months)")->check(CLI::IsMember({"F", "M"}));
  cmd->add_option("-o,--out", *out, "Output folder (created if missing)")->required();
  add_frame_options(cmd, rq->frame);
  cmd->add_flag("--accept-poor-registration", rq->accept_poor_registration,
                "Go on when b did not land on a ([compare.quality]; otherwise exit 3); the report says so");
  cmd->add_flag("--pdf", rq->pdf, "Also write report.pdf (A4, printed by headless Chromium; [report.chromium])");
  cmd->add_flag("--keep-identifiers", rq->keep_identifiers,
                "Name the input files in the report (by default it says scan a / scan b: file names may identify "
                "the patient)");
  add_outputs_option(cmd, context);
  add_units_option(cmd, context);
  add_ct_options(cmd, context);
  add_dicom_out_options(cmd, context, rq->dicom, *pacs);
  cmd->callback([&context, rq, out, pacs] {
    rq->out_dir = *out;
    finish_dicom_flags(rq->dicom, *pacs);
    const CompareRun r = run_compare(*rq, context.run());
    const Comparison& c = r.comparison;
    const std::string b = r.atlas ? rq->atlas_store + " " + r.atlas->bin : rq->b;
    std::printf("compare %s vs %s -> %s\n", rq->a.c_str(), b.c_str(), out->c_str());
    for (const auto& [side, f] : r.frames) std::printf("  frame %s: %s\n", side.c_str(), input_frame_text(f).c_str());
    for (const auto& [side, u] : r.units)
      if (u.scale != 1.0) std::printf("  units %s: %s\n", side.c_str(), units_text(u).c_str());
    std::printf("  registration: %s, rms %.3f mm, %s\n", mode_name(c.registration.mode).c_str(), c.registration.rms,
                c.registration.converged ? "converged" : "NOT converged");
    print_side("a", c.a_scores, c.a_indices);
    print_side("b", c.b_scores, c.b_indices);
    const ReferencePlacement& ci = r.ci_reference;
    if (ci.placed)
      std::printf(
          "  a    CI %.1f skin, %.1f bone-equivalent; reference %.1f at %.1f months (%s): z %+.2f, percentile %.0f\n",
          ci.measured, ci.bone_equivalent, ci.reference_mean, ci.age_months, ci.sex.c_str(), ci.z, ci.percentile);
    else
      std::printf("  a    CI not placed on the reference curve: %s\n", ci.reason.c_str());
    std::printf("  a    %s\n", standard_measures_text(r.standards).c_str());
    for (std::size_t t = 0; t < c.changed.thresholds.size(); ++t)
      std::printf("  DS(t=%.2f): max %.4f  min %.4f  mean %.4f  gaussian %.4f\n", c.changed.thresholds[t],
                  c.changed.ds[t][0], c.changed.ds[t][1], c.changed.ds[t][2], c.changed.ds[t][3]);
    print_findings_and_report(r.findings, *out, rq->pdf || rq->dicom.wanted());
    if (r.dicom) std::printf("  %s\n", results_dicom_text(*r.dicom).c_str());
    context.write_summary(r);
  });
}

}  // namespace cranio::app
