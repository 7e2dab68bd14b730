// The atlas bin's members' indices and scores (docs/indices.md, "Among the
// atlas bin"): measured from their stored surfaces as scan a is measured,
// kept in the store, and scan a's placed among them.
#include <cranio/core.h>
#include <cranio/pipeline.h>

#include "outputs.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace cranio {
std::map<std::string, double> head_measure_values(const HeadMeasures& m) {
  const HeadIndices& ix = m.indices;
  const std::map<std::string, double> all{
      {"cvai_percent", ix.cvai},
      {"cva_mm", std::abs(ix.diagonal_left_mm - ix.diagonal_right_mm)},
      {"cephalic_index", ix.cephalic_index},
      {"head_circumference_cm", ix.head_circumference_mm / 10.0},
      {"volume_ml", ix.volume_ml},
      {"PAS", m.scores.PAS},
      {"AS", m.scores.AS},
  };
  // An index the surface does not give is NaN (HeadIndices), and so is
  // every one derived from it.
  std::map<std::string, double> out;
  for (const auto& [name, value] : all)
    if (std::isfinite(value)) out[name] = value;
  return out;
}

std::string member_measure_method(const Settings& s) {
  ConfigDocument doc;
  write_tree(doc, "compare", s.compare);
  // How b is registered onto a measures nothing of a.
  std::erase_if(doc.sections, [](const auto& kv) {
    const std::string& name = kv.first;
    return name.rfind("compare.registration", 0) == 0 || name == "compare.refine" || name == "compare.quality";
  });
  return sha256_hex(to_toml(doc)).substr(0, 16);
}

BinMemberMeasures bin_member_measures(const std::string& store, const std::string& bin, const Run& run,
                                      bool remeasure) {
  const Settings& s = run.settings;
  const std::string method = member_measure_method(s);
  BinMemberMeasures out;
  out.bin = bin;
  std::vector<MemberMeasures> kept =
      remeasure ? std::vector<MemberMeasures>{} : read_member_measures(store, bin, method);
  std::set<int> have;
  for (const MemberMeasures& m : kept) have.insert(m.position);
  std::vector<int> missing;
  for (const BinMember& m : show_bin(store, bin).roster)
    if (!have.contains(m.position)) missing.push_back(m.position);
  std::vector<MemberMeasures> measured;
  if (!missing.empty()) {
    run.info("measuring " + std::to_string(missing.size()) + " member(s) of bin " + bin + " for their ranges");
    for (auto& [position, surface] : read_bin_surfaces(store, bin, missing)) {
      surface.frame = Frame::Lps;
      MemberMeasures m{position, {}};
      try {
        m.values = head_measure_values(measure_head(surface, s.compare));
      } catch (const InputError& e) {
        // A member that is no measurable head gives no measure; it still
        // counts as measured, and the others are placed.
        run.info("bin " + bin + " member " + std::to_string(position) + " gives no measures: " + e.problem());
      } catch (const ComputationError& e) {
        run.info("bin " + bin + " member " + std::to_string(position) + " gives no measures: " + e.problem());
      }
      measured.push_back(std::move(m));
    }
    out.measured_now = static_cast<int>(measured.size());
    try {
      record_member_measures(store, bin, method, measured, s.atlas.store);
    } catch (const EnvironmentError& e) {
      out.recorded = false;
      out.not_recorded = e.problem();
    }
  }
  out.members = std::move(kept);
  out.members.insert(out.members.end(), measured.begin(), measured.end());
  std::sort(out.members.begin(), out.members.end(),
            [](const MemberMeasures& a, const MemberMeasures& b) { return a.position < b.position; });
  return out;
}

std::map<std::string, BinPlacement> place_among_members(const std::map<std::string, double>& values,
                                                        const BinMemberMeasures& bin, const MemberMeasureOptions& o) {
  std::map<std::string, BinPlacement> out;
  for (const auto& [name, value] : values) {
    BinPlacement p;
    p.bin = bin.bin;
    p.min_members = o.min_members;
    p.value = value;
    std::vector<double> v;
    for (const MemberMeasures& m : bin.members)
      if (const auto it = m.values.find(name); it != m.values.end()) v.push_back(it->second);
    p.members = static_cast<int>(v.size());
    if (p.members >= std::max(o.min_members, 2)) {
      double sum = 0.0;
      for (double x : v) sum += x;
      p.mean = sum / p.members;
      double ss = 0.0;
      for (double x : v) ss += (x - p.mean) * (x - p.mean);
      p.sd = std::sqrt(ss / (p.members - 1));
      p.z = p.sd > 0 ? (value - p.mean) / p.sd : std::numeric_limits<double>::quiet_NaN();
      const auto equal = std::count_if(v.begin(), v.end(), [&](double x) { return x == value; });
      p.below = static_cast<int>(std::count_if(v.begin(), v.end(), [&](double x) { return x < value; }));
      p.percentile = 100.0 * (p.below + 0.5 * static_cast<double>(equal)) / p.members;
    }
    out[name] = p;
  }
  return out;
}

void to_json(nlohmann::json& j, const BinPlacement& p) {
  j = {{"bin", p.bin},
       {"members", p.members},
       {"min_members", p.min_members},
       {"value", pipeline_detail::finite_or_null(p.value)},
       {"mean", pipeline_detail::finite_or_null(p.mean)},
       {"sd", pipeline_detail::finite_or_null(p.sd)},
       {"z", pipeline_detail::finite_or_null(p.z)},
       {"percentile", pipeline_detail::finite_or_null(p.percentile)},
       {"below", p.below},
       {"placed", p.placed()}};
}

}  // namespace cranio
