// The self-contained HTML report: size, what it embeds, what it escapes, the
// viewer's data read back, the SVG plots, the palettes, the PDF's errors, and
// the pages in a real browser (tests/browser/report_test.mjs in Chromium).
#include <gtest/gtest.h>

#include <cranio/io.h>
#include <cranio/report.h>
#include <cranio/synth.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <cstdlib>
#include <cstring>
#include <regex>

#include "test_support.h"

namespace cranio::test {
namespace {

namespace fs = std::filesystem;

std::string decode_base64(const std::string& s) {
  auto digit = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    return c == '+' ? 62 : 63;
  };
  std::string out;
  for (std::size_t i = 0; i + 3 < s.size(); i += 4) {
    const int n = (digit(s[i]) << 18) | (digit(s[i + 1]) << 12) | (s[i + 2] == '=' ? 0 : digit(s[i + 2]) << 6) |
                  (s[i + 3] == '=' ? 0 : digit(s[i + 3]));
    out += static_cast<char>((n >> 16) & 255);
    if (s[i + 2] != '=') out += static_cast<char>((n >> 8) & 255);
    if (s[i + 3] != '=') out += static_cast<char>(n & 255);
  }
  return out;
}

nlohmann::json viewer_block(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"cranio-data\">";
  const auto a = html.find(open);
  const auto b = html.find("</script>", a);
  if (a == std::string::npos || b == std::string::npos) return {};
  return nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
}

template <class T>
std::vector<T> decoded(const nlohmann::json& b64) {
  const std::string bytes = decode_base64(b64.get<std::string>());
  std::vector<T> out(bytes.size() / sizeof(T));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(T));
  return out;
}

ViewerSurface surface_with_maps(const Mesh& m, const std::string& key, int maps) {
  ViewerSurface s{key, "scan " + key, m, {}, {}, {}, {}};
  for (int i = 0; i < maps; ++i) {
    Eigen::VectorXd v = (m.V.col(0).array() + 10.0 * i) / 100.0;
    s.maps.push_back({"m" + std::to_string(i), "map " + std::to_string(i), "mm", MapKind::Diverging, v, -1.0, 1.0});
  }
  return s;
}

TEST(HtmlReport, An80kComparisonIsOnePageUnder15MbWithEverythingInline) {
  ScratchDir dir;
  HeadOptions o;
  o.vertices = 80000;
  Mesh a = infant_head(o).mesh;
  ASSERT_GT(a.V.rows(), 70000);
  a.colors.resize(a.V.rows(), 3);
  for (Eigen::Index v = 0; v < a.V.rows(); ++v) a.colors.row(v) << 200, 150, static_cast<std::uint8_t>(v % 256);
  HtmlReport r;
  r.title = "t";
  r.surfaces = {surface_with_maps(a, "a", 5), surface_with_maps(infant_head(o).mesh, "b", 3)};
  // 20 static pictures of the size VTK writes (800 x 800 PNG, 70-110 kB).
  for (int g = 0; g < 4; ++g) {
    HtmlFigureGroup fg{"group " + std::to_string(g), {}};
    for (int i = 0; i < 5; ++i) {
      const fs::path p = dir / ("p" + std::to_string(g) + std::to_string(i) + ".png");
      write_file(p, std::string(110000, static_cast<char>('a' + i)));
      fg.images.push_back(p);
    }
    r.figures.push_back(fg);
  }
  write_html_report(r, dir / "report.html");
  const std::string html = read_file(dir / "report.html");
  std::printf("report.html for an 80k-vertex comparison with 20 pictures: %.2f MB\n", html.size() / 1e6);
  EXPECT_LT(html.size(), 15u * 1000 * 1000) << html.size() << " bytes";
  // Nothing outside the page: every image inline, no external script, style or link.
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(std::count(html.begin(), html.end(), '\0'), 0);
  std::size_t images = 0;
  for (auto at = html.find("<img src=\"data:image/png;base64,"); at != std::string::npos;
       at = html.find("<img src=\"data:image/png;base64,", at + 1))
    ++images;
  EXPECT_EQ(images, 20u);
  EXPECT_NE(html.find("Three.js Authors"), std::string::npos)
      << "the viewer (three.js, MIT) is inline with its licence";
  // The viewer's data: decimated for display, colours and maps kept.
  const nlohmann::json data = viewer_block(html);
  ASSERT_EQ(data["surfaces"].size(), 2u);
  const nlohmann::json& sa = data["surfaces"][0];
  const auto positions = decoded<float>(sa["positions"]);
  const auto faces = decoded<std::uint32_t>(sa["faces"]);
  const int kept = sa["vertices"].get<int>();
  EXPECT_LE(kept, HtmlOptions{}.decimation.target_vertices * 11 / 10);
  EXPECT_GT(kept, HtmlOptions{}.decimation.target_vertices / 2);
  EXPECT_EQ(sa["full_vertices"].get<Eigen::Index>(), a.V.rows());
  ASSERT_EQ(positions.size(), 3u * kept);
  for (std::uint32_t f : faces) ASSERT_LT(f, static_cast<std::uint32_t>(kept));
  ASSERT_EQ(sa["maps"].size(), 5u);
  EXPECT_EQ(decoded<std::uint16_t>(sa["maps"][2]["values"]).size(), static_cast<std::size_t>(kept));
  EXPECT_EQ(decode_base64(sa["texture"].get<std::string>()).size(), 3u * kept);
  // Each kept vertex carries its own map value (to the quantisation step).
  const auto codes = decoded<std::uint16_t>(sa["maps"][0]["values"]);
  for (int v = 0; v < kept; v += 97) {
    const double x = positions[3 * v] / 100.0;
    EXPECT_NEAR(-1.0 + 2.0 * codes[v] / 65534.0, std::clamp(x, -1.0, 1.0), 1e-3) << v;
  }
}

