// metrics.json of a comparison: scores, indices, DS, atlas deviation,
// frames, registration and the settings that ran.
#include <cranio/core.h>

#include <cstdio>

#include "compare_outputs.h"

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
                           {{"cephalic_index", ix.cephalic_index},
                            {"cvai", ix.cvai},
                            {"head_circumference_mm", ix.head_circumference_mm},
                            {"volume_ml", ix.volume_ml},
                            {"width_mm", ix.width_mm},
                            {"length_mm", ix.length_mm}}}});
  return j;
}

nlohmann::json atlas_json(const AtlasComparison& a, const Mesh& b_head, const std::string& store) {
  const Eigen::VectorXd& sd = a.deviation.signed_distance_mm;
  const Eigen::VectorXd& z = a.deviation.z;
  Eigen::Index worst = 0, zmin = 0;
  sd.minCoeff(&worst);
  z.minCoeff(&zmin);
  return {{"store", store},
          {"bin", a.bin},
          {"members", a.members},
          {"signed_distance_mm", {{"min", sd.minCoeff()}, {"max", sd.maxCoeff()}, {"mean", sd.mean()}}},
          {"z", {{"min", z.minCoeff()}, {"max", z.maxCoeff()}}},
          {"most_inside_head_frame_mm", {b_head.V(worst, 0), b_head.V(worst, 1), b_head.V(worst, 2)}},
          {"lowest_z_head_frame_mm", {b_head.V(zmin, 0), b_head.V(zmin, 1), b_head.V(zmin, 2)}}};
}

}  // namespace

nlohmann::json comparison_metrics(const CompareRun& run, const CompareRequest& rq, const Settings& s) {
  const Comparison& c = run.comparison;
  nlohmann::json metrics;
  metrics["a"] = side_json(c.a_scores, c.a_thesis_scores, c.a_indices, s.compare);
  metrics["b"] = side_json(c.b_scores, c.b_thesis_scores, c.b_indices, s.compare);
  const ChangedArea& ds = c.changed;
  for (std::size_t t = 0; t < ds.thresholds.size(); ++t) {
    char key[32];
    std::snprintf(key, sizeof key, "%g", ds.thresholds[t]);
    metrics["DS"][key] = {{"max", ds.ds[t][0]}, {"min", ds.ds[t][1]}, {"mean", ds.ds[t][2]}, {"gaussian", ds.ds[t][3]}};
  }
  if (run.atlas) metrics["atlas"] = atlas_json(*run.atlas, c.b_head, rq.atlas_store);
  metrics["pictures"] = run.pictures;
  for (const auto& [side, e] : run.frames) metrics["frame"][side] = frame_estimate_json(e);
  if (!run.pictures_skipped.empty()) metrics["pictures_skipped"] = run.pictures_skipped;
  metrics["registration"] = registration_json(c.registration);
  metrics["parameters"] = config_json(to_document(s, "resolved"));
  metrics["inputs"] = {{"a", rq.a},
                       {"b", run.atlas ? rq.atlas_store + " (" + run.atlas->bin + ")" : rq.b},
                       {"input_frame", rq.input_frame}};
  return metrics;
}

}  // namespace cranio::pipeline_detail
