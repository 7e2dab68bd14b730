// `cranio follow-up`: one child's visits through `compare`: each later
// visit against the one before it, the last against the first, and with an
// atlas each visit against its age bin; then the measures per visit, the
// trend and one report.
#include <cranio/core.h>
#include <cranio/core/config.h>
#include <cranio/pipeline.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "../compare/compare_outputs.h"
#include "follow_up_internal.h"
#include "outputs.h"

namespace cranio {
namespace {

namespace fs = std::filesystem;

double number(const ConfigValue& v, const std::string& source, const std::string& field) {
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  throw InputError("age_months must be a number", ErrorContext(source, "", field), "e.g. age_months = 6.5");
}

// [visit.1] surface = "...", age_months = N; the tables' order is the file's.
std::vector<Visit> toml_visits(const fs::path& file) {
  const ConfigDocument doc = read_config(file);
  std::vector<Visit> out;
  for (const auto& [section, keys] : doc.sections) {
    if (section.rfind("visit.", 0) != 0)
      throw InputError("unknown table [" + section + "]", ErrorContext(file.string(), "", section),
                       "write one [visit.N] table per visit, with surface and age_months");
    const auto s = keys.find("surface");
    const auto a = keys.find("age_months");
    if (s == keys.end() || a == keys.end() || !std::holds_alternative<std::string>(s->second))
      throw InputError("[" + section + "] needs surface and age_months", ErrorContext(file.string(), "", section),
                       "e.g. surface = \"visit1.ply\" and age_months = 4");
    out.push_back({std::get<std::string>(s->second), number(a->second, file.string(), section + ".age_months")});
  }
  return out;
}

std::vector<Visit> csv_visits(const fs::path& file) {
  std::istringstream in(read_file_bytes(file));
  std::string line;
  std::getline(in, line);
  if (line.rfind("surface,age_months", 0) != 0)
    throw InputError("the first line must be the header surface,age_months", ErrorContext(file.string(), "", "line 1"));
  std::vector<Visit> out;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::size_t comma = line.rfind(',');
    char* end = nullptr;
    const std::string age = comma == std::string::npos ? "" : line.substr(comma + 1);
    const double months = std::strtod(age.c_str(), &end);
    if (comma == std::string::npos || end == age.c_str())
      throw InputError("not 'surface,age_months': " + line.substr(0, 80),
                       ErrorContext(file.string(), "", "line " + std::to_string(n)));
    out.push_back({line.substr(0, comma), months});
  }
  return out;
}

std::vector<Visit> visits_of(const FollowUpRequest& rq) {
  std::vector<Visit> v = rq.visits;
  if (!rq.visits_file.empty()) {
    require_input_path(rq.visits_file, "--visits");
    const fs::path file = rq.visits_file;
    std::vector<Visit> read = file.extension() == ".toml" ? toml_visits(file) : csv_visits(file);
    for (Visit& x : read)
      if (fs::path(x.surface).is_relative()) x.surface = (file.parent_path() / x.surface).string();
    v.insert(v.end(), read.begin(), read.end());
  }
  if (v.size() < 2)
    throw InputError("a follow-up needs at least two visits", {rq.visits_file, "", "--visit"},
                     "give --visit FILE:AGE twice or more, or --visits FILE");
  for (const Visit& x : v) {
    if (!(x.age_months >= 0.0))
      throw InputError("a visit's age must be a number of months >= 0", {x.surface, "", "age_months"});
    require_input_path(x.surface, "--visit");
  }
  std::stable_sort(v.begin(), v.end(), [](const Visit& a, const Visit& b) { return a.age_months < b.age_months; });
  return v;
}

CompareRequest request_for(const FollowUpRequest& rq, const Visit& a, const fs::path& out) {
  CompareRequest c;
  c.a = a.surface;
  c.age_months = a.age_months;
  c.sex = rq.sex;
  c.frame = rq.frame;
  c.accept_poor_registration = rq.accept_poor_registration;
  c.out_dir = out;
  c.keep_identifiers = rq.keep_identifiers;
  return c;
}

VisitMeasures a_side(const CompareRun& c, const Visit& v) {
  VisitMeasures m;
  m.age_months = v.age_months;
  m.indices = c.comparison.a_indices;
  m.scores = c.comparison.a_scores;
  m.standards = c.standards;
  m.ci_reference = c.ci_reference;
  m.findings = c.findings;
  return m;
}

VisitChange change_of(const CompareRun& c, int from, int to, const std::string& folder) {
  VisitChange ch;
  ch.from = from;
  ch.to = to;
  ch.folder = folder;
  ch.registration_rms_mm = c.comparison.registration.rms;
  for (std::size_t i = 0; i < c.comparison.changed.thresholds.size(); ++i)
    if (std::abs(c.comparison.changed.thresholds[i] - 0.5) < 1e-9)
      ch.changed_area_percent = 100.0 * c.comparison.changed.ds[i][2];
  ch.pictures = c.pictures;
  return ch;
}

void collect_warnings(FollowUpRun& out, const CompareRun& c, const std::string& what) {
  for (const auto& [side, f] : c.frames)
    if (f.confidence != "declared" && f.confidence != "high")
      out.warnings.emplace_back(what + ", frame of " + side, "confidence " + f.confidence);
  if (!c.comparison.quality.passed)
    out.warnings.emplace_back(what, "registration quality: " + c.comparison.quality.failures);
  if (!c.pictures_skipped.empty()) out.warnings.emplace_back(what + ", pictures", c.pictures_skipped);
}

}  // namespace