TEST(HtmlReport, MapsAreQuantisedOverTheirRangeWithNaNKept) {
  ScratchDir dir;
  const Mesh m = icosphere(50.0, 3).mesh;
  ViewerSurface s{"a", "a", m, {}, {}, {}, {}};
  Eigen::VectorXd v = m.V.col(2) / 25.0;  // -2 .. 2, clamped to the range -1 .. 1
  v(0) = std::numeric_limits<double>::quiet_NaN();
  s.maps.push_back({"z", "z-score", "SD", MapKind::Diverging, v, -1.0, 1.0});
  HtmlReport r;
  r.surfaces = {s};
  write_html_report(r, dir / "r.html");
  const nlohmann::json data = viewer_block(read_file(dir / "r.html"));
  const auto codes = decoded<std::uint16_t>(data["surfaces"][0]["maps"][0]["values"]);
  ASSERT_EQ(codes.size(), static_cast<std::size_t>(m.V.rows()));
  EXPECT_EQ(codes[0], 65535);
  for (Eigen::Index i = 1; i < m.V.rows(); ++i)
    ASSERT_NEAR(-1.0 + 2.0 * codes[i] / 65534.0, std::clamp(v(i), -1.0, 1.0), 2.0 / 65534.0) << i;
  EXPECT_EQ(data["surfaces"][0]["maps"][0]["unit"], "SD");
  EXPECT_EQ(data["palettes"]["thesis"]["sequential"].get<std::string>().size(), 256u * 6);
}

TEST(HtmlReport, TextIsEscapedAndNoDataEndsTheScript) {
  ScratchDir dir;
  const Mesh m = icosphere(50.0, 2).mesh;
  HtmlReport r;
  r.title = "<b>x</b> & \"y\"";
  r.warnings = {{"frame of a", "<script>alert(1)</script>"}};
  r.surfaces = {{"a", "</script><script>alert(2)</script>", m, {}, {}, {}, {}}};
  write_html_report(r, dir / "r.html");
  const std::string html = read_file(dir / "r.html");
  EXPECT_NE(html.find("&lt;b&gt;x&lt;/b&gt; &amp; &quot;y&quot;"), std::string::npos);
  EXPECT_EQ(html.find("<script>alert"), std::string::npos);
  EXPECT_EQ(html.find("</script><script>alert(2)"), std::string::npos);
  EXPECT_EQ(viewer_block(html)["surfaces"][0]["label"], "</script><script>alert(2)</script>");
  // The warnings come before any table.
  EXPECT_LT(html.find("Read first"), html.find("<table"));
}

