// `cranio compare <a> <b> -o OUTDIR`: thesis chapter 3 between two surfaces
// (a: pre-surgery or subject; b: post-surgery or reference).
#include <cranio/atlas.h>
#include <cranio/compare.h>
#include <cranio/core.h>
#include <cranio/fixtures.h>
#include <cranio/registration.h>
#include <cranio/report.h>
#include <cranio/surface.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <tuple>

#include "commands.h"

namespace cranio::app {
namespace {

Mesh to_lps(Mesh m, const std::string& frame) {
  if (frame == "ras") {
    m.V.col(0) *= -1.0;
    m.V.col(1) *= -1.0;
  }
  m.frame = Frame::Lps;
  return m;
}

nlohmann::json side_json(const FlatnessScores& f, const HeadIndices& ix) {
  return {{"LAFS", f.LAFS},
          {"RAFS", f.RAFS},
          {"AS", f.AS},
          {"LPFS", f.LPFS},
          {"RPFS", f.RPFS},
          {"PAS", f.PAS},
          {"indices",
           {{"cephalic_index", ix.cephalic_index},
            {"cvai", ix.cvai},
            {"head_circumference_mm", ix.head_circumference_mm},
            {"volume_ml", ix.volume_ml},
            {"width_mm", ix.width_mm},
            {"length_mm", ix.length_mm}}}};
}

void colour_by(Mesh& m, const Eigen::VectorXd& c) {
  m.colors.resize(m.V.rows(), 3);
  for (Eigen::Index v = 0; v < m.V.rows(); ++v)
    m.colors.row(v) = (false_color(c(v)) * 255.0).array().round().cast<std::uint8_t>().transpose();
}

}  // namespace

void add_compare_command(CLI::App& app, Context& context) {
  auto* cmd =
      app.add_subcommand("compare", "Compare two head surfaces: curvature maps, flatness, changed area, indices");
  struct Args {
    std::string a, b, out, frame = "lps";
    std::string atlas, bin, sex, reference;
    double age = std::numeric_limits<double>::quiet_NaN();
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("a", args->a, "Pre-surgery (or subject) surface")->required();
  cmd->add_option("b", args->b, "Post-surgery (or reference) surface; omit with --atlas");
  cmd->add_option("--atlas", args->atlas, "Compare against the mean of this atlas store's bin instead of b");
  cmd->add_option("--bin", args->bin, "Atlas bin, e.g. F_3-6m");
  cmd->add_option("--age-months", args->age, "Pick the atlas bin by age (with --sex)");
  cmd->add_option("--sex", args->sex, "Pick the atlas bin by sex (with --age-months)")
      ->check(CLI::IsMember({"F", "M"}));
  cmd->add_option("-o,--out", args->out, "Output folder (created if missing)")->required();
  cmd->add_option("--input-frame", args->frame,
                  "Frame of the inputs: lps (DICOM patient), ras, or auto (3dMD scans: aligned to a reference head)")
      ->check(CLI::IsMember({"lps", "ras", "auto"}))
      ->capture_default_str();
  cmd->add_option("--reference", args->reference,
                  "Reference head in LPS for --input-frame auto (default: the generated infant head)");
  cmd->callback([&context, args] {
    namespace fs = std::filesystem;
    const Settings& s = context.settings();
    if (args->atlas.empty() == args->b.empty())
      throw InputError("give either a second surface b or --atlas STORE", {"", "", "compare"},
                       "cranio compare a.ply b.ply -o OUT, or cranio compare a.ply --atlas STORE --bin B -o OUT");
    std::optional<Atlas> atlas;
    std::string bin = args->bin;
    if (!args->atlas.empty()) {
      if (bin.empty()) {
        if (std::isnan(args->age) || args->sex.empty())
          throw InputError("which atlas bin?", {args->atlas, "", "--bin"},
                           "pass --bin B, or --age-months N with --sex F|M");
        bin = bin_for(args->age, args->sex, s.atlas).name();
      } else {
        (void)parse_bin(bin, s.atlas);
      }
      atlas = load_atlas(args->atlas, bin);
      atlas->mesh.frame = Frame::Lps;
    }
    nlohmann::json frame_json;
    std::optional<Mesh> reference;
    auto place = [&](Mesh m, const std::string& name) {
      if (args->frame != "auto") return to_lps(std::move(m), args->frame);
      if (!reference) reference = args->reference.empty() ? infant_head(s.head).clean : read_mesh(args->reference);
      const FrameEstimate e = estimate_head_frame(m, *reference);
      frame_json[name] = {{"confidence", e.confidence},
                          {"fit_median_mm", e.fit_median_mm},
                          {"coarse_rms_best", e.best_coarse_rms},
                          {"coarse_rms_second", e.second_coarse_rms},
                          {"symmetry_rms_mm", e.symmetry_rms_mm},
                          {"symmetry_correction_deg", e.symmetry_correction_deg},
                          {"to_lps",
                           {{"scale", e.to_lps.scale},
                            {"rotation",
                             {{e.to_lps.R(0, 0), e.to_lps.R(0, 1), e.to_lps.R(0, 2)},
                              {e.to_lps.R(1, 0), e.to_lps.R(1, 1), e.to_lps.R(1, 2)},
                              {e.to_lps.R(2, 0), e.to_lps.R(2, 1), e.to_lps.R(2, 2)}}},
                            {"translation", {e.to_lps.t.x(), e.to_lps.t.y(), e.to_lps.t.z()}}}}};
      context.info(name + ": automatic frame, confidence " + e.confidence);
      Mesh out = transformed(m, e.to_lps);
      out.frame = Frame::Lps;
      return out;
    };
    const Mesh a = place(read_mesh(args->a), "a");
    const Mesh b = atlas ? atlas->mesh : place(read_mesh(args->b), "b");
    const fs::path dir = args->out;
    context.info("comparing " + args->b + " with " + args->a);
    Comparison cmp;
    try {
      cmp = compare_surfaces(a, b, s.compare, s.registration, s.features);
    } catch (const InputError& e) {
      // Name the file the bad surface came from.
      const std::string& field = e.context().field;
      // Registration moves b onto a: its "moving" set is b, "fixed" is a.
      const bool is_a = field == "surface a" || field.rfind("fixed", 0) == 0;
      const bool is_b = field == "surface b" || field.rfind("moving", 0) == 0;
      const std::string file = is_a ? args->a : is_b ? args->b : std::string();
      throw InputError(e.problem(), {file, {}, field}, e.hint());
    }
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (!fs::is_directory(dir)) throw InputError("cannot create output folder", {dir.string()});
    const RegistrationResult& reg = cmp.registration;
    const Mesh &ha = cmp.a_head, &hb = cmp.b_head;
    const MeshFeatures &fa = cmp.a_features, &fb = cmp.b_features;
    const CurvatureDifferences& dc = cmp.dc;
    const ChangedArea& ds = cmp.changed;
    const FlatnessScores &sa = cmp.a_scores, &sb = cmp.b_scores;
    const HeadIndices &ia = cmp.a_indices, &ib = cmp.b_indices;

    // Per-vertex outputs.
    auto with_features = [](Mesh m, const MeshFeatures& f) {
      attach_features(m, f);
      return m;
    };
    Mesh va = with_features(ha, fa);
    va.arrays["DC_k1"] = dc.k1;
    va.arrays["DC_k2"] = dc.k2;
    va.arrays["DC_H"] = dc.H;
    va.arrays["DC_K"] = dc.K;
    va.arrays["partner_distance_mm"] = reg.match_distance;
    write_mesh(va, dir / "a_features.vtp");
    write_mesh(with_features(hb, fb), dir / "b_features.vtp");
    const struct {
      const char* name;
      const Eigen::VectorXd *ka, *kb, *d;
      double alpha;
    } maps[] = {{"k1", &fa.k1, &fb.k1, &dc.k1, s.compare.alpha_principal},
                {"k2", &fa.k2, &fb.k2, &dc.k2, s.compare.alpha_principal},
                {"H", &fa.H, &fb.H, &dc.H, s.compare.alpha_principal},
                {"K", &fa.K, &fb.K, &dc.K, s.compare.alpha_gaussian}};
    for (const auto& mp : maps) {
      auto colour_curvature = [&](Mesh m, const Eigen::VectorXd& k) {
        Eigen::VectorXd c(k.size());
        for (Eigen::Index v = 0; v < k.size(); ++v)
          c(v) = normalised_curvature(k(v), mp.alpha, s.compare.negative_curvature);
        colour_by(m, c);
        return m;
      };
      write_mesh(colour_curvature(ha, *mp.ka), dir / ("a_" + std::string(mp.name) + ".ply"));
      write_mesh(colour_curvature(hb, *mp.kb), dir / ("b_" + std::string(mp.name) + ".ply"));
      Mesh d = ha;
      colour_by(d, *mp.d);
      write_mesh(d, dir / ("dc_" + std::string(mp.name) + ".ply"));
    }
    std::string csv = "index,x,y,z,nx,ny,nz,area,k1,k2,H,K,partner,DC_k1,DC_k2,DC_H,DC_K\n";
    char line[640];
    for (Eigen::Index v = 0; v < ha.V.rows(); ++v) {
      std::snprintf(line, sizeof line,
                    "%lld,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%.6g,%.6g,%.6g,%.6g\n",
                    static_cast<long long>(v), ha.V(v, 0), ha.V(v, 1), ha.V(v, 2), fa.vertex_normals(v, 0),
                    fa.vertex_normals(v, 1), fa.vertex_normals(v, 2), fa.vertex_area(v), fa.k1(v), fa.k2(v), fa.H(v),
                    fa.K(v), reg.correspondence(v), dc.k1(v), dc.k2(v), dc.H(v), dc.K(v));
      csv += line;
    }
    write_text_atomically(dir / "per_vertex.csv", csv);
    nlohmann::json atlas_json;
    if (atlas) {
      // Deviation from the norm: the atlas mean moved onto the scan (b_head
      // keeps the atlas's vertex order), signed distance along its normals.
      Atlas moved = *atlas;
      moved.mesh.V = hb.V;
      const AtlasDeviation dev = atlas_deviation(moved, ha, s.atlas);
      Mesh m = atlas_to_mesh(moved);
      m.arrays["signed_distance_mm"] = dev.signed_distance_mm;
      m.arrays["z"] = dev.z;
      write_mesh(m, dir / "atlas_deviation.vtp");
      Eigen::VectorXd colour(dev.z.size());
      for (Eigen::Index v = 0; v < colour.size(); ++v) colour(v) = 0.5 + std::clamp(dev.z(v), -3.0, 3.0) / 6.0;
      Mesh zc = moved.mesh;
      colour_by(zc, colour);
      write_mesh(zc, dir / "atlas_z.ply");
      Eigen::Index worst = 0;
      dev.signed_distance_mm.minCoeff(&worst);
      Eigen::Index zmin = 0;
      dev.z.minCoeff(&zmin);
      atlas_json = {{"store", args->atlas},
                    {"bin", bin},
                    {"members", atlas->members},
                    {"signed_distance_mm",
                     {{"min", dev.signed_distance_mm.minCoeff()},
                      {"max", dev.signed_distance_mm.maxCoeff()},
                      {"mean", dev.signed_distance_mm.mean()}}},
                    {"z", {{"min", dev.z.minCoeff()}, {"max", dev.z.maxCoeff()}}},
                    {"most_inside_head_frame_mm", {hb.V(worst, 0), hb.V(worst, 1), hb.V(worst, 2)}},
                    {"lowest_z_head_frame_mm", {hb.V(zmin, 0), hb.V(zmin, 1), hb.V(zmin, 2)}}};
    }
    write_histogram_png(sa.histogram, dir / "a_normal_histogram.png");
    write_histogram_png(sb.histogram, dir / "b_normal_histogram.png");

    // Pictures: five views each, offscreen (needs X: xvfb-run on servers).
    nlohmann::json pictures = nlohmann::json::array();
    std::string skipped;
    auto render = [&](const Mesh& m, const Eigen::VectorXd& values, const std::string& name, ColourMap colours,
                      double lo, double hi, const std::string& title) {
      RenderOptions ro;
      ro.colours = colours;
      ro.range_min = lo;
      ro.range_max = hi;
      ro.title = title;
      const RenderResult r = render_views(m, values, dir / name, ro);
      if (!r.rendered) skipped = r.skipped_reason;
      for (const auto& f : r.files) pictures.push_back(f.filename().string());
    };
    {
      Eigen::VectorXd c(fa.H.size());
      for (Eigen::Index v = 0; v < c.size(); ++v)
        c(v) = normalised_curvature(fa.H(v), s.compare.alpha_principal, s.compare.negative_curvature);
      render(ha, c, "a_H", ColourMap::ThesisFalseColour, 0.0, 1.0, "c(H)");
      render(ha, dc.H, "dc_H", ColourMap::ThesisFalseColour, 0.0, 1.0, "DC(H)");
    }
    if (atlas) {
      const Mesh dev = read_mesh(dir / "atlas_deviation.vtp");
      const Eigen::VectorXd sd = dev.arrays.at("signed_distance_mm").col(0), z = dev.arrays.at("z").col(0);
      render(dev, sd, "atlas_signed_distance", ColourMap::Diverging, sd.minCoeff(), sd.maxCoeff(),
             "signed distance (mm)");
      render(dev, z, "atlas_z", ColourMap::Diverging, -3.0, 3.0, "z-score");
    }

    nlohmann::json metrics;
    metrics["a"] = side_json(sa, ia);
    metrics["b"] = side_json(sb, ib);
    for (std::size_t t = 0; t < ds.thresholds.size(); ++t) {
      char key[32];
      std::snprintf(key, sizeof key, "%g", ds.thresholds[t]);
      metrics["DS"][key] = {
          {"max", ds.ds[t][0]}, {"min", ds.ds[t][1]}, {"mean", ds.ds[t][2]}, {"gaussian", ds.ds[t][3]}};
    }
    if (atlas) metrics["atlas"] = atlas_json;
    metrics["pictures"] = pictures;
    if (!frame_json.is_null()) metrics["frame"] = frame_json;
    if (!skipped.empty()) metrics["pictures_skipped"] = skipped;
    metrics["registration"] = registration_json(reg);
    metrics["parameters"] = config_json(to_document(s, "resolved"));
    metrics["inputs"] = {
        {"a", args->a}, {"b", atlas ? args->atlas + " (" + bin + ")" : args->b}, {"input_frame", args->frame}};
    write_text_atomically(dir / "metrics.json", metrics.dump(2) + "\n");

    // The page surgeons read: the same numbers and the pictures.
    {
      auto num = [](double x, int digits = 3) {
        char text[64];
        std::snprintf(text, sizeof text, "%.*f", digits, x);
        return std::string(text);
      };
      const std::string b_name = atlas ? "atlas " + bin : "b";
      HtmlReport rep;
      rep.title = "cranio comparison: " + fs::path(args->a).filename().string() + " vs " +
                  (atlas ? args->atlas + " (" + bin + ")" : fs::path(args->b).filename().string());
      rep.facts = {
          {"a", args->a},
          {"b", atlas ? args->atlas + ", bin " + bin + ", " + std::to_string(atlas->members) + " members" : args->b},
          {"registration", mode_name(reg.mode) + " CPD, rms " + num(reg.rms) + " mm, " +
                               (reg.converged ? "converged" : "NOT converged")},
          {"preset", context.options().preset},
          {"cranio", version()}};
      if (!frame_json.is_null())
        for (const char* side : {"a", "b"})
          if (frame_json.contains(side))
            rep.facts.emplace_back(std::string("automatic frame of ") + side,
                                   frame_json[side]["confidence"].get<std::string>() + " confidence");
      HtmlTable scores{"Flatness and asymmetry (thesis 3.14; AS < 0: left flatter), clinical indices",
                       {"", "LAFS", "RAFS", "AS", "LPFS", "RPFS", "PAS", "CI", "CVAI %", "HC mm", "volume ml"},
                       {}};
      for (const auto& [name, f, ix] : {std::tuple{std::string("a"), sa, ia}, std::tuple{b_name, sb, ib}})
        scores.rows.push_back({name, num(f.LAFS, 2), num(f.RAFS, 2), num(f.AS, 4), num(f.LPFS, 2), num(f.RPFS, 2),
                               num(f.PAS, 4), num(ix.cephalic_index, 1), num(ix.cvai, 2),
                               num(ix.head_circumference_mm, 1), num(ix.volume_ml, 0)});
      rep.tables.push_back(scores);
      HtmlTable dst{
          "Relative changed surface area DS (thesis Tables 3.3-3.5)", {"t", "max", "min", "mean", "gaussian"}, {}};
      for (std::size_t t = 0; t < ds.thresholds.size(); ++t)
        dst.rows.push_back({num(ds.thresholds[t], 2), num(ds.ds[t][0], 4), num(ds.ds[t][1], 4), num(ds.ds[t][2], 4),
                            num(ds.ds[t][3], 4)});
      rep.tables.push_back(dst);
      if (atlas)
        rep.tables.push_back({"Deviation from the norm (negative: inside the atlas mean)",
                              {"", "min", "max", "mean"},
                              {{"signed distance mm", num(atlas_json["signed_distance_mm"]["min"].get<double>(), 2),
                                num(atlas_json["signed_distance_mm"]["max"].get<double>(), 2),
                                num(atlas_json["signed_distance_mm"]["mean"].get<double>(), 2)},
                               {"z-score", num(atlas_json["z"]["min"].get<double>(), 2),
                                num(atlas_json["z"]["max"].get<double>(), 2), ""}}});
      auto group = [&](const std::string& caption, const std::string& prefix) {
        HtmlFigureGroup g{caption, {}};
        for (const auto& p : pictures)
          if (p.get<std::string>().rfind(prefix, 0) == 0) g.images.push_back(p.get<std::string>());
        if (!g.images.empty()) rep.figures.push_back(g);
      };
      group("Mean curvature c(H) of a (thesis 3.10, 3.11)", "a_H_");
      group("Curvature difference DC(H) (thesis 3.12)", "dc_H_");
      group("Signed distance to the atlas mean", "atlas_signed_distance_");
      group("z-score against the atlas", "atlas_z_");
      rep.figures.push_back(
          {"Weighted normal histograms (thesis 3.13)", {"a_normal_histogram.png", "b_normal_histogram.png"}});
      rep.note = skipped;
      write_html_report(rep, dir / "report.html");
    }
    context.record_config(dir);

    std::printf("compare %s vs %s -> %s\n", args->a.c_str(),
                atlas ? (args->atlas + " " + bin).c_str() : args->b.c_str(), dir.string().c_str());
    std::printf("  registration: %s, rms %.3f mm, %s\n", mode_name(reg.mode).c_str(), reg.rms,
                reg.converged ? "converged" : "NOT converged");
    std::printf(
        "  %-4s LAFS %8.3f RAFS %8.3f AS %+.4f  LPFS %8.3f RPFS %8.3f PAS %+.4f  CI %.1f CVAI %.2f HC %.1f mm\n", "a",
        sa.LAFS, sa.RAFS, sa.AS, sa.LPFS, sa.RPFS, sa.PAS, ia.cephalic_index, ia.cvai, ia.head_circumference_mm);
    std::printf(
        "  %-4s LAFS %8.3f RAFS %8.3f AS %+.4f  LPFS %8.3f RPFS %8.3f PAS %+.4f  CI %.1f CVAI %.2f HC %.1f mm\n", "b",
        sb.LAFS, sb.RAFS, sb.AS, sb.LPFS, sb.RPFS, sb.PAS, ib.cephalic_index, ib.cvai, ib.head_circumference_mm);
    for (std::size_t t = 0; t < ds.thresholds.size(); ++t)
      std::printf("  DS(t=%.2f): max %.4f  min %.4f  mean %.4f  gaussian %.4f\n", ds.thresholds[t], ds.ds[t][0],
                  ds.ds[t][1], ds.ds[t][2], ds.ds[t][3]);
    context.write_summary(metrics);
  });
}

}  // namespace cranio::app
