// metrics.json of a comparison: scores, indices, DS, atlas deviation,
// frames, registration and the settings that ran.
#include <cranio/core.h>

#include <cmath>
#include <cstdio>

#include "compare_outputs.h"
#include "outputs.h"

namespace cranio::pipeline_detail {
namespace {

nlohmann::json scores_json(const FlatnessScores& f) {
  return {{"LAFS", f.LAFS}, {"RAFS", f.RAFS}, {"AS", f.AS}, {"LPFS", f.LPFS}, {"RPFS", f.RPFS}, {"PAS", f.PAS}};
}

// LAFS ... PAS hold the preset's measure; the thesis's literal 3.14 values
// always sit beside them under "thesis_3_14".
nlohmann::json side_json(const FlatnessScores& f, const FlatnessScores& thesis, const HeadIndices& ix,
                         const CompareOptions& o) {
  nlohmann::json j = scores_json(f);
  const bool sectors = o.flatness_measure == FlatnessMeasure::SectorVolume;
  j["flatness_measure"] = sectors ? "sector_volume" : "thesis_histogram";
  j["flatness_units"] = sectors ? "share of the head volume" : "sum of c(H) weights (thesis 3.13)";
  j["thesis_3_14"] = scores_json(thesis);
  j.update(nlohmann::json{{"indices",
                           {{"cephalic_index", pipeline_detail::finite_or_null(ix.cephalic_index)},
                            {"cvai", pipeline_detail::finite_or_null(ix.cvai)},
                            {"head_circumference_mm", pipeline_detail::finite_or_null(ix.head_circumference_mm)},
                            {"volume_ml", pipeline_detail::finite_or_null(ix.volume_ml)},
                            {"width_mm", pipeline_detail::finite_or_null(ix.width_mm)},
                            {"length_mm", pipeline_detail::finite_or_null(ix.length_mm)},
                            {"unavailable", ix.unavailable},
                            {"holes_filled", ix.holes_filled},
                            {"filled_area_mm2", ix.filled_area_mm2}}}});
  for (const char* k : {"LAFS", "RAFS", "AS", "LPFS", "RPFS", "PAS"})
    if (j.contains(k) && j[k].is_number() && !std::isfinite(j[k].get<double>())) j[k] = nullptr;
  return j;
}

nlohmann::json atlas_json(const AtlasComparison& a, const Mesh& b_head, const std::string& store) {
  const CoveredRange sd = covered_range(a.deviation.signed_distance_mm);
  const CoveredRange z = covered_range(a.deviation.z);
  auto at = [&](Eigen::Index v) {
    return v < 0 ? nlohmann::json(nullptr) : nlohmann::json{b_head.V(v, 0), b_head.V(v, 1), b_head.V(v, 2)};
  };
  const auto nv = static_cast<double>(a.deviation.signed_distance_mm.size());
  nlohmann::json j = {
      {"bin", a.bin},
      {"members", a.members},
      {"revision", a.revision},
      {"revision_sha256", a.revision_sha256},
      {"statistic", spread_name(a.moved.statistic)},
      {"covered_fraction", nv > 0 ? static_cast<double>(sd.count) / nv : 0.0},
      {"signed_distance_mm",
       {{"min", pipeline_detail::finite_or_null(sd.min)},
        {"max", pipeline_detail::finite_or_null(sd.max)},
        {"mean", pipeline_detail::finite_or_null(sd.mean)}}},
      {"z", {{"min", pipeline_detail::finite_or_null(z.min)}, {"max", pipeline_detail::finite_or_null(z.max)}}},
      {"most_inside_head_frame_mm", at(sd.argmin)},
      {"lowest_z_head_frame_mm", at(z.argmin)},
      {"member_ranges", a.ranges},
      {"member_measures",
       {{"members", a.member_measures.members.size()},
        {"measured_now", a.member_measures.measured_now},
        {"recorded", a.member_measures.recorded},
        {"not_recorded", a.member_measures.not_recorded}}}};
  if (!store.empty()) j["store"] = store;  // a path: only with --keep-identifiers
  return j;
}

nlohmann::json reference_json(const ReferencePlacement& p, const GrowthReferenceOptions& o) {
  nlohmann::json j = {
      {"placed", p.placed},
      {"measured_skin", p.measured},
      {"bone_equivalent", p.bone_equivalent},
      {"soft_tissue_mm", o.soft_tissue_mm},
      {"curve", o.ci_curve.empty() ? "built-in normative-growth/CI.csv (cuMIP normative cranial growth)" : "[file]"},
      {"convention",
       "reference: 100 x maximum width / maximum length of the cranial bone from CT; measured: the same ratio on the "
       "skin surface above the plane of maximum circumference, made bone-equivalent by removing soft_tissue_mm from "
       "each end of width and length"},
      {"sd_source", "Likus et al. 2014, CT of 180 Caucasian children aged 0-36 months (the curve has no spread)"}};
  if (p.placed) {
    j.update({{"age_months", p.age_months},
              {"sex", p.sex},
              {"reference_mean", p.reference_mean},
              {"reference_sd", p.reference_sd},
              {"z", p.z},
              {"percentile", p.percentile}});
  } else {
    j["reason"] = p.reason;
  }
  return j;
}

}  // namespace

CompareRecord compare_record(const CompareRequest& rq, const CompareRun& run, const Settings& s) {
  CompareRecord r;
  // Input paths may name the patient: by default each input is named by
  // the start of its content's SHA-256 (the same file gives the same key).
  auto input = [&](const std::string& path) { return input_name(path, rq.keep_identifiers); };
  r.a = input(rq.a);
  if (run.atlas) {
    r.atlas_store = rq.keep_identifiers ? rq.atlas_store : "";
    r.b = (r.atlas_store.empty() ? std::string("atlas") : r.atlas_store) + " (" + run.atlas->bin + ")";
  } else {
    r.b = input(rq.b);
  }
  r.input_frame = rq.frame.frame;
  r.poor_registration_accepted = !run.comparison.quality.passed && rq.accept_poor_registration;
  r.settings = s;
  return r;
}

}  // namespace cranio::pipeline_detail