TEST(HtmlReport, RefusesAMapOfTheWrongLengthAndWritesNothing) {
  ScratchDir dir;
  const Mesh m = icosphere(50.0, 2).mesh;
  HtmlReport r;
  r.surfaces = {{"a", "a", m, {{"k", "k", "", MapKind::Sequential, Eigen::VectorXd::Zero(3), 0.0, 1.0}}, {}, {}, {}}};
  EXPECT_THROW(write_html_report(r, dir / "r.html"), InputError);
  EXPECT_FALSE(fs::exists(dir / "r.html"));
  HtmlOptions o;
  o.decimation.target_vertices = 10;
  r.surfaces[0].maps.clear();
  EXPECT_THROW(write_html_report(r, dir / "r.html", o), InputError);
}

TEST(HtmlReport, HistogramSvgHasEveryBinInItsColourAndTheBandsWhereTheyLie) {
  NormalHistogram h;
  h.weight = Eigen::MatrixXd::Zero(12, 12);
  h.weight(7, 8) = 4.0;  // elevation bin 7 (15..30 deg), azimuth bin 8 (60..90 deg): the peak, red
  const std::string svg = histogram_svg(h, {{"LAFS", 30, 90, -45, -15}});
  const std::regex bin("<rect class=\"bin\" x=\"([0-9.]+)\" y=\"([0-9.]+)\"[^>]*fill=\"([^\"]+)\"");
  int bins = 0, red = 0;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), bin); it != std::sregex_iterator(); ++it) {
    ++bins;
    if ((*it)[3] == "rgb(255,0,0)") {
      ++red;
      EXPECT_DOUBLE_EQ(std::stod((*it)[1]), 46 + 8 * 60.0);  // left edge at azimuth 60
      EXPECT_DOUBLE_EQ(std::stod((*it)[2]), 12 + (11 - 7) * 24.0);
    }
  }
  EXPECT_EQ(bins, 144);
  EXPECT_EQ(red, 1);
  // LAFS spans azimuth 30..90 (x 46 + 210 .. 46 + 270 at 2 px/deg), elevation -15..-45 downwards.
  EXPECT_NE(svg.find("class=\"band\" x=\"466\" y=\"180\" width=\"120\" height=\"48\""), std::string::npos)
      << svg.substr(0, 400);
  EXPECT_NE(svg.find(">LAFS</text>"), std::string::npos);
  EXPECT_NE(svg.find("azimuth (degrees"), std::string::npos);
}

TEST(HtmlReport, LineChartDrawsEveryLineBandAndPointWithUnits) {
  LineChart c{"CI",
              "age (months)",
              "cephalic index (%)",
              {{"mean", {0, 12, 24}, {84, 82, 81}, false}},
              {{"P16-P84", {0, 12, 24}, {77, 75, 74}, {91, 89, 88}}},
              {{"scan a", 6, 90}}};
  const std::string svg = line_chart_svg(c);
  EXPECT_EQ(std::count(svg.begin(), svg.end(), '\n'), 0);
  EXPECT_NE(svg.find("class=\"line\" d=\"M"), std::string::npos);
  EXPECT_NE(svg.find("class=\"band\" d=\"M"), std::string::npos);
  EXPECT_NE(svg.find("class=\"point\""), std::string::npos);
  EXPECT_NE(svg.find(">age (months)<"), std::string::npos);
  EXPECT_NE(svg.find(">cephalic index (%)<"), std::string::npos);
  EXPECT_NE(svg.find(">scan a<"), std::string::npos);
  // An empty chart still draws its axes (no NaN coordinates).
  EXPECT_EQ(line_chart_svg({}).find("nan"), std::string::npos);
}

