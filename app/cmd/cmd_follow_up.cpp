// `cranio follow-up --visit FILE:AGE ... --sex F|M -o OUT` (or --visits
// FILE): one child's visits, their measures on the reference curves, the
// changes between visits and the trend, in one report.
#include <cstdio>
#include <memory>

#include "commands.h"

namespace cranio::app {
namespace {

// "visit3.ply:12.5": the age after the last colon (a path may hold colons).
Visit parse_visit(const std::string& text) {
  const std::size_t colon = text.rfind(':');
  char* end = nullptr;
  const std::string age = colon == std::string::npos ? "" : text.substr(colon + 1);
  const double months = std::strtod(age.c_str(), &end);
  if (colon == std::string::npos || end == age.c_str() || *end != '\0')
    throw InputError("--visit takes FILE:AGE_MONTHS, got '" + text + "'", {"", "", "--visit"},
                     "e.g. --visit visit1.ply:4 --visit visit2.ply:9.5");
  return {text.substr(0, colon), months};
}

}  // namespace

void add_follow_up_command(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand("follow-up",
                                 "One child's visits: measures per visit on the reference curves, the "
                                 "changes between visits and the trend");
  auto rq = std::make_shared<FollowUpRequest>();
  auto visits = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto pacs = std::make_shared<std::string>();
  cmd->add_option("--visit", *visits, "A visit as FILE:AGE_MONTHS (repeat it; two or more)");
  cmd->add_option("--visits", rq->visits_file,
                  "A visits file: CSV (surface,age_months) or TOML ([visit.N] with surface and age_months)");
  cmd->add_option("--sex", rq->sex, "The child's sex F or M")->required()->check(CLI::IsMember({"F", "M"}));
  cmd->add_option("--atlas", rq->atlas_store, "Also compare each visit with its age bin of this atlas store");
  cmd->add_option("-o,--out", *out, "Output folder (created if missing)")->required();
  add_frame_options(cmd, rq->frame);
  cmd->add_flag("--accept-poor-registration", rq->accept_poor_registration,
                "Go on when a visit did not land on another ([compare.quality]); the report says so");
  cmd->add_flag("--pdf", rq->pdf, "Also write report.pdf (A4, headless Chromium; [report.chromium])");
  cmd->add_flag("--keep-identifiers", rq->keep_identifiers,
                "Name the visits' files in the outputs (by default their content hashes)");
  add_outputs_option(cmd, context);
  add_units_option(cmd, context);
  add_ct_options(cmd, context);
  add_dicom_out_options(cmd, context, rq->dicom, *pacs);
  cmd->callback([&context, rq, visits, out, pacs] {
    rq->out_dir = *out;
    finish_dicom_flags(rq->dicom, *pacs);
    for (const std::string& v : *visits) rq->visits.push_back(parse_visit(v));
    const FollowUpRun r = run_follow_up(*rq, context.run());
    std::printf("follow-up of %zu visits -> %s\n", r.visits.size(), out->c_str());
    for (const std::string& t : r.trend) std::printf("  trend: %s\n", t.c_str());
    print_findings_and_report(r.latest_findings, *out, rq->pdf || rq->dicom.wanted());
    if (r.dicom) std::printf("  %s\n", results_dicom_text(*r.dicom).c_str());
    context.write_summary(r);
  });
}

}  // namespace cranio::app