FollowUpRun run_follow_up(const FollowUpRequest& rq, const Run& run) {
  if (rq.sex != "F" && rq.sex != "M")
    throw InputError("a follow-up needs the child's sex", {"", "", "--sex"}, "pass --sex F or --sex M");
  const std::vector<Visit> visits = visits_of(rq);
  require_output_folder(rq.out_dir, "--out");
  std::error_code ec;
  const bool latest_ct = fs::is_directory(visits.back().surface, ec);
  check_results_dicom_request(rq.dicom, latest_ct);
  pipeline_detail::make_output_folder(rq.out_dir);
  FollowUpRun out;
  out.sex = rq.sex;
  out.settings = run.settings;
  const int n = static_cast<int>(visits.size());
  // a is measured at its own size and frame; b is registered onto a
  // (similarity, then refinement), so only a's measures are the visit's.
  auto pair = [&](int a, int b, const std::string& folder) {
    CompareRequest c = request_for(rq, visits[static_cast<std::size_t>(a)], rq.out_dir / "changes" / folder);
    c.b = visits[static_cast<std::size_t>(b)].surface;
    fs::create_directories(c.out_dir);
    const std::string what = "visit " + std::to_string(a + 1) + " against visit " + std::to_string(b + 1);
    run.info("follow-up: " + what);
    CompareRun r = run_compare(c, run);
    collect_warnings(out, r, what);
    out.changes.push_back(change_of(r, std::min(a, b) + 1, std::max(a, b) + 1, folder));
    return r;
  };
  // Each later visit against the one before it (a: the later visit).
  out.visits.resize(visits.size());
  for (int k = 1; k < n; ++k) {
    const CompareRun r = pair(k, k - 1, "visit" + std::to_string(k + 1) + "_from_visit" + std::to_string(k));
    out.visits[static_cast<std::size_t>(k)] = a_side(r, visits[static_cast<std::size_t>(k)]);
    if (k == n - 1) out.latest_findings = r.findings;
  }
  // The last visit registered onto the first (a: the first visit, whose
  // measures this comparison gives).
  out.visits[0] = a_side(pair(0, n - 1, "visit1_to_visit" + std::to_string(n)), visits[0]);
  if (!rq.atlas_store.empty())
    for (int k = 0; k < n; ++k) {
      CompareRequest c = request_for(rq, visits[static_cast<std::size_t>(k)],
                                     rq.out_dir / "visits" / ("visit" + std::to_string(k + 1) + "_vs_atlas"));
      c.atlas_store = rq.atlas_store;
      fs::create_directories(c.out_dir);
      const CompareRun r = run_compare(c, run);
      collect_warnings(out, r, "visit " + std::to_string(k + 1) + " against the atlas");
      out.visits[static_cast<std::size_t>(k)].findings = r.findings;
      if (k == n - 1) out.latest_findings = r.findings;
    }
  for (std::size_t k = 0; k < visits.size(); ++k)
    out.visits[k].surface = pipeline_detail::input_name(visits[k].surface, rq.keep_identifiers);
  out.trend = pipeline_detail::follow_up_trend(out);
  write_text_atomically(rq.out_dir / "metrics.json", nlohmann::json(out).dump(2) + "\n");
  pipeline_detail::write_follow_up_report(out, rq, run);
  record_config(run, rq.out_dir);
  if (rq.pdf || rq.dicom.wanted())
    print_pdf(rq.out_dir / "report.html", rq.out_dir / "report.pdf", run.settings.report.chromium);
  if (rq.dicom.wanted())
    out.dicom =
        write_results_dicom(rq.dicom, latest_ct ? ct_series_patient(visits.back().surface, run) : PatientStudy{},
                            out.latest_findings, rq.out_dir / "report.pdf", "Head shape follow-up", run);
  return out;
}

}  // namespace cranio
