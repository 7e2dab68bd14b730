// `cranio follow-up` on a generated child: four visits whose head
// circumference follows a known WHO z and whose flattening lessens. The
// report and metrics.json must give the trajectory the heads were made with.
#include <gtest/gtest.h>

#include <cranio/io.h>
#include <cranio/pipeline.h>
#include <cranio/synth.h>
#include <nlohmann/json.hpp>

#include <cmath>

#include "test_support.h"

namespace cranio::test {
namespace {

namespace fs = std::filesystem;

Mesh head_frame_mesh(const Mesh& lps) {
  Mesh m = transformed(lps, lps_to_head(lps.V.colwise().mean().transpose()));
  m.frame = Frame::Head;
  return m;
}

struct Truth {
  double age = 0, hc_cm = 0, hc_z = 0, cvai = 0;
};

// A head whose measured circumference is WHO's value at z for this age, sheared by `shear`.
Truth write_visit(const fs::path& file, double age, double z, double shear) {
  const double target_cm = standard_value_at(z, age, "F", builtin_who_head_circumference());
  HeadOptions o;
  o.vertices = 8000;
  o.asymmetry = shear;
  const double hc0 = head_indices(head_frame_mesh(infant_head(o).mesh)).head_circumference_mm / 10.0;
  const double k = target_cm / hc0;
  o.length_mm *= k;
  o.width_mm *= k;
  o.height_mm *= k;
  const Mesh head = infant_head(o).mesh;
  write_mesh(head, file);
  const HeadIndices ix = head_indices(head_frame_mesh(head));
  const StandardPlacement p =
      place_on_standard(ix.head_circumference_mm / 10.0, age, "F", builtin_who_head_circumference());
  return {age, ix.head_circumference_mm / 10.0, p.z, ix.cvai};
}

TEST(CliFollowUp, FourVisitsGiveTheTrajectoryTheyWereMadeWith) {
  ScratchDir dir;
  const double z_true = -0.5;
  const std::vector<double> ages{4.0, 7.0, 10.0, 14.0}, shears{0.16, 0.11, 0.06, 0.02};
  std::vector<Truth> truth;
  for (std::size_t k = 0; k < ages.size(); ++k)
    truth.push_back(write_visit(dir / ("smith_v" + std::to_string(k + 1) + ".ply"), ages[k], z_true, shears[k]));
  // The visits file lists them out of order; visit 4 comes as --visit.
  write_file(dir / "visits.csv", "surface,age_months\nsmith_v3.ply,10\nsmith_v1.ply,4\nsmith_v2.ply,7\n");
  const RunResult r = run_cranio("follow-up --visits " + (dir / "visits.csv").string() + " --visit " +
                                 (dir / "smith_v4.ply").string() + ":14 --sex F -o " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json m = nlohmann::json::parse(read_file(dir / "out/metrics.json"));
  ASSERT_EQ(m["visits"].size(), 4u);
  double previous_cvai = 1e9;
  for (std::size_t k = 0; k < 4; ++k) {
    const nlohmann::json& v = m["visits"][k];
    EXPECT_EQ(v["age_months"].get<double>(), ages[k]);
    const double hc_cm = v["head_circumference_mm"].get<double>() / 10.0;
    const double z = v["standards"]["head_circumference_who"]["z"].get<double>();
    EXPECT_NEAR(hc_cm, truth[k].hc_cm, 0.01 * truth[k].hc_cm) << "visit " << k + 1;
    EXPECT_NEAR(z, z_true, 0.25) << "visit " << k + 1 << ": HC should follow WHO z " << z_true;
    const double cvai = v["cvai_percent"].get<double>();
    EXPECT_NEAR(cvai, truth[k].cvai, 0.75) << "visit " << k + 1;
    EXPECT_LT(cvai, previous_cvai) << "the flattening lessens";
    previous_cvai = cvai;
    std::printf(
        "visit %zu at %.0f months: HC %.1f cm (made %.1f), WHO z %+.2f (made %+.2f); CVAI %.1f %% (made %.1f)\n", k + 1,
        ages[k], hc_cm, truth[k].hc_cm, z, truth[k].hc_z, cvai, truth[k].cvai);
  }
  ASSERT_EQ(m["changes"].size(), 4u) << "three consecutive changes and the first to the last";
  EXPECT_EQ(m["changes"][3]["from"], 1);
  EXPECT_EQ(m["changes"][3]["to"], 4);
  for (const auto& c : m["changes"])
    EXPECT_TRUE(fs::exists(dir / "out" / c["folder"].get<std::string>() / "report.html"));
  const std::string trend = m["trend"][0];
  EXPECT_EQ(trend.rfind("CVAI ", 0), 0u) << trend;
  EXPECT_NE(r.out.find("trend: " + trend), std::string::npos) << r.out;
  EXPECT_EQ(m["latest_findings"][0]["measure"], "CVAI");
  // The report: findings of the latest visit with the trend, and the plots on their reference curves.
  const std::string html = read_file(dir / "out/report.html");
  EXPECT_NE(html.find("<h2>Findings</h2>"), std::string::npos);
  EXPECT_NE(html.find("Trend: " + trend), std::string::npos);
  for (const char* plot : {"CVAI against the CHOA levels", "Head circumference on the WHO standard (F)",
                           "Cephalic index on the reference curve (F", "Asymmetry scores"})
    EXPECT_NE(html.find(plot), std::string::npos) << plot;
  EXPECT_NE(html.find("alt=\"dc_H_back\""), std::string::npos) << "the change pictures";
  // No file name in the outputs by default.
  for (const std::string& text : {html, m.dump()}) EXPECT_EQ(text.find("smith"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "out/config.toml"));
}

// With --atlas, the latest visit's findings place it among its bin's
// members (docs/indices.md, "Among the atlas bin"): three girls of 10
// months, 106 to 110 mm wide; the child's last visit is wider than all.
TEST(CliFollowUp, WithAnAtlasTheLatestVisitIsPlacedAmongItsBinsMembers) {
  ScratchDir dir;
  const std::string store = (dir / "store").string();
  ASSERT_EQ(run_cranio("atlas init " + store).exit_code, 0);
  for (int i = 0; i < 3; ++i) {
    HeadOptions o;
    o.vertices = 6000;
    o.seed = 30 + i;
    o.width_mm = 106.0 + 2.0 * i;
    write_mesh(infant_head(o).mesh, dir / "m.ply");
    const RunResult add =
        run_cranio("atlas add " + store + " " + (dir / "m.ply").string() + " --age-months 10 --sex F");
    ASSERT_EQ(add.exit_code, 0) << add.err;
  }
  for (int k = 0; k < 2; ++k) {
    HeadOptions o;
    o.vertices = 6000;
    o.seed = 40;
    o.width_mm = 118.0 + 2.0 * k;
    write_mesh(infant_head(o).mesh, dir / ("v" + std::to_string(k + 1) + ".ply"));
  }
  write_file(dir / "c.toml", "[report.render]\nenabled = false\n");  // numbers, not pictures
  const RunResult r = run_cranio("--config " + (dir / "c.toml").string() + " follow-up --visit " +
                                 (dir / "v1.ply").string() + ":9.5 --visit " + (dir / "v2.ply").string() +
                                 ":11 --sex F --atlas " + store + " -o " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json m = nlohmann::json::parse(read_file(dir / "out/metrics.json"));
  bool placed = false;
  for (const nlohmann::json& f : m["latest_findings"])
    if (f["measure"] == "cephalic index") {
      placed = true;
      std::printf("latest visit: %s\n", f["sentence"].get<std::string>().c_str());
      ASSERT_TRUE(f.contains("atlas_bin")) << f.dump();
      EXPECT_EQ(f["atlas_bin"]["bin"], "F_9-12m");
      EXPECT_EQ(f["atlas_bin"]["members"], 3);
      EXPECT_EQ(f["atlas_bin"]["below"], 3);
      EXPECT_GT(f["atlas_bin"]["z"].get<double>(), 1.0);
      EXPECT_NE(f["sentence"].get<std::string>().find("Among the 3 members of the atlas bin F_9-12m"),
                std::string::npos)
          << f["sentence"];
    }
  EXPECT_TRUE(placed) << m["latest_findings"].dump();
}

TEST(CliFollowUp, OneVisitOrABadVisitIsRefusedWithTheFix) {
  ScratchDir dir;
  HeadOptions o;
  o.vertices = 3000;
  write_mesh(infant_head(o).mesh, dir / "v1.ply");
  const RunResult one =
      run_cranio("follow-up --visit " + (dir / "v1.ply").string() + ":4 --sex F -o " + (dir / "out").string());
  EXPECT_EQ(one.exit_code, 3);
  EXPECT_NE(one.err.find("at least two visits"), std::string::npos) << one.err;
  const RunResult bad = run_cranio("follow-up --visit " + (dir / "v1.ply").string() + " --visit " +
                                   (dir / "v1.ply").string() + ":6 --sex F -o " + (dir / "out").string());
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_NE(bad.err.find("FILE:AGE_MONTHS"), std::string::npos) << bad.err;
  write_file(dir / "visits.csv", "surface,age_months\nv1.ply,four\n");
  const RunResult csv =
      run_cranio("follow-up --visits " + (dir / "visits.csv").string() + " --sex F -o " + (dir / "out").string());
  EXPECT_EQ(csv.exit_code, 3);
  EXPECT_NE(csv.err.find("line 2"), std::string::npos) << csv.err;
  EXPECT_FALSE(fs::exists(dir / "out")) << "nothing is written for a refused request";
}

// --dicom-out with surfaces needs the study named, and its lookup the PACS:
// both are refused with the flag to add before any comparison runs.
TEST(CliFollowUp, DicomResultsWithoutTheirStudyAreRefusedBeforeAnyWork) {
  ScratchDir dir;
  HeadOptions o;
  o.vertices = 3000;
  write_mesh(infant_head(o).mesh, dir / "v1.ply");
  const std::string v = (dir / "v1.ply").string();
  const std::string visits = "--visit " + v + ":4 --visit " + v + ":7 --sex F -o " + (dir / "out").string();
  const RunResult none = run_cranio("follow-up " + visits + " --dicom-out " + (dir / "dicom").string());
  EXPECT_EQ(none.exit_code, 3);
  EXPECT_NE(none.err.find("--study ACCESSION or --patient-id ID"), std::string::npos) << none.err;
  const RunResult no_pacs =
      run_cranio("follow-up " + visits + " --dicom-out " + (dir / "dicom").string() + " --study A1");
  EXPECT_EQ(no_pacs.exit_code, 3);
  EXPECT_NE(no_pacs.err.find("--pacs HOST:PORT:AE"), std::string::npos) << no_pacs.err;
  const RunResult compare = run_cranio("compare " + v + " " + v + " -o " + (dir / "out").string() + " --dicom-out " +
                                       (dir / "dicom").string() + " --pacs nowhere:104");
  EXPECT_EQ(compare.exit_code, 3);
  EXPECT_NE(compare.err.find("HOST:PORT:AE"), std::string::npos) << compare.err;
  EXPECT_FALSE(fs::exists(dir / "out")) << "nothing is written for a refused request";
  EXPECT_FALSE(fs::exists(dir / "dicom"));
}

}  // namespace
}  // namespace cranio::test
