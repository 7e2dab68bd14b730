// Presets and config files: 1:1 mapping, unknown keys, types, round trips.
#include <gtest/gtest.h>

#include <cranio/pipeline.h>

#include "test_support.h"

namespace cranio::test {
namespace {

// Sections that start from a top-level section of the same name, and their
// subsections; the presets leave them out unless a stage should differ.
// Returns the section they start from, or empty.
std::string base_of(const std::string& section) {
  for (const std::string root : {"compare.registration", "compare.features", "atlas.registration", "atlas.features",
                                 "compare.indices.fill_holes"})
    if (section == root || section.starts_with(root + "."))
      return root.substr(root.rfind('.') + 1) + section.substr(root.size());
  return {};
}
bool inherits(const std::string& section) {
  return !base_of(section).empty();
}

TEST(Config, DefaultPresetEqualsOptionsDefaults) {
  // configs/default.toml lists every key with the value the structs carry,
  // so reading the preset onto defaults must change nothing.
  const ConfigDocument from_structs = to_document(Settings{}, "structs");
  const ConfigDocument preset = parse_config(builtin_presets().at("default"), "default");
  auto listed = from_structs.sections;
  std::erase_if(listed, [](const auto& kv) { return inherits(kv.first); });
  auto own = preset.sections;
  std::erase_if(own, [](const auto& kv) { return inherits(kv.first); });
  EXPECT_EQ(own, listed);
  // An inheriting section lists only the keys where its stage differs, each
  // with the struct's value.
  for (const auto& [section, values] : preset.sections) {
    if (!inherits(section)) continue;
    for (const auto& [key, value] : values) {
      EXPECT_EQ(value, from_structs.sections.at(section).at(key)) << section << "." << key;
      const std::string base = base_of(section);
      EXPECT_NE(value, from_structs.sections.at(base).at(key)) << section << "." << key << " equals its base";
    }
  }
  // ... and the shared sections resolve to their bases, which equal the structs.
  EXPECT_EQ(to_document(resolve_settings("default", std::nullopt), "x").sections, from_structs.sections);
}

TEST(Config, SharedSectionsStartFromTheirBaseAndOverrideKeyByKey) {
  ScratchDir dir;
  write_file(dir / "c.toml",
             "[registration]\nmax_iterations = 77\n[atlas.registration]\nmode = \"affine\"\n"
             "[compare.features]\njet_neighbours = 123\n");
  const Settings s = resolve_settings("default", dir / "c.toml");
  EXPECT_EQ(s.registration.max_iterations, 77);
  EXPECT_EQ(s.compare.registration.max_iterations, 77);
  EXPECT_EQ(s.atlas.registration.max_iterations, 77);
  EXPECT_EQ(s.atlas.registration.mode, CpdMode::Affine);
  EXPECT_EQ(s.compare.registration.mode, CpdMode::Rigid);
  EXPECT_EQ(s.registration.mode, CpdMode::Rigid);
  EXPECT_EQ(s.compare.features.jet_neighbours, 123);
  EXPECT_EQ(s.features.jet_neighbours, Settings{}.features.jet_neighbours);
  EXPECT_EQ(s.atlas.features.jet_neighbours, Settings{}.features.jet_neighbours);
  // The record lists every shared section whole, so it reproduces the run.
  write_file(dir / "rec.toml", to_toml(to_document(s, "rec")));
  EXPECT_EQ(to_document(resolve_settings("default", dir / "rec.toml"), "x").sections, to_document(s, "x").sections);
}

TEST(Config, ThesisPresetListsEverySection) {
  const ConfigDocument from_structs = to_document(Settings{}, "structs");
  const ConfigDocument thesis = parse_config(builtin_presets().at("thesis"), "thesis");
  for (const auto& [section, values] : from_structs.sections) {
    if (inherits(section)) continue;
    ASSERT_TRUE(thesis.sections.count(section)) << section;
    for (const auto& [key, value] : values)
      EXPECT_TRUE(thesis.sections.at(section).count(key)) << section << "." << key;
  }
  EXPECT_NO_THROW(resolve_settings("thesis", std::nullopt));
}

TEST(Config, UnknownKeyIsAnErrorNamingFileSectionAndKey) {
  ScratchDir dir;
  write_file(dir / "c.toml", "[demo]\nheads = 2\nhaeds = 3\n");
  try {
    resolve_settings("default", dir / "c.toml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("c.toml"), std::string::npos) << msg;
    EXPECT_NE(msg.find("[demo] haeds"), std::string::npos) << msg;
    EXPECT_NE(msg.find("unknown key"), std::string::npos) << msg;
  }
}

TEST(Config, UnknownSectionIsAnError) {
  ScratchDir dir;
  write_file(dir / "c.toml", "[demoo]\nheads = 2\n");
  EXPECT_THROW(resolve_settings("default", dir / "c.toml"), ConfigError);
  write_file(dir / "top.toml", "heads = 2\n");
  EXPECT_THROW(resolve_settings("default", dir / "top.toml"), ConfigError);
}

TEST(Config, WrongTypeIsAnError) {
  ScratchDir dir;
  write_file(dir / "c.toml", "[demo]\nheads = \"four\"\n");
  try {
    resolve_settings("default", dir / "c.toml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("expected an integer"), std::string::npos) << e.what();
  }
  write_file(dir / "d.toml", "[demo]\nheads = 2.5\n");
  EXPECT_THROW(resolve_settings("default", dir / "d.toml"), ConfigError);
}

TEST(Config, IntegerIsAcceptedForANumber) {
  ScratchDir dir;
  write_file(dir / "c.toml", "[demo]\nflatten_depth_mm = 3\n");
  EXPECT_DOUBLE_EQ(resolve_settings("default", dir / "c.toml").demo.flatten_depth_mm, 3.0);
}

TEST(Config, FileOverridesPresetKeyByKey) {
  ScratchDir dir;
  write_file(dir / "c.toml", "[synth.head]\nwidth_mm = 100.5\n");
  const Settings s = resolve_settings("default", dir / "c.toml");
  EXPECT_DOUBLE_EQ(s.head.width_mm, 100.5);
  EXPECT_DOUBLE_EQ(s.head.length_mm, HeadOptions{}.length_mm);
}

TEST(Config, SyntaxErrorNamesTheLine) {
  ScratchDir dir;
  write_file(dir / "c.toml", "[demo]\nheads = 2\nseed = = 3\n");
  try {
    resolve_settings("default", dir / "c.toml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
}

TEST(Config, ResolvedConfigRoundTrips) {
  ScratchDir dir;
  Settings s;
  s.head.width_mm = 99.25;
  s.head.flatten_region = "left_posterior";
  s.demo.heads = 9;
  s.mesh_info.relative_area_eps = 3e-9;
  write_file(dir / "resolved.toml", to_toml(to_document(s, "test")));
  const Settings r = resolve_settings("default", dir / "resolved.toml");
  EXPECT_EQ(to_document(r, "x").sections, to_document(s, "x").sections);
}

TEST(Config, UnknownPresetIsAnError) {
  EXPECT_THROW(resolve_settings("fast", std::nullopt), ConfigError);
}

enum class Mode { Rigid, Affine };
struct ChoiceOptions {
  Mode mode = Mode::Rigid;
  std::vector<double> t{0.25, 0.5};
  template <class V>
  void visit(V& v) {
    v.choice("mode", mode, {{"rigid", Mode::Rigid}, {"affine", Mode::Affine}});
    v("t", t);
  }
};

TEST(Config, ChoicesAndArrays) {
  ChoiceOptions o;
  read_section(parse_config("[r]\nmode = \"affine\"\nt = [0.1, 0.9]\n", "s"), "r", o);
  EXPECT_EQ(o.mode, Mode::Affine);
  EXPECT_EQ(o.t, (std::vector<double>{0.1, 0.9}));
  EXPECT_THROW(read_section(parse_config("[r]\nmode = \"nonrigid2\"\n", "s"), "r", o), ConfigError);
  ConfigDocument doc;
  write_section(doc, "r", o);
  EXPECT_EQ(std::get<std::string>(doc.sections["r"]["mode"]), "affine");
}

}  // namespace
}  // namespace cranio::test