namespace cranio {

void to_json(nlohmann::json& metrics, const CompareRun& run) {
  using namespace pipeline_detail;
  const Comparison& c = run.comparison;
  const Settings& s = run.record.settings;
  metrics = nlohmann::json::object();
  metrics["a"] = side_json(c.a_scores, c.a_thesis_scores, c.a_indices, s.compare);
  metrics["b"] = side_json(c.b_scores, c.b_thesis_scores, c.b_indices, s.compare);
  metrics["a"]["indices"]["cephalic_index_reference"] = reference_json(run.ci_reference, s.compare.indices.reference);
  metrics["a"]["standards"] = standard_measures_json(run.standards);
  metrics["findings"] = run.findings;
  const ChangedArea& ds = c.changed;
  for (std::size_t t = 0; t < ds.thresholds.size(); ++t) {
    char key[32];
    std::snprintf(key, sizeof key, "%g", ds.thresholds[t]);
    metrics["DS"][key] = {{"max", ds.ds[t][0]}, {"min", ds.ds[t][1]}, {"mean", ds.ds[t][2]}, {"gaussian", ds.ds[t][3]}};
  }
  if (run.atlas) metrics["atlas"] = atlas_json(*run.atlas, c.b_head, run.record.atlas_store);
  metrics["pictures"] = run.pictures;
  if (run.dicom) metrics["dicom"] = *run.dicom;  // the CLI's summary (metrics.json is written before the objects)
  if (run.seconds.total > 0) {                   // the CLI's summary too: set once every output is written
    const CompareRunSeconds& t = run.seconds;
    const CompareSeconds& in = c.seconds;
    metrics["seconds"] = {{"read", t.read},
                          {"compare", t.compare},
                          {"atlas", t.atlas},
                          {"maps", t.maps},
                          {"pictures", t.pictures},
                          {"report", t.report},
                          {"pdf", t.pdf},
                          {"dicom", t.dicom},
                          {"total", t.total},
                          {"compare_stages",
                           {{"decimation", in.decimation},
                            {"registration", in.registration},
                            {"refine", in.refine},
                            {"features", in.features},
                            {"differences", in.differences},
                            {"scores", in.scores},
                            {"indices", in.indices}}}};
  }
  for (const auto& [side, f] : run.frames) metrics["frame"][side] = input_frame_json(f);
  for (const auto& [side, u] : run.units) metrics["input_units"][side] = units_json(u);
  if (!run.pictures_skipped.empty()) metrics["pictures_skipped"] = run.pictures_skipped;
  metrics["registration"] = registration_json(c.registration);
  const RegistrationQuality& q = c.quality;
  metrics["registration"]["quality"] = {{"passed", q.passed},
                                        {"accepted", run.record.poor_registration_accepted},
                                        {"overlap", q.overlap},
                                        {"overlap_distance_mm", s.compare.quality.overlap_distance_mm},
                                        {"median_mm", q.median_mm},
                                        {"covered_points", q.covered},
                                        {"rotation_deg", q.rotation_deg},
                                        {"scale", q.scale},
                                        {"rms_mm", q.rms_mm},
                                        {"failures", q.failures}};
  metrics["parameters"] = config_json(to_document(s, "resolved"));
  metrics["inputs"] = {{"a", run.record.a}, {"b", run.record.b}, {"input_frame", run.record.input_frame}};
}

}  // namespace cranio