TEST(HtmlReport, PalettesKeepTheThesisColoursAndTheSafeOnesRiseInLightness) {
  for (double t : {0.0, 0.25, 0.5, 0.75, 1.0})
    EXPECT_TRUE(palette_colour(Palette::Thesis, MapKind::Sequential, t).isApprox(false_color(t))) << t;
  EXPECT_TRUE(palette_colour(Palette::Thesis, MapKind::Diverging, 0.5).isApprox(Eigen::Vector3d::Ones()));
  EXPECT_GT(palette_colour(Palette::ColourBlindSafe, MapKind::Diverging, 0.5).minCoeff(), 0.95);
  // Viridis reads in grey and with every colour-vision deficiency because
  // its lightness rises throughout.
  double last = -1.0;
  for (int i = 0; i <= 20; ++i) {
    const Eigen::Vector3d c = palette_colour(Palette::ColourBlindSafe, MapKind::Sequential, i / 20.0);
    const double luma = 0.2126 * c.x() + 0.7152 * c.y() + 0.0722 * c.z();
    EXPECT_GT(luma, last) << i;
    last = luma;
  }
  EXPECT_TRUE(palette_colour(Palette::Thesis, MapKind::Sequential, std::nan("")).allFinite());
}

TEST(HtmlReport, AMissingChromiumIsAnEnvironmentErrorWithTheFix) {
  ScratchDir dir;
  write_file(dir / "r.html", "<html></html>");
  ChromiumOptions o;
  o.executable = (dir / "no-chromium").string();
  try {
    print_pdf(dir / "r.html", dir / "r.pdf", o);
    FAIL() << "no error";
  } catch (const EnvironmentError& e) {
    EXPECT_NE(std::string(e.what()).find("apt-get install chromium"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "r.pdf"));
}

// Two heads through `cranio compare --pdf`, then the page and the PDF in
// headless Chromium (tests/browser/report_test.mjs): offline, no console
// errors, the head's silhouette, map, palette and view switches, the plots,
// the PDF's pages and text.
TEST(HtmlReport, TheComparisonReportWorksInChromiumAndPrintsToPdf) {
  ScratchDir dir;
  HeadOptions o;
  Mesh b = infant_head(o).mesh;
  o.flatten_region = "left_posterior";
  o.flatten_depth_mm = 6.0;
  Mesh a = infant_head(o).mesh;
  a.colors.resize(a.V.rows(), 3);  // a "texture": skin tone with a band
  for (Eigen::Index v = 0; v < a.V.rows(); ++v)
    a.colors.row(v) << 224, static_cast<std::uint8_t>(a.V(v, 2) > 0 ? 172 : 120), 150;
  write_mesh(a, dir / "patient_smith.ply");
  write_mesh(b, dir / "b.ply");
  const RunResult r = run_cranio("compare " + (dir / "patient_smith.ply").string() + " " + (dir / "b.ply").string() +
                                 " --age-months 5 --sex F --pdf -o " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string html = read_file(dir / "out/report.html");
  EXPECT_EQ(html.find("patient_smith"), std::string::npos) << "file names only with --keep-identifiers";
  ASSERT_TRUE(fs::exists(dir / "out/report.pdf"));
  check_in_chromium("compare", dir / "out/report.html", dir / "out/report.pdf", dir / "browser.log");
}

// With --keep-identifiers the report names the files; by default it does not.
TEST(HtmlReport, FileNamesAppearOnlyWithKeepIdentifiers) {
  ScratchDir dir;
  HeadOptions o;
  o.vertices = 3000;
  write_mesh(infant_head(o).mesh, dir / "smith_john.ply");
  o.flatten_region = "right_anterior";
  o.flatten_depth_mm = 4.0;
  write_mesh(infant_head(o).mesh, dir / "doe_jane.ply");
  const std::string inputs = (dir / "smith_john.ply").string() + " " + (dir / "doe_jane.ply").string();
  ASSERT_EQ(run_cranio("compare " + inputs + " -o " + (dir / "plain").string()).exit_code, 0);
  ASSERT_EQ(run_cranio("compare " + inputs + " --keep-identifiers -o " + (dir / "named").string()).exit_code, 0);
  const std::string plain = read_file(dir / "plain/report.html"), named = read_file(dir / "named/report.html");
  for (const char* name : {"smith_john", "doe_jane"}) {
    EXPECT_EQ(plain.find(name), std::string::npos) << name;
    EXPECT_NE(named.find(name), std::string::npos) << name;
  }
  EXPECT_EQ(plain.find(dir.path().string()), std::string::npos) << "no input path";
}

// A store of three heads through `cranio atlas report --pdf`, then the page
// and the PDF in headless Chromium.
TEST(HtmlReport, TheAtlasReportWorksInChromiumAndPrintsToPdf) {
  ScratchDir dir;
  const std::string store = (dir / "store").string();
  ASSERT_EQ(run_cranio("atlas init " + store).exit_code, 0);
  for (int i = 0; i < 3; ++i) {
    HeadOptions o;
    o.vertices = 6000;
    o.width_mm = 108.0 + 4.0 * i;
    o.seed = i + 1;
    const fs::path f = dir / ("h" + std::to_string(i) + ".ply");
    write_mesh(infant_head(o).mesh, f);
    const RunResult r = run_cranio("atlas add " + store + " " + f.string() + " --age-months " + std::to_string(3 + i) +
                                   " --sex " + (i == 1 ? "M" : "F"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const RunResult r = run_cranio("atlas report " + store + " --bin F_3-6m --pdf -o " + (dir / "rep").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string html = read_file(dir / "rep/atlas_F_3-6m.html");
  EXPECT_NE(html.find("<td>3-4</td><td>1</td><td>0</td><td>1</td>"), std::string::npos) << "members by age and sex";
  EXPECT_NE(html.find("<td>5-6</td><td>1</td><td>0</td><td>1</td>"), std::string::npos);
  EXPECT_EQ(html.find("<td>4-5</td>"), std::string::npos) << "the male member is in bin M_3-6m";
  const RunResult bad = run_cranio("atlas report " + store + " --bin F_0-1m -o " + (dir / "rep2").string());
  EXPECT_EQ(bad.exit_code, 3) << bad.err;
  check_in_chromium("atlas", dir / "rep/atlas_F_3-6m.html", dir / "rep/atlas_F_3-6m.pdf", dir / "browser.log");
}

}  // namespace
}  // namespace cranio::test

namespace cranio::test {
namespace {

// The pixels of one PDF page, drawn by pdftoppm (poppler-utils), as RGB.
struct PageImage {
  int width = 0, height = 0;
  std::string rgb;
};
PageImage pdf_page(const fs::path& pdf, int page, const fs::path& scratch) {
  const fs::path stem = scratch / "page";
  const std::string cmd = "pdftoppm -r 60 -f " + std::to_string(page) + " -l " + std::to_string(page) +
                          " -singlefile '" + pdf.string() + "' '" + stem.string() + "'";
  PageImage img;
  if (std::system(cmd.c_str()) != 0) return img;
  const std::string ppm = read_file(stem.string() + ".ppm");
  int maxval = 0, consumed = 0;
  if (std::sscanf(ppm.c_str(), "P6 %d %d %d%n", &img.width, &img.height, &maxval, &consumed) != 3) return img;
  img.rgb = ppm.substr(static_cast<std::size_t>(consumed) + 1);
  return img;
}

// A girl of 5 months with a sheared head flattened at the right back,
// compared with a symmetric one, DISPLAY unset: the report opens with the
// findings (CVAI and its CHOA level first), the measures are in
// metrics.json as printed, and the PDF's first page alone carries the
// findings and the head pictures with their map.
TEST(HtmlReport, TheReportOpensWithTheFindingsAndItsFirstPagePrintsThePicturesWithoutX) {
  if (!tool_on_path("chromium") || !tool_on_path("pdftoppm"))
    GTEST_SKIP() << "SKIPPED: chromium or pdftoppm not installed (bash scripts/bootstrap)";
  ScratchDir dir;
  HeadOptions o;
  o.vertices = 12000;
  write_mesh(infant_head(o).mesh, dir / "b.ply");
  o.asymmetry = 0.12;
  o.flatten_region = "right_posterior";
  o.flatten_depth_mm = 5.0;
  write_mesh(infant_head(o).mesh, dir / "a.ply");
  const RunResult r =
      run_cranio_env("env -u DISPLAY", "compare " + (dir / "a.ply").string() + " " + (dir / "b.ply").string() +
                                           " --age-months 5 --sex F --pdf -o " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json m = nlohmann::json::parse(read_file(dir / "out/metrics.json"));
  ASSERT_TRUE(m.contains("findings")) << m.dump();
  const nlohmann::json& cvai = m["findings"][0];
  EXPECT_EQ(cvai["measure"], "CVAI");
  EXPECT_EQ(cvai["value"].get<double>(), m["a"]["standards"]["cvai_percent"].get<double>());
  const int level = m["a"]["standards"]["choa_level"].get<int>();
  EXPECT_GE(level, 2) << "the shear should give a plagiocephaly";
  const std::string sentence = cvai["sentence"];
  EXPECT_NE(sentence.find("Right posterior flattening"), std::string::npos) << sentence;
  EXPECT_NE(sentence.find("CHOA level " + std::to_string(level)), std::string::npos) << sentence;
  EXPECT_TRUE(cvai["outside_normal"].get<bool>());
  const nlohmann::json& hc = m["findings"][2];
  EXPECT_EQ(hc["measure"], "head circumference");
  EXPECT_NEAR(hc["z"].get<double>(), m["a"]["standards"]["head_circumference_who"]["z"].get<double>(), 1e-12);
  EXPECT_LT(hc["normal_low"].get<double>(), hc["normal_high"].get<double>());
  EXPECT_NE(r.out.find(sentence), std::string::npos) << "the command prints the findings:\n" << r.out;
  // The page: the findings before everything else, the thesis's measures last.
  const std::string html = read_file(dir / "out/report.html");
  const std::size_t findings = html.find("<h2>Findings</h2>"), methods = html.find("Methods and measures");
  ASSERT_NE(findings, std::string::npos);
  ASSERT_NE(methods, std::string::npos);
  EXPECT_LT(findings, html.find("3D view"));
  EXPECT_LT(html.find("3D view"), methods);
  EXPECT_GT(html.find("Weighted normal histogram of a (thesis 3.13)"), methods);
  EXPECT_GT(html.find("Relative changed surface area DS"), methods);
  EXPECT_NE(html.find("alt=\"dc_H_back\""), std::string::npos) << "the first page's pictures";
  // Page 1 of the PDF: text and coloured head pictures (the DC map's greens and reds), drawn without X.
  const PageImage page = pdf_page(dir / "out/report.pdf", 1, dir.path());
  ASSERT_GT(page.width, 0) << "pdftoppm could not draw page 1";
  long long coloured = 0, dark = 0;
  for (std::size_t i = 0; i + 2 < page.rgb.size(); i += 3) {
    const int red = static_cast<unsigned char>(page.rgb[i]), green = static_cast<unsigned char>(page.rgb[i + 1]),
              blue = static_cast<unsigned char>(page.rgb[i + 2]);
    if (std::max({red, green, blue}) - std::min({red, green, blue}) > 80) ++coloured;
    if (std::max({red, green, blue}) < 110) ++dark;
  }
  const long long pixels = static_cast<long long>(page.width) * page.height;
  EXPECT_GT(coloured, pixels / 50) << "page 1 has no head pictures in colour";
  EXPECT_GT(dark, pixels / 200) << "page 1 has no text";
  std::printf("page 1: %d x %d px, %.1f %% coloured, %.1f %% dark\n", page.width, page.height,
              100.0 * static_cast<double>(coloured) / static_cast<double>(pixels),
              100.0 * static_cast<double>(dark) / static_cast<double>(pixels));
}

}  // namespace
}  // namespace cranio::test

namespace cranio::test {
namespace {

// Three visits through `cranio follow-up --pdf`, then the page in headless
// Chromium: the findings with the CVAI trend, the four plots, the PDF.
TEST(HtmlReport, TheFollowUpReportWorksInChromium) {
  ScratchDir dir;
  std::string visits;
  const double ages[] = {4.0, 8.0, 12.0}, shears[] = {0.14, 0.08, 0.02};
  for (int k = 0; k < 3; ++k) {
    HeadOptions o;
    o.vertices = 5000;
    o.asymmetry = shears[k];
    const double grow = 1.0 + 0.04 * k;
    o.length_mm *= grow;
    o.width_mm *= grow;
    o.height_mm *= grow;
    const fs::path file = dir / ("v" + std::to_string(k + 1) + ".ply");
    write_mesh(infant_head(o).mesh, file);
    visits += " --visit " + file.string() + ":" + std::to_string(ages[k]);
  }
  const RunResult r = run_cranio("follow-up" + visits + " --sex M --pdf -o " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  check_in_chromium("follow-up", dir / "out/report.html", dir / "out/report.pdf", dir / "browser.log");
}

}  // namespace
}  // namespace cranio::test
